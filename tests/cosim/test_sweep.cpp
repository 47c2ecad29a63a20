// The sweep machinery (parallel points, failed points, determinism), the optimum fit, the
// result files and the command line, on the test FMUs.
#include <gtest/gtest.h>

#include <cmath>

#include "cosim/cli.hpp"
#include "cosim/error.hpp"
#include "cosim/report.hpp"
#include "cosim/run.hpp"
#include "test_support.hpp"

namespace cosim::test {
namespace {

class CosimSweep : public ::testing::Test {
  protected:
    void SetUp() override {
        box_ = std::make_unique<Sandbox>("sweep");
        makeFmu(box_->in("mass.fmu"), Kind::mass);
        makeFmu(box_->in("coupler.fmu"), Kind::coupler);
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
    std::unique_ptr<Sandbox> box_;
};

TEST_F(CosimSweep, FailedPointIsReportedAndTheOthersFinish) {
    const auto ssd = readSsd(box_->in("two-mass.ssd"));
    FmuCache cache;
    auto sink = std::make_shared<LogSink>(nullptr);
    RunSettings settings;
    settings.algorithm.step_s = 1e-3;
    std::size_t calls = 0;
    const auto outcomes =
        runSweep(ssd, cache, sink, settings, grid(), 2,
                 [&](std::size_t done, std::size_t total, std::size_t, const SweepOutcome&) {
                     ++calls;
                     EXPECT_LE(done, total);
                 });
    EXPECT_EQ(calls, 9u);
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
        if (i == 4) {
            EXPECT_FALSE(outcomes[i].ok);
            EXPECT_NE(outcomes[i].error.find("body"), std::string::npos) << outcomes[i].error;
            EXPECT_NE(outcomes[i].error.find("mass must be positive"), std::string::npos)
                << outcomes[i].error;
        } else {
            EXPECT_TRUE(outcomes[i].ok) << i << ": " << outcomes[i].error;
            EXPECT_DOUBLE_EQ(outcomes[i].metrics.stopTime_s, 0.5);
        }
    }
}

TEST_F(CosimSweep, ThreadedAndSerialSweepsGiveIdenticalResults) {
    const auto ssd = readSsd(box_->in("two-mass.ssd"));
    FmuCache cache;
    auto sink = std::make_shared<LogSink>(nullptr);
    RunSettings settings;
    const auto serial = runSweep(ssd, cache, sink, settings, grid(), 1);
    const auto threaded = runSweep(ssd, cache, sink, settings, grid(), 3);
    ASSERT_EQ(serial.size(), threaded.size());
    for (std::size_t i = 0; i < serial.size(); ++i) {
        EXPECT_EQ(serial[i].ok, threaded[i].ok);
        EXPECT_EQ(serial[i].metrics.finalOutputs, threaded[i].metrics.finalOutputs) << i;
    }
    // The points differ from each other (so equality above is not trivial), and a point
    // after the failed one is unaffected by it: same as a fresh runner.
    EXPECT_NE(serial[0].metrics.finalOutputs, serial[8].metrics.finalOutputs);
    Runner fresh(ssd, cache, sink);
    EXPECT_EQ(fresh.run(grid()[5], settings).finalOutputs, serial[5].metrics.finalOutputs);
}

TEST(CosimOptimum, ParabolaVertexIsExactOnAParabola) {
    auto f = [](double x) { return 2.0 * (x - 3.2) * (x - 3.2) + 0.5; };
    std::vector<std::pair<double, double>> xy;
    for (double x = 1.0; x <= 8.0; x += 0.5) {
        xy.emplace_back(x, f(x));
    }
    const Optimum o = findOptimum(xy);
    EXPECT_TRUE(o.fitted);
    EXPECT_FALSE(o.atEdge);
    EXPECT_NEAR(o.x, 3.2, 1e-12);
    EXPECT_NEAR(o.y, 0.5, 1e-12);
    EXPECT_DOUBLE_EQ(o.gridX, 3.0);
    // Unequal spacing too.
    const double x[3] = {1.0, 2.5, 7.0};
    const double y[3] = {f(1.0), f(2.5), f(7.0)};
    const auto v = parabolaVertex(x, y);
    ASSERT_TRUE(v);
    EXPECT_NEAR(v->first, 3.2, 1e-12);
}

TEST(CosimOptimum, MinimumAtTheEdgeIsFlaggedAndNaNsSkipped) {
    std::vector<std::pair<double, double>> xy = {
        {1, 0.9}, {2, 0.8}, {3, std::nan("")}, {4, 0.7}, {5, 0.6}};
    const Optimum o = findOptimum(xy);
    EXPECT_TRUE(o.atEdge);
    EXPECT_FALSE(o.fitted);
    EXPECT_DOUBLE_EQ(o.x, 5.0);
    EXPECT_TRUE(std::isnan(findOptimum({}).x));
}

TEST(CosimReport, SweepCsvHasTheInterfaceColumnsAndQuotesFailures) {
    std::vector<RidePoint> points = {{3.0, 0.2}, {3.5, 0.2}};
    std::vector<SweepOutcome> outcomes(2);
    outcomes[0].ok = true;
    outcomes[0].metrics.wkRms_m_s2 = 0.25;
    outcomes[0].metrics.vdv_m_s1_75 = 1.5;
    outcomes[0].metrics.maxAbsAccel_m_s2 = 2.0;
    outcomes[0].metrics.stopContacts = 3;
    outcomes[0].metrics.liftoffFraction = 0.0;
    outcomes[0].metrics.cavitationFraction = 0.125;
    outcomes[1].error = "instance 'hsu1' failed at t = 1 s: bad, \"really\"\nbad";
    const std::string csv = sweepCsv(points, outcomes);
    EXPECT_EQ(csv,
              "pre_orifice_mm,ground_velocity_m_s,wk_rms_m_s2,vdv_m_s1_75,max_abs_accel_m_s2,"
              "stop_contacts,liftoff_fraction,cavitation_fraction,status\n"
              "3,0.2,0.25,1.5,2,3,0,0.125,ok\n"
              "3.5,0.2,,,,,,,\"failed: instance 'hsu1' failed at t = 1 s: bad, \"\"really\"\" "
              "bad\"\n");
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
}  // namespace cosim::test
