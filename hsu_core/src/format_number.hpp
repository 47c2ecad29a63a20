// Numbers in hsu_core's error messages: locale-independent, a fixed number of significant digits.
#pragma once

#include <cstdio>
#include <string>

namespace hsu::detail {

inline std::string num(double v, int significantDigits = 9) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", significantDigits, v);
    return buf;
}

}  // namespace hsu::detail
