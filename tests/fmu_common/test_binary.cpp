// The shared objects export only fmi2* and depend only on the C library family.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

namespace {

std::string run(const std::string& command) {
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
    if (!pipe)
        return "";
    std::string out;
    char buffer[512];
    while (fgets(buffer, sizeof buffer, pipe.get()))
        out += buffer;
    return out;
}

void checkBinary(const std::string& so) {
    const std::string symbols = run("nm -D --defined-only '" + so + "'");
    ASSERT_FALSE(symbols.empty()) << so;
    std::istringstream lines(symbols);
    std::string line;
    int fmi2 = 0;
    while (std::getline(lines, line)) {
        const std::string name = line.substr(line.rfind(' ') + 1);
        EXPECT_EQ(name.rfind("fmi2", 0), 0u) << "exported: " << name << " from " << so;
        ++fmi2;
    }
    EXPECT_EQ(fmi2, 34) << symbols;  // every FMI 2.0 CS and common function
    const std::string deps = run("ldd '" + so + "'");
    std::istringstream dl(deps);
    while (std::getline(dl, line)) {
        const bool cFamily = line.find("libc.so") != std::string::npos ||
                             line.find("libm.so") != std::string::npos ||
                             line.find("ld-linux") != std::string::npos ||
                             line.find("linux-vdso") != std::string::npos ||
                             line.find("libpthread") != std::string::npos ||
                             line.find("libdl.so") != std::string::npos;
#ifdef HSU_SANITIZE_BUILD
        const bool sanitizer = line.find("libasan") != std::string::npos ||
                               line.find("libubsan") != std::string::npos ||
                               line.find("libstdc++") != std::string::npos ||
                               line.find("libgcc_s") != std::string::npos;
        if (sanitizer)
            continue;
#endif
        EXPECT_TRUE(cFamily) << "dependency outside the C library family: " << line;
    }
}

}  // namespace

TEST(FmuCommonBinary, MassExportsOnlyFmi2AndNeedsOnlyLibc) {
    checkBinary(std::string(HSU_TEST_MASS_DIR) + "/binaries/linux64/mass.so");
}

TEST(FmuCommonBinary, SpringExportsOnlyFmi2AndNeedsOnlyLibc) {
    checkBinary(std::string(HSU_TEST_SPRING_DIR) + "/binaries/linux64/spring.so");
}
