// libFuzzer target: cosim::parseModelDescription (libxml2, hardened) on arbitrary text.
// Refusals are cosim::Error; anything else escaping, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cosim/error.hpp"
#include "cosim/model_description.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const cosim::ModelDescription md = cosim::parseModelDescription(text, "fuzz.xml");
        for (const auto& v : md.variables)
            (void)md.find(v.name);
    } catch (const cosim::Error&) {
    }
    return 0;
}
