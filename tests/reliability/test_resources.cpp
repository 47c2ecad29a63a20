// Malformed look-up tables in a copy of hsu.fmu's resources/ folder: missing file, empty, garbage,
// too short, non-monotone, NaN → fmi2Instantiate returns NULL with a log naming the file (and
// the line, where the fault is on one line).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fmu_under_test.hpp"

namespace reliability {
namespace {

namespace fs = std::filesystem;

const char* const kTables[] = {"floating_piston.csv", "valve_resistance.csv", "kinematics.csv"};

std::vector<std::string> readLines(const fs::path& p) {
    std::ifstream in(p);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);)
        lines.push_back(l);
    return lines;
}

void writeLines(const fs::path& p, const std::vector<std::string>& lines) {
    std::ofstream out(p, std::ios::trunc);
    for (const auto& l : lines)
        out << l << '\n';
}

// Index (0-based) of the first data line: after the comments and the header.
std::size_t firstDataLine(const std::vector<std::string>& lines) {
    std::size_t k = 0;
    while (k < lines.size() && (lines[k].empty() || lines[k][0] == '#'))
        ++k;
    return k + 1;
}

// A private copy of the resources folder, removed at the end.
class ResourceCopy {
  public:
    explicit ResourceCopy(const std::string& tag) {
        std::random_device rd;
        dir_ = fs::temp_directory_path() /
               ("hsu-reliability-" + tag + "-" + std::to_string(rd()) + "/resources");
        fs::create_directories(dir_);
        fs::copy(fs::path(HSU_FMU_DIR) / "resources", dir_, fs::copy_options::recursive);
    }
    ~ResourceCopy() {
        std::error_code ec;
        fs::remove_all(dir_.parent_path(), ec);
    }
    const fs::path& dir() const { return dir_; }

  private:
    fs::path dir_;
};

struct Attempt {
    bool instantiated = false;
    std::string log;
};

Attempt instantiateWith(const fs::path& resources) {
    auto& f = hsu();
    fmi2test::LogSink sink;
    fmi2CallbackFunctions cb = sink.functions();
    const std::string uri = "file://" + resources.string();
    fmi2Component c = f.lib().Instantiate("broken", fmi2CoSimulation, f.loaded.guid.c_str(),
                                          uri.c_str(), &cb, fmi2False, fmi2False);
    Attempt a{c != nullptr, sink.all()};
    if (c)
        f.lib().FreeInstance(c);
    return a;
}

struct Corruption {
    const char* name;
    // edits the table's lines; returns the 1-based line number at fault, or 0 if none is
    // expected in the message
    std::function<std::size_t(std::vector<std::string>&)> edit;
};

const Corruption kCorruptions[] = {
    {"garbage",
     [](std::vector<std::string>& l) {
         const std::size_t k = firstDataLine(l) + 5;
         l[k] = "this,is,not,a number";
         return k + 1;
     }},
    {"missing column",
     [](std::vector<std::string>& l) {
         const std::size_t k = firstDataLine(l) + 2;
         l[k] = l[k].substr(0, l[k].rfind(','));
         return k + 1;
     }},
    {"nan",
     [](std::vector<std::string>& l) {
         const std::size_t k = firstDataLine(l) + 3;
         l[k] = "nan" + l[k].substr(l[k].find(','));
         return std::size_t{0};  // refused by the table's monotonicity or finiteness check
     }},
    {"too short",
     [](std::vector<std::string>& l) {
         l.resize(firstDataLine(l) + 1);  // header and one point
         return std::size_t{0};
     }},
    {"non-monotone",
     [](std::vector<std::string>& l) {
         const std::size_t k = firstDataLine(l) + 10;
         std::swap(l[k], l[k + 1]);
         return std::size_t{0};  // the message names the point
     }},
    {"header only",
     [](std::vector<std::string>& l) {
         l.resize(firstDataLine(l));
         return std::size_t{0};
     }},
    {"empty", [](std::vector<std::string>& l) {
         l.clear();
         return std::size_t{0};
     }}};

TEST(ReliabilityResources, IntactCopyInstantiates) {
    ResourceCopy copy("intact");
    const Attempt a = instantiateWith(copy.dir());
    EXPECT_TRUE(a.instantiated) << a.log;  // so the refusals below are the corruption's doing
}

TEST(ReliabilityResources, MissingTableIsNamed) {
    for (const char* table : kTables) {
        ResourceCopy copy("missing");
        fs::remove(copy.dir() / table);
        const Attempt a = instantiateWith(copy.dir());
        EXPECT_FALSE(a.instantiated) << table;
        EXPECT_NE(a.log.find(table), std::string::npos) << table << ":\n" << a.log;
    }
}

TEST(ReliabilityResources, MissingResourcesFolderIsRefused) {
    ResourceCopy copy("nofolder");
    const Attempt a = instantiateWith(copy.dir() / "does-not-exist");
    EXPECT_FALSE(a.instantiated);
    EXPECT_FALSE(a.log.empty());
}

TEST(ReliabilityResources, CorruptTableIsRefusedWithFileAndLine) {
    for (const char* table : kTables) {
        for (const auto& c : kCorruptions) {
            SCOPED_TRACE(std::string(table) + ": " + c.name);
            ResourceCopy copy("corrupt");
            const fs::path path = copy.dir() / table;
            std::vector<std::string> lines = readLines(path);
            ASSERT_GT(lines.size(), 20u);
            const std::size_t line = c.edit(lines);
            writeLines(path, lines);
            const Attempt a = instantiateWith(copy.dir());
            EXPECT_FALSE(a.instantiated);
            EXPECT_NE(a.log.find(table), std::string::npos) << a.log;
            if (line > 0) {
                EXPECT_NE(a.log.find(std::string(table) + ":" + std::to_string(line)),
                          std::string::npos)
                    << "line " << line << " not named:\n"
                    << a.log;
            }
        }
    }
}

TEST(ReliabilityResources, BinaryGarbageIsRefused) {
    for (const char* table : kTables) {
        ResourceCopy copy("binary");
        std::ofstream out(copy.dir() / table, std::ios::binary | std::ios::trunc);
        std::mt19937 rng(42);
        for (int k = 0; k < 4096; ++k)
            out.put(static_cast<char>(rng() & 0xff));
        out.close();
        const Attempt a = instantiateWith(copy.dir());
        EXPECT_FALSE(a.instantiated) << table;
        EXPECT_NE(a.log.find(table), std::string::npos) << table << ":\n" << a.log;
    }
}

// The binary form of each table beside it (<name>.bin, written at build time): loaded while it
// matches the CSV text, refused by name when damaged, ignored when absent or stale (the CSV
// corruptions above are all refused although their .bin files are intact: the CSV is the truth).
std::string binaryOf(const char* table) {
    return fs::path(table).replace_extension(".bin").string();
}

TEST(ReliabilityResources, ShippedTablesHaveTheirBinaryForm) {
    for (const char* table : kTables) {
        const fs::path bin = fs::path(HSU_FMU_DIR) / "resources" / binaryOf(table);
        EXPECT_TRUE(fs::is_regular_file(bin)) << bin;
        EXPECT_GT(fs::file_size(bin),
                  fs::file_size(fs::path(HSU_FMU_DIR) / "resources" / table) / 4);
    }
}

TEST(ReliabilityResources, DamagedBinaryTableIsRefusedByName) {
    for (const char* table : kTables) {
        for (const char* damage : {"flipped byte", "truncated", "bad magic", "empty"}) {
            SCOPED_TRACE(std::string(table) + ": " + damage);
            ResourceCopy copy("bin");
            const fs::path bin = copy.dir() / binaryOf(table);
            std::string bytes;
            {
                std::ifstream in(bin, std::ios::binary);
                std::ostringstream ss;
                ss << in.rdbuf();
                bytes = ss.str();
            }
            ASSERT_GT(bytes.size(), 1000u);
            const std::string d = damage;
            if (d == "flipped byte")
                bytes[bytes.size() / 2] ^= 0x01;
            if (d == "truncated")
                bytes.resize(bytes.size() - 8);
            if (d == "bad magic")
                bytes[0] = 'X';
            if (d == "empty")
                bytes.clear();
            std::ofstream(bin, std::ios::binary | std::ios::trunc) << bytes;
            const Attempt a = instantiateWith(copy.dir());
            EXPECT_FALSE(a.instantiated);
            EXPECT_NE(a.log.find(binaryOf(table) + ": corrupt binary table"), std::string::npos)
                << a.log;
        }
    }
}

TEST(ReliabilityResources, MissingOrStaleBinaryFallsBackToTheCsv) {
    ResourceCopy missing("nobin");
    for (const char* table : kTables)
        fs::remove(missing.dir() / binaryOf(table));
    Attempt a = instantiateWith(missing.dir());
    EXPECT_TRUE(a.instantiated) << a.log;

    ResourceCopy stale("stale");
    for (const char* table : kTables)
        std::ofstream(stale.dir() / table, std::ios::app) << "# edited after packing\n";
    a = instantiateWith(stale.dir());
    EXPECT_TRUE(a.instantiated) << a.log;
}

}  // namespace
}  // namespace reliability
