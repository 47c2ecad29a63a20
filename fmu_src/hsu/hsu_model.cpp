// The HSU FMU: hsu::HsuModel behind the fmu_common hooks. Continuous states: the transferred oil
// mass M [kg] (the unit's only dynamic state) and the dissipated energy E [J] (its quadrature);
// with semiActive also the pre-orifice diameter dv1 [m] behind its first-order actuator.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fmu/error.hpp"
#include "fmu/model.hpp"
#include "fmu/resource_uri.hpp"
#include "hsu/model.hpp"
#include "hsu/parameters.hpp"
#include "hsu/table.hpp"
#include "hsu/tables.hpp"
#include "hsu_variables.hpp"

namespace {

using namespace hsu_fmu;

// Which parameters shape each shipped table (hsu_core/MODEL.md Eqs. 15, 17'-19, 20-27). The tables
// in resources/ are generated at build time with the defaults of hsu::HsuParameters.
constexpr std::array<std::string_view, 7> kFloatingPistonShape = {
    "chargePressure",         "oilDensity", "bulkModulus", "gasGamma",
    "floatingPistonDiameter", "oilLength2", "gasLength"};
constexpr std::array<std::string_view, 11> kValveShape = {"oilDensity",
                                                          "dischargeCoefficient",
                                                          "seatDischargeCoefficient",
                                                          "preOrificeDiameter",
                                                          "valveSeatDiameter",
                                                          "valveCrackPressure",
                                                          "valveSpringRate",
                                                          "valveFirstStageLift",
                                                          "valveSecondStagePressure",
                                                          "valveSecondStageSpringRate",
                                                          "valveMaxLift"};
constexpr std::array<std::string_view, 5> kKinematicsShape = {
    "armLength", "crankLength", "armAngleRebound", "armRotationMax", "crankAxisAngle"};

double field(const hsu::HsuParameters& p, std::string_view name) {
    return p.*(hsu::findParameterField(name)->member);
}

// The first shaping parameter that differs from the shipped table's, or empty.
template <std::size_t N>
std::string_view changedField(const hsu::HsuParameters& p,
                              const std::array<std::string_view, N>& shape) {
    const hsu::HsuParameters shipped;
    for (auto name : shape) {
        if (field(p, name) != field(shipped, name))
            return name;
    }
    return {};
}

bool sameParameters(const hsu::HsuParameters& a, const hsu::HsuParameters& b) {
    for (const auto& f : hsu::parameterFields()) {
        if (a.*(f.member) != b.*(f.member))
            return false;
    }
    return true;
}

class HsuFmuModel final : public fmu::Model {
  public:
    explicit HsuFmuModel(const fmu::ModelEnvironment& env) : env_(env) { loadShippedTables(); }

    std::size_t stateCount() const override { return semiActive_ ? 3 : 2; }

    // fmi2Reset keeps the tables read from resources/ and the built model: configure() rebuilds
    // the model only if the parameters differ from the ones it was built with, as after creation.
    bool resetKeepingResources() override {
        lastOutput_.reset();
        return true;
    }

    void configure(const fmu::Values& v) override {
        hsu::HsuParameters p;
        const auto fields = hsu::parameterFields();
        for (std::size_t i = 0; i < fields.size(); ++i)
            p.*(fields[i].member) = v.real(physicsParameter(i));
        const bool rig = v.boolean(kRigMode);
        const bool useTables = v.boolean(kUseLookupTables);
        const std::string& characteristic = v.string(kValveCharacteristic);
        configureActuator(v, p, characteristic);
        if (model_ && rig == rigMode_ && useTables == useTables_ &&
            characteristic == characteristic_ && sameParameters(p, model_->parameters()))
            return;  // nothing changed: keep the model and its tables

        try {
            p.validate();
        } catch (const hsu::ParameterError& e) {
            throw fmu::Error("parameter '" + e.field() + "' refused: " + e.what());
        }

        hsu::HsuModelOptions options;
        hsu::HsuTables tables;
        if (useTables) {
            options.floatingPiston = options.valve = options.kinematics = hsu::Relation::Table;
            tables.floatingPiston = shippedOrRebuilt(p, kFloatingPistonShape,
                                                     shipped_.floatingPiston, "floating-piston");
            tables.valveResistance =
                shippedOrRebuilt(p, kValveShape, shipped_.valveResistance, "valve-resistance");
            const bool kinematicsShipped = !changedFieldLogged(p, kKinematicsShape, "kinematic");
            if (kinematicsShipped) {
                tables.stroke = shipped_.stroke;
                tables.leverRatio = shipped_.leverRatio;
            }
        }
        if (!characteristic.empty())
            tables.valveCharacteristic = valveCharacteristic(characteristic, p.oilDensity);

        try {
            lastOutput_.reset();
            model_.emplace(p, options, std::move(tables));
        } catch (const hsu::ParameterError& e) {
            throw fmu::Error("parameter '" + e.field() + "' refused: " + e.what());
        } catch (const std::exception& e) {
            throw fmu::Error(std::string("cannot build the HSU model: ") + e.what());
        }
        rigMode_ = rig;
        useTables_ = useTables;
        characteristic_ = characteristic;
    }

    fmu::IntegratorOptions integratorOptions(const fmu::Values& v) const override {
        fmu::IntegratorOptions o;
        // fmi2SetupExperiment's tolerance overrides the relative one. 1e-5 on M (static M is of
        // order 0.05-0.8 kg; 1e-8 kg is ~10 Pa of P1, ~0.1 N of wheel force; E is rtol-bound)
        // moves the ride sweep's weighted rms by at most 0.03 % of its value against 1e-6 /
        // 1e-9 kg, a tenth of the co-simulation's own coupling error, at 23 % less work per
        // sweep point (README, Performance: tolerance table).
        o.relativeTolerance = 1e-5;
        o.absoluteTolerance = 1e-8;  // kg
        o.maxSteps = 50000;
        // The unit is a first-order stiff system driven by position inputs: crossing a
        // communication point where the master sets new inputs needs no CVODE restart, and
        // not restarting halves the cost of a step (tools/bench, hsu-microbench HsuFmuDoStep).
        o.restartOnInputChange = false;
        // semiActive adds the actuator's state to CVODE's weighted rms error norm: at rest (a
        // constant command, its error exactly 0) the norm over 3 states is sqrt(2/3) of the
        // one over M and E, so the same tolerances would take larger steps than the passive
        // unit. Tolerances scaled by sqrt(2/3) give the passive norm, and the passive law's
        // steps, to rounding (hsu_core/MODEL.md §2, "A moving pre-orifice").
        if (v.boolean(kSemiActive))
            o.toleranceScale = std::sqrt(2.0 / 3.0);
        return o;
    }

    bool inputUsed(ValueReference vr) const override {
        return semiActive_ || vr != kOrificeDiameterCommand;
    }

    void initialState(const fmu::Values& v, double, std::span<double> x) override {
        // Static point of the initial drive: P1 = P2 (hsu_core/MODEL.md §2, "its initial state").
        const double stroke = rigMode_ ? v.real(kStroke) : model_->arm(v.real(kWheelTravel)).stroke;
        try {
            x[0] = model_->staticTransferredMass(stroke);
        } catch (const std::exception& e) {
            throw fmu::Error(std::string("no static point for the initial ") +
                             (rigMode_ ? "stroke" : "wheelTravel") + ": " + e.what());
        }
        x[1] = 0.0;
        if (semiActive_)  // the actuator at rest at its initial command
            x[2] = std::clamp(v.real(kOrificeDiameterCommand), diameterMin_m_, diameterMax_m_);
    }

    void derivatives(const fmu::Values& v, double t, std::span<const double> x,
                     std::span<double> dxdt) override {
        const hsu::HsuOutputs o = evaluate(v, t, x[0], diameter(x), /*recoverable=*/true);
        dxdt[0] = o.massFlow;         // dM/dt, kg/s
        dxdt[1] = o.dissipatedPower;  // dE/dt, W
        if (semiActive_)
            dxdt[2] = actuatorRate(v, t, x[2]);  // d(dv1)/dt, m/s
    }

    bool hasJacobian() const override { return true; }
    void jacobian(const fmu::Values& v, double t, std::span<const double> x,
                  std::span<const double>, fmu::JacobianRef& J) override {
        // d(dM/dt)/dM from the core; E is a quadrature (its row does not feed back into M).
        const hsu::HsuOutputs o = evaluate(v, t, x[0], diameter(x), true);
        J.set(0, 0, o.massFlowPerMass);
        if (semiActive_) {
            J.set(0, 2, o.massFlowPerPreOrificeDiameter);
            J.set(2, 2, -1.0 / actuatorTimeConstant_s_);  // d/d(dv1) of (clamp(cmd) - dv1)/tau
        }
    }

    void outputs(fmu::Values& v, double t, std::span<const double> x) override {
        const hsu::HsuOutputs& o = evaluateForOutput(v, t, x[0], diameter(x));
        v.setReal(kWheelForce, o.wheelForce);
        v.setReal(kStrutForce, o.strutForce);
        v.setReal(kPistonStroke, o.stroke);
        v.setReal(kPistonVelocity, o.strokeRate);
        v.setReal(kP1, o.p1);
        v.setReal(kP2, o.p2);
        v.setReal(kP3, o.p3);
        v.setReal(kDeltaP, o.deltaP);
        v.setReal(kMassFlow, o.massFlow);
        v.setReal(kFloatingPistonPosition, o.floatingPistonPosition);
        v.setReal(kValveLift, o.valveLift);
        v.setBoolean(kCavitating, o.cavitating);
        v.setReal(kDissipatedEnergy, x[1]);
        v.setReal(kTransferredMass, x[0]);
        v.setReal(kLeverRatio, o.leverRatio);
        v.setReal(kStopForce, o.stopForce);
        v.setBoolean(kBeyondStop, o.stopForce != 0.0);
        v.setReal(kPreOrificeDiameterActual, diameter(x).value_or(p().preOrificeDiameter));
    }

    // d(wheelForce)/dt along the motion: the inputs on the same within-step motion as the
    // derivatives, M moved by its flow. Wheel mode: from the core's partials (one evaluation,
    // the one the outputs were computed from when the importer read them first). Rig mode: a
    // central difference in time.
    double outputDerivative(const fmu::Values& v, double t, std::span<const double> x,
                            ValueReference vr) override {
        if (vr != kWheelForce)
            throw fmu::Error("no output derivative for value reference " + std::to_string(vr));
        const double M = x[0];
        const std::optional<double> dv1 = diameter(x);
        if (!rigMode_) {
            const hsu::HsuOutputs& o = evaluateForOutput(v, t, M, dv1);
            return model_->wheelForceRate(o, M, driveSlope(v, t, kWheelTravel, kWheelTravelRate));
        }
        // (dv1 enters the force only through dM/dt: held over the 2e-7 s difference)
        const double mdot = evaluate(v, t, M, dv1, false).massFlow;
        const double dt = 1e-7;
        const double Fp = evaluate(v, t + dt, M + mdot * dt, dv1, false).wheelForce;
        const double Fm = evaluate(v, t - dt, M - mdot * dt, dv1, false).wheelForce;
        return (Fp - Fm) / (2 * dt);
    }

  private:
    // A position input within the step: the importer's extrapolation when it set a derivative
    // (fmi2SetRealInputDerivatives), else the position advanced with its rate input, so that a
    // sample-and-hold importer (no input derivatives) still drives the unit smoothly: with the
    // hydraulic time constant of ~0.1 ms, a stroke held still for a 1 ms step would let P1
    // relax to P2 inside every step.
    static double drive(const fmu::Values& v, double t, ValueReference position,
                        ValueReference rate) {
        const fmu::Values::Slot& s = v.slot(v.indexOf(*v.find(position)));
        return s.real + driveSlope(v, t, position, rate) * (t - s.realTime);
    }
    static double driveSlope(const fmu::Values& v, double t, ValueReference position,
                             ValueReference rate) {
        const fmu::Values::Slot& s = v.slot(v.indexOf(*v.find(position)));
        return s.realDerivative != 0.0 ? s.realDerivative : inputAt(v, t, rate);
    }
    // An input at time t on its importer-given extrapolation (constant without a derivative).
    static double inputAt(const fmu::Values& v, double t, ValueReference vr) {
        const fmu::Values::Slot& s = v.slot(v.indexOf(*v.find(vr)));
        return s.real + s.realDerivative * (t - s.realTime);
    }

    const hsu::HsuParameters& p() const { return model_->parameters(); }

    // The pre-orifice diameter when semiActive (the core's exact moving-orifice law), else none
    // (the fixed preOrificeDiameter through the selected valve path, exactly as before). The
    // actuator's end stops hold it in [min, max] even where the solver's state overshoots.
    std::optional<double> diameter(std::span<const double> x) const {
        if (!semiActive_)
            return std::nullopt;
        return std::clamp(x[2], diameterMin_m_, diameterMax_m_);
    }

    // d(dv1)/dt = (clamp(dv1_cmd, min, max) - dv1)/tau (hsu_core/MODEL.md §2): the command on
    // its extrapolation (finite: fmi2SetReal refuses NaN and inf).
    double actuatorRate(const fmu::Values& v, double t, double dv1) const {
        const double command = inputAt(v, t, kOrificeDiameterCommand);
        return (std::clamp(command, diameterMin_m_, diameterMax_m_) - dv1) /
               actuatorTimeConstant_s_;
    }

    // Reads and checks semiActive and the actuator's data (before the model is (re)built); the
    // data are checked whether or not semiActive is set, as every other parameter is.
    void configureActuator(const fmu::Values& v, const hsu::HsuParameters& params,
                           const std::string& characteristic) {
        semiActive_ = v.boolean(kSemiActive);
        actuatorTimeConstant_s_ = v.real(kOrificeActuatorTimeConstant);
        diameterMin_m_ = v.real(kOrificeDiameterMin);
        diameterMax_m_ = v.real(kOrificeDiameterMax);
        auto refuse = [](const char* name, double value, const char* rule) {
            throw fmu::Error(std::string("parameter '") + name +
                             "' refused: " + std::to_string(value) + " " + rule);
        };
        if (!(actuatorTimeConstant_s_ > 0.0))  // the FMI max (10 s) is checked at set
            refuse("orificeActuatorTimeConstant", actuatorTimeConstant_s_, "s must be > 0");
        if (!(diameterMin_m_ > 0.0 && diameterMin_m_ < params.pistonDiameter))
            refuse("orificeDiameterMin", diameterMin_m_, "m must lie in (0, pistonDiameter)");
        if (!(diameterMax_m_ >= diameterMin_m_ && diameterMax_m_ < params.pistonDiameter))
            refuse("orificeDiameterMax", diameterMax_m_,
                   "m must lie in [orificeDiameterMin, pistonDiameter)");
        if (!semiActive_)
            return;
        if (!characteristic.empty())
            throw fmu::Error(
                "parameter 'semiActive' refused: a measured valveCharacteristic has no "
                "pre-orifice to move (leave valveCharacteristic empty)");
    }

    hsu::HsuOutputs evaluate(const fmu::Values& v, double t, double M, std::optional<double> dv1,
                             bool recoverable) const {
        try {
            if (rigMode_)
                return model_->evaluateStroke(drive(v, t, kStroke, kStrokeRate),
                                              inputAt(v, t, kStrokeRate), M, dv1);
            return model_->evaluateWheel(drive(v, t, kWheelTravel, kWheelTravelRate),
                                         inputAt(v, t, kWheelTravelRate), M, dv1);
        } catch (const std::exception& e) {
            // Off a table or outside the cylinder (e.g. a stroke beyond the oil length): the
            // solver may recover with a smaller step; reported with the core's message.
            if (recoverable)
                throw fmu::Discard(e.what());
            throw fmu::Error(e.what());
        }
    }

    // An evaluation for outputs: the last one is kept, keyed by everything the core reads (the
    // driven position, its rate input, M), since the importer's fmi2GetReal and
    // fmi2GetRealOutputDerivatives after a step ask for the same point.
    const hsu::HsuOutputs& evaluateForOutput(const fmu::Values& v, double t, double M,
                                             std::optional<double> dv1) {
        const ValueReference position = rigMode_ ? kStroke : kWheelTravel;
        const ValueReference rate = rigMode_ ? kStrokeRate : kWheelTravelRate;
        const std::array<double, 4> key = {drive(v, t, position, rate), inputAt(v, t, rate), M,
                                           dv1.value_or(0.0)};
        if (!lastOutput_ || lastOutput_->first != key)
            lastOutput_.emplace(key, evaluate(v, t, M, dv1, /*recoverable=*/false));
        return lastOutput_->second;
    }

    void loadShippedTables() {
        if (env_.resourceDir.empty())
            throw fmu::Error("the HSU FMU needs its resources/ folder (look-up tables)");
        auto read = [&](std::string_view file) {
            const auto path = env_.resourceDir / std::string(file);
            try {
                return hsu::readTableFile(path.string());  // through its .bin when current
            } catch (const std::exception& e) {
                throw fmu::Error("cannot load the table '" + path.string() + "': " + e.what());
            }
        };
        const hsu::CsvTable fp = read(hsu::files::kFloatingPiston);
        const hsu::CsvTable rv = read(hsu::files::kValveResistance);
        const hsu::CsvTable kin = read(hsu::files::kKinematics);
        try {
            shipped_ = hsu::HsuTables::fromCsv(&fp, &rv, &kin);
        } catch (const std::exception& e) {
            throw fmu::Error("bad look-up table in '" + env_.resourceDir.string() +
                             "': " + e.what());
        }
    }

    template <std::size_t N>
    bool changedFieldLogged(const hsu::HsuParameters& p,
                            const std::array<std::string_view, N>& shape, const char* table) {
        const std::string_view changed = changedField(p, shape);
        if (changed.empty())
            return false;
        env_.log(fmu::LogCategory::Events, std::string("rebuilding the ") + table +
                                               " table in memory: '" + std::string(changed) +
                                               "' differs from the table shipped in resources/");
        return true;
    }

    template <std::size_t N>
    std::optional<hsu::LookupTable> shippedOrRebuilt(const hsu::HsuParameters& p,
                                                     const std::array<std::string_view, N>& shape,
                                                     const std::optional<hsu::LookupTable>& table,
                                                     const char* name) {
        if (changedFieldLogged(p, shape, name))
            return std::nullopt;  // HsuModel generates it from the current parameters
        return table;
    }

    hsu::LookupTable valveCharacteristic(const std::string& spec, double oilDensity) const {
        // CSV text (it has a line break or a comma), or the name of a file in resources/.
        const auto [text, source] =
            fmu::textOrResourceFile(spec, env_.resourceDir, "valveCharacteristic");
        try {
            return hsu::HsuTables::valveCharacteristicFromCsv(hsu::parseCsv(text, source),
                                                              oilDensity, source);
        } catch (const std::exception& e) {
            throw fmu::Error(std::string("valveCharacteristic refused: ") + e.what());
        }
    }

    fmu::ModelEnvironment env_;
    hsu::HsuTables shipped_;
    std::optional<hsu::HsuModel> model_;
    std::optional<std::pair<std::array<double, 4>, hsu::HsuOutputs>> lastOutput_;
    bool rigMode_ = false;
    bool semiActive_ = false;
    double actuatorTimeConstant_s_ = 0.01;
    double diameterMin_m_ = 1e-3;
    double diameterMax_m_ = 8e-3;
    bool useTables_ = true;
    std::string characteristic_;
};

}  // namespace

std::unique_ptr<fmu::Model> fmu::createModel(const ModelEnvironment& environment) {
    return std::make_unique<HsuFmuModel>(environment);
}
