// The hsu-cosim command line (info, simulate, sweep), callable from tests.
#pragma once

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cosim/archive.hpp"
#include "cosim/ssd.hpp"

namespace cosim {

/// A system read from an .ssd, an .ssp (unpacked into a private folder that lives as long as
/// this object) or a single .fmu (a system of one component named after its model identifier).
struct LoadedSystem {
    SystemStructure structure;
    std::optional<TempDir> unpacked;
    bool singleFmu = false;
};
LoadedSystem loadSystem(const std::filesystem::path& file,
                        const std::vector<std::filesystem::path>& searchDirs);

/// Parses "1,2.5,3" or "START:STOP:STEP" (inclusive, e.g. "1:8:0.5"); cosim::Error naming
/// `what` otherwise.
std::vector<double> parseList(const std::string& text, const char* what);

/// Where the built-in ride.ssd and the FMUs are looked for, and which Python draws the plots.
struct Installation {
    std::filesystem::path rideSsd;
    std::vector<std::filesystem::path> fmuDirs;
    std::string python;
    std::filesystem::path plotScript;
    std::filesystem::path defaultStudy;  ///< ride_sweep.toml next to the binary
    static Installation detect();
};

/// Runs the command line; returns the process exit code. Errors are printed to `err` as one
/// line, results to `out`.
int runCli(int argc, char** argv, std::FILE* out = stdout, std::FILE* err = stderr);

}  // namespace cosim
