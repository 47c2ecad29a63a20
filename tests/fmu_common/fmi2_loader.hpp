// Test helper: loads an FMU shared object with dlopen and resolves every FMI 2.0 CS entry, plus
// a collecting logger. Usable by any test that drives an unpacked FMU through the C API.
#pragma once

#include <dlfcn.h>

#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fmi2/fmi2.h"

namespace fmi2test {

#define FMI2TEST_FUNCTIONS(X)                                                                     \
    X(GetTypesPlatform)                                                                           \
    X(GetVersion)                                                                                 \
    X(SetDebugLogging)                                                                            \
    X(Instantiate) X(FreeInstance) X(SetupExperiment) X(EnterInitializationMode)                  \
        X(ExitInitializationMode) X(Terminate) X(Reset) X(GetReal) X(GetInteger) X(GetBoolean)    \
            X(GetString) X(SetReal) X(SetInteger) X(SetBoolean) X(SetString) X(GetFMUstate)       \
                X(SetFMUstate) X(FreeFMUstate) X(SerializedFMUstateSize) X(SerializeFMUstate)     \
                    X(DeSerializeFMUstate) X(GetDirectionalDerivative) X(SetRealInputDerivatives) \
                        X(GetRealOutputDerivatives) X(DoStep) X(CancelStep) X(GetStatus)          \
                            X(GetRealStatus) X(GetIntegerStatus) X(GetBooleanStatus)              \
                                X(GetStringStatus)

class Library {
  public:
    explicit Library(const std::string& path) {
        // NODELETE: the code stays mapped after dlclose, so sanitizer reports can name it
        handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
        if (!handle_)
            throw std::runtime_error(std::string("dlopen failed: ") + dlerror());
#define FMI2TEST_LOAD(name)                                                   \
    name = reinterpret_cast<fmi2##name##TYPE*>(dlsym(handle_, "fmi2" #name)); \
    if (!name)                                                                \
        throw std::runtime_error("missing symbol fmi2" #name " in " + path);
        FMI2TEST_FUNCTIONS(FMI2TEST_LOAD)
#undef FMI2TEST_LOAD
    }
    ~Library() {
        if (handle_)
            dlclose(handle_);
    }
    Library(const Library&) = delete;
    Library& operator=(const Library&) = delete;

#define FMI2TEST_MEMBER(name) fmi2##name##TYPE* name = nullptr;
    FMI2TEST_FUNCTIONS(FMI2TEST_MEMBER)
#undef FMI2TEST_MEMBER

  private:
    void* handle_ = nullptr;
};

// Collects the FMU's log messages ("[status] category: message").
struct LogSink {
    std::mutex mutex;
    std::vector<std::string> messages;
    std::vector<std::string> categories;
    std::vector<fmi2Status> statuses;

    static void callback(fmi2ComponentEnvironment env, fmi2String, fmi2Status status,
                         fmi2String category, fmi2String message, ...) {
        auto* self = static_cast<LogSink*>(env);
        char buffer[4096];
        va_list args;
        va_start(args, message);
        std::vsnprintf(buffer, sizeof buffer, message, args);
        va_end(args);
        std::lock_guard lock(self->mutex);
        self->messages.emplace_back(buffer);
        self->categories.emplace_back(category ? category : "(NULL)");
        self->statuses.push_back(status);
    }
    fmi2CallbackFunctions functions() {
        return fmi2CallbackFunctions{&LogSink::callback, nullptr, nullptr, nullptr, this};
    }
    std::string all() {
        std::lock_guard lock(mutex);
        std::string s;
        for (const auto& m : messages)
            s += m + "\n";
        return s;
    }
    bool contains(const std::string& text) {
        std::lock_guard lock(mutex);
        for (const auto& m : messages) {
            if (m.find(text) != std::string::npos)
                return true;
        }
        return false;
    }
    void clear() {
        std::lock_guard lock(mutex);
        messages.clear();
        categories.clear();
        statuses.clear();
    }
};

// The guid attribute of an unpacked FMU's modelDescription.xml.
inline std::string readGuid(const std::string& fmuDir) {
    std::ifstream in(fmuDir + "/modelDescription.xml");
    std::stringstream s;
    s << in.rdbuf();
    const std::string text = s.str();
    const auto at = text.find("guid=\"");
    if (at == std::string::npos)
        throw std::runtime_error("no guid in " + fmuDir);
    const auto end = text.find('"', at + 6);
    return text.substr(at + 6, end - at - 6);
}

}  // namespace fmi2test
