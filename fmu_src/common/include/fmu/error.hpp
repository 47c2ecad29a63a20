// Exceptions of the FMU layer. Inside C++ code errors are exceptions; the extern "C" entries of
// fmi2_functions.cpp turn them into an fmi2Status and a log message.
#pragma once

#include <stdexcept>
#include <string>

namespace fmu {

// A failure that ends the current call with fmi2Error (bad argument, bad parameter, ...).
class Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// A failure the importer may recover from (e.g. with a smaller communication step):
// fmi2Discard. Throw it from a model hook when an evaluation is not possible at this point
// (the CVODE wrapper then retries with a smaller internal step).
class Discard : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

}  // namespace fmu
