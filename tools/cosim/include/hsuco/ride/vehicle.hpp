// The vehicle as a run plug-in: recognising the hull and its HSUs by their variables, the
// static-equilibrium initialiser, the hull's default stop time and the ride metric set.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "hsuco/system/run.hpp"

namespace hsuco::ride {

/// The components of the built-in vehicle, found by their variables: the hull has
/// staticWheelTravel and wheelForce[i] inputs; each HSU has wheelTravel/wheelForce and is
/// connected to the hull. Empty hull index when the system is not a vehicle.
struct VehicleLayout {
    std::optional<std::size_t> hull;
    std::vector<std::size_t> hsus;  ///< station order (hsu on wheelForce[1] first)

    static VehicleLayout find(System& system);
};

/// Gravity used for the static wheel load ms·g/n when the hull does not say it.
inline constexpr double kDefaultGravity_m_s2 = 9.81;

/// Static equilibrium (vehicle_core/MODEL.md §3): with wheelTravel = δ and zero rate, each HSU
/// starts at its static point (P1 = P2) and reports wheelForce(δ); the secant method finds δ_s with
/// mean wheelForce(δ_s) = ms·g/n, then the hull's staticWheelTravel is set to δ_s.
/// Call in initialisation mode. Returns δ_s (m).
double solveStaticEquilibrium(System& system, const VehicleLayout& layout,
                              double gravity_m_s2 = kDefaultGravity_m_s2);

/// The vehicle's RunPlugin: metrics() are the columns of columns.hpp (the six of sweep.csv,
/// then absorbed_power_w, collected on request).
std::shared_ptr<const RunPlugin> vehiclePlugin();

}  // namespace hsuco::ride
