// The FMI 2.0 call-order matrix of the standard (call_order_matrix.hpp) on the mass test FMU.
#include <gtest/gtest.h>

#include "call_order_matrix.hpp"
#include "fmu_harness.hpp"

using harness::Instance;
namespace M = test_fmus::mass;

namespace {

call_order::CallOrderProfile massProfile() {
    call_order::CallOrderProfile p;
    p.fmu = &harness::mass();
    p.realOutput = M::position;
    p.realInput = M::force;
    p.integerOutput = M::stepCount;
    p.hasInteger = true;
    p.booleanOutput = M::moving;
    p.stringVariable = M::label;
    p.beforeSetup = [](Instance& i) { ASSERT_EQ(i.setReal(M::failAfterTime, 0.0), fmi2OK); };
    return p;
}

}  // namespace

TEST(FmuCommonCallOrder, MatrixOfTheStandard) {
    call_order::checkMatrix(massProfile());
}

TEST(FmuCommonCallOrder, TypicalLifecycleIsClean) {
    Instance i(harness::mass());
    i.initialize();
    for (int k = 0; k < 10; ++k)
        ASSERT_EQ(i.step(0.1 * k, 0.1), fmi2OK);
    ASSERT_EQ(i.lib().Terminate(i.c), fmi2OK);
    EXPECT_EQ(i.real(M::velocity), 0.0);
    ASSERT_EQ(i.lib().Reset(i.c), fmi2OK);
    i.initialize();
    for (const fmi2Status s : i.sink.statuses)
        EXPECT_EQ(s, fmi2OK) << i.sink.all();
}
