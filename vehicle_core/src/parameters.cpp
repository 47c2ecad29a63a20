#include "vehicle/parameters.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace vehicle {
namespace {

[[noreturn]] void fail(const std::string& field, double value, const std::string& limit) {
    throw std::invalid_argument(
        fmt::format("VehicleParameters.{} = {:.17g} is invalid: {}", field, value, limit));
}

void requirePositive(const char* field, double value) {
    if (!std::isfinite(value) || !(value > 0.0)) {
        fail(field, value, "must be finite and > 0");
    }
}

void requireNonNegative(const char* field, double value) {
    if (!std::isfinite(value) || value < 0.0) {
        fail(field, value, "must be finite and >= 0");
    }
}

// Upper limits: far beyond any tracked vehicle, they keep the states, forces and delays finite,
// so that a typo (1e300 for 1e3) is named here rather than met as an overflow later.
void requireAtMost(const char* field, double value, double limit, const char* unit) {
    if (!(value <= limit)) {
        fail(field, value, fmt::format("must be <= {:g} {}", limit, unit));
    }
}

}  // namespace

void VehicleParameters::validate() const {
    requirePositive("sprungMass", sprungMass);
    requireAtMost("sprungMass", sprungMass, 1e7, "kg");
    requirePositive("pitchInertia", pitchInertia);
    requireAtMost("pitchInertia", pitchInertia, 1e10, "kg*m^2");
    requirePositive("unsprungMass", unsprungMass);
    requireAtMost("unsprungMass", unsprungMass, 1e6, "kg");
    requirePositive("trackStiffness", trackStiffness);
    requireAtMost("trackStiffness", trackStiffness, 1e12, "N/m");
    requireNonNegative("trackDamping", trackDamping);
    requireAtMost("trackDamping", trackDamping, 1e10, "N*s/m");
    requirePositive("gravity", gravity);
    requireAtMost("gravity", gravity, 1e3, "m/s^2");
    requirePositive("wheelTravelMax", wheelTravelMax);
    requireAtMost("wheelTravelMax", wheelTravelMax, 10.0, "m");

    for (std::size_t i = 0; i < kStations; ++i) {
        if (!std::isfinite(stationPosition[i])) {
            fail(fmt::format("stationPosition[{}]", i + 1), stationPosition[i], "must be finite");
        }
        if (!(std::abs(stationPosition[i]) <= 100.0)) {
            fail(fmt::format("stationPosition[{}]", i + 1), stationPosition[i],
                 "must lie within 100 m of the centre of gravity");
        }
        if (i > 0 && !(stationPosition[i] < stationPosition[i - 1])) {
            fail(fmt::format("stationPosition[{}]", i + 1), stationPosition[i],
                 fmt::format("stations must be ordered front to rear (strictly below "
                             "stationPosition[{}] = {:.17g})",
                             i, stationPosition[i - 1]));
        }
    }
    // One staticWheelTravel for every station needs equal static loads, i.e. no static pitch
    // moment: Σ l_i = 0 (physics.md §5). An unbalanced layout is refused rather than guessed.
    double sumL = 0.0;
    double sumAbsL = 0.0;
    for (double l : stationPosition) {
        sumL += l;
        sumAbsL += std::abs(l);
    }
    if (std::abs(sumL) > 1e-9 * sumAbsL) {
        fail("stationPosition (sum)", sumL,
             "the station positions must sum to 0 (centre of gravity at the stations' mean): "
             "with one staticWheelTravel the static loads are equal only then");
    }
    const double front = stationPosition.front();
    const double rear = stationPosition.back();
    if (!std::isfinite(driverPosition) || driverPosition > front || driverPosition < rear) {
        fail("driverPosition", driverPosition,
             fmt::format("the driver must sit on the hull, between the rear station ({:.17g} m) "
                         "and the front station ({:.17g} m)",
                         rear, front));
    }
    if (!std::isfinite(staticWheelTravel) || staticWheelTravel < 0.0 ||
        staticWheelTravel > wheelTravelMax) {
        fail("staticWheelTravel", staticWheelTravel,
             fmt::format("must lie in [0, wheelTravelMax = {:.17g}] m", wheelTravelMax));
    }

    if (terrainMode != TerrainMode::sweptSine && terrainMode != TerrainMode::external) {
        fail("terrainMode", static_cast<int>(terrainMode),
             "must be 1 (swept sine) or 2 (external)");
    }
    requireNonNegative("groundVelocityAmplitude", groundVelocityAmplitude);
    requireAtMost("groundVelocityAmplitude", groundVelocityAmplitude, 100.0, "m/s");
    if (!inPhaseTerrain) {
        requirePositive("vehicleSpeed", vehicleSpeed);
    }
    requireAtMost("vehicleSpeed", vehicleSpeed, 1e4, "m/s");
    requirePositive("sweepStartFrequency", sweepStartFrequency);
    requireAtMost("sweepStartFrequency", sweepStartFrequency, 1e4, "Hz");
    if (!std::isfinite(sweepStopFrequency) || !(sweepStopFrequency > sweepStartFrequency)) {
        fail("sweepStopFrequency", sweepStopFrequency,
             fmt::format("must be finite and > sweepStartFrequency = {:.17g} Hz",
                         sweepStartFrequency));
    }
    requireAtMost("sweepStopFrequency", sweepStopFrequency, 1e5, "Hz");
    requirePositive("sweepDuration", sweepDuration);
    requireAtMost("sweepDuration", sweepDuration, 1e9, "s");
    if (sweepLaw != SweepLaw::logarithmic && sweepLaw != SweepLaw::linear) {
        fail("sweepLaw", static_cast<int>(sweepLaw), "must be 1 (logarithmic) or 2 (linear)");
    }
    requireNonNegative("rmsStartTime", rmsStartTime);
    requireAtMost("rmsStartTime", rmsStartTime, 1e9, "s");
}

}  // namespace vehicle
