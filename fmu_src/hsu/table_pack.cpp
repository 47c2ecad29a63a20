// hsu-table-pack: writes the binary form (hsu::packTable) of each CSV table given, beside it
// (<name>.bin), so that the HSU FMU loads its tables without parsing numbers. Build-time tool.
//   hsu-table-pack TABLE.csv...
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

#include "hsu/table.hpp"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s TABLE.csv...\n", argv[0]);
        return 2;
    }
    try {
        for (int k = 1; k < argc; ++k) {
            const std::string csv = argv[k];
            const std::string text = hsu::readFileText(csv);
            const std::string bytes = hsu::packTable(hsu::parseCsv(text, csv), text);
            const std::string bin = hsu::binaryTablePath(csv);
            std::ofstream out(bin, std::ios::binary | std::ios::trunc);
            if (!out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())) ||
                !out.flush())
                throw std::runtime_error(bin + ": cannot write");
            // the round trip: what the FMU will read is what the CSV says, bit for bit
            const auto back = hsu::unpackTable(bytes, bin, text);
            if (!back || back->columns != hsu::parseCsv(text, csv).columns)
                throw std::runtime_error(bin + ": does not read back as " + csv);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hsu-table-pack: %s\n", e.what());
        return 1;
    }
    return 0;
}
