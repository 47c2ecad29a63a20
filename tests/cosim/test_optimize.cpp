// hsu-cosim optimize: an analytic objective through a test FMU (the quadratic and Rosenbrock
// reach their known optima, a constraint binds where the Lagrange condition says), common
// random numbers (two runs identical; a scan smooth where fresh seeds make it ragged), bad input
// refused by name before any run, 1 and 2 threads and 2 MPI ranks identical, --resume replaying
// the journal, and on the vehicle: the optimum orifice of the 0.3 m/s swept sine against the
// grid sweep's parabola optimum, and the random-terrain study repeatable with common seeds.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <regex>

#include <fmt/format.h>

#include "hsuco/import/error.hpp"
#include "hsuco/ride/ride.hpp"
#include "hsuco/study/optimize.hpp"
#include "hsuco/system/load.hpp"
#include "test_support.hpp"

namespace hsuco::test {
namespace {

std::string analyticXml() {
    std::string vars;
    const char* params[][3] = {{"x", "0", "0"},
                               {"y", "1", "0"},
                               {"function", "2", "1"},
                               {"seed", "3", "-1"},
                               {"noise", "4", "0.2"}};
    for (const auto& p : params) {
        vars += realParameterXml(p[0], std::stoi(p[1]), p[2]);
    }
    for (const auto& [name, vr] : {std::pair{"f", 5}, std::pair{"g", 6}}) {
        vars += realOutputXml(name, vr);
    }
    return testModelDescription("analytic", "{6d1f4a0c-analytic-0001}", "0.005", vars);
}

const std::string kSsd = oneComponentSsd("analytic", "analytic", "analytic.fmu", "0.005");

// Two variables x, y over [-2, 3] x [-2, 3] from (-1, 2).
std::string analyticStudy(const std::string& optimize, const std::string& extra = "") {
    return "[study]\nname = \"analytic\"\nsystem = \"analytic.ssd\"\n\n[settings]\nstep = "
           "0.001\n\n[metrics]\ncollect = [\"analytic.f\", \"analytic.g\"]\n\n[optimize]\n" +
           optimize + R"(
objective = "analytic.f"

[[optimize.variable]]
variable = "x"
bounds = [-2.0, 3.0]
start = -1.0

[[optimize.variable]]
variable = "analytic.y"
bounds = [-2.0, 3.0]
start = 2.0
)" + extra;
}

double jsonNumber(const std::string& json, const std::string& key) {
    const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
    std::smatch m;
    if (!std::regex_search(json, m, re)) {
        ADD_FAILURE() << "no " << key << " in " << json;
        return NAN;
    }
    return std::stod(m[1].str());
}

class CosimOptimize : public ::testing::Test {
  protected:
    void SetUp() override {
        box_ = std::make_unique<Sandbox>("optimize");
        writeZip(box_->in("analytic.fmu"),
                 {{"modelDescription.xml", analyticXml(), std::nullopt},
                  {"binaries/linux64/analytic.so", readAll(COSIM_TEST_ANALYTIC_SO), 0100755u}});
        writeText(box_->in("analytic.ssd"), kSsd);
        setenv("TMPDIR", "/tmp", 1);  // mpirun's session folder: a plain one
        setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
        setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
        setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 1);
    }
    fs::path file(const std::string& name, const std::string& text) const {
        writeText(box_->in(name), text);
        return box_->in(name);
    }
    fs::path out(const std::string& name) const { return box_->root() / name; }
    // hsu-cosim optimize FILE --out OUT ARGS (the binary; stdout+stderr into OUT.log).
    int optimize(const fs::path& f, const std::string& o, const std::string& args = "",
                 const std::string& launcher = "") const {
        return shell(launcher + quote(COSIM_TEST_HSU_COSIM) + " optimize " + quote(f.string()) +
                     " --no-plot --out " + quote(out(o).string()) + " " + args + " > " +
                     quote(out(o + ".log").string()) + " 2>&1");
    }
    std::string read(const std::string& f) const { return readAll(box_->root() / f); }
    std::unique_ptr<Sandbox> box_;
};

TEST_F(CosimOptimize, QuadraticAndRosenbrockReachTheirKnownOptima) {
    const auto q = file("q.toml", analyticStudy("algorithm = \"bobyqa\"\nmax_evaluations = "
                                                "100\nxtol_rel = 1e-8\n"));
    ASSERT_EQ(optimize(q, "q"), 0) << read("q.log");
    const std::string qj = read("q/optimize.json");
    EXPECT_NEAR(jsonNumber(qj, "x"), 1.5, 1e-4) << qj;
    EXPECT_NEAR(jsonNumber(qj, "analytic.y"), -0.5, 1e-4) << qj;
    EXPECT_NEAR(jsonNumber(qj, "objective"), 3.0, 1e-8) << qj;

    const auto r = file("r.toml", analyticStudy("algorithm = \"sbplx\"\nmax_evaluations = "
                                                "2000\nxtol_rel = 1e-10\n",
                                                "\n[set]\nfunction = 2\n"));
    ASSERT_EQ(optimize(r, "r"), 0) << read("r.log");
    const std::string rj = read("r/optimize.json");
    EXPECT_NEAR(jsonNumber(rj, "x"), 1.0, 1e-3) << rj;
    EXPECT_NEAR(jsonNumber(rj, "analytic.y"), 1.0, 2e-3) << rj;
    EXPECT_LT(jsonNumber(rj, "objective"), 1e-6) << rj;
    EXPECT_NE(rj.find("\"stop_reason\": \"xtol_rel reached\""), std::string::npos) << rj;
    // history.csv: one row per evaluation, the optimum among them.
    const std::string h = read("r/history.csv");
    EXPECT_EQ(h.substr(0, h.find('\n')),
              "evaluation,x,analytic.y,objective,mean,worst,all:analytic.f,status");
    EXPECT_EQ(static_cast<long>(std::count(h.begin(), h.end(), '\n')),
              1 + static_cast<long>(jsonNumber(rj, "evaluations")));
}

TEST_F(CosimOptimize, ConstraintBindsWhereTheLagrangeConditionSays) {
    // min (x - 1.5)^2 + 2 (y + 0.5)^2 subject to x + y <= 0.5: on the line, 2 (x - 1.5) =
    // 4 (y + 0.5), so x = 7/6, y = -2/3.
    const auto c =
        file("c.toml", analyticStudy("algorithm = \"cobyla\"\nmax_evaluations = 400\nxtol_rel "
                                     "= 1e-9\n",
                                     "\n[[optimize.constraint]]\nmetric = \"analytic.g\"\nmax = "
                                     "0.5\n"));
    ASSERT_EQ(optimize(c, "c"), 0) << read("c.log");
    const std::string j = read("c/optimize.json");
    EXPECT_NEAR(jsonNumber(j, "x"), 7.0 / 6.0, 1e-3) << j;
    EXPECT_NEAR(jsonNumber(j, "analytic.y"), -2.0 / 3.0, 1e-3) << j;
    EXPECT_LE(jsonNumber(j, "analytic.g"), 0.5 + 1e-9) << j;
}

TEST_F(CosimOptimize, BadInputIsRefusedByNameBeforeAnyRun) {
    const std::string good = "algorithm = \"bobyqa\"\n";
    auto refused = [&](const std::string& name, const std::string& text,
                       const std::string& expect) {
        const auto f = file(name + ".toml", text);
        EXPECT_EQ(optimize(f, name), 1) << text;
        const std::string log = read(name + ".log");
        EXPECT_NE(log.find(expect), std::string::npos) << log;
        EXPECT_FALSE(fs::exists(out(name) / "journal.tsv")) << name << ": a run started";
    };
    std::string reversed = analyticStudy(good);
    reversed.replace(reversed.find("bounds = [-2.0, 3.0]"), 20, "bounds = [3.0, -2.0]");
    refused("reversed", reversed, "reversed.toml:18: variable 1 ('x'): bounds reversed");
    std::string outside = analyticStudy(good);
    outside.replace(outside.find("start = -1.0"), 12, "start = 4.0");
    refused("outside", outside, "outside.toml:19: variable 1 ('x'): start 4 is outside");
    std::string notSettable = analyticStudy(good);
    notSettable.replace(notSettable.find("variable = \"x\""), 14, "variable = \"analytic.g\"");
    refused("settable", notSettable,
            "settable.toml:17: parameter 'analytic.g' is not a settable variable");
    std::string noMetric = analyticStudy(good);
    noMetric.replace(noMetric.find("\"analytic.f\"\n\n[["), 12, "\"\"");
    refused("nometric", noMetric, "nometric.toml:14: [optimize] objective names no metric");
    std::string unknownMetric = analyticStudy(good);
    unknownMetric.replace(unknownMetric.find("\"analytic.f\"\n\n[["), 12, "\"analytic.ff\"");
    refused("unknown", unknownMetric, "metric 'analytic.ff' is not a metric or Real output");
    refused("algo", analyticStudy("algorithm = \"bobyqua\"\n"),
            "algo.toml:12: [optimize] algorithm 'bobyqua' is not an NLopt algorithm");
    refused("grad", analyticStudy("algorithm = \"LD_MMA\"\n"), "needs gradients");
    refused("noconstr",
            analyticStudy(good, "\n[[optimize.constraint]]\nmetric = \"analytic.g\"\nmax = 0\n"),
            "algorithm 'bobyqa' takes no constraints");
}

TEST_F(CosimOptimize, CommonRandomNumbersGiveIdenticalRunsAndASmoothScan) {
    const std::string seeds = "seeds = [1, 2, 3, 4]\nseed_variable = \"seed\"\n";
    const auto f = file("crn.toml", analyticStudy("algorithm = \"bobyqa\"\nmax_evaluations = "
                                                  "60\n" +
                                                      seeds,
                                                  "\n[set]\nnoise = 0.5\n"));
    ASSERT_EQ(optimize(f, "a", "--threads 1"), 0) << read("a.log");
    ASSERT_EQ(optimize(f, "b", "--threads 1"), 0) << read("b.log");
    EXPECT_EQ(read("a/optimize.json"), read("b/optimize.json"));
    EXPECT_EQ(read("a/history.csv"), read("b/history.csv"));

    // A scan of x (y = -0.5) through the library: with the same seeds at every point the
    // objective is the seed-mean of scaled, shifted copies of one parabola (one minimum); with
    // fresh seeds per point it is ragged (local minima that are noise).
    auto spec = readOptimizeStudy(f);
    const LoadedSystem loaded = loadSystem(*spec.study.system, {});
    FmuCache cache;
    bindOptimize(spec, loaded.structure, cache, ride::plugin()->metrics());
    auto scanMinima = [&](bool fresh) {
        spec.freshSeeds = fresh;
        PointPlan base;
        base.structure = &loaded.structure;
        base.cache = &cache;
        base.sink = std::make_shared<LogSink>(stderr, fmi2Warning);
        base.settings.algorithm.step_s = 0.001;
        const Optimizer opt(spec, base, {{"analytic", "noise", "0.5"}}, ExecOptions{}, nullptr);
        std::vector<double> f;
        for (int i = 0; i <= 40; ++i) {
            const auto e =
                opt.evaluate({-1.0 + 0.125 * i, -0.5}, static_cast<std::size_t>(i), nullptr);
            EXPECT_TRUE(e.ok) << e.error;
            f.push_back(e.objective);
        }
        int minima = 0;
        for (std::size_t i = 1; i + 1 < f.size(); ++i) {
            minima += f[i] < f[i - 1] && f[i] < f[i + 1];
        }
        return minima;
    };
    const int common = scanMinima(false), fresh = scanMinima(true);
    std::printf("41-point scan of x: %d local minimum/a with common seeds, %d with fresh seeds\n",
                common, fresh);
    EXPECT_EQ(common, 1);
    EXPECT_GT(fresh, 1);
}

TEST_F(CosimOptimize, OneAndTwoThreadsAndTwoMpiRanksGiveIdenticalResults) {
    const auto f = file("p.toml", analyticStudy("algorithm = \"nelder-mead\"\nmax_evaluations = "
                                                "40\nseeds = [1, 2, 3]\nseed_variable = "
                                                "\"seed\"\n",
                                                R"(
[[optimize.scenario]]
name = "quadratic"
set = { function = 1 }

[[optimize.scenario]]
name = "rosenbrock"
weight = 0.5
set = { function = 2 }
)"));
    ASSERT_EQ(optimize(f, "t1", "--threads 1"), 0) << read("t1.log");
    ASSERT_EQ(optimize(f, "t2", "--threads 2"), 0) << read("t2.log");
    const std::string json = read("t1/optimize.json");
    EXPECT_NE(json.find("\"points_per_evaluation\": 6"), std::string::npos) << json;
    EXPECT_EQ(read("t2/optimize.json"), json);
    EXPECT_EQ(read("t2/history.csv"), read("t1/history.csv"));
    if (std::string(COSIM_TEST_MPIEXEC).empty()) {
        GTEST_SKIP() << "built without MPI (HSU_WITH_MPI=OFF or libopenmpi-dev missing)";
    }
    ASSERT_EQ(optimize(f, "m2", "", quote(COSIM_TEST_MPIEXEC) + " --oversubscribe -n 2 "), 0)
        << read("m2.log");
    EXPECT_EQ(read("m2/optimize.json"), json);
    EXPECT_EQ(read("m2/history.csv"), read("t1/history.csv"));
    EXPECT_NE(read("m2/run.json").find("\"ranks\": 2"), std::string::npos);
}

TEST_F(CosimOptimize, ResumeReplaysTheJournalWithoutRunningAgain) {
    const auto f = file("j.toml", analyticStudy("algorithm = \"bobyqa\"\nmax_evaluations = 30\n"
                                                "seeds = [5, 6]\nseed_variable = \"seed\"\n"));
    ASSERT_EQ(optimize(f, "j", "--threads 2"), 0) << read("j.log");
    const std::string json = read("j/optimize.json");
    const std::string journal = read("j/journal.tsv");
    // Keep the header and the first 9 points (as after Ctrl-C in evaluation 5), then resume.
    std::size_t cut = 0;
    for (std::size_t rows = 0; (cut = journal.find('\n', cut) + 1) != 0;) {
        if (journal.compare(cut, 2, "F\t") != 0 && journal.compare(cut, 9, "hsu-cosim") != 0 &&
            ++rows > 9) {
            break;
        }
    }
    writeText(out("j") / "journal.tsv", journal.substr(0, cut));
    ASSERT_EQ(optimize(f, "j", "--resume --threads 1"), 0) << read("j.log");
    EXPECT_EQ(read("j/optimize.json"), json);
    const std::string log = read("j.log");
    EXPECT_NE(log.find("evaluation 4/30: "), std::string::npos);
    EXPECT_NE(log.find("[2 point(s) from the journal]"), std::string::npos) << log;
    EXPECT_NE(log.find("[1 point(s) from the journal]"), std::string::npos) << log;
    EXPECT_NE(read("j/run.json").find("\"resumed_points\": 9"), std::string::npos);
    // The same command again without --resume keeps the journal (refused by name); --overwrite
    // starts over.
    EXPECT_EQ(optimize(f, "j", "--threads 1"), 1);
    EXPECT_NE(read("j.log").find("holds " + (out("j") / "journal.tsv").string() +
                                 " of an earlier run; pass --resume"),
              std::string::npos)
        << read("j.log");
    EXPECT_EQ(read("j/journal.tsv").substr(0, cut), journal.substr(0, cut));
    ASSERT_EQ(optimize(f, "j", "--overwrite --threads 1"), 0) << read("j.log");
    EXPECT_EQ(read("j/optimize.json"), json);
    // A journal of another study is refused by name.
    const auto g = file("g.toml", analyticStudy("algorithm = \"bobyqa\"\nmax_evaluations = 31\n"
                                                "seeds = [5, 6]\nseed_variable = \"seed\"\n"));
    EXPECT_EQ(shell(quote(COSIM_TEST_HSU_COSIM) + " optimize " + quote(g.string()) +
                    " --no-plot --resume --out " + quote(out("j").string()) + " > " +
                    quote(out("g.log").string()) + " 2>&1"),
              1);
    EXPECT_NE(read("g.log").find("was written for another study"), std::string::npos)
        << read("g.log");
}

// The shipped optimize_sine_03.toml against the grid sweep at 0.3 m/s, both with a 10 s sweep
// (the shipped 60 s gives 2.97 mm on the grid): the optimiser's orifice is the parabola vertex of
// the 0.5 mm grid within 0.05 mm, in at most 20 evaluations.
TEST_F(CosimOptimize, SineOptimumAgreesWithTheSweepParabolaOnTheVehicle) {
    const std::string common = " --set sweepDuration=10 --threads 2 --no-plot --fmu-dir " +
                               quote(COSIM_TEST_FMU_DIR) + " " + quote(COSIM_TEST_RIDE_SSD);
    ASSERT_EQ(shell(quote(COSIM_TEST_HSU_COSIM) +
                    " sweep --orifice-mm 1:8:0.5 --ground-velocity 0.3 --out " +
                    quote(out("grid").string()) + common + " > " + quote(out("grid.log").string()) +
                    " 2>&1"),
              0)
        << read("grid.log");
    const double grid = jsonNumber(read("grid/optima.json"), "pre_orifice_mm");
    // the study names the built-in vehicle: its FMUs from the build tree
    const std::string study =
        fs::path(COSIM_TEST_RIDE_SSD).parent_path() / "studies" / "optimize_sine_03.toml";
    ASSERT_EQ(shell(quote(COSIM_TEST_HSU_COSIM) + " optimize " + quote(study) + " --out " +
                    quote(out("opt").string()) +
                    " --set sweepDuration=10 --threads 2 --no-plot --fmu-dir " +
                    quote(COSIM_TEST_FMU_DIR) + " > " + quote(out("opt.log").string()) + " 2>&1"),
              0)
        << read("opt.log");
    const std::string j = read("opt/optimize.json");
    EXPECT_NEAR(jsonNumber(j, "pre_orifice_mm"), grid, 0.05) << j;
    EXPECT_LE(jsonNumber(j, "evaluations"), 20.0) << j;
    EXPECT_NE(j.find("\"name\": \"all\""), std::string::npos) << j;
}

// The shipped random-terrain study (common random numbers on the vehicle), shortened to 3
// evaluations of 3 s roads: runs on 2 threads, on 1 and on 2 MPI ranks give byte-identical
// optimize.json and history.csv, and every scenario x seed point ran (4 x 2 per evaluation).
TEST_F(CosimOptimize, TerrainStudyIsIdenticalOnThreadsAndMpiRanksOnTheVehicle) {
    const fs::path shipped =
        fs::path(COSIM_TEST_RIDE_SSD).parent_path() / "studies" / "optimize_terrain.toml";
    std::string text = readAll(shipped);
    const auto at = text.find("max_evaluations = 20");
    ASSERT_NE(at, std::string::npos) << shipped;
    text.replace(at, 20, "max_evaluations = 3");
    const auto f = file("terrain.toml", text);
    const std::string args = "--stop-time 3 --fmu-dir " + quote(COSIM_TEST_FMU_DIR);
    ASSERT_EQ(optimize(f, "r2", args + " --threads 2"), 0) << read("r2.log");
    ASSERT_EQ(optimize(f, "r1", args + " --threads 1"), 0) << read("r1.log");
    const std::string json = read("r2/optimize.json");
    EXPECT_EQ(read("r1/optimize.json"), json);
    EXPECT_EQ(read("r1/history.csv"), read("r2/history.csv"));
    EXPECT_NE(json.find("\"points_per_evaluation\": 8"), std::string::npos) << json;
    EXPECT_NE(json.find("\"evaluations\": 3"), std::string::npos) << json;
    EXPECT_GT(jsonNumber(json, "objective"), 0.0) << json;  // W, a mean power
    if (std::string(COSIM_TEST_MPIEXEC).empty()) {
        GTEST_SKIP() << "built without MPI (HSU_WITH_MPI=OFF or libopenmpi-dev missing)";
    }
    ASSERT_EQ(optimize(f, "m2", args, quote(COSIM_TEST_MPIEXEC) + " --oversubscribe -n 2 "), 0)
        << read("m2.log");
    EXPECT_EQ(read("m2/optimize.json"), json);
    EXPECT_EQ(read("m2/history.csv"), read("r2/history.csv"));
}

}  // namespace
}  // namespace hsuco::test
