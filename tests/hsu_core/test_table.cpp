// LookupTable (PCHIP) and the CSV reader/writer.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "hsu/table.hpp"

namespace {

std::string errorOf(auto&& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "(no exception)";
}

TEST(HsuCoreTable, ReproducesLinearDataExactly) {
    const hsu::LookupTable t("lin", {0.0, 1.0, 3.0, 4.0}, {1.0, 3.0, 7.0, 9.0});
    for (double x : {0.0, 0.25, 1.0, 2.2, 3.9, 4.0}) {
        EXPECT_NEAR(t(x), 1.0 + 2.0 * x, 1e-14);
        EXPECT_NEAR(t.derivative(x), 2.0, 1e-13);
    }
}

TEST(HsuCoreTable, SmoothFunctionConvergesAndIsC1) {
    std::vector<double> x, y;
    for (int k = 0; k <= 200; ++k) {
        x.push_back(0.01 * k);
        y.push_back(std::exp(x.back()));
    }
    const hsu::LookupTable t("exp", x, y);
    for (double q = 0.003; q < 2.0; q += 0.0137)
        EXPECT_NEAR(t(q), std::exp(q), 1e-6);
    // C1: derivative continuous across a knot.
    const double knot = x[57];
    EXPECT_NEAR(t.derivative(knot - 1e-12), t.derivative(knot + 1e-12), 1e-6);
}

TEST(HsuCoreTable, MonotoneDataGiveMonotoneInterpolant) {
    // A step: a plain cubic spline would overshoot here.
    const hsu::LookupTable t("step", {0, 1, 2, 3, 4, 5}, {0, 0, 0, 1, 1, 1});
    double prev = -1.0;
    for (double q = 0.0; q <= 5.0; q += 0.01) {
        const double v = t(q);
        EXPECT_GE(v, prev - 1e-15);
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 1.0);
        prev = v;
    }
}

TEST(HsuCoreTable, OutsideRangeNamesTableValueAndRange) {
    const hsu::LookupTable t("stroke x(delta)", {0.0, 0.408}, {0.0, 0.0845}, "m", "m");
    EXPECT_THROW(t(0.5), hsu::TableRangeError);
    const std::string msg = errorOf([&] { t(0.5); });
    EXPECT_NE(msg.find("stroke x(delta)"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0.5 m"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[0 m, 0.408 m]"), std::string::npos) << msg;
    EXPECT_THROW(t(-1e-9), hsu::TableRangeError);
    EXPECT_THROW(t(std::nan("")), hsu::TableRangeError);
    EXPECT_NO_THROW(t(0.408));
}

TEST(HsuCoreTable, RejectsBadKnots) {
    EXPECT_THROW(hsu::LookupTable("a", {0.0}, {1.0}), hsu::TableFormatError);
    EXPECT_THROW(hsu::LookupTable("a", {0.0, 1.0}, {1.0}), hsu::TableFormatError);
    EXPECT_THROW(hsu::LookupTable("a", {0.0, 1.0, 1.0}, {1.0, 2.0, 3.0}), hsu::TableFormatError);
    EXPECT_THROW(hsu::LookupTable("a", {0.0, NAN}, {1.0, 2.0}), hsu::TableFormatError);
}

TEST(HsuCoreTable, InverseSwapsAxes) {
    const hsu::LookupTable t("sq", {1, 2, 3, 4}, {1, 4, 9, 16});
    const auto inv = t.inverse("sqrt");
    for (double x : {1.0, 2.0, 3.0, 4.0})
        EXPECT_NEAR(inv(x * x), x, 1e-14);
}

TEST(HsuCoreCsv, RoundTripIsExact) {
    hsu::CsvTable t;
    t.names = {"deltaP", "Rv"};
    t.units = {"Pa", "Pa*s^2/kg^2"};
    t.columns = {{0.0, 0.1, 1.0 / 3.0, 1e5}, {3.1271383921532262e7, M_PI, -1e-300, 2.5}};
    std::ostringstream out;
    hsu::writeCsv(out, t, "two\nlines");
    const std::string text = out.str();
    EXPECT_EQ(text.rfind("# two\n# lines\ndeltaP [Pa],Rv [Pa*s^2/kg^2]\n", 0), 0u) << text;
    const auto back = hsu::parseCsv(text, "mem.csv");
    EXPECT_EQ(back.names, t.names);
    EXPECT_EQ(back.units, t.units);
    EXPECT_EQ(back.columns, t.columns);  // bit-exact
    const auto lt = back.lookup("deltaP", "Rv", "valve");
    EXPECT_EQ(lt.xUnit(), "Pa");
    EXPECT_NE(errorOf([&] { back.lookup("deltaP", "h", "valve"); }).find("no column 'h'"),
              std::string::npos);
}

TEST(HsuCoreCsv, ErrorsNameTheLine) {
    const std::string header = "# comment\nx [m],y [m]\n";
    auto err = [&](const std::string& body) {
        return errorOf([&] { hsu::parseCsv(header + body, "t.csv"); });
    };
    EXPECT_NE(err("0,1\n1,abc\n").find("t.csv:4:"), std::string::npos) << err("0,1\n1,abc\n");
    EXPECT_NE(err("0,1\n1,2,3\n").find("t.csv:4:"), std::string::npos);
    EXPECT_NE(err("0,1\n\n2,2\n1,3\n").find("t.csv:6:"), std::string::npos);  // not increasing
    EXPECT_NE(err("0,1\n\n2,2\n1,3\n").find("strictly increasing"), std::string::npos);
    EXPECT_NE(err("0,1\n").find("too short"), std::string::npos);
    EXPECT_NE(err("0,1\n1,inf\n").find("t.csv:4:"), std::string::npos);
    EXPECT_NE(err("0,1\n1,1.5x\n").find("t.csv:4:"), std::string::npos);
    EXPECT_NE(errorOf([] { hsu::parseCsv("# only comments\n", "e.csv"); }).find("no header"),
              std::string::npos);
    EXPECT_NO_THROW(hsu::parseCsv(header + "0,1\r\n 1 , +2 \n", "t.csv"));
}

}  // namespace
