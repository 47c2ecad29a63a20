// Shared pieces of the C-API tests: the loaded test FMUs and an RAII instance.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "fmi2_loader.hpp"
#ifdef HSU_TEST_MASS_DIR
#include "fmus/test_fmus.hpp"
#endif

namespace harness {

struct LoadedFmu {
    std::string dir;
    std::string guid;
    std::unique_ptr<fmi2test::Library> lib;
    std::string resourceUri() const { return "file://" + dir + "/resources"; }
};

#ifdef HSU_TEST_MASS_DIR  // the test FMUs of tests/fmu_common
inline LoadedFmu& mass() {
    static LoadedFmu f{HSU_TEST_MASS_DIR, fmi2test::readGuid(HSU_TEST_MASS_DIR),
                       std::make_unique<fmi2test::Library>(std::string(HSU_TEST_MASS_DIR) +
                                                           "/binaries/linux64/mass.so")};
    return f;
}

inline LoadedFmu& spring() {
    static LoadedFmu f{HSU_TEST_SPRING_DIR, fmi2test::readGuid(HSU_TEST_SPRING_DIR),
                       std::make_unique<fmi2test::Library>(std::string(HSU_TEST_SPRING_DIR) +
                                                           "/binaries/linux64/spring.so")};
    return f;
}
#endif

class Instance {
  public:
    explicit Instance(LoadedFmu& fmu, const std::string& name = "inst", bool loggingOn = true)
        : fmu_(fmu), callbacks_(sink.functions()) {
        c = lib().Instantiate(name.c_str(), fmi2CoSimulation, fmu.guid.c_str(),
                              fmu.resourceUri().c_str(), &callbacks_, fmi2False,
                              loggingOn ? fmi2True : fmi2False);
        if (!c)
            throw std::runtime_error("instantiation failed: " + sink.all());
    }
    ~Instance() {
        if (c)
            lib().FreeInstance(c);
    }
    Instance(const Instance&) = delete;
    Instance& operator=(const Instance&) = delete;

    fmi2test::Library& lib() { return *fmu_.lib; }

    void initialize(double startTime = 0.0) {
        ASSERT_EQ(lib().SetupExperiment(c, fmi2False, 0.0, startTime, fmi2False, 0.0), fmi2OK);
        ASSERT_EQ(lib().EnterInitializationMode(c), fmi2OK);
        ASSERT_EQ(lib().ExitInitializationMode(c), fmi2OK) << sink.all();
    }
    fmi2Status setReal(fmi2ValueReference vr, double value) {
        return lib().SetReal(c, &vr, 1, &value);
    }
    double real(fmi2ValueReference vr) {
        double v = -999.0;
        EXPECT_EQ(lib().GetReal(c, &vr, 1, &v), fmi2OK) << sink.all();
        return v;
    }
    fmi2Status step(double t, double h) { return lib().DoStep(c, t, h, fmi2True); }

    fmi2test::LogSink sink;
    fmi2Component c = nullptr;

  private:
    LoadedFmu& fmu_;
    fmi2CallbackFunctions callbacks_;
};

}  // namespace harness
