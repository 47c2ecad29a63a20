// The monolithic reference of the ride co-simulation: the same hsu_core and vehicle_core code as
// the HSU and hull FMUs, assembled into one ODE and integrated by one CVODE instance (BDF,
// Newton, dense direct solver). It is the accuracy and speed reference for hsu-cosim and a second
// way to run one sweep point.
//
// State vector x (32):
//   [0, 16)   hull and wheels, vehicle::HullState layout [z_s, θ, z_u1..6, ż_s, θ̇, ż_u1..6]
//   [16, 22)  M_i, transferred oil mass of HSU i (hsu_core/MODEL.md §2), kg
//   [22, 30)  ISO 2631-1 Wk filter (continuous state space, input z̈_d, states in m/s²)
//   30        ∫ a_w² dt since rmsStartTime, m²/s³
//   31        ∫ a_w⁴ dt since rmsStartTime, m⁴/s⁷
// Coupling, exactly as the co-simulation exchanges it but without a communication step:
//   δ_i, δ̇_i = HullModel::wheelTravel(x)            (hull → HSU i)
//   fs_i     = HsuModel::evaluateWheel(δ_i, δ̇_i, M_i).wheelForce   (HSU i → hull)
//   dM_i/dt  = HsuModel::evaluateWheel(...).massFlow
//   ẋ_hull   = HullModel::evaluate(x, fs, ground(t)).derivative
// Initial state: static equilibrium (hull at rest at δ_s, each HSU at its static point P1 = P2),
// δ_s from mean static wheel force = ms·g/6, as hsu-cosim does it.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "hsu/model.hpp"
#include "hsu/parameters.hpp"
#include "vehicle/parameters.hpp"

namespace monolithic {

/// Solver and run settings. The defaults are the tight reference; relativeTolerance = 1e-6 is
/// the tolerance of the FMUs' own solvers.
struct RunSettings {
    double relativeTolerance = 1e-9;   ///< CVODE rtol, 1
    double absoluteTolerance = 1e-11;  ///< CVODE atol (scalar, every state), state units
    /// Stop time, s; NaN: the sweep duration.
    double stopTime_s = std::numeric_limits<double>::quiet_NaN();
    double maxStep_s = 0.0;   ///< CVODE maximum internal step, s (0: none)
    long maxSteps = 5000000;  ///< CVODE steps allowed for the whole run
    int maxOrder = 5;         ///< CVODE BDF order, 1..5
    /// true: the model's own Jacobian (exact for the linear hull, wheels and Wk filter, forward
    /// differences of the six units' evaluateWheel only); false: CVODE's difference quotients
    /// of the whole right-hand side (32 evaluations per Jacobian).
    bool analyticJacobian = true;

    /// Throws std::invalid_argument naming the field, its value and the limit.
    void validate() const;
};

/// What a run gives (the hull FMU's ride metrics at the stop time).
struct RunResult {
    double wkRms_m_s2 = 0.0;           ///< weighted rms of z̈_d since rmsStartTime, m/s²
    double vdv_m_s1_75 = 0.0;          ///< vibration dose value, m/s^1.75
    double staticWheelTravel_m = 0.0;  ///< δ_s used for the initial state
    double stopTime_s = 0.0;
    long steps = 0;           ///< CVODE internal steps
    long rhsEvaluations = 0;  ///< right-hand-side calls (including difference quotients)
    double wall_s = 0.0;      ///< wall time of initialisation + integration
};

/// The coupled model of one sweep point.
class RideModel {
  public:
    static constexpr std::size_t kHullStates = 16;
    static constexpr std::size_t kMass0 = kHullStates;  ///< first M_i
    static constexpr std::size_t kFilter0 = kMass0 + 6;
    static constexpr std::size_t kFilterStates = 8;
    static constexpr std::size_t kIntegralA2 = kFilter0 + kFilterStates;
    static constexpr std::size_t kIntegralA4 = kIntegralA2 + 1;
    static constexpr std::size_t kStateCount = kIntegralA4 + 1;  ///< 32

    /// HSU options: the FMU's default is the look-up tables (useLookupTables = true), so is this
    /// one's. Validates both parameter sets (hsu::ParameterError, std::invalid_argument).
    RideModel(const hsu::HsuParameters& hsuParameters,
              const vehicle::VehicleParameters& vehicleParameters,
              const hsu::HsuModelOptions& hsuOptions = tableOptions());

    /// All three relations through their look-up tables, as the HSU FMU does by default.
    static hsu::HsuModelOptions tableOptions();

    /// Initialises at static equilibrium and integrates to the stop time.
    /// Throws std::runtime_error when CVODE fails (the message names the time and the reason).
    RunResult run(const RunSettings& settings = {}) const;

    /// δ_s: mean static wheel force = ms·g/6 (each HSU at its static point).
    double staticWheelTravel() const;

    /// The initial state of run(): static equilibrium (kStateCount entries).
    std::vector<double> staticState() const;
    /// dx/dt at (t, x) (x: kStateCount entries), as CVODE sees it.
    std::vector<double> derivativesAt(double t_s, std::span<const double> x) const;
    /// ∂(dx/dt)/∂x at (t, x) as run() gives it to CVODE (RunSettings::analyticJacobian),
    /// row-major kStateCount × kStateCount.
    std::vector<double> jacobianAt(double t_s, std::span<const double> x) const;

    const hsu::HsuModel& hsu() const { return hsu_; }
    const vehicle::VehicleParameters& vehicleParameters() const { return vehicle_; }

  private:
    hsu::HsuModel hsu_;
    vehicle::VehicleParameters vehicle_;
};

}  // namespace monolithic
