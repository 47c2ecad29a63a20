// A test FMU with a known optimum, for the optimiser (FMI 2.0 C API only, no physics): its
// output f is an analytic function of two parameters x, y, constant in time:
//   function = 1: the quadratic  f = (x - 1.5)^2 + 2 (y + 0.5)^2 + 3   (minimum 3 at (1.5, -0.5))
//   function = 2: Rosenbrock     f = (1 - x)^2 + 100 (y - x^2)^2       (minimum 0 at (1, 1))
// and g = x + y (for a constraint). A parameter seed >= 0 makes f a "random realisation"
// f (1 + a (u1 - 1/2)) + a (u2 - 1/2), with u1, u2 in [0, 1) drawn from the seed (splitmix64)
// and a = noise: the same seed gives the same smooth function of x, y (common random numbers),
// a new seed at every point makes a scan ragged.
#define FMI2_EXPORTING
#include "fmi2/fmi2.h"
#include "fmi2_unsupported.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>
#include <string>

#define ANALYTIC_GUID "{6d1f4a0c-analytic-0001}"

namespace {

enum Vr : fmi2ValueReference { kX, kY, kFunction, kSeed, kNoise, kF, kG, kCount };

double uniform(std::uint64_t& state) {  // splitmix64 -> [0, 1)
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

struct Model {
    double value[kCount] = {0.0, 0.0, 1.0, -1.0, 0.2, 0.0, 0.0};
    double time = 0.0;

    void update() {
        const double x = value[kX], y = value[kY];
        double f = value[kFunction] == 2.0 ? (1 - x) * (1 - x) + 100 * (y - x * x) * (y - x * x)
                                           : (x - 1.5) * (x - 1.5) + 2 * (y + 0.5) * (y + 0.5) + 3;
        if (value[kSeed] >= 0.0) {
            std::uint64_t state = static_cast<std::uint64_t>(value[kSeed]);
            const double u1 = uniform(state), u2 = uniform(state);
            f = f * (1 + value[kNoise] * (u1 - 0.5)) + value[kNoise] * (u2 - 0.5);
        }
        value[kF] = f;
        value[kG] = x + y;
    }
};

Model* model(fmi2Component c) {
    return static_cast<Model*>(c);
}

}  // namespace

#define SIMPLE_FMU_GUID ANALYTIC_GUID
#include "fmi2_simple_model.hpp"

extern "C" {

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    model(c)->update();
    return fmi2OK;
}
fmi2Status fmi2Reset(fmi2Component c) {
    new (model(c)) Model;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Model* m = model(c);
    m->update();
    for (size_t i = 0; i < n; ++i) {
        if (vr[i] >= kCount) {
            return fmi2Error;
        }
        v[i] = m->value[vr[i]];
    }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                       const fmi2Real v[]) {
    for (size_t i = 0; i < n; ++i) {
        if (vr[i] >= kF) {
            return fmi2Error;
        }
        model(c)->value[vr[i]] = v[i];
    }
    return fmi2OK;
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component, const fmi2ValueReference[], size_t n,
                                       const fmi2Integer[], const fmi2Real[]) {
    return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component, const fmi2ValueReference[], size_t n,
                                        const fmi2Integer[], fmi2Real value[]) {
    for (size_t i = 0; i < n; ++i) {
        value[i] = 0.0;  // constant in time
    }
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean) {
    model(c)->time = t + h;
    return fmi2OK;
}

}  // extern "C"
