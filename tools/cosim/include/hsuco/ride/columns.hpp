// The ride plug-in's names in one place: the sweep.csv columns of tools/cosim/README.md and the FMU
// variables the sweep preset varies. Nothing outside hsuco/ride/ spells them.
#pragma once

#include <cstddef>

namespace hsuco::ride {

// Parameter columns of the ride sweep.
inline constexpr const char* kPreOrificeColumn = "pre_orifice_mm";
inline constexpr const char* kGroundVelocityColumn = "ground_velocity_m_s";

// The metric set, in sweep.csv's column order.
inline constexpr const char* kWkRmsColumn = "wk_rms_m_s2";
inline constexpr const char* kVdvColumn = "vdv_m_s1_75";
inline constexpr const char* kMaxAbsAccelColumn = "max_abs_accel_m_s2";
inline constexpr const char* kStopContactsColumn = "stop_contacts";
inline constexpr const char* kLiftoffColumn = "liftoff_fraction";
inline constexpr const char* kCavitationColumn = "cavitation_fraction";
// Collected only on request ([metrics] collect, ride-limit): the hull's driverAbsorbedPower.
inline constexpr const char* kAbsorbedPowerColumn = "absorbed_power_w";

/// Indices into RunResult::metrics (the order above).
enum class Metric : std::size_t {
    WkRms,
    Vdv,
    MaxAbsAccel,
    StopContacts,
    Liftoff,
    Cavitation,
    AbsorbedPower
};

// The variables the sweep preset sets (every component that has them).
inline constexpr const char* kPreOrificeVariable = "preOrificeDiameter";
inline constexpr const char* kGroundVelocityVariable = "groundVelocityAmplitude";

/// RunResult::summary key of the static equilibrium's wheel travel (m).
inline constexpr const char* kStaticWheelTravel = "static_wheel_travel_m";

}  // namespace hsuco::ride
