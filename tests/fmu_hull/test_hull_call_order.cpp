// The FMI 2.0 call-order matrix of the standard (tests/fmu_common/call_order_matrix.hpp) on
// hull.fmu: every function in every reachable state.
#include <gtest/gtest.h>

#include <cfloat>
#include <memory>
#include <string>

#include "call_order_matrix.hpp"
#include "hull_fmu_client.hpp"

namespace {

const std::string kBinary = hull_test::kFmuDir + "/binaries/linux64/hull.so";

}  // namespace

TEST(FmuHullCallOrder, MatrixOfTheStandard) {
    static harness::LoadedFmu fmu{hull_test::kFmuDir, fmi2test::readGuid(hull_test::kFmuDir),
                                  std::make_unique<fmi2test::Library>(kBinary)};
    using hull_test::Hull;
    call_order::CallOrderProfile p;
    p.fmu = &fmu;
    p.realOutput = Hull::vr("wheelTravel[1]");
    p.realInput = Hull::vr("wheelForce[1]");
    p.booleanOutput = Hull::vr("inPhaseTerrain");  // the only Boolean (a parameter: readable)
    p.integerOutput = Hull::vr("stopContacts");
    p.hasInteger = true;
    p.hasString = false;  // the hull has no String variable
    // stepFailed: the hull is linear between lift-off events and takes any finite force, so the
    // only honest way to make a step fail is a force whose accelerations overflow a double:
    // wheelForce[1] = DBL_MAX N gives a non-finite right-hand side at the first evaluation, which
    // fmu_common reports to CVODE as a recoverable failure; CVODE gives up
    // (CV_FIRST_RHSFUNC_ERR) and fmi2DoStep returns fmi2Discard. The input is finite, so
    // fmi2SetReal accepts it (inputs have no [min, max]).
    const fmi2ValueReference force = p.realInput;
    p.afterInit = [force](harness::Instance& i) {
        ASSERT_EQ(i.setReal(force, DBL_MAX), fmi2OK) << i.sink.all();
    };
    // the output derivatives at that point are not finite either: refusing them with a reason
    // is a correct answer
    p.stepFailedEvaluates = false;
    call_order::checkMatrix(p);
}

// The stepFailed state above is a real one: the step reports where it stopped, the instance
// can be reset and then runs like a fresh one.
TEST(FmuHullCallOrder, OverflowingForceIsDiscardedAndResetRecovers) {
    hull_test::Hull failed("failed"), fresh("fresh");
    failed.initialise();
    ASSERT_EQ(failed.setReal("wheelForce[1]", DBL_MAX), fmi2OK);
    ASSERT_EQ(failed.step(0.0, 0.1), fmi2Discard) << failed.log().all();
    EXPECT_TRUE(failed.log().contains("not finite")) << failed.log().all();
    fmi2Real last = -1.0;
    ASSERT_EQ(failed.lib().GetRealStatus(failed.component(), fmi2LastSuccessfulTime, &last),
              fmi2OK);
    EXPECT_EQ(last, 0.0);
    ASSERT_EQ(failed.lib().Reset(failed.component()), fmi2OK) << failed.log().all();
    failed.initialise();
    fresh.initialise();
    for (int k = 0; k < 20; ++k) {
        ASSERT_EQ(failed.step(0.01 * k, 0.01), fmi2OK) << failed.log().all();
        ASSERT_EQ(fresh.step(0.01 * k, 0.01), fmi2OK);
    }
    EXPECT_EQ(failed.real("heave"), fresh.real("heave"));
    EXPECT_EQ(failed.real("wheelTravel[1]"), fresh.real("wheelTravel[1]"));
}
