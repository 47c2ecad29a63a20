// The real vehicle: tools/cosim/ride.ssd with six hsu.fmu and one hull.fmu (from the build's
// fmus/ folder, or $HSU_FMU_DIR). Short runs only: the full sweep is for the README command.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "hsuco/app/cli.hpp"
#include "hsuco/import/error.hpp"
#include "hsuco/ride/columns.hpp"
#include "hsuco/ride/ride.hpp"
#include "hsuco/study/engine.hpp"
#include "hsuco/study/table.hpp"
#include "hsuco/system/run.hpp"
#include "test_support.hpp"

namespace hsuco::test {
namespace {

// The engine's options with `n` worker threads (the rest as the CLI's defaults).
ExecOptions onThreads(std::size_t n) {
    ExecOptions o;
    o.threads = n;
    return o;
}

std::optional<fs::path> vehicleFmuDir() {
    std::vector<fs::path> candidates;
    if (const char* env = std::getenv("HSU_FMU_DIR"); env != nullptr && *env != '\0') {
        candidates.emplace_back(env);
    }
    candidates.emplace_back(COSIM_TEST_FMU_DIR);
    for (const auto& dir : candidates) {
        if (fs::is_regular_file(dir / "hsu.fmu") && fs::is_regular_file(dir / "hull.fmu")) {
            return dir;
        }
    }
    return std::nullopt;
}

#define REQUIRE_VEHICLE_FMUS(dir)                                                  \
    const auto dir = vehicleFmuDir();                                              \
    if (!dir) {                                                                    \
        GTEST_SKIP() << "hsu.fmu and hull.fmu not built in " << COSIM_TEST_FMU_DIR \
                     << " (build the hsu_fmu_fmu and hull_fmu_fmu targets)";       \
    }

class CosimVehicle : public ::testing::Test {
  protected:
    std::shared_ptr<LogSink> sink_ = std::make_shared<LogSink>(stderr, fmi2Warning);
};

// Vertical position of the driver's station relative to static equilibrium, max over a run.
struct Still {
    double maxHeave_m = 0.0, maxPitch_rad = 0.0;
};

TEST_F(CosimVehicle, StartsAtStaticEquilibriumWithoutSettlingTransient) {
    REQUIRE_VEHICLE_FMUS(dir);
    const auto ssd = readSsd(COSIM_TEST_RIDE_SSD, {*dir});
    ASSERT_EQ(ssd.components.size(), 7u);
    ASSERT_EQ(ssd.connections.size(), 18u);
    FmuCache cache;
    Runner runner(ssd, cache, sink_, ride::plugin());
    RunSettings settings;
    settings.stopTime_s = 0.5;
    const std::vector<Assignment> flat = {{"hull", "groundVelocityAmplitude", "0"}};

    auto still = [&](bool equilibrium, RunResult* metrics) {
        settings.initialise = equilibrium;
        Still s;
        *metrics = runner.run(flat, settings, [&](TimePoint, System& sys) {
            Instance& hull = sys.instance("hull");
            const auto& md = hull.description();
            s.maxHeave_m =
                std::max(s.maxHeave_m, std::fabs(hull.getReal(md.at("heave").valueReference)));
            s.maxPitch_rad =
                std::max(s.maxPitch_rad, std::fabs(hull.getReal(md.at("pitch").valueReference)));
        });
        return s;
    };
    RunResult m;
    const Still balanced = still(true, &m);
    // hsu_core/MODEL.md §5: the static point of the calibrated HSU is at 0.1737 m (full CVODE
    // model), 0.175 m quasi-statically; ms g / 6 = 21000 kg * 9.81 / 6 per station.
    EXPECT_NEAR(m.summary.at(ride::kStaticWheelTravel), 0.1737, 0.02 * 0.1737);
    EXPECT_LT(balanced.maxHeave_m, 1e-9);
    EXPECT_LT(balanced.maxPitch_rad, 1e-9);
    const double wheelForce = runner.system().instance("hsu3").getReal(
        runner.system().instance("hsu3").description().at("wheelForce").valueReference);
    EXPECT_NEAR(wheelForce, 21000.0 * 9.81 / 6.0, 1e-3);

    // Without the equilibrium step the hull starts at the FMU's default staticWheelTravel and
    // settles visibly: the check above is not trivially met.
    const Still settling = still(false, &m);
    EXPECT_GT(settling.maxHeave_m, 1e-4);
}

// issue 20: the default coupling reads the FMUs' <ModelStructure>: the HSUs' wheelForce depends
// at once on wheelTravel, the hull's wheelTravel is a state; so the HSUs step first, and the run
// is bit for bit Gauss-Seidel in the order hsu1..hsu6, hull (and differs from the .ssd order,
// hull first).
TEST_F(CosimVehicle, FeedthroughFirstStepsTheHsusBeforeTheHull) {
    REQUIRE_VEHICLE_FMUS(dir);
    const auto ssd = readSsd(COSIM_TEST_RIDE_SSD, {*dir});
    FmuCache cache;
    Runner runner(ssd, cache, sink_, ride::plugin());
    const auto& hsu = runner.system().instance("hsu1").description();
    const auto& hull = runner.system().instance("hull").description();
    EXPECT_TRUE(hsu.hasDirectFeedthrough(hsu.at("wheelForce")));
    EXPECT_FALSE(hull.hasDirectFeedthrough(hull.at("wheelTravel[1]")));
    EXPECT_TRUE(hull.hasDirectFeedthrough(hull.at("driverAcceleration")));
    RunSettings s;
    s.stopTime_s = 0.3;
    const std::vector<Assignment> point = {{"hull", "sweepDuration", "0.3"}};
    auto rms = [&](Coupling coupling, std::vector<std::string> order) {
        s.algorithm.coupling = coupling;
        s.algorithm.order = std::move(order);
        return runner.run(point, s).metrics.at(static_cast<std::size_t>(ride::Metric::WkRms));
    };
    EXPECT_EQ(RunSettings{}.algorithm.coupling, Coupling::FeedthroughFirst);
    const double feedthroughFirst = rms(Coupling::FeedthroughFirst, {});
    const double hsusFirst =
        rms(Coupling::GaussSeidel, {"hsu1", "hsu2", "hsu3", "hsu4", "hsu5", "hsu6", "hull"});
    const double hullFirst = rms(Coupling::GaussSeidel, {});
    EXPECT_EQ(feedthroughFirst, hsusFirst);
    EXPECT_NE(feedthroughFirst, hullFirst);
}

TEST_F(CosimVehicle, SweepReportsAFailedPointFinishesTheOthersAndIsThreadIndependent) {
    REQUIRE_VEHICLE_FMUS(dir);
    const auto ssd = readSsd(COSIM_TEST_RIDE_SSD, {*dir});
    FmuCache cache;
    // The sweep preset of `hsu-cosim sweep` on the engine the CLI runs.
    Study study = ride::sweepStudy(ssd, cache, {2.0, -1.0, 5.0}, {0.3}, COSIM_TEST_RIDE_SSD);
    const auto points = studyPoints(study, {{"hull", "sweepDuration", "1"}});
    PointPlan plan;
    plan.structure = &ssd;
    plan.cache = &cache;
    plan.sink = std::make_shared<LogSink>(nullptr);
    plan.plugin = ride::plugin();
    for (const auto& p : points) {
        plan.points.push_back(p.assignments);
    }
    plan.metrics = study.metrics;
    const auto serial = runPoints(plan, onThreads(1));
    const auto threaded = runPoints(plan, onThreads(2));
    const Rows a(serial.begin(), serial.end()), b(threaded.begin(), threaded.end());
    EXPECT_EQ(studyCsv(study, points, a), studyCsv(study, points, b));
    ASSERT_EQ(serial[0].state, ResultRow::State::Ok) << serial[0].error;
    ASSERT_EQ(serial[2].state, ResultRow::State::Ok) << serial[2].error;
    EXPECT_EQ(serial[1].state, ResultRow::State::Failed);
    EXPECT_NE(serial[1].error.find("hsu1"), std::string::npos) << serial[1].error;
    EXPECT_NE(serial[1].error.find("preOrificeDiameter"), std::string::npos) << serial[1].error;
    const auto rms = static_cast<std::size_t>(ride::Metric::WkRms);
    EXPECT_GT(serial[0].values.at(rms), 0.0);
    // More damping (smaller orifice) and less damping give different ride: not a constant.
    EXPECT_NE(serial[0].values.at(rms), serial[2].values.at(rms));
}

TEST_F(CosimVehicle, CliSweepWritesTableOptimaAndFigure) {
    REQUIRE_VEHICLE_FMUS(dir);
    Sandbox box("cli-sweep");
    const fs::path out = box.root() / "sweep out";
    std::vector<std::string> args = {"sweep",        "--fmu-dir", dir->string(),
                                     "--orifice-mm", "1,3,8",     "--ground-velocity",
                                     "0.3",          "--set",     "hull.sweepDuration=1",
                                     "--threads",    "2",         "--out",
                                     out.string()};
    const bool python = fs::exists(COSIM_TEST_PYTHON);
    if (!python) {
        args.push_back("--no-plot");
    }
    setenv("HSU_PYTHON", COSIM_TEST_PYTHON, 1);
    const int rc = cli(args);
    unsetenv("HSU_PYTHON");
    ASSERT_EQ(rc, 0);
    const std::string csv = readAll(out / "sweep.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << csv;
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "pre_orifice_mm,ground_velocity_m_s,wk_rms_m_s2,vdv_m_s1_75,max_abs_accel_m_s2,"
              "stop_contacts,liftoff_fraction,cavitation_fraction,status");
    std::size_t ok = 0;
    for (auto at = csv.find(",ok\n"); at != std::string::npos; at = csv.find(",ok\n", at + 1)) {
        ++ok;
    }
    EXPECT_EQ(ok, 3u) << csv;
    const std::string optima = readAll(out / "optima.json");
    EXPECT_NE(optima.find("\"ground_velocity_m_s\": 0.3"), std::string::npos) << optima;
    if (python) {
        EXPECT_GT(fs::file_size(out / "ride-sweep.png"), 10000u);
    } else {
        std::fprintf(stderr, "no Python at %s: figure not drawn\n", COSIM_TEST_PYTHON);
    }
}

TEST_F(CosimVehicle, SspArchiveRunsExactlyLikeTheSsd) {
    REQUIRE_VEHICLE_FMUS(dir);
    if (!fs::is_regular_file(COSIM_TEST_RIDE_SSP)) {
        GTEST_SKIP() << COSIM_TEST_RIDE_SSP << " not built (target ride_ssp)";
    }
    const LoadedSystem ssp = loadSystem(COSIM_TEST_RIDE_SSP, {});
    ASSERT_TRUE(ssp.unpacked);
    EXPECT_EQ(ssp.structure.find("hsu4")->resolvedSource,
              ssp.unpacked->path() / "resources" / "hsu.fmu");
    const LoadedSystem ssd = loadSystem(COSIM_TEST_RIDE_SSD, {*dir});
    RunSettings settings;
    settings.stopTime_s = 0.3;
    FmuCache cache;
    Runner a(ssp.structure, cache, sink_, ride::plugin());
    Runner b(ssd.structure, cache, sink_, ride::plugin());
    const RunResult ma = a.run({}, settings);
    const RunResult mb = b.run({}, settings);
    const auto rms = static_cast<std::size_t>(ride::Metric::WkRms);
    EXPECT_GT(ma.metrics.at(rms), 0.0);
    EXPECT_EQ(ma.metrics.at(rms), mb.metrics.at(rms));
    EXPECT_EQ(ma.finalOutputs, mb.finalOutputs);
}

}  // namespace
}  // namespace hsuco::test
