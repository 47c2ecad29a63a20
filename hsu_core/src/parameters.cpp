#include "hsu/parameters.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "format_number.hpp"
#include "hsu/physics.hpp"

namespace hsu {
namespace {

using P = HsuParameters;

constexpr std::array<ParameterField, 27> kFields{{
    {"chargePressure", &P::chargePressure, "Pa", "P0, gauge pressure of all chambers at rebound"},
    {"oilDensity", &P::oilDensity, "kg/m3", "rho0, oil density at P0"},
    {"bulkModulus", &P::bulkModulus, "Pa", "Ke, effective bulk modulus"},
    {"gasGamma", &P::gasGamma, "1", "gamma, adiabatic index"},
    {"cavitationPressure", &P::cavitationPressure, "Pa", "Pcav, floor of p1 (gauge)"},
    {"pistonDiameter", &P::pistonDiameter, "m", "D1, main-piston bore"},
    {"floatingPistonDiameter", &P::floatingPistonDiameter, "m", "D2 = D3, floating-piston bore"},
    {"oilLength1", &P::oilLength1, "m", "L1, chamber-1 length at rebound"},
    {"oilLength2", &P::oilLength2, "m", "L2, chamber-2 length at rebound"},
    {"gasLength", &P::gasLength, "m", "L3, gas length at rebound"},
    {"dischargeCoefficient", &P::dischargeCoefficient, "1", "Cd, pre-orifice"},
    {"seatDischargeCoefficient", &P::seatDischargeCoefficient, "1", "Cd_s, valve-seat curtain"},
    {"preOrificeDiameter", &P::preOrificeDiameter, "m", "dv1, damper pre-orifice"},
    {"valveSeatDiameter", &P::valveSeatDiameter, "m", "dv2, valve seat"},
    {"valveCrackPressure", &P::valveCrackPressure, "Pa", "Psp, first-stage preload"},
    {"valveSpringRate", &P::valveSpringRate, "N/m", "kv, first-stage spring rate"},
    {"valveFirstStageLift", &P::valveFirstStageLift, "m",
     "h1, first-stage stop (<0: single stage)"},
    {"valveSecondStagePressure", &P::valveSecondStagePressure, "Pa", "P2nd, second-stage lift"},
    {"valveSecondStageSpringRate", &P::valveSecondStageSpringRate, "N/m", "kv2, second stage"},
    {"valveMaxLift", &P::valveMaxLift, "m", "hmax, valve lift at its stop"},
    {"laminarPressureDrop", &P::laminarPressureDrop, "Pa", "dP_lam, laminar regularisation"},
    {"armLength", &P::armLength, "m", "Rw, axle-arm length"},
    {"crankLength", &P::crankLength, "m", "c, crank length"},
    {"armAngleRebound", &P::armAngleRebound, "rad", "alpha_r, arm angle below horizontal"},
    {"armRotationMax", &P::armRotationMax, "rad", "theta_max, arm rotation rebound -> bump"},
    {"crankAxisAngle", &P::crankAxisAngle, "rad", "eta, crank-to-HSU-axis angle at rebound"},
    {"stopStiffness", &P::stopStiffness, "N/m", "bump/rebound stop stiffness on delta"},
}};

std::string num(double v) {
    return detail::num(v, 6);
}

[[noreturn]] void fail(std::string_view field, double value, std::string_view unit,
                       const std::string& limit) {
    throw ParameterError(std::string(field), "HSU parameter " + std::string(field) + " = " +
                                                 num(value) + " " + std::string(unit) +
                                                 " is invalid: " + limit);
}

}  // namespace

std::span<const ParameterField> parameterFields() {
    return kFields;
}

const ParameterField* findParameterField(std::string_view name) {
    for (const auto& f : kFields) {
        if (f.name == name)
            return &f;
    }
    return nullptr;
}

void HsuParameters::validate() const {
    for (const auto& f : kFields) {
        const double v = this->*f.member;
        if (!std::isfinite(v))
            fail(f.name, v, f.unit, "must be a finite number");
    }
    auto positive = [&](std::string_view name, double v, std::string_view unit) {
        if (!(v > 0.0))
            fail(name, v, unit, "must be > 0");
    };
    auto nonNegative = [&](std::string_view name, double v, std::string_view unit) {
        if (!(v >= 0.0))
            fail(name, v, unit, "must be >= 0");
    };
    // Upper limits: far beyond any suspension unit, they keep the derived quantities (volumes,
    // strokes, areas) finite, so a typo is named here rather than as a NaN volume later.
    auto atMost = [&](std::string_view name, double v, std::string_view unit, double limit) {
        if (!(v <= limit))
            fail(name, v, unit, "must be <= " + num(limit) + " " + std::string(unit));
    };
    for (std::string_view name :
         {"pistonDiameter", "floatingPistonDiameter", "oilLength1", "oilLength2", "gasLength",
          "valveSeatDiameter", "armLength", "crankLength", "valveMaxLift"})
        atMost(name, this->*findParameterField(name)->member, "m", 10.0);
    atMost("bulkModulus", bulkModulus, "Pa", 1e20);  // large values: the rigid-oil limit
    for (std::string_view name : {"chargePressure", "valveCrackPressure",
                                  "valveSecondStagePressure", "laminarPressureDrop"})
        atMost(name, this->*findParameterField(name)->member, "Pa", 1e11);
    for (std::string_view name : {"valveSpringRate", "valveSecondStageSpringRate", "stopStiffness"})
        atMost(name, this->*findParameterField(name)->member, "N/m", 1e12);
    atMost("oilDensity", oilDensity, "kg/m3", 2e4);
    atMost("gasGamma", gasGamma, "", 5.0 / 3.0);  // monatomic gas: the largest adiabatic index

    positive("chargePressure", chargePressure, "Pa");
    positive("oilDensity", oilDensity, "kg/m3");
    positive("bulkModulus", bulkModulus, "Pa");
    if (!(gasGamma > 1.0))
        fail("gasGamma", gasGamma, "", "must be > 1");
    if (!(cavitationPressure >= -1.01325e5))
        fail("cavitationPressure", cavitationPressure, "Pa",
             "must be >= -1.01325e5 Pa (vacuum, gauge)");
    if (!(cavitationPressure < chargePressure))
        fail("cavitationPressure", cavitationPressure, "Pa",
             "must be < chargePressure = " + num(chargePressure) + " Pa");
    positive("pistonDiameter", pistonDiameter, "m");
    positive("floatingPistonDiameter", floatingPistonDiameter, "m");
    positive("oilLength1", oilLength1, "m");
    positive("oilLength2", oilLength2, "m");
    positive("gasLength", gasLength, "m");
    if (!(dischargeCoefficient > 0.0 && dischargeCoefficient <= 1.0))
        fail("dischargeCoefficient", dischargeCoefficient, "", "must be in (0, 1]");
    if (!(seatDischargeCoefficient > 0.0 && seatDischargeCoefficient <= 1.0))
        fail("seatDischargeCoefficient", seatDischargeCoefficient, "", "must be in (0, 1]");
    positive("preOrificeDiameter", preOrificeDiameter, "m");
    if (!(preOrificeDiameter < pistonDiameter))
        fail("preOrificeDiameter", preOrificeDiameter, "m",
             "must be smaller than the bore pistonDiameter = " + num(pistonDiameter) + " m");
    positive("valveSeatDiameter", valveSeatDiameter, "m");
    if (!(valveSeatDiameter < floatingPistonDiameter))
        fail("valveSeatDiameter", valveSeatDiameter, "m",
             "must be smaller than the bore floatingPistonDiameter = " +
                 num(floatingPistonDiameter) + " m");
    nonNegative("valveCrackPressure", valveCrackPressure, "Pa");
    positive("valveSpringRate", valveSpringRate, "N/m");
    positive("valveMaxLift", valveMaxLift, "m");
    if (twoStageValve()) {
        if (!(valveMaxLift > valveFirstStageLift))
            fail("valveMaxLift", valveMaxLift, "m",
                 "must exceed valveFirstStageLift = " + num(valveFirstStageLift) +
                     " m in two-stage mode");
        nonNegative("valveSecondStagePressure", valveSecondStagePressure, "Pa");
        positive("valveSecondStageSpringRate", valveSecondStageSpringRate, "N/m");
        // Eq. 17': the second stage moves once the first is on its stop; below that pressure
        // the lift would jump to h1 where the second stage starts
        const double seatArea = kPi / 4 * valveSeatDiameter * valveSeatDiameter;
        const double firstStageOpen =
            valveCrackPressure + valveSpringRate * valveFirstStageLift / seatArea;
        if (!(valveSecondStagePressure >= firstStageOpen))
            fail("valveSecondStagePressure", valveSecondStagePressure, "Pa",
                 "must be >= the pressure at which the first stage reaches its stop, "
                 "valveCrackPressure + valveSpringRate*valveFirstStageLift/seat area = " +
                     num(firstStageOpen) + " Pa");
    }
    positive("laminarPressureDrop", laminarPressureDrop, "Pa");
    nonNegative("stopStiffness", stopStiffness, "N/m");

    // Trailing arm: delta(theta) and x(theta) must both be strictly increasing on [0, theta_max],
    // i.e. cos(alpha_r - theta) > 0 (arm never vertical) and sin(eta - theta) > 0 (dx/ddelta keeps
    // its sign).
    positive("armLength", armLength, "m");
    positive("crankLength", crankLength, "m");
    positive("armRotationMax", armRotationMax, "rad");
    const double halfPi = kPi / 2;
    if (!(armAngleRebound < halfPi))
        fail("armAngleRebound", armAngleRebound, "rad",
             "the arm reaches 90 deg inside the travel: must be < pi/2");
    if (!(armAngleRebound - armRotationMax > -halfPi))
        fail("armRotationMax", armRotationMax, "rad",
             "the arm reaches -90 deg inside the travel: must be < armAngleRebound + pi/2 = " +
                 num(armAngleRebound + halfPi) + " rad");
    if (!(crankAxisAngle < kPi))
        fail("crankAxisAngle", crankAxisAngle, "rad",
             "dx/ddelta changes sign at rebound: must be < pi");
    if (!(crankAxisAngle - armRotationMax > 0.0))
        fail("crankAxisAngle", crankAxisAngle, "rad",
             "dx/ddelta changes sign inside the travel: must be > armRotationMax = " +
                 num(armRotationMax) + " rad");
    const double xMax = maxStroke(*this);
    if (!(xMax < oilLength1))
        fail("oilLength1", oilLength1, "m",
             "must exceed the full stroke x_max = " + num(xMax) + " m of the crank geometry");
}

}  // namespace hsu
