// The FMI 2.0 call-order matrix of the standard (tests/fmu_common/call_order_matrix.hpp) on
// hsu.fmu: every function in every reachable state.
#include <gtest/gtest.h>

#include "call_order_matrix.hpp"
#include "hsu_fmu_fixture.hpp"

TEST(HsuFmuCallOrder, MatrixOfTheStandard) {
    static harness::LoadedFmu fmu{
        HSU_FMU_DIR, fmi2test::readGuid(HSU_FMU_DIR),
        std::make_unique<fmi2test::Library>(std::string(HSU_FMU_DIR) + "/binaries/linux64/hsu.so")};
    const auto& h = hsu_test::fmu();
    call_order::CallOrderProfile p;
    p.fmu = &fmu;
    p.realOutput = h.ref("wheelForce");
    p.realInput = h.ref("wheelTravel");
    p.booleanOutput = h.ref("cavitating");
    p.stringVariable = h.ref("valveCharacteristic");
    p.hasInteger = false;  // the HSU has no Integer variable
    // stepFailed: in rig mode, a stroke beyond the oil length empties chamber 1 (V1 <= 0), which
    // the model refuses; CVODE gives up and fmi2DoStep returns fmi2Discard.
    const fmi2ValueReference rig = h.ref("rigMode"), stroke = h.ref("stroke");
    p.beforeSetup = [rig](harness::Instance& i) {
        const fmi2Boolean on = fmi2True;
        ASSERT_EQ(i.lib().SetBoolean(i.c, &rig, 1, &on), fmi2OK);
    };
    p.afterInit = [stroke](harness::Instance& i) { ASSERT_EQ(i.setReal(stroke, 0.5), fmi2OK); };
    p.stepFailedEvaluates = false;
    call_order::checkMatrix(p);
}
