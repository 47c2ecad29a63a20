// A small driver for valgrind memcheck: N cycles of instantiate / setup / initialise / a few
// steps / read outputs / terminate / free of one FMU through the FMI 2.0 C API, so that any leak
// or invalid access grows with N and valgrind reports it. Usage:
//   reliability_memcheck FMU_DIR MODEL_IDENTIFIER CYCLES STEPS
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "fmi2_loader.hpp"

namespace {

int run(const std::string& dir, const std::string& id, int cycles, int steps) {
    fmi2test::Library lib(dir + "/binaries/linux64/" + id + ".so");
    const std::string guid = fmi2test::readGuid(dir);
    const std::string uri = "file://" + dir + "/resources";
    // vr 1 is the first input of both FMUs (hsu: wheelTravel, hull: wheelForce[1])
    const fmi2ValueReference input = 1;
    std::vector<fmi2ValueReference> outputs;
    for (fmi2ValueReference vr = 1; vr < 400; ++vr)
        outputs.push_back(vr);
    for (int k = 0; k < cycles; ++k) {
        fmi2test::LogSink sink;
        fmi2CallbackFunctions cb = sink.functions();
        fmi2Component c = lib.Instantiate("memcheck", fmi2CoSimulation, guid.c_str(), uri.c_str(),
                                          &cb, fmi2False, k % 2 == 0 ? fmi2True : fmi2False);
        if (!c) {
            std::fprintf(stderr, "cycle %d: instantiation failed: %s\n", k, sink.all().c_str());
            return 1;
        }
        bool ok = lib.SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2OK &&
                  lib.EnterInitializationMode(c) == fmi2OK &&
                  lib.ExitInitializationMode(c) == fmi2OK;
        double base = 0.0;
        ok = ok && lib.GetReal(c, &input, 1, &base) == fmi2OK;
        for (int s = 0; ok && s < steps; ++s) {
            const double u = base * (1.0 + 1e-3 * s);
            ok = lib.SetReal(c, &input, 1, &u) == fmi2OK &&
                 lib.DoStep(c, 1e-3 * s, 1e-3, fmi2True) == fmi2OK;
        }
        // every vr below 400: the unknown ones make this an fmi2Error (error path exercised too)
        std::vector<double> values(outputs.size());
        lib.GetReal(c, outputs.data(), outputs.size(), values.data());
        fmi2FMUstate state = nullptr;
        lib.GetFMUstate(c, &state);
        lib.FreeFMUstate(c, &state);
        lib.Terminate(c);
        lib.FreeInstance(c);
        if (!ok) {
            std::fprintf(stderr, "cycle %d failed: %s\n", k, sink.all().c_str());
            return 1;
        }
    }
    std::printf("%d cycles of %d steps of %s: ok\n", cycles, steps, id.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: %s FMU_DIR MODEL_IDENTIFIER CYCLES STEPS\n", argv[0]);
        return 2;
    }
    try {
        return run(argv[1], argv[2], std::atoi(argv[3]), std::atoi(argv[4]));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
}
