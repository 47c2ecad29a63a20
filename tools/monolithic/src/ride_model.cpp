#include "monolithic/ride_model.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fmu/cvode_integrator.hpp"
#include "fmu/error.hpp"
#include "vehicle/hull_model.hpp"
#include "vehicle/static_equilibrium.hpp"
#include "vehicle/terrain.hpp"
#include "vehicle/weighting.hpp"

namespace monolithic {

namespace {

using vehicle::kStations;

// Forward-difference step of the units' partials: √ε · max(|y|, scale of y)
constexpr double kRootEps = 1.4901161193847656e-08;           // √(2^-52)
constexpr std::array<double, 3> kScale = {1e-3, 1e-3, 1e-6};  // δ m, δ̇ m/s, M kg

void require(bool ok, const char* field, double value, const char* limit) {
    if (!ok) {
        throw std::invalid_argument(std::string("monolithic::RunSettings: ") + field + " = " +
                                    std::to_string(value) + " (must be " + limit + ")");
    }
}

// Everything the right-hand side needs, built once per run.
struct Ode {
    const hsu::HsuModel& hsu;
    vehicle::HullModel hull;
    vehicle::SweptSine sweep;
    vehicle::StationTerrain terrain;
    vehicle::StateSpaceFilter wk;
    double rmsStartTime_s;
    long evaluations = 0;

    Ode(const hsu::HsuModel& h, const vehicle::VehicleParameters& p)
        : hsu(h),
          hull(p),
          sweep(vehicle::SweptSine::fromVehicle(p)),
          terrain(sweep,
                  vehicle::stationDelays(p.stationPosition, p.vehicleSpeed, p.inPhaseTerrain)),
          wk(vehicle::continuousWeighting(
              vehicle::WeightingParameters::iso(vehicle::Weighting::Wk))),
          rmsStartTime_s(p.rmsStartTime) {
        if (static_cast<std::size_t>(wk.order()) != RideModel::kFilterStates) {
            throw std::logic_error("monolithic: the Wk filter has " + std::to_string(wk.order()) +
                                   " states, expected 8");
        }
    }

    // a_w = C·x_f + D·z̈_d (D = 0 for Wk), m/s²
    double weighted(std::span<const double> x, double driverAcceleration) const {
        double aw = wk.D * driverAcceleration;
        for (std::size_t j = 0; j < RideModel::kFilterStates; ++j) {
            aw += wk.C(static_cast<Eigen::Index>(j)) * x[RideModel::kFilter0 + j];
        }
        return aw;
    }

    void derivatives(double t, std::span<const double> x, std::span<double> dxdt) {
        ++evaluations;
        const vehicle::HullState state = vehicle::HullState::fromVector(x.data());
        const vehicle::WheelTravel travel = hull.wheelTravel(state);
        vehicle::StationArray wheelForce{};  // fs_i, N
        for (std::size_t i = 0; i < kStations; ++i) {
            hsu::HsuOutputs o;
            try {
                o = hsu.evaluateWheel(travel.travel[i], travel.rate[i], x[RideModel::kMass0 + i]);
            } catch (const std::exception& e) {
                // off a table or outside the cylinder: let CVODE retry with a smaller step
                throw fmu::Discard("HSU " + std::to_string(i + 1) + ": " + e.what());
            }
            wheelForce[i] = o.wheelForce;
            dxdt[RideModel::kMass0 + i] = o.massFlow;  // dM_i/dt, kg/s
        }
        const vehicle::HullResponse r = hull.evaluate(state, wheelForce, terrain.at(t));
        const vehicle::HullState::Vector d = r.derivative.toVector();
        for (std::size_t k = 0; k < RideModel::kHullStates; ++k) {
            dxdt[k] = d[k];
        }
        // Wk filter: ẋ_f = A·x_f + B·z̈_d
        const double u = r.driverAcceleration;
        for (std::size_t i = 0; i < RideModel::kFilterStates; ++i) {
            double s = wk.B(static_cast<Eigen::Index>(i)) * u;
            for (std::size_t j = 0; j < RideModel::kFilterStates; ++j) {
                s += wk.A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) *
                     x[RideModel::kFilter0 + j];
            }
            dxdt[RideModel::kFilter0 + i] = s;
        }
        const bool counting = t >= rmsStartTime_s;
        const double aw = weighted(x, u);
        const double aw2 = aw * aw;
        dxdt[RideModel::kIntegralA2] = counting ? aw2 : 0.0;
        dxdt[RideModel::kIntegralA4] = counting ? aw2 * aw2 : 0.0;
    }

    // ∂F/∂(δ, δ̇, M) and ∂(dM/dt)/∂(δ, δ̇, M) of one unit, by forward differences of
    // evaluateWheel alone (the only nonlinear part of the model).
    struct UnitPartials {
        double wheelForce = 0.0;           // fs, N
        std::array<double, 3> force{};     // N/m, N s/m, N/kg
        std::array<double, 3> massFlow{};  // kg/(s m), kg/m, 1/s
    };
    UnitPartials unitPartials(double delta_m, double rate_m_s, double M_kg) const {
        const std::array<double, 3> at = {delta_m, rate_m_s, M_kg};
        const hsu::HsuOutputs o0 = hsu.evaluateWheel(delta_m, rate_m_s, M_kg);
        UnitPartials p;
        p.wheelForce = o0.wheelForce;
        for (std::size_t k = 0; k < 3; ++k) {
            std::array<double, 3> y = at;
            const double h = kRootEps * std::max(std::fabs(y[k]), kScale[k]);
            y[k] += h;
            const hsu::HsuOutputs o = hsu.evaluateWheel(y[0], y[1], y[2]);
            p.force[k] = (o.wheelForce - o0.wheelForce) / h;
            p.massFlow[k] = (o.massFlow - o0.massFlow) / h;
        }
        return p;
    }

    // J = ∂f/∂x of derivatives(): the hull, the wheels and the Wk filter are linear (the track
    // force's lift-off clamp piecewise), so their entries are exact; the six units' partials
    // come from unitPartials. δ_i = δ_s + z_ui − z_s − l_i θ, δ̇_i = ż_ui − ż_s − l_i θ̇
    // (vehicle_core/MODEL.md §2).
    void jacobian(double t, std::span<const double> x, fmu::JacobianRef& jac) const {
        using R = RideModel;
        const vehicle::VehicleParameters& p = hull.parameters();
        const vehicle::HullState state = vehicle::HullState::fromVector(x.data());
        const vehicle::WheelTravel travel = hull.wheelTravel(state);
        std::array<UnitPartials, kStations> units;
        vehicle::StationArray wheelForce{};  // fs_i, N
        for (std::size_t i = 0; i < kStations; ++i) {
            try {
                units[i] = unitPartials(travel.travel[i], travel.rate[i], x[R::kMass0 + i]);
            } catch (const std::exception& e) {
                throw fmu::Discard("HSU " + std::to_string(i + 1) + " Jacobian: " + e.what());
            }
            wheelForce[i] = units[i].wheelForce;
        }
        const vehicle::HullResponse response = hull.evaluate(state, wheelForce, terrain.at(t));
        jac.set(0, 8, 1.0);  // dz_s/dt = ż_s
        jac.set(1, 9, 1.0);  // dθ/dt = θ̇
        // rows of ż_s, θ̇ (and so of z̈_d) over the 22 hull and unit columns
        std::array<double, R::kFilter0> heave{}, pitch{};
        for (std::size_t i = 0; i < kStations; ++i) {
            const std::size_t zu = 2 + i, vu = 10 + i, m = R::kMass0 + i;
            jac.set(zu, vu, 1.0);  // dz_ui/dt = ż_ui
            const UnitPartials& d = units[i];
            const double l = p.stationPosition[i];
            // column → (∂δ_i, ∂δ̇_i, ∂M_i) of that column
            const std::array<std::pair<std::size_t, std::array<double, 3>>, 7> cols = {{
                {0, {-1.0, 0.0, 0.0}},
                {1, {-l, 0.0, 0.0}},
                {zu, {1.0, 0.0, 0.0}},
                {8, {0.0, -1.0, 0.0}},
                {9, {0.0, -l, 0.0}},
                {vu, {0.0, 1.0, 0.0}},
                {m, {0.0, 0.0, 1.0}},
            }};
            for (const auto& [c, w] : cols) {
                const double dF = d.force[0] * w[0] + d.force[1] * w[1] + d.force[2] * w[2];
                const double dG =
                    d.massFlow[0] * w[0] + d.massFlow[1] * w[1] + d.massFlow[2] * w[2];
                heave[c] += dF / p.sprungMass;         // ms·z̈_s = Σ fs_i − ms·g
                pitch[c] += dF * l / p.pitchInertia;   // Is·θ̈ = Σ fs_i·l_i
                jac.set(vu, c, -dF / p.unsprungMass);  // mu·z̈_ui = Ft_i − fs_i − mu·g
                jac.set(m, c, dG);                     // dM_i/dt
            }
            // Ft_i = max(0, Ft0 + ku (z_gi − z_ui) + cu (ż_gi − ż_ui)): while the wheel is on the
            // track, (vu, zu) and (vu, vu) are written again with the track terms added
            if (response.liftedOff[i] == 0.0) {
                jac.set(vu, zu, -(d.force[0] + p.trackStiffness) / p.unsprungMass);
                jac.set(vu, vu, -(d.force[1] + p.trackDamping) / p.unsprungMass);
            }
        }
        // Wk filter ẋ_f = A x_f + B z̈_d and the integrals of a_w², a_w⁴, a_w = C x_f + D z̈_d.
        const bool counting = t >= rmsStartTime_s;
        std::array<double, R::kFilter0> driver{};  // ∂z̈_d/∂x_c
        for (std::size_t c = 0; c < R::kFilter0; ++c) {
            driver[c] = heave[c] + p.driverPosition * pitch[c];
            jac.set(8, c, heave[c]);
            jac.set(9, c, pitch[c]);
        }
        const double u = response.driverAcceleration;
        const double aw = weighted(x, u);
        const double a2 = counting ? 2.0 * aw : 0.0, a4 = counting ? 4.0 * aw * aw * aw : 0.0;
        for (std::size_t c = 0; c < R::kFilter0; ++c) {
            if (driver[c] == 0.0) {
                continue;
            }
            for (std::size_t k = 0; k < R::kFilterStates; ++k) {
                jac.set(R::kFilter0 + k, c, wk.B(static_cast<Eigen::Index>(k)) * driver[c]);
            }
            jac.set(R::kIntegralA2, c, a2 * wk.D * driver[c]);
            jac.set(R::kIntegralA4, c, a4 * wk.D * driver[c]);
        }
        for (std::size_t j = 0; j < R::kFilterStates; ++j) {
            const auto jj = static_cast<Eigen::Index>(j);
            for (std::size_t k = 0; k < R::kFilterStates; ++k) {
                jac.set(R::kFilter0 + k, R::kFilter0 + j, wk.A(static_cast<Eigen::Index>(k), jj));
            }
            jac.set(R::kIntegralA2, R::kFilter0 + j, a2 * wk.C(jj));
            jac.set(R::kIntegralA4, R::kFilter0 + j, a4 * wk.C(jj));
        }
    }
};

}  // namespace

void RunSettings::validate() const {
    require(relativeTolerance > 0.0 && relativeTolerance < 1.0, "relativeTolerance",
            relativeTolerance, "in (0, 1)");
    require(absoluteTolerance > 0.0 && std::isfinite(absoluteTolerance), "absoluteTolerance",
            absoluteTolerance, "> 0 and finite");
    require(std::isnan(stopTime_s) || (stopTime_s > 0.0 && std::isfinite(stopTime_s)), "stopTime_s",
            stopTime_s, "> 0, or NaN for the sweep duration");
    require(maxStep_s >= 0.0, "maxStep_s", maxStep_s, ">= 0 (0: no limit)");
    require(maxSteps >= 1, "maxSteps", static_cast<double>(maxSteps), ">= 1");
    require(maxOrder >= 1 && maxOrder <= 5, "maxOrder", maxOrder, "in 1..5");
}

hsu::HsuModelOptions RideModel::tableOptions() {
    hsu::HsuModelOptions o;
    o.floatingPiston = o.valve = o.kinematics = hsu::Relation::Table;
    return o;
}

RideModel::RideModel(const hsu::HsuParameters& hsuParameters,
                     const vehicle::VehicleParameters& vehicleParameters,
                     const hsu::HsuModelOptions& hsuOptions)
    : hsu_(hsuParameters, hsuOptions), vehicle_(vehicleParameters) {
    vehicle_.validate();
}

double RideModel::staticWheelTravel() const {
    // Wheel force of a unit at rest at wheel travel δ, at its static point (P1 = P2).
    auto staticForce = [this](double delta_m) {
        const double M_kg = hsu_.staticTransferredMass(hsu_.arm(delta_m).stroke);
        return hsu_.evaluateWheel(delta_m, 0.0, M_kg).wheelForce;
    };
    return vehicle::staticWheelTravel(staticForce, vehicle_);
}

// Row-major 32 × 32 entries, for jacobianAt.
class MatrixRef final : public fmu::JacobianRef {
  public:
    explicit MatrixRef(std::vector<double>& m) : m_(m) {}
    void set(std::size_t row, std::size_t col, double value) override {
        m_.at(row * RideModel::kStateCount + col) = value;
    }

  private:
    std::vector<double>& m_;
};

std::vector<double> RideModel::derivativesAt(double t_s, std::span<const double> x) const {
    vehicle::VehicleParameters p = vehicle_;
    p.staticWheelTravel = staticWheelTravel();
    Ode ode(hsu_, p);
    std::vector<double> dxdt(kStateCount, 0.0);
    ode.derivatives(t_s, x.first(kStateCount), dxdt);
    return dxdt;
}

std::vector<double> RideModel::jacobianAt(double t_s, std::span<const double> x) const {
    vehicle::VehicleParameters p = vehicle_;
    p.staticWheelTravel = staticWheelTravel();
    Ode ode(hsu_, p);
    std::vector<double> j(kStateCount * kStateCount, 0.0);
    MatrixRef ref(j);
    ode.jacobian(t_s, x.first(kStateCount), ref);
    return j;
}

std::vector<double> RideModel::staticState() const {
    const double delta_m = staticWheelTravel();
    std::vector<double> x(kStateCount, 0.0);
    const double M0_kg = hsu_.staticTransferredMass(hsu_.arm(delta_m).stroke);
    for (std::size_t i = 0; i < kStations; ++i) {
        x[kMass0 + i] = M0_kg;
    }
    return x;
}

RunResult RideModel::run(const RunSettings& settings) const {
    settings.validate();
    const auto start = std::chrono::steady_clock::now();
    RunResult result;
    vehicle::VehicleParameters p = vehicle_;
    p.staticWheelTravel = result.staticWheelTravel_m = staticWheelTravel();
    Ode ode(hsu_, p);
    const double stop = std::isnan(settings.stopTime_s) ? p.sweepDuration : settings.stopTime_s;
    result.stopTime_s = stop;

    // Static equilibrium: hull states 0, every unit at its static transferred mass.
    std::array<double, kStateCount> x{};
    const double M0_kg = hsu_.staticTransferredMass(hsu_.arm(p.staticWheelTravel).stroke);
    for (std::size_t i = 0; i < kStations; ++i) {
        x[kMass0 + i] = M0_kg;
    }

    fmu::IntegratorOptions options;
    options.relativeTolerance = settings.relativeTolerance;
    options.absoluteTolerance = settings.absoluteTolerance;
    options.maxSteps = settings.maxSteps;
    options.maxStepSize = settings.maxStep_s;
    options.maxOrder = settings.maxOrder;
    options.linearSolver = fmu::LinearSolverKind::Dense;
    const fmu::CvodeIntegrator::Jacobian jacobian =
        [&ode](double t, std::span<const double> y, std::span<const double>, fmu::JacobianRef& j) {
            ode.jacobian(t, y, j);
        };
    fmu::CvodeIntegrator cvode(
        kStateCount, options,
        [&ode](double t, std::span<const double> y, std::span<double> dydt) {
            ode.derivatives(t, y, dydt);
        },
        settings.analyticJacobian ? jacobian : fmu::CvodeIntegrator::Jacobian{}, {});
    cvode.reinit(0.0, x);
    try {
        cvode.advanceTo(stop, x);
    } catch (const fmu::IntegrationError& e) {
        throw std::runtime_error(std::string("monolithic run: ") + e.what());
    }
    result.steps = cvode.totalSteps();
    result.rhsEvaluations = ode.evaluations;
    const double counted = stop - std::max(p.rmsStartTime, 0.0);
    result.wkRms_m_s2 = counted > 0.0 ? std::sqrt(std::max(0.0, x[kIntegralA2]) / counted) : 0.0;
    result.vdv_m_s1_75 = std::pow(std::max(0.0, x[kIntegralA4]), 0.25);
    result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

}  // namespace monolithic
