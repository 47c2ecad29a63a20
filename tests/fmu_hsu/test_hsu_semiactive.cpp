// semiActive = true (hsu_core/MODEL.md §2, "A moving pre-orifice"; fmu_src/README.md): the
// pre-orifice actuator's first-order response, its limits, a non-finite command, the moving-orifice
// valve law against the fixed-orifice one (and the recorded loops of tests/data/), and
// semiActive = false leaving the FMU bit for bit as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "hsu_fmu_fixture.hpp"

using hsu_test::Hsu;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kXMax_m = 0.1033;  // rig stroke amplitude scale: x = x0 (1 - cos), x0 < x_max/2

// A rig run: stroke x(t) = a (1 - cos 2 pi f t) (secant input derivative per step), `setup`
// configures the instance before initialization; `command(t)` (if any) is set before each step
// and command(-h) during initialization. rtol: the experiment's tolerance (0: the FMU's own).
// Returns strutForce and preOrificeDiameterActual after each step.
struct RigRun {
    std::vector<double> t, force, diameter;
};
RigRun rigRun(const std::function<void(Hsu&)>& setup, double f_Hz, double a_m, double end_s,
              double h_s, const std::function<double(double)>& command = {}, double rtol = 0.0,
              bool smoothRate = false) {
    Hsu hsu("semi");
    EXPECT_EQ(hsu.setBoolean("rigMode", true), fmi2OK);
    setup(hsu);
    auto x = [&](double t) { return a_m * (1 - std::cos(2 * kPi * f_Hz * t)); };
    auto u = [&](double t) { return a_m * 2 * kPi * f_Hz * std::sin(2 * kPi * f_Hz * t); };
    EXPECT_EQ(Hsu::lib().SetupExperiment(hsu.c, rtol > 0 ? fmi2True : fmi2False, rtol, 0.0,
                                         fmi2False, 0.0),
              fmi2OK);
    EXPECT_EQ(Hsu::lib().EnterInitializationMode(hsu.c), fmi2OK);
    EXPECT_EQ(hsu.setReal("stroke", x(0)), fmi2OK);
    EXPECT_EQ(hsu.setReal("strokeRate", u(0)), fmi2OK);
    if (command) {
        EXPECT_EQ(hsu.setReal("orificeDiameterCommand", command(-h_s)), fmi2OK);
    }
    EXPECT_EQ(hsu.exitInit(), fmi2OK) << hsu.sink.all();
    RigRun r;
    const auto n = static_cast<long>(std::llround(end_s / h_s));
    for (long k = 0; k < n; ++k) {
        const double t = static_cast<double>(k) * h_s;
        EXPECT_EQ(hsu.setReal("stroke", x(t)), fmi2OK);
        EXPECT_EQ(hsu.setReal("strokeRate", u(t)), fmi2OK);
        EXPECT_EQ(hsu.setDerivative("stroke", (x(t + h_s) - x(t)) / h_s), fmi2OK);
        if (smoothRate) {
            EXPECT_EQ(hsu.setDerivative("strokeRate", (u(t + h_s) - u(t)) / h_s), fmi2OK);
        }
        if (command) {
            EXPECT_EQ(hsu.setReal("orificeDiameterCommand", command(t)), fmi2OK);
        }
        if (hsu.step(t, h_s) != fmi2OK) {
            ADD_FAILURE() << "fmi2DoStep at t = " << t << "\n" << hsu.sink.all();
            break;
        }
        r.t.push_back(t + h_s);
        r.force.push_back(hsu.real("strutForce"));
        r.diameter.push_back(hsu.real("preOrificeDiameterActual"));
    }
    return r;
}

double maxAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
    EXPECT_EQ(a.size(), b.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
        worst = std::max(worst, std::abs(a[k] - b[k]));
    return worst;
}
double range(const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return *hi - *lo;
}

// Held stroke, a command step at t = 0 from dv0 (the initial command) to dv1: the actuator's
// diameter against dv1 + (dv0 - dv1) exp(-t/tau).
RigRun commandStep(
    double tau_s, double dv0, double dv1, double end_s, double h_s,
    const std::function<void(Hsu&)>& extra = [](Hsu&) {}) {
    return rigRun(
        [&](Hsu& h) {
            EXPECT_EQ(h.setBoolean("semiActive", true), fmi2OK);
            EXPECT_EQ(h.setReal("orificeActuatorTimeConstant", tau_s), fmi2OK);
            extra(h);
        },
        1.0, 0.0, end_s, h_s, [&](double t) { return t < 0.0 ? dv0 : dv1; });
}

}  // namespace

// The time at which the diameter has covered 1 - 1/e of the step is tau within 1 %, and every
// sample lies on the exponential within 0.2 % of the step.
TEST(HsuFmuSemiActive, CommandStepIsAFirstOrderLagWithItsTimeConstant) {
    for (double tau : {0.01, 0.05}) {
        const double dv0 = 3e-3, dv1 = 5e-3, h = tau / 200;
        const RigRun r = commandStep(tau, dv0, dv1, 4 * tau, h);
        ASSERT_FALSE(r.t.empty());
        const double target = dv1 + (dv0 - dv1) * std::exp(-1.0);
        double t63 = -1.0;
        for (std::size_t k = 1; k < r.t.size() && t63 < 0; ++k) {
            if (r.diameter[k - 1] < target && r.diameter[k] >= target)
                t63 = r.t[k - 1] +
                      (target - r.diameter[k - 1]) / (r.diameter[k] - r.diameter[k - 1]) * h;
        }
        EXPECT_NEAR(t63, tau, 0.01 * tau) << "tau = " << tau;
        for (std::size_t k = 0; k < r.t.size(); ++k)
            EXPECT_NEAR(r.diameter[k], dv1 + (dv0 - dv1) * std::exp(-r.t[k] / tau),
                        2e-3 * (dv1 - dv0))
                << "t = " << r.t[k];
    }
}

// A command beyond the limits drives the orifice to the limit, never past it; an initial command
// outside them starts the orifice at the limit.
TEST(HsuFmuSemiActive, LimitsHold) {
    auto limits = [](Hsu& h) {
        EXPECT_EQ(h.setReal("orificeDiameterMin", 2e-3), fmi2OK);
        EXPECT_EQ(h.setReal("orificeDiameterMax", 4e-3), fmi2OK);
    };
    const RigRun up = commandStep(0.01, 3e-3, 20e-3, 0.1, 1e-3, limits);
    for (double d : up.diameter)
        EXPECT_LE(d, 4e-3 * (1 + 1e-9));
    EXPECT_NEAR(up.diameter.back(), 4e-3, 1e-4 * 4e-3);
    const RigRun down = commandStep(0.01, 3e-3, -1.0, 0.1, 1e-3, limits);
    for (double d : down.diameter)
        EXPECT_GE(d, 2e-3 * (1 - 1e-9));
    EXPECT_NEAR(down.diameter.back(), 2e-3, 1e-4 * 2e-3);
    const RigRun start = commandStep(0.01, 9e-3, 9e-3, 0.01, 1e-3, limits);
    for (double d : start.diameter)
        EXPECT_EQ(d, 4e-3);
}

// A command that is not a number is refused at fmi2SetReal, naming the input (as every Real
// input of the FMUs); the orifice goes on after the last accepted command.
TEST(HsuFmuSemiActive, NonFiniteCommandIsRefused) {
    Hsu hsu("nan");
    EXPECT_EQ(hsu.setBoolean("semiActive", true), fmi2OK);
    EXPECT_EQ(hsu.setBoolean("rigMode", true), fmi2OK);
    EXPECT_EQ(hsu.enterInit(), fmi2OK);
    EXPECT_EQ(hsu.exitInit(), fmi2OK) << hsu.sink.all();
    EXPECT_EQ(hsu.setReal("orificeDiameterCommand", 5e-3), fmi2OK);
    for (double bad :
         {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        EXPECT_EQ(hsu.setReal("orificeDiameterCommand", bad), fmi2Error);
        EXPECT_NE(hsu.sink.all().find("orificeDiameterCommand"), std::string::npos)
            << hsu.sink.all();
    }
}

// At a constant command the moving-orifice law (exact, with dv1 a state) gives the loop of the
// fixed orifice on the exact relations, to within the solver's tolerance: both run at rtol 1e-9
// agree to 1e-5 of the force range (at the FMU's own 1e-5 the extra state, which changes CVODE's
// error norm, moves the sampled loop by about 3e-4 of its range).
TEST(HsuFmuSemiActive, ConstantCommandMatchesTheFixedOrificeExactLaw) {
    for (double dv1 : {1e-3, 3e-3, 8e-3}) {
        const RigRun fixed = rigRun(
            [&](Hsu& h) {
                EXPECT_EQ(h.setBoolean("useLookupTables", false), fmi2OK);
                EXPECT_EQ(h.setReal("preOrificeDiameter", dv1), fmi2OK);
            },
            1.0, 0.25 * kXMax_m, 1.0, 1e-3, {}, 1e-9);
        const RigRun semi = rigRun(
            [&](Hsu& h) {
                EXPECT_EQ(h.setBoolean("useLookupTables", false), fmi2OK);
                EXPECT_EQ(h.setBoolean("semiActive", true), fmi2OK);
            },
            1.0, 0.25 * kXMax_m, 1.0, 1e-3, [&](double) { return dv1; }, 1e-9);
        EXPECT_LT(maxAbsDifference(semi.force, fixed.force), 1e-5 * range(fixed.force))
            << "dv1 = " << dv1;
        for (double d : semi.diameter)
            EXPECT_EQ(d, dv1);
    }
}

// semiActive = false: the command input and the actuator parameters change nothing, bit for bit
// (the recorded loops and the default sweep check the same path against independent data).
TEST(HsuFmuSemiActive, PassiveIgnoresTheCommandBitForBit) {
    const RigRun plain = rigRun([](Hsu&) {}, 9.0, 0.25 * kXMax_m, 0.3, 1e-3);
    const RigRun commanded = rigRun(
        [](Hsu& h) {
            EXPECT_EQ(h.setBoolean("semiActive", false), fmi2OK);
            EXPECT_EQ(h.setReal("orificeActuatorTimeConstant", 0.5), fmi2OK);
            EXPECT_EQ(h.setReal("orificeDiameterMax", 2e-3), fmi2OK);
        },
        9.0, 0.25 * kXMax_m, 0.3, 1e-3, [](double t) { return 1e-3 + 0.01 * t; });
    ASSERT_EQ(plain.force.size(), commanded.force.size());
    for (std::size_t k = 0; k < plain.force.size(); ++k)
        EXPECT_EQ(plain.force[k], commanded.force[k]) << "t = " << plain.t[k];
    for (double d : commanded.diameter)
        EXPECT_EQ(d, 3e-3);  // preOrificeDiameter
}

// Bad actuator data is refused at initialization, naming the parameter.
TEST(HsuFmuSemiActive, BadActuatorParametersAreRefused) {
    struct Bad {
        const char* name;
        double value;
    };
    for (const Bad& b : {Bad{"orificeActuatorTimeConstant", 0.0}, Bad{"orificeDiameterMin", 0.0},
                         Bad{"orificeDiameterMax", 0.5e-3}}) {
        Hsu hsu("bad");
        EXPECT_EQ(hsu.setBoolean("semiActive", true), fmi2OK);
        EXPECT_EQ(hsu.setReal(b.name, b.value), fmi2OK);
        EXPECT_EQ(hsu.enterInit(), fmi2OK);
        EXPECT_EQ(hsu.exitInit(), fmi2Error) << b.name;
        EXPECT_NE(hsu.sink.all().find(b.name), std::string::npos) << hsu.sink.all();
    }
    Hsu hsu("measured");
    EXPECT_EQ(hsu.setBoolean("semiActive", true), fmi2OK);
    EXPECT_EQ(hsu.setString("valveCharacteristic", "deltaP,massFlow\n0,0\n1e6,1\n"), fmi2OK);
    EXPECT_EQ(hsu.enterInit(), fmi2OK);
    EXPECT_EQ(hsu.exitInit(), fmi2Error);
    EXPECT_NE(hsu.sink.all().find("semiActive"), std::string::npos) << hsu.sink.all();
}

namespace {

// The largest |a - b| / |b| over the samples (strutForce = P1 ap1 > 0 on these loops).
double maxRelativeDifference(const std::vector<double>& a, const std::vector<double>& b) {
    EXPECT_EQ(a.size(), b.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
        worst = std::max(worst, std::abs(a[k] - b[k]) / std::abs(b[k]));
    return worst;
}

// The recorded rig cases of tests/data (f, dv1) at the FMU's own tolerance, 1 ms, 2 cycles.
struct RigCase {
    double f_Hz, dv1_m;
};
constexpr RigCase kRigCases[] = {{1.0, 1e-3}, {1.0, 3e-3}, {1.0, 8e-3}, {9.0, 1e-3}};
constexpr double kRigAmplitude_m = 0.5 * 0.08452365234813988;  // x_max/2 (tests/data/README.md)

RigRun passiveRig(const RigCase& c, bool tables) {
    return rigRun(
        [&](Hsu& h) {
            EXPECT_EQ(h.setBoolean("useLookupTables", tables), fmi2OK);
            EXPECT_EQ(h.setReal("preOrificeDiameter", c.dv1_m), fmi2OK);
        },
        c.f_Hz, kRigAmplitude_m, 2.0 / c.f_Hz, 1e-3);
}
RigRun passiveLawRig(const RigCase& c, bool tables) {
    return rigRun(
        [&](Hsu& h) {
            EXPECT_EQ(h.setBoolean("useLookupTables", tables), fmi2OK);
            EXPECT_EQ(h.setBoolean("semiActive", true), fmi2OK);
        },
        c.f_Hz, kRigAmplitude_m, 2.0 / c.f_Hz, 1e-3, [&](double) { return c.dv1_m; });
}

// One rig case on the exact relations (useLookupTables = false) at the FMU's own tolerance, or
// the experiment tolerance rtol: the passive unit, or the semi-active one with the command held at
// the case's dv1 (the passive law).
RigRun exactRig(const RigCase& c, bool semiActive, double rtol = 0.0, bool smoothRate = false) {
    return rigRun(
        [&](Hsu& h) {
            EXPECT_EQ(h.setBoolean("useLookupTables", false), fmi2OK);
            EXPECT_EQ(h.setBoolean("semiActive", semiActive), fmi2OK);
            EXPECT_EQ(h.setReal("preOrificeDiameter", c.dv1_m), fmi2OK);
        },
        c.f_Hz, kRigAmplitude_m, 2.0 / c.f_Hz, 1e-3, [&](double) { return c.dv1_m; }, rtol,
        smoothRate);
}

}  // namespace

// The passive law on a semi-active unit (semiActive = true, the command held at dv1) against the
// fixed orifice, both on the exact relations, at the FMU's own rtol 1e-5. The valve law is the same
// function of (dP, dv1) bit for bit, the actuator's state rests exactly (its error is 0) and the
// tolerances scaled by sqrt(2/3) give CVODE the passive unit's error norm, but only to rounding
// (1/(s rtol |y| + s atol) is not s^-1/(rtol |y| + atol) bit for bit). What is left is how the
// integrator amplifies a rounding-level change, which the passive unit shows against itself with
// its tolerance one ulp larger: on this rig (stroke rate set without a derivative, so CVODE
// restarts at each 1 ms step) 2.4e-9 ... 7.0e-7 of the force; the passive law lies within 4 times
// that (measured 4.1e-9 ... 8.3e-7; without the scale 7.0e-5 ... 2.8e-2). So 1e-9 holds only where
// the passive unit itself holds it against a one-ulp change (hsu_core/MODEL.md §2).
TEST(HsuFmuSemiActive, PassiveLawOnTheExactRelationsIsWithinTheOneUlpSpread) {
    for (const RigCase& c : kRigCases) {
        const RigRun fixed = exactRig(c, false, 1e-5);
        const RigRun ulp = exactRig(c, false, std::nextafter(1e-5, 1.0));
        const RigRun semi = exactRig(c, true);
        const double spread = maxRelativeDifference(ulp.force, fixed.force);
        const double rel = maxRelativeDifference(semi.force, fixed.force);
        EXPECT_LE(rel, std::max(1e-9, 4 * spread)) << c.f_Hz << " Hz, dv1 = " << c.dv1_m;
        EXPECT_LT(rel, 2e-6) << c.f_Hz << " Hz, dv1 = " << c.dv1_m;
        std::printf("[ measured ] %g Hz, %g mm: passive law %.2e, passive one-ulp spread %.2e\n",
                    c.f_Hz, c.dv1_m * 1e3, rel, spread);
    }
}

// With the shipped tables (the FMU's default) the passive unit's valve is the Rv(dP) table of its
// one preOrificeDiameter, the semi-active unit's the exact law (a moving orifice has no such
// table): the loops then differ by the table's interpolation error, measured as the passive
// unit's exact-against-table difference (7.3e-6 of the force at 1 Hz 1 mm ... 8.7e-8 at 8 mm).
TEST(HsuFmuSemiActive, PassiveLawAgainstTheValveTableDiffersByTheTableErrorOnly) {
    for (const RigCase& c : kRigCases) {
        const RigRun table = passiveRig(c, /*tables=*/true);
        const RigRun exact = passiveRig(c, /*tables=*/false);
        const RigRun semi = passiveLawRig(c, /*tables=*/true);
        const double tableShare = maxRelativeDifference(exact.force, table.force);
        const double rel = maxRelativeDifference(semi.force, table.force);
        EXPECT_LE(rel, 2 * tableShare + 2e-6) << c.f_Hz << " Hz, dv1 = " << c.dv1_m;
        std::printf("[ measured ] %g Hz, %g mm: semi-active vs table %.2e, exact vs table %.2e\n",
                    c.f_Hz, c.dv1_m * 1e3, rel, tableShare);
    }
}

// semiActive = false with a moving command set without a derivative (a controller connected,
// laws 2-5) on the smooth rig (every input with its derivative: CVODE keeps its history across
// steps, where any restart would show): the four recorded cases bit for bit as without the
// command. (Before the HSU declared the command unused when not semiActive, each changed command
// restarted CVODE and the vehicle with a controller moved by 1e-4.)
TEST(HsuFmuSemiActive, PassiveIgnoresAMovingCommandOnTheRecordedCases) {
    for (const RigCase& c : kRigCases) {
        auto setup = [&](Hsu& h) { EXPECT_EQ(h.setReal("preOrificeDiameter", c.dv1_m), fmi2OK); };
        const RigRun plain =
            rigRun(setup, c.f_Hz, kRigAmplitude_m, 2.0 / c.f_Hz, 1e-3, {}, 0.0, true);
        const RigRun commanded = rigRun(
            setup, c.f_Hz, kRigAmplitude_m, 2.0 / c.f_Hz, 1e-3,
            [](double t) { return std::clamp(2e-3 + 3e-3 * std::sin(40 * t), 1e-3, 4e-3); }, 0.0,
            true);
        EXPECT_EQ(maxRelativeDifference(commanded.force, plain.force), 0.0) << c.f_Hz;
    }
}
