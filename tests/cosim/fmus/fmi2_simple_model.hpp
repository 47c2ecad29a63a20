// The FMI 2.0 functions that a one-instance test FMU of constant-in-time or self-stepping
// outputs (analytic.cpp, linear_ride.cpp) spells the same way: version strings, instantiation
// of its `Model` (checked against SIMPLE_FMU_GUID), setup, the mode changes that do nothing,
// termination and the last successful time. Before including: a default-constructible
// `Model` with a member `double time`, `Model* model(fmi2Component)`, and SIMPLE_FMU_GUID.
#pragma once

#include <cstring>
#include <new>

#include "fmi2/fmi2.h"

extern "C" {

const char* fmi2GetTypesPlatform(void) {
    return fmi2TypesPlatform;
}
const char* fmi2GetVersion(void) {
    return fmi2Version;
}
fmi2Status fmi2SetDebugLogging(fmi2Component, fmi2Boolean, size_t, const fmi2String[]) {
    return fmi2OK;
}
fmi2Component fmi2Instantiate(fmi2String, fmi2Type type, fmi2String guid, fmi2String,
                              const fmi2CallbackFunctions*, fmi2Boolean, fmi2Boolean) {
    if (type != fmi2CoSimulation || guid == nullptr || std::strcmp(guid, SIMPLE_FMU_GUID) != 0) {
        return nullptr;
    }
    return new (std::nothrow) Model;
}
void fmi2FreeInstance(fmi2Component c) {
    delete model(c);
}
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean, fmi2Real, fmi2Real start, fmi2Boolean,
                               fmi2Real) {
    model(c)->time = start;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component) {
    return fmi2OK;
}
fmi2Status fmi2Terminate(fmi2Component) {
    return fmi2OK;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
    if (s != fmi2LastSuccessfulTime) {
        return fmi2Discard;
    }
    *value = model(c)->time;
    return fmi2OK;
}

}  // extern "C"
