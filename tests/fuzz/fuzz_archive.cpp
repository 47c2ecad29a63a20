// libFuzzer target: cosim::extractZip (libzip) on arbitrary bytes as a .fmu/.ssp archive, then
// cosim::sharedObjectProblem on every file it unpacked under binaries/.
// Refusals are cosim::Error; anything else escaping, a crash, a leak or a sanitizer report is a
// finding. Small limits keep each run fast and bounded in memory.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>

#include "cosim/archive.hpp"
#include "cosim/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    cosim::TempDir work("hsu-fuzz-archive");
    const auto archive = work.path() / "input.fmu";
    {
        std::ofstream out(archive, std::ios::binary);
        out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    }
    const auto destination = work.path() / "out";
    std::filesystem::create_directory(destination);
    cosim::ArchiveLimits limits;
    limits.maxEntries = 64;
    limits.maxEntryBytes = 1u << 20;
    limits.maxTotalBytes = 4u << 20;
    limits.ratioCheckFromBytes = 64u << 10;
    try {
        cosim::extractZip(archive, destination, limits);
        // what was unpacked under binaries/: the master's check of a binary's first bytes
        std::error_code ec;
        for (const auto& e :
             std::filesystem::recursive_directory_iterator(destination / "binaries", ec)) {
            if (e.is_regular_file(ec))
                (void)cosim::sharedObjectProblem(e.path());
        }
    } catch (const cosim::Error&) {
        // refused with a reason: the expected outcome for most inputs
    }
    // nothing may have been written outside the destination folder
    for (const auto& e : std::filesystem::directory_iterator(work.path())) {
        if (e.path() != archive && e.path() != destination)
            __builtin_trap();
    }
    return 0;
}
