// Value references of the hull FMU (one place; the table in hull_table.cpp and the model use
// them). Per-station variables are vr = base + i − 1 for station i = 1 (front) … 6 (rear).
#pragma once

#include "fmu/variables.hpp"

namespace hull_fmu {

using fmu::ValueReference;

// Inputs
inline constexpr ValueReference wheelForce = 1;      // [N] base, stations 1..6
inline constexpr ValueReference terrainHeight = 11;  // [m]
inline constexpr ValueReference terrainRate = 21;    // [m/s]

// Per-station outputs
inline constexpr ValueReference wheelTravel = 101;        // [m] δ_i
inline constexpr ValueReference wheelTravelRate = 111;    // [m/s]
inline constexpr ValueReference groundHeight = 121;       // [m] z_gi
inline constexpr ValueReference groundRate = 131;         // [m/s]
inline constexpr ValueReference trackForce = 141;         // [N] Ft_i
inline constexpr ValueReference wheelPosition = 151;      // [m] z_ui
inline constexpr ValueReference wheelAcceleration = 161;  // [m/s2]

// Scalar outputs
inline constexpr ValueReference heave = 201;
inline constexpr ValueReference pitch = 202;
inline constexpr ValueReference heaveRate = 203;
inline constexpr ValueReference pitchRate = 204;
inline constexpr ValueReference heaveAcceleration = 205;
inline constexpr ValueReference pitchAcceleration = 206;
inline constexpr ValueReference driverAcceleration = 207;
inline constexpr ValueReference driverWeightedAcceleration = 208;
inline constexpr ValueReference driverWeightedRms = 209;
inline constexpr ValueReference driverVdv = 210;
inline constexpr ValueReference sweepFrequency = 211;
inline constexpr ValueReference liftoffFraction = 212;
inline constexpr ValueReference stopContactTime = 213;
inline constexpr ValueReference driverPeakWeightedAcceleration = 214;
inline constexpr ValueReference stopContacts = 220;  // Integer

// Parameters
inline constexpr ValueReference terrainMode = 301;  // Integer
inline constexpr ValueReference groundVelocityAmplitude = 302;
inline constexpr ValueReference vehicleSpeed = 303;
inline constexpr ValueReference sweepStartFrequency = 304;
inline constexpr ValueReference sweepStopFrequency = 305;
inline constexpr ValueReference sweepDuration = 306;
inline constexpr ValueReference sweepLaw = 307;        // Integer
inline constexpr ValueReference inPhaseTerrain = 308;  // Boolean
inline constexpr ValueReference sprungMass = 311;
inline constexpr ValueReference pitchInertia = 312;
inline constexpr ValueReference unsprungMass = 313;
inline constexpr ValueReference trackStiffness = 314;
inline constexpr ValueReference trackDamping = 315;
inline constexpr ValueReference driverPosition = 316;
inline constexpr ValueReference staticWheelTravel = 317;
inline constexpr ValueReference wheelTravelMax = 318;
inline constexpr ValueReference gravity = 319;
inline constexpr ValueReference rmsStartTime = 320;
inline constexpr ValueReference stationPosition = 331;  // [m] base, stations 1..6

}  // namespace hull_fmu
