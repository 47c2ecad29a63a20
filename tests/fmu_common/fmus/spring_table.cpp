#include "fmu/model.hpp"
#include "test_fmus.hpp"

namespace fmu {

const ModelInfo& modelInfo() {
    using namespace test_fmus::spring;
    using C = Causality;
    using V = Variability;
    static const ModelInfo info{
        .modelName = "spring",
        .modelIdentifier = "spring",
        .description =
            "Test FMU of fmu_common: a massless spring-damper between two bodies "
            "(force on body 1)",
        .version = "0.1.0",
        .author = "hsu_vehicle",
        .needsResources = true,
        .variables = {
            {.name = "x1",
             .vr = x1,
             .causality = C::Input,
             .variability = V::Continuous,
             .start = 0.0,
             .unit = "m",
             .description = "position of body 1"},
            {.name = "v1",
             .vr = v1,
             .causality = C::Input,
             .variability = V::Continuous,
             .start = 0.0,
             .unit = "m/s",
             .description = "velocity of body 1"},
            {.name = "x2",
             .vr = x2,
             .causality = C::Input,
             .variability = V::Continuous,
             .start = 0.0,
             .unit = "m",
             .description = "position of body 2"},
            {.name = "v2",
             .vr = v2,
             .causality = C::Input,
             .variability = V::Continuous,
             .start = 0.0,
             .unit = "m/s",
             .description = "velocity of body 2"},
            {.name = "force",
             .vr = force,
             .causality = C::Output,
             .variability = V::Continuous,
             .unit = "N",
             .description = "force on body 1 (body 2 gets -force)"},
            {.name = "stiffness",
             .vr = stiffness,
             .causality = C::Parameter,
             .variability = V::Tunable,
             .start = 100.0,
             .unit = "N/m",
             .min = 0.0},
            {.name = "damping",
             .vr = damping,
             .causality = C::Parameter,
             .variability = V::Tunable,
             .start = 1.0,
             .unit = "N.s/m",
             .min = 0.0},
            {.name = "length",
             .vr = length,
             .causality = C::Parameter,
             .variability = V::Fixed,
             .start = 0.0,
             .unit = "m",
             .displayUnit = "mm",
             .description = "free length"},
        }};
    return info;
}

}  // namespace fmu
