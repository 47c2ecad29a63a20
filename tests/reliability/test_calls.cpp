// Bad calls and impossible inputs on both FMUs: wrong value references, wrong types, NULL
// arrays, bad instantiation arguments → fmi2Error/NULL; NaN/inf inputs refused; inputs far
// outside the physics (travel beyond the stops, absurd rates, 1e9 N into the hull) → a defined
// result or fmi2Discard/fmi2Error in bounded time; after a CVODE failure fmi2Reset gives a run
// identical to a fresh instance's.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "bounded.hpp"
#include "fmu_under_test.hpp"

namespace reliability {
namespace {

constexpr fmi2ValueReference kNoSuchVr = 987654;

class Calls : public testing::TestWithParam<const char*> {
  protected:
    FmuUnderTest& f() { return std::string(GetParam()) == "hsu" ? hsu() : hull(); }
    fmi2ValueReference firstOf(const std::string& causality, const std::string& type) {
        const auto v = f().select(causality, type);
        if (v.empty())
            throw std::runtime_error(f().id + " has no " + causality + " " + type);
        return v.front().vr;
    }
};

TEST_P(Calls, WrongValueReferencesTypesAndNullArrays) {
    const fmi2ValueReference input = firstOf("input", "Real");
    const fmi2ValueReference output = firstOf("output", "Real");
    const fmi2ValueReference boolean = f().variables.front().vr;  // any, used with wrong types
    double r = 0.0;
    fmi2Integer n = 0;
    fmi2Boolean b = fmi2False;
    fmi2String s = nullptr;
    const double one = 1.0;
    // Each bad call on a fresh, initialised instance (an fmi2Error moves it to state error).
    auto expectError = [&](const char* what, auto call) {
        harness::Instance i(f().loaded, f().id);
        i.initialize();
        i.sink.clear();
        EXPECT_EQ(call(i), fmi2Error) << what;
        EXPECT_FALSE(i.sink.all().empty()) << what << ": refused without a message";
    };
    expectError("GetReal unknown vr",
                [&](harness::Instance& i) { return i.lib().GetReal(i.c, &kNoSuchVr, 1, &r); });
    expectError("SetReal unknown vr",
                [&](harness::Instance& i) { return i.lib().SetReal(i.c, &kNoSuchVr, 1, &one); });
    expectError("SetReal of an output",
                [&](harness::Instance& i) { return i.lib().SetReal(i.c, &output, 1, &one); });
    expectError("GetInteger of a Real",
                [&](harness::Instance& i) { return i.lib().GetInteger(i.c, &input, 1, &n); });
    expectError("GetBoolean of a Real",
                [&](harness::Instance& i) { return i.lib().GetBoolean(i.c, &input, 1, &b); });
    expectError("GetString of a Real",
                [&](harness::Instance& i) { return i.lib().GetString(i.c, &input, 1, &s); });
    expectError("SetInteger of a Real", [&](harness::Instance& i) {
        const fmi2Integer v = 1;
        return i.lib().SetInteger(i.c, &input, 1, &v);
    });
    expectError("GetReal NULL vr",
                [&](harness::Instance& i) { return i.lib().GetReal(i.c, nullptr, 1, &r); });
    expectError("GetReal NULL values",
                [&](harness::Instance& i) { return i.lib().GetReal(i.c, &output, 1, nullptr); });
    expectError("SetReal NULL values",
                [&](harness::Instance& i) { return i.lib().SetReal(i.c, &input, 1, nullptr); });
    expectError("GetString NULL values",
                [&](harness::Instance& i) { return i.lib().GetString(i.c, &boolean, 1, nullptr); });
    // nvr larger than the valid part of the request: the unknown second vr refuses the whole
    // call, and the first (valid) value is not changed (atomic set)
    {
        harness::Instance i(f().loaded, f().id);
        i.initialize();
        const double before = i.real(input);
        const fmi2ValueReference vrs[] = {input, kNoSuchVr};
        const double values[] = {before + 1e-3, 0.0};
        EXPECT_EQ(i.lib().SetReal(i.c, vrs, 2, values), fmi2Error);
        double after = -1.0;
        EXPECT_EQ(i.lib().GetReal(i.c, &input, 1, &after), fmi2OK);  // allowed in error
        EXPECT_EQ(after, before);
    }
    expectError("SetRealInputDerivatives order 0", [&](harness::Instance& i) {
        const fmi2Integer order = 0;
        return i.lib().SetRealInputDerivatives(i.c, &input, 1, &order, &one);
    });
    expectError("SetRealInputDerivatives order 2 (maxOutputDerivativeOrder 1)",
                [&](harness::Instance& i) {
                    const fmi2Integer order = 2;
                    return i.lib().SetRealInputDerivatives(i.c, &input, 1, &order, &one);
                });
    expectError("DoStep h < 0",
                [&](harness::Instance& i) { return i.lib().DoStep(i.c, 0.0, -1e-3, fmi2True); });
    expectError("DoStep h NaN", [&](harness::Instance& i) {
        return i.lib().DoStep(i.c, 0.0, std::nan(""), fmi2True);
    });
    expectError("DoStep at the wrong time",
                [&](harness::Instance& i) { return i.lib().DoStep(i.c, 5.0, 1e-3, fmi2True); });
    // nvr = 0 with NULL arrays is a legal empty request
    {
        harness::Instance i(f().loaded, f().id);
        i.initialize();
        EXPECT_EQ(i.lib().GetReal(i.c, nullptr, 0, nullptr), fmi2OK);
        EXPECT_EQ(i.lib().SetReal(i.c, nullptr, 0, nullptr), fmi2OK);
    }
}

TEST_P(Calls, BadInstantiationArgumentsGiveNull) {
    auto& lib = f().lib();
    fmi2test::LogSink sink;
    fmi2CallbackFunctions cb = sink.functions();
    const std::string uri = f().loaded.resourceUri();
    const std::string guid = f().loaded.guid;
    EXPECT_EQ(lib.Instantiate("x", fmi2CoSimulation, "{not-the-guid}", uri.c_str(), &cb, fmi2False,
                              fmi2False),
              nullptr);
    EXPECT_TRUE(sink.contains("GUID") || sink.contains("guid")) << sink.all();
    EXPECT_EQ(lib.Instantiate("x", fmi2ModelExchange, guid.c_str(), uri.c_str(), &cb, fmi2False,
                              fmi2False),
              nullptr);
    EXPECT_EQ(lib.Instantiate(nullptr, fmi2CoSimulation, guid.c_str(), uri.c_str(), &cb, fmi2False,
                              fmi2False),
              nullptr);
    EXPECT_EQ(
        lib.Instantiate("x", fmi2CoSimulation, nullptr, uri.c_str(), &cb, fmi2False, fmi2False),
        nullptr);
    EXPECT_EQ(lib.Instantiate("x", fmi2CoSimulation, guid.c_str(), uri.c_str(), nullptr, fmi2False,
                              fmi2False),
              nullptr);
    EXPECT_EQ(lib.Instantiate("x", fmi2CoSimulation, guid.c_str(), "http://example.org/res", &cb,
                              fmi2False, fmi2False),
              nullptr);
    lib.FreeInstance(nullptr);  // a no-op, must not crash
}

TEST_P(Calls, NonFiniteInputsAreRefusedAtSetReal) {
    for (const auto& v : f().select("input", "Real")) {
        for (double x :
             {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
              -std::numeric_limits<double>::infinity()}) {
            harness::Instance i(f().loaded, f().id);
            i.initialize();
            EXPECT_EQ(i.setReal(v.vr, x), fmi2Error) << v.name << " = " << x;
            EXPECT_TRUE(i.sink.contains(v.name)) << v.name << ":\n" << i.sink.all();
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Reliability, Calls, testing::Values("hsu", "hull"),
                         [](const testing::TestParamInfo<const char*>& info) {
                             return std::string(info.param);
                         });

struct RunResult {
    fmi2Status status = fmi2OK;  // first non-OK status
    int steps = 0;               // steps completed with fmi2OK
    std::vector<double> outputs;
    bool finite = true;
};

// n steps of h with the given inputs held, then all Real outputs.
RunResult drive(FmuUnderTest& f, harness::Instance& i, const std::vector<std::string>& names,
                const std::vector<double>& values, int n, double h, double t0 = 0.0) {
    RunResult r;
    for (std::size_t k = 0; k < names.size(); ++k) {
        r.status = i.setReal(f.vr(names[k]), values[k]);
        if (r.status == fmi2Error)
            return r;
    }
    r.status = fmi2OK;
    for (; r.steps < n; ++r.steps) {
        r.status = i.step(t0 + h * r.steps, h);
        if (r.status != fmi2OK)
            return r;
    }
    for (const auto& v : f.select("output", "Real")) {
        double y = 0.0;
        EXPECT_EQ(i.lib().GetReal(i.c, &v.vr, 1, &y), fmi2OK);
        r.outputs.push_back(y);
        r.finite = r.finite && std::isfinite(y);
    }
    return r;
}

std::string fmt(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", x);
    return b;
}

struct Impossible {
    const char* label;  // the test name's suffix
    const char* fmu;
    std::vector<std::string> names;
    std::vector<double> values;
};

void PrintTo(const Impossible& c, std::ostream* os) {
    *os << c.label;
}

class ImpossibleInputs : public testing::TestWithParam<Impossible> {};

TEST_P(ImpossibleInputs, DefinedResultInBoundedTime) {
    const Impossible& c = GetParam();
    FmuUnderTest& f = std::string(c.fmu) == "hsu" ? hsu() : hull();
    std::string what = f.id;
    for (std::size_t k = 0; k < c.names.size(); ++k)
        what += " " + c.names[k] + "=" + fmt(c.values[k]);
    const RunResult r = runBounded(what, [&] {
        harness::Instance i(f.loaded, f.id);
        i.initialize();
        RunResult run = drive(f, i, c.names, c.values, 50, 1e-3);
        if (run.status != fmi2OK) {
            EXPECT_FALSE(i.sink.all().empty()) << what << ": failed without a message";
        }
        return run;
    });
    if (r.status == fmi2OK) {
        EXPECT_TRUE(r.finite) << what << ": accepted, but an output is not finite";
    } else {
        EXPECT_TRUE(r.status == fmi2Discard || r.status == fmi2Error || r.status == fmi2Warning)
            << what << ": status " << r.status;
    }
    std::printf("%s: %s after %d steps\n", what.c_str(),
                r.status == fmi2OK        ? "OK"
                : r.status == fmi2Discard ? "discard"
                                          : "error/warning",
                r.steps);
}

INSTANTIATE_TEST_SUITE_P(
    Reliability, ImpossibleInputs,
    testing::Values(
        // wheel travel far beyond the bump stop (the arm's travel is about 0.35 m)
        Impossible{"HsuTravel10m", "hsu", {"wheelTravel"}, {10.0}},
        Impossible{"HsuTravelMinus10m", "hsu", {"wheelTravel"}, {-10.0}},  // far below full rebound
        Impossible{
            "HsuRate1e6", "hsu", {"wheelTravel", "wheelTravelRate"}, {0.1, 1e6}},  // absurd rate
        Impossible{"HsuRateMinus1e300", "hsu", {"wheelTravelRate"}, {-1e300}},
        Impossible{"HsuTravelDblMax", "hsu", {"wheelTravel"}, {DBL_MAX}},
        Impossible{"HullForce1e9", "hull", {"wheelForce[1]"}, {1e9}},
        Impossible{"HullForces1e9Alternating",
                   "hull",
                   {"wheelForce[1]", "wheelForce[2]", "wheelForce[3]", "wheelForce[4]",
                    "wheelForce[5]", "wheelForce[6]"},
                   {1e9, -1e9, 1e9, -1e9, 1e9, -1e9}},
        Impossible{"HullForceMinus1e300", "hull", {"wheelForce[3]"}, {-1e300}},
        Impossible{"HullTerrain1e6", "hull", {"terrainHeight[1]", "terrainRate[1]"}, {1e6, 1e6}}));

// After a CVODE failure, fmi2Reset + the same run gives exactly the fresh instance's result.
TEST(ReliabilityReset, HsuAfterCvodeFailureRunsLikeFresh) {
    FmuUnderTest& f = hsu();
    const fmi2ValueReference rig = f.vr("rigMode");
    const fmi2Boolean on = fmi2True;
    harness::Instance failed(f.loaded, "failed"), fresh(f.loaded, "fresh");
    auto setupRig = [&](harness::Instance& i) {
        ASSERT_EQ(i.lib().SetBoolean(i.c, &rig, 1, &on), fmi2OK);
        i.initialize();
    };
    setupRig(failed);
    // a stroke beyond the oil length empties chamber 1: the model refuses it, CVODE gives up
    const RunResult bad = drive(f, failed, {"stroke"}, {0.5}, 1, 0.1);
    ASSERT_EQ(bad.status, fmi2Discard) << failed.sink.all();
    ASSERT_EQ(failed.lib().Reset(failed.c), fmi2OK) << failed.sink.all();
    setupRig(failed);
    setupRig(fresh);
    const std::vector<std::string> in = {"strokeRate"};  // the stroke follows the rate
    const std::vector<double> u = {0.05};
    const RunResult a = drive(f, failed, in, u, 30, 1e-3);
    const RunResult b = drive(f, fresh, in, u, 30, 1e-3);
    ASSERT_EQ(a.status, fmi2OK) << failed.sink.all();
    ASSERT_EQ(b.status, fmi2OK);
    EXPECT_EQ(a.outputs, b.outputs);  // bit-identical: the reset left nothing behind
}

}  // namespace
}  // namespace reliability
