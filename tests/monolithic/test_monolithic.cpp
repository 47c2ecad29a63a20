// The monolithic reference (tools/monolithic) on its own, and the co-simulation (hsu-cosim's
// Runner on tools/cosim/ride.ssd with the built FMUs) against it. Short sweeps (the 0.1 -> 30 Hz
// log sweep compressed into kSweepDuration_s) keep the test run short; the full 60 s figures are
// in the README's performance section (tools/bench).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "hsu/model.hpp"
#include "hsuco/ride/columns.hpp"
#include "hsuco/ride/ride.hpp"
#include "hsuco/system/run.hpp"
#include "hsuco/system/ssd.hpp"
#include "monolithic/ride_model.hpp"

namespace {

namespace fs = std::filesystem;

constexpr double kSweepDuration_s = 4.0;

std::optional<fs::path> vehicleFmuDir() {
    std::vector<fs::path> candidates;
    if (const char* env = std::getenv("HSU_FMU_DIR"); env != nullptr && *env != '\0') {
        candidates.emplace_back(env);
    }
    candidates.emplace_back(MONOLITHIC_TEST_FMU_DIR);
    for (const auto& dir : candidates) {
        if (fs::is_regular_file(dir / "hsu.fmu") && fs::is_regular_file(dir / "hull.fmu")) {
            return dir;
        }
    }
    return std::nullopt;
}

monolithic::RideModel model(double orifice_mm, double groundVelocity_m_s,
                            double sweepDuration_s = kSweepDuration_s) {
    hsu::HsuParameters hp;
    hp.preOrificeDiameter = orifice_mm * 1e-3;
    vehicle::VehicleParameters vp;
    vp.groundVelocityAmplitude = groundVelocity_m_s;
    vp.sweepDuration = sweepDuration_s;
    return monolithic::RideModel(hp, vp);
}

TEST(MonolithicModel, StaticEquilibriumIsTheHsuStaticPointForTheStationLoad) {
    const monolithic::RideModel m = model(3.0, 0.0);
    // Independent path: hsu_core's own inverse static problem for the station load ms g / 6.
    const vehicle::VehicleParameters vp;
    const double load_N = vp.sprungMass * vp.gravity / 6.0;
    const hsu::StaticPoint sp = m.hsu().staticPointForLoad(load_N);
    EXPECT_NEAR(m.staticWheelTravel(), sp.wheelTravel, 1e-6);
    // hsu_core/MODEL.md §5: δ_s = 0.1737 m (full CVODE model), 0.175 m quasi-statically.
    EXPECT_NEAR(m.staticWheelTravel(), 0.1737, 0.02 * 0.1737);
}

TEST(MonolithicModel, FlatGroundStaysAtRest) {
    monolithic::RunSettings s;
    s.stopTime_s = 1.0;
    const monolithic::RunResult r = model(3.0, 0.0).run(s);
    // Started exactly at static equilibrium: no settling transient, a_w = 0 to solver accuracy.
    EXPECT_LT(r.wkRms_m_s2, 1e-6);
    EXPECT_LT(r.vdv_m_s1_75, 1e-5);
}

TEST(MonolithicModel, WeightedRmsConvergesWithTolerance) {
    monolithic::RunSettings tight, loose;
    loose.relativeTolerance = 1e-6;
    loose.absoluteTolerance = 1e-9;
    const monolithic::RideModel m = model(3.0, 0.3);
    const double reference = m.run(tight).wkRms_m_s2;
    const double fmuTolerance = m.run(loose).wkRms_m_s2;
    ASSERT_GT(reference, 0.05);
    // the FMUs' own solver tolerance is well inside the 0.5 % the co-simulation is allowed
    EXPECT_NEAR(fmuTolerance, reference, 1e-3 * reference);
}

// The Jacobian run() gives CVODE (exact hull, wheel and filter entries, forward differences of
// the units alone) against central differences of the whole right-hand side, away from rest so
// every block is non-zero: wheels moving, masses off their static values, filter excited.
TEST(MonolithicModel, JacobianMatchesCentralDifferencesOfTheRightHandSide) {
    using R = monolithic::RideModel;
    const R m = model(3.0, 0.3);
    std::vector<double> x = m.staticState();
    x[0] = 4e-3;   // z_s, m
    x[1] = -2e-3;  // θ, rad
    x[8] = 0.05;   // ż_s, m/s
    x[9] = -0.03;  // θ̇, rad/s
    for (std::size_t i = 0; i < 6; ++i) {
        const double s = static_cast<double>(i) - 2.5;
        x[2 + i] = 1e-3 * s;                 // z_ui, m
        x[10 + i] = 0.04 * s;                // ż_ui, m/s
        x[R::kMass0 + i] *= 1.0 + 2e-3 * s;  // M_i, kg
    }
    for (std::size_t k = 0; k < R::kFilterStates; ++k) {
        x[R::kFilter0 + k] = 0.1 * static_cast<double>(k + 1);
    }
    const double t_s = 1.0;  // inside the counting window (rmsStartTime 0)
    const std::vector<double> J = m.jacobianAt(t_s, x);
    const std::size_t n = R::kStateCount;
    std::vector<double> fd(n * n, 0.0);
    for (std::size_t c = 0; c < n; ++c) {
        const double h = 1e-6 * std::max(std::fabs(x[c]), 1e-3);
        std::vector<double> up = x, down = x;
        up[c] += h;
        down[c] -= h;
        const std::vector<double> fu = m.derivativesAt(t_s, up), fdn = m.derivativesAt(t_s, down);
        for (std::size_t r = 0; r < n; ++r) {
            fd[r * n + c] = (fu[r] - fdn[r]) / (2 * h);
        }
    }
    for (std::size_t r = 0; r < n; ++r) {
        double rowScale = 0.0;
        for (std::size_t c = 0; c < n; ++c) {
            rowScale = std::max(rowScale, std::fabs(fd[r * n + c]));
        }
        for (std::size_t c = 0; c < n; ++c) {
            const double want = fd[r * n + c], got = J[r * n + c];
            EXPECT_NEAR(got, want, 1e-4 * std::fabs(want) + 1e-6 * rowScale)
                << "J(" << r << ", " << c << ")";
        }
    }
}

// Same results with the model's Jacobian as with CVODE's difference quotients (the Jacobian only
// steers Newton's iteration), and no more steps.
TEST(MonolithicModel, ModelJacobianGivesTheDifferenceQuotientResult) {
    const monolithic::RideModel m = model(3.0, 0.3, 2.0);
    monolithic::RunSettings own, dq;
    own.relativeTolerance = dq.relativeTolerance = 1e-6;
    own.absoluteTolerance = dq.absoluteTolerance = 1e-9;
    dq.analyticJacobian = false;
    const monolithic::RunResult a = m.run(own), b = m.run(dq);
    EXPECT_NEAR(a.wkRms_m_s2, b.wkRms_m_s2, 1e-5 * b.wkRms_m_s2);
    EXPECT_LE(a.steps, b.steps + b.steps / 10);
    EXPECT_LT(a.rhsEvaluations, b.rhsEvaluations);
}

TEST(MonolithicModel, RefusesBadSettings) {
    monolithic::RunSettings s;
    s.relativeTolerance = 0.0;
    EXPECT_THROW(model(3.0, 0.3).run(s), std::invalid_argument);
    s = monolithic::RunSettings{};
    s.maxOrder = 6;
    EXPECT_THROW(model(3.0, 0.3).run(s), std::invalid_argument);
    hsu::HsuParameters hp;
    hp.preOrificeDiameter = -1e-3;
    EXPECT_ANY_THROW(monolithic::RideModel(hp, vehicle::VehicleParameters{}));
}

struct Point {
    double orifice_mm, groundVelocity_m_s;
};
void PrintTo(const Point& p, std::ostream* os) {
    *os << p.orifice_mm << " mm, " << p.groundVelocity_m_s << " m/s";
}

class CosimAgainstMonolithic : public ::testing::TestWithParam<Point> {};

// issue 7: the co-simulated weighted rms at the default communication step is within 0.5 % of
// the monolithic one; issue 20: with the default feedthrough-first coupling within 0.2 %. The
// errors measured on these 4 s sweeps: +0.005, +0.077, +0.045, +0.068 % (Jacobi, the old scheme:
// +0.38 % on the bench's 10 s point, tools/bench/README.md "Coupling"); the bound leaves room for
// other compilers and platforms.
constexpr double kCosimTolerance = 2e-3;
TEST_P(CosimAgainstMonolithic, WeightedRmsWithinTheCouplingTolerance) {
    const auto dir = vehicleFmuDir();
    if (!dir) {
        GTEST_SKIP() << "hsu.fmu and hull.fmu not built in " << MONOLITHIC_TEST_FMU_DIR;
    }
    const Point p = GetParam();
    const double reference = model(p.orifice_mm, p.groundVelocity_m_s).run().wkRms_m_s2;

    const hsuco::SystemStructure ssd = hsuco::readSsd(MONOLITHIC_TEST_RIDE_SSD, {*dir});
    hsuco::FmuCache cache;
    auto sink = std::make_shared<hsuco::LogSink>(stderr, fmi2Warning);
    hsuco::Runner runner(ssd, cache, sink, hsuco::ride::plugin());
    std::vector<hsuco::Assignment> a = {
        {"hull", "groundVelocityAmplitude", fmt::format("{}", p.groundVelocity_m_s)},
        {"hull", "sweepDuration", fmt::format("{}", kSweepDuration_s)}};
    for (int i = 1; i <= 6; ++i) {
        a.push_back({fmt::format("hsu{}", i), "preOrificeDiameter",
                     fmt::format("{}", p.orifice_mm * 1e-3)});
    }
    const hsuco::RunSettings defaults;  // the default communication step and coupling
    const hsuco::RunResult m = runner.run(a, defaults);
    const double wkRms_m_s2 = m.metrics.at(static_cast<std::size_t>(hsuco::ride::Metric::WkRms));
    ASSERT_GT(reference, 0.05);
    std::printf("co-simulation vs monolithic at %g mm, %g m/s: %+.4f %%\n", p.orifice_mm,
                p.groundVelocity_m_s, 100 * (wkRms_m_s2 / reference - 1.0));
    EXPECT_NEAR(wkRms_m_s2, reference, kCosimTolerance * reference)
        << "co-simulation " << wkRms_m_s2 << " vs monolithic " << reference << " m/s2 at "
        << p.orifice_mm << " mm, " << p.groundVelocity_m_s << " m/s, step "
        << defaults.algorithm.step_s << " s";
}

INSTANTIATE_TEST_SUITE_P(
    Monolithic, CosimAgainstMonolithic,
    ::testing::Values(Point{1.0, 0.5}, Point{8.0, 0.2}, Point{3.0, 0.3}, Point{5.0, 0.4}),
    [](const auto& info) {
        return fmt::format("dv1_{}mm_Vg_{}mm_s", static_cast<int>(info.param.orifice_mm),
                           static_cast<int>(std::lround(info.param.groundVelocity_m_s * 1000)));
    });

}  // namespace
