// fmuResourceLocation (FMI 2.0, section 2.1.6: a URI, RFC 3986) -> a filesystem path.
#pragma once

#include <filesystem>
#include <string_view>

namespace fmu {

// Accepts "file:/abs/path", "file:///abs/path" and "file://localhost/abs/path" (scheme and host
// case-insensitive), with percent-escapes ("%20" -> ' ', "%25" -> '%', ...), with or without a
// trailing slash. Returns the absolute path without trailing slash ("/" stays "/").
// Throws fmu::Error naming the URI and the fault for: another scheme (http:, ...), a relative
// reference, a host other than localhost, a query or fragment, a malformed escape ("%2", "%G0"),
// an escaped NUL ("%00") and an empty path.
std::filesystem::path resourcePathFromUri(std::string_view uri);

}  // namespace fmu
