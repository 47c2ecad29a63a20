// The sweep machinery (parallel points, failed points, determinism), the optimum fit, the
// result files and the command line, on the test FMUs.
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include "hsuco/app/cli.hpp"
#include "hsuco/import/error.hpp"
#include "hsuco/ride/ride.hpp"
#include "hsuco/ride/sweep.hpp"
#include "hsuco/study/engine.hpp"
#include "hsuco/study/table.hpp"
#include "hsuco/study/writers.hpp"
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

class CosimSweep : public ::testing::Test {
  protected:
    void SetUp() override {
        box_ = std::make_unique<Sandbox>("sweep");
        makeFmu(box_->in("mass.fmu"), Kind::Mass);
        makeFmu(box_->in("coupler.fmu"), Kind::Coupler);
        TwoMassSsdOptions ssd;
        ssd.bodyParameters = {{"x0", "0.1"}};
        writeText(box_->in("two-mass.ssd"), twoMassSsdXml(ssd));
    }
    std::vector<std::vector<Assignment>> grid() const {
        std::vector<std::vector<Assignment>> points;
        for (const char* k : {"50", "100", "200"}) {
            for (const char* c : {"0", "1", "2"}) {
                points.push_back({{"coupler", "stiffness", k}, {"coupler", "damping", c}});
            }
        }
        points[4].push_back({"body", "mass", "-1"});  // impossible: exit init fails
        return points;
    }
    // The grid on the engine the CLI runs, collecting every Real output's final value
    // (body.x, body.v, coupler.force1, coupler.x, coupler.v).
    static constexpr std::size_t kOutputs = 5;
    PointPlan plan(const SystemStructure& ssd, FmuCache& cache) const {
        PointPlan p;
        p.structure = &ssd;
        p.cache = &cache;
        p.sink = std::make_shared<LogSink>(nullptr);
        p.points = grid();
        for (std::size_t k = 0; k < kOutputs; ++k) {
            p.metrics.push_back({fmt::format("output{}", k), 0, k, std::nullopt, false});
        }
        return p;
    }
    std::unique_ptr<Sandbox> box_;
};

TEST_F(CosimSweep, FailedPointIsReportedAndTheOthersFinish) {
    const auto ssd = readSsd(box_->in("two-mass.ssd"));
    FmuCache cache;
    std::size_t calls = 0;
    const auto rows = runPoints(plan(ssd, cache), onThreads(2), [&](const ResultRow& r) {
        ++calls;
        EXPECT_LT(r.index, 9u);
    });
    EXPECT_EQ(calls, 9u);
    for (std::size_t i = 0; i < rows.size(); ++i) {
        if (i == 4) {
            EXPECT_EQ(rows[i].state, ResultRow::State::Failed);
            EXPECT_NE(rows[i].error.find("body"), std::string::npos) << rows[i].error;
            EXPECT_NE(rows[i].error.find("mass must be positive"), std::string::npos)
                << rows[i].error;
        } else {
            EXPECT_EQ(rows[i].state, ResultRow::State::Ok) << i << ": " << rows[i].error;
            EXPECT_EQ(rows[i].values.size(), kOutputs);
        }
    }
}

TEST_F(CosimSweep, ThreadedAndSerialSweepsGiveIdenticalResults) {
    const auto ssd = readSsd(box_->in("two-mass.ssd"));
    FmuCache cache;
    const auto serial = runPoints(plan(ssd, cache), onThreads(1));
    const auto threaded = runPoints(plan(ssd, cache), onThreads(3));
    ASSERT_EQ(serial.size(), threaded.size());
    for (std::size_t i = 0; i < serial.size(); ++i) {
        EXPECT_EQ(serial[i].state, threaded[i].state);
        EXPECT_EQ(serial[i].values, threaded[i].values) << i;
    }
    // The points differ from each other (so equality above is not trivial), and a point
    // after the failed one is unaffected by it: same as a fresh runner.
    EXPECT_NE(serial[0].values, serial[8].values);
    Runner fresh(ssd, cache, std::make_shared<LogSink>(nullptr));
    const RunResult r = fresh.run(grid()[5], RunSettings{});
    EXPECT_DOUBLE_EQ(r.stopTime_s, 0.5);
    EXPECT_EQ(r.finalOutputs, serial[5].values);
}

TEST(CosimOptimum, ParabolaVertexIsExactOnAParabola) {
    auto f = [](double x) { return 2.0 * (x - 3.2) * (x - 3.2) + 0.5; };
    std::vector<std::pair<double, double>> xy;
    for (double x = 1.0; x <= 8.0; x += 0.5) {
        xy.emplace_back(x, f(x));
    }
    const ride::Optimum o = ride::findOptimum(xy);
    EXPECT_TRUE(o.fitted);
    EXPECT_FALSE(o.atEdge);
    EXPECT_NEAR(o.x, 3.2, 1e-12);
    EXPECT_NEAR(o.y, 0.5, 1e-12);
    EXPECT_DOUBLE_EQ(o.gridX, 3.0);
    // Unequal spacing too.
    const double x[3] = {1.0, 2.5, 7.0};
    const double y[3] = {f(1.0), f(2.5), f(7.0)};
    const auto v = ride::parabolaVertex(x, y);
    ASSERT_TRUE(v);
    EXPECT_NEAR(v->first, 3.2, 1e-12);
}

TEST(CosimOptimum, MinimumAtTheEdgeIsFlaggedAndNaNsSkipped) {
    std::vector<std::pair<double, double>> xy = {
        {1, 0.9}, {2, 0.8}, {3, std::nan("")}, {4, 0.7}, {5, 0.6}};
    const ride::Optimum o = ride::findOptimum(xy);
    EXPECT_TRUE(o.atEdge);
    EXPECT_FALSE(o.fitted);
    EXPECT_DOUBLE_EQ(o.x, 5.0);
    EXPECT_TRUE(std::isnan(ride::findOptimum({}).x));
}

TEST(CosimReport, SweepCsvHasTheInterfaceColumnsAndQuotesFailures) {
    // The ride sweep's columns (tools/cosim/README.md) as the sweep preset names them.
    Study study;
    for (const char* column : {"pre_orifice_mm", "ground_velocity_m_s"}) {
        StudyParameter p;
        p.column = column;
        study.parameters.push_back(p);
    }
    const auto& set = ride::plugin()->metrics();
    for (std::size_t k = 0; k < set.size(); ++k) {
        if (set[k].byDefault) {  // as the sweep preset: absorbed_power_w only on request
            study.metrics.push_back({set[k].name, 0, std::nullopt, k, set[k].count});
        }
    }
    const std::vector<StudyPoint> points = {{{3.0, 0.2}, {}}, {{3.5, 0.2}, {}}, {{4.0, 0.2}, {}}};
    Rows rows(3);
    rows[0] = ResultRow{0, ResultRow::State::Ok, {0.25, 1.5, 2.0, 3.0, 0.0, 0.125}, ""};
    rows[1] = ResultRow{
        1, ResultRow::State::Failed, {}, "instance 'hsu1' failed at t = 1 s: bad, \"really\" bad"};
    const std::string csv = studyCsv(study, points, rows);  // point 2 did not run: no row
    EXPECT_EQ(csv,
              "pre_orifice_mm,ground_velocity_m_s,wk_rms_m_s2,vdv_m_s1_75,max_abs_accel_m_s2,"
              "stop_contacts,liftoff_fraction,cavitation_fraction,status\n"
              "3,0.2,0.25,1.5,2,3,0,0.125,ok\n"
              "3.5,0.2,,,,,,,\"failed: instance 'hsu1' failed at t = 1 s: bad, \"\"really\"\" "
              "bad\"\n");
}

TEST(CosimReport, RowsReadBackFromTheJournalTextAreWrittenIdentically) {
    std::vector<StudyMetric> metrics = {{"a", 0, 0, std::nullopt, false},
                                        {"n", 0, 1, std::nullopt, true},
                                        {"b", 0, 2, std::nullopt, false}};
    const ResultRow row{7, ResultRow::State::Ok, {0.1 + 0.2, 42.0, std::nan("")}, ""};
    const std::string line = encodeRow(row, metrics);
    EXPECT_EQ(line, "R\t7\tok\t3\t0.30000000000000004\t42\t\t");
    const auto back = decodeRow(line);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->values[0], 0.1 + 0.2);
    EXPECT_TRUE(std::isnan(back->values[2]));
    EXPECT_EQ(encodeRow(*back, metrics), line);
    EXPECT_FALSE(decodeRow("R\t7\tok\t1\tnot-a-number\t"));
}

TEST(CosimReport, JsonWriterEscapesAndNullsNaN) {
    JsonWriter j;
    j.beginObject();
    j.key("a\"b").value("line\nbreak");
    j.key("n").value(std::nan(""));
    j.key("list").beginArray().value(1.5).value(true).endArray();
    j.endObject();
    EXPECT_EQ(j.str(),
              "{\n  \"a\\\"b\": \"line\\nbreak\",\n  \"n\": null,\n  \"list\": [\n    1.5,\n    "
              "true\n  ]\n}\n");
}

TEST(CosimCli, ListsAndRanges) {
    const auto grid = parseList("1:8:0.5", "--orifice-mm");
    ASSERT_EQ(grid.size(), 15u);
    EXPECT_DOUBLE_EQ(grid.front(), 1.0);
    EXPECT_DOUBLE_EQ(grid[5], 3.5);
    EXPECT_DOUBLE_EQ(grid.back(), 8.0);
    EXPECT_EQ(parseList("0.2,0.3,0.4,0.5", "v"), (std::vector<double>{0.2, 0.3, 0.4, 0.5}));
    EXPECT_THROW(parseList("1,x", "v"), Error);
    EXPECT_THROW(parseList("8:1:0.5", "v"), Error);
    EXPECT_THROW(parseList("1:8", "v"), Error);
}

TEST_F(CosimSweep, CliSimulatesASingleFmuWithDefaultInputs) {
    const fs::path csv = box_->root() / "out dir" / "mass.csv";
    std::string out, err;
    ASSERT_EQ(
        cli({"simulate", box_->in("mass.fmu").string(), "--stop-time", "1", "--set", "force=3",
             "--set", "mass.mass=2", "--out", csv.string(), "--output-interval", "0.25"},
            &out, &err),
        0)
        << err;
    const std::string text = readAll(csv);
    EXPECT_EQ(text.substr(0, text.find('\n')), "time [s],mass.x [m],mass.v [m/s]");
    // Five rows (0, 0.25, 0.5, 0.75, 1 s); x(1) = F t^2 / (2 m) = 0.75 exactly for this FMU.
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 6);
    const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
    double t = 0, x = 0, v = 0;
    ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%lf,%lf", &t, &x, &v), 3) << last;
    EXPECT_EQ(t, 1.0);
    EXPECT_NEAR(x, 0.75, 1e-12);
    EXPECT_NEAR(v, 1.5, 1e-12);
    const std::string meta = readAll(box_->root() / "out dir" / "mass.json");
    EXPECT_NE(meta.find("\"guid\": \"{6d1f4a0c-mass-0001}\""), std::string::npos) << meta;
    EXPECT_NE(meta.find("\"step_s\": 0.001"), std::string::npos) << meta;
    EXPECT_NE(meta.find("\"wall_time_s\""), std::string::npos) << meta;
}

TEST_F(CosimSweep, CliErrorsAreOneLineNamingWhatIsWrong) {
    std::string out, err;
    EXPECT_NE(cli({"info", box_->in("nonesuch.fmu").string()}, &out, &err), 0);
    EXPECT_NE(err.find("nonesuch.fmu"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;

    EXPECT_NE(cli({"simulate", box_->in("two-mass.ssd").string(), "--set", "body.nonesuch=1",
                   "--out", (box_->root() / "x.csv").string()},
                  &out, &err),
              0);
    EXPECT_NE(err.find("nonesuch"), std::string::npos) << err;

    EXPECT_NE(cli({"simulate", box_->in("two-mass.ssd").string(), "--set", "body.mass=-1", "--out",
                   (box_->root() / "x.csv").string()},
                  &out, &err),
              0);
    EXPECT_NE(err.find("'body'"), std::string::npos) << err;
    EXPECT_NE(err.find("mass must be positive"), std::string::npos) << err;

    EXPECT_EQ(cli({"info", box_->in("mass.fmu").string()}, &out, &err), 0) << err;
    EXPECT_NE(out.find("GUID:             {6d1f4a0c-mass-0001}"), std::string::npos) << out;
    EXPECT_NE(out.find("maxOutputDerivativeOrder               1"), std::string::npos) << out;
    EXPECT_NE(out.find("failAt"), std::string::npos) << out;
}

TEST_F(CosimSweep, CliSimulatesAnSsdSystem) {
    const fs::path csv = box_->root() / "two.csv";
    std::string out, err;
    ASSERT_EQ(cli({"simulate", box_->in("two-mass.ssd").string(), "--var", "body.x", "--var",
                   "coupler.force1", "--coupling", "gauss-seidel", "--order", "coupler,body",
                   "--set", "coupler.stiffness=100", "--out", csv.string()},
                  &out, &err),
              0)
        << err;
    const std::string text = readAll(csv);
    EXPECT_EQ(text.substr(0, text.find('\n')), "time [s],body.x [m],coupler.force1 [N]");
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 52);  // header + 0 ... 0.5 s by 0.01
}

}  // namespace
}  // namespace hsuco::test
