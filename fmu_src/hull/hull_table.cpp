// The hull FMU's variable table (interfaces.md "Hull FMU"): value references, start values and
// the model description all come from here. Start values are the vehicle_core defaults.
#include <cstdint>
#include <optional>
#include <string>

#include "fmu/model.hpp"
#include "hull_variables.hpp"
#include "vehicle/parameters.hpp"

namespace fmu {
namespace {

using C = Causality;
using V = Variability;

struct RealSpec {
    std::string unit;
    std::string description;
    std::string displayUnit = "";
    std::optional<double> min = std::nullopt;
    std::optional<double> max = std::nullopt;
    bool analyticDerivative = false;  // output: the model gives its time derivative
};

Variable input(std::string name, ValueReference vr, double start, const RealSpec& s) {
    Variable v;
    v.name = std::move(name);
    v.vr = vr;
    v.causality = C::Input;
    v.variability = V::Continuous;
    v.start = start;
    v.unit = s.unit;
    v.displayUnit = s.displayUnit;
    v.description = s.description;
    return v;
}

Variable output(std::string name, ValueReference vr, const RealSpec& s) {
    Variable v;
    v.name = std::move(name);
    v.vr = vr;
    v.causality = C::Output;
    v.variability = V::Continuous;
    v.unit = s.unit;
    v.displayUnit = s.displayUnit;
    v.description = s.description;
    v.providesOutputDerivative = s.analyticDerivative;
    return v;
}

Variable parameter(std::string name, ValueReference vr, double start, const RealSpec& s) {
    Variable v;
    v.name = std::move(name);
    v.vr = vr;
    v.causality = C::Parameter;
    v.variability = V::Fixed;
    v.start = start;
    v.unit = s.unit;
    v.displayUnit = s.displayUnit;
    v.description = s.description;
    v.min = s.min;
    v.max = s.max;
    return v;
}

std::string station(const char* base, std::size_t i) {
    return std::string(base) + "[" + std::to_string(i + 1) + "]";
}

// The description of a per-station variable names its station.
RealSpec atStation(RealSpec s, std::size_t i) {
    s.description += " (station " + std::to_string(i + 1) +
                     (i == 0                        ? ", front)"
                      : i + 1 == vehicle::kStations ? ", rear)"
                                                    : ")");
    return s;
}

ModelInfo makeInfo() {
    using namespace hull_fmu;
    const vehicle::VehicleParameters d;  // the defaults (physics.md §6)
    const double staticWheelForce = d.sprungMass * d.gravity / 6.0;

    ModelInfo info;
    info.modelName = "hull";
    info.modelIdentifier = "hull";
    info.description =
        "Rigid hull (bounce, pitch) with six road-wheel masses on the track, a constant-velocity "
        "swept-sine terrain with wheelbase delays and the ISO 2631-1 Wk ride metrics at the "
        "driver's station (physics.md sections 4, 5, 7)";
    info.version = "0.1.0";
    info.author = "hsu_vehicle";
    info.needsResources = false;
    auto& vars = info.variables;

    for (std::size_t i = 0; i < vehicle::kStations; ++i) {
        vars.push_back(
            input(station("wheelForce", i), wheelForce + i, staticWheelForce,
                  atStation({"N",
                             "force of the suspension unit on hull and wheel (HSU wheelForce), "
                             "positive pushes the hull up"},
                            i)));
    }
    for (std::size_t i = 0; i < vehicle::kStations; ++i) {
        vars.push_back(input(station("terrainHeight", i), terrainHeight + i, 0.0,
                             atStation({"m", "ground height (terrainMode = 2)", "mm"}, i)));
    }
    for (std::size_t i = 0; i < vehicle::kStations; ++i) {
        vars.push_back(input(station("terrainRate", i), terrainRate + i, 0.0,
                             atStation({"m/s", "ground rate (terrainMode = 2)"}, i)));
    }

    struct PerStation {
        const char* name;
        ValueReference base;
        RealSpec spec;
    };
    const PerStation perStation[] = {
        {"wheelTravel",
         wheelTravel,
         {"m", "wheel travel δ_i = δ_s + z_ui − (z_s + l_i·θ), 0 at full rebound, bump +", "mm",
          std::nullopt, std::nullopt, true}},
        {"wheelTravelRate",
         wheelTravelRate,
         {"m/s", "dδ_i/dt", "", std::nullopt, std::nullopt, true}},
        {"groundHeight", groundHeight, {"m", "terrain height", "mm"}},
        {"groundRate", groundRate, {"m/s", "terrain rate"}},
        {"trackForce", trackForce, {"N", "ground force on the road wheel (0 while lifted off)"}},
        {"wheelPosition",
         wheelPosition,
         {"m", "road-wheel displacement z_ui from static equilibrium", "mm", std::nullopt,
          std::nullopt, true}},
        {"wheelAcceleration", wheelAcceleration, {"m/s2", "road-wheel acceleration"}},
    };
    for (const auto& p : perStation) {
        for (std::size_t i = 0; i < vehicle::kStations; ++i) {
            vars.push_back(output(station(p.name, i), p.base + i, atStation(p.spec, i)));
        }
    }

    vars.push_back(output(
        "heave", heave,
        {"m", "hull bounce z_s from static equilibrium", "mm", std::nullopt, std::nullopt, true}));
    vars.push_back(output("pitch", pitch,
                          {"rad", "hull pitch θ from static equilibrium, nose up +", "",
                           std::nullopt, std::nullopt, true}));
    vars.push_back(
        output("heaveRate", heaveRate, {"m/s", "dz_s/dt", "", std::nullopt, std::nullopt, true}));
    vars.push_back(
        output("pitchRate", pitchRate, {"rad/s", "dθ/dt", "", std::nullopt, std::nullopt, true}));
    vars.push_back(
        output("heaveAcceleration", heaveAcceleration, {"m/s2", "hull bounce acceleration"}));
    vars.push_back(
        output("pitchAcceleration", pitchAcceleration, {"rad/s2", "hull pitch acceleration"}));
    vars.push_back(output("driverAcceleration", driverAcceleration,
                          {"m/s2",
                           "vertical acceleration of the hull at the driver's station, "
                           "gravity removed"}));
    vars.push_back(output("driverWeightedAcceleration", driverWeightedAcceleration,
                          {"m/s2", "driverAcceleration through the ISO 2631-1 Wk filter"}));
    vars.push_back(output("driverWeightedRms", driverWeightedRms,
                          {"m/s2", "running rms of the weighted acceleration since rmsStartTime"}));
    vars.push_back(output("driverVdv", driverVdv,
                          {"m/s1.75",
                           "vibration dose value of the weighted acceleration since "
                           "rmsStartTime"}));
    vars.push_back(output("driverPeakWeightedAcceleration", driverPeakWeightedAcceleration,
                          {"m/s2",
                           "largest |driverWeightedAcceleration| at the communication "
                           "points since rmsStartTime"}));
    vars.push_back(
        output("sweepFrequency", sweepFrequency,
               {"Hz", "instantaneous frequency of the swept sine at the front station"}));
    vars.push_back(output("liftoffFraction", liftoffFraction,
                          {"1", "share of time × stations with track force 0 since rmsStartTime"}));
    vars.push_back(output("stopContactTime", stopContactTime,
                          {"s",
                           "station-seconds with the wheel travel outside [0, "
                           "wheelTravelMax] since rmsStartTime"}));
    {
        Variable v;
        v.name = "stopContacts";
        v.vr = stopContacts;
        v.type = Type::Integer;
        v.causality = C::Output;
        v.variability = V::Discrete;
        v.description =
            "bump/rebound stop contacts since rmsStartTime: entries of a station's travel into "
            "the range outside [0, wheelTravelMax], seen at the communication points";
        vars.push_back(v);
    }

    {
        Variable v;
        v.name = "terrainMode";
        v.vr = terrainMode;
        v.type = Type::Integer;
        v.causality = C::Parameter;
        v.variability = V::Fixed;
        v.start = std::int32_t{1};
        v.description =
            "1: built-in constant-velocity swept sine; 2: external terrainHeight[i] "
            "and terrainRate[i] inputs";
        v.min = 1;
        v.max = 2;
        vars.push_back(v);
    }
    vars.push_back(parameter("groundVelocityAmplitude", groundVelocityAmplitude,
                             d.groundVelocityAmplitude,
                             {"m/s", "V_g, ground velocity amplitude of the swept sine", "", 0.0}));
    vars.push_back(parameter("vehicleSpeed", vehicleSpeed, d.vehicleSpeed,
                             {"m/s", "U, sets the station delays (l_1 − l_i)/U", "", 0.0}));
    vars.push_back(parameter("sweepStartFrequency", sweepStartFrequency, d.sweepStartFrequency,
                             {"Hz", "f0, sweep start frequency", "", 0.0}));
    vars.push_back(parameter("sweepStopFrequency", sweepStopFrequency, d.sweepStopFrequency,
                             {"Hz", "f1, sweep stop frequency (> f0)", "", 0.0}));
    vars.push_back(parameter("sweepDuration", sweepDuration, d.sweepDuration,
                             {"s", "T, sweep duration", "", 0.0}));
    {
        Variable v;
        v.name = "sweepLaw";
        v.vr = sweepLaw;
        v.type = Type::Integer;
        v.causality = C::Parameter;
        v.variability = V::Fixed;
        v.start = std::int32_t{1};
        v.description = "1 logarithmic, 2 linear";
        v.min = 1;
        v.max = 2;
        vars.push_back(v);
    }
    {
        Variable v;
        v.name = "inPhaseTerrain";
        v.vr = inPhaseTerrain;
        v.type = Type::Boolean;
        v.causality = C::Parameter;
        v.variability = V::Fixed;
        v.start = false;
        v.description = "true: every station sees the ground at the same time (no delays)";
        vars.push_back(v);
    }
    vars.push_back(parameter("sprungMass", sprungMass, d.sprungMass,
                             {"kg", "ms, sprung mass (half vehicle)", "", 0.0}));
    vars.push_back(parameter("pitchInertia", pitchInertia, d.pitchInertia,
                             {"kg.m2", "Is, pitch inertia (half vehicle)", "", 0.0}));
    vars.push_back(parameter("unsprungMass", unsprungMass, d.unsprungMass,
                             {"kg", "mu, unsprung mass per station", "", 0.0}));
    vars.push_back(parameter("trackStiffness", trackStiffness, d.trackStiffness,
                             {"N/m", "ku, road-wheel/track radial stiffness", "", 0.0}));
    vars.push_back(parameter("trackDamping", trackDamping, d.trackDamping,
                             {"N.s/m", "cu, road-wheel/track damping", "", 0.0}));
    for (std::size_t i = 0; i < vehicle::kStations; ++i) {
        vars.push_back(
            parameter(station("stationPosition", i), stationPosition + i, d.stationPosition[i],
                      atStation({"m", "l_i, station position, positive forward of the CoG"}, i)));
    }
    vars.push_back(parameter("driverPosition", driverPosition, d.driverPosition,
                             {"m", "l_d, driver's station, positive forward of the CoG"}));
    vars.push_back(parameter("staticWheelTravel", staticWheelTravel, d.staticWheelTravel,
                             {"m", "δ_s, wheel travel at static equilibrium", "mm", 0.0}));
    vars.push_back(parameter(
        "wheelTravelMax", wheelTravelMax, d.wheelTravelMax,
        {"m", "δ_max, travel from full rebound to full bump (stop contacts)", "mm", 0.0}));
    vars.push_back(parameter("gravity", gravity, d.gravity, {"m/s2", "g", "", 0.0}));
    vars.push_back(parameter("rmsStartTime", rmsStartTime, d.rmsStartTime,
                             {"s", "when the ride metrics start counting", "", 0.0}));
    return info;
}

}  // namespace

const ModelInfo& modelInfo() {
    static const ModelInfo info = makeInfo();
    return info;
}

}  // namespace fmu
