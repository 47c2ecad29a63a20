// Helpers for the master's tests: zip archives written with libzip, the test FMUs' model
// descriptions, sandbox folders, and the command line run in process.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zip.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hsuco/app/cli.hpp"

extern char** environ;

namespace hsuco::test {

namespace fs = std::filesystem;

/// Starts argv (no shell) with stdout and stderr to `log`; its pid, or -1.
inline pid_t spawnLogged(const std::vector<std::string>& argv, const fs::path& log) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    std::vector<char*> args;
    for (const auto& a : argv) {
        args.push_back(const_cast<char*>(a.c_str()));
    }
    args.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    return rc == 0 ? pid : -1;
}

struct ZipEntry {
    std::string name;
    std::string data;
    std::optional<unsigned> unixMode;  ///< e.g. 0120777 for a symbolic link
};

// Runs `hsu-cosim ARGS...` in process (hsuco::runCli); its stdout and stderr into *out / *err.
inline int cli(std::vector<std::string> args, std::string* out = nullptr,
               std::string* err = nullptr) {
    args.insert(args.begin(), "hsu-cosim");
    std::vector<char*> argv;
    for (auto& a : args) {
        argv.push_back(a.data());
    }
    std::FILE* o = std::tmpfile();
    std::FILE* e = std::tmpfile();
    const int rc = runCli(static_cast<int>(argv.size()), argv.data(), o, e);
    auto slurp = [](std::FILE* f) {
        std::rewind(f);
        std::string s;
        char buf[4096];
        while (std::size_t n = std::fread(buf, 1, sizeof buf, f)) {
            s.append(buf, n);
        }
        std::fclose(f);
        return s;
    };
    const std::string so = slurp(o), se = slurp(e);
    if (out)
        *out = so;
    if (err)
        *err = se;
    return rc;
}

// The modelDescription.xml and one-component SSD of a test FMU written in a test (the analytic
// FMU of test_optimize, the linear ride of test_ride_limit): Real parameter and output lines,
// the description around them, and a system holding only that FMU.
inline std::string realParameterXml(const std::string& name, int vr, const std::string& start) {
    return "    <ScalarVariable name=\"" + name + "\" valueReference=\"" + std::to_string(vr) +
           "\" causality=\"parameter\" variability=\"fixed\"><Real start=\"" + start +
           "\"/></ScalarVariable>\n";
}

inline std::string realOutputXml(const std::string& name, int vr) {
    return "    <ScalarVariable name=\"" + name + "\" valueReference=\"" + std::to_string(vr) +
           "\" causality=\"output\" variability=\"continuous\" "
           "initial=\"calculated\"><Real/></ScalarVariable>\n";
}

inline std::string testModelDescription(const std::string& model, const std::string& guid,
                                        const std::string& stopTime, const std::string& vars) {
    return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
           "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"" +
           model + "\" guid=\"" + guid +
           "\" generationTool=\"cosim tests\">\n"
           "  <CoSimulation modelIdentifier=\"" +
           model +
           "\" canHandleVariableCommunicationStepSize=\"true\"/>\n"
           "  <DefaultExperiment startTime=\"0\" stopTime=\"" +
           stopTime + "\" stepSize=\"0.001\"/>\n  <ModelVariables>\n" + vars +
           "  </ModelVariables>\n  <ModelStructure/>\n</fmiModelDescription>\n";
}

inline std::string oneComponentSsd(const std::string& system, const std::string& component,
                                   const std::string& fmuFile, const std::string& stopTime) {
    return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
           "<ssd:SystemStructureDescription version=\"1.0\" name=\"" +
           system +
           "\"\n    xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\">\n"
           "  <ssd:System name=\"" +
           system + "\">\n    <ssd:Elements>\n      <ssd:Component name=\"" + component +
           "\" source=\"" + fmuFile +
           "\"/>\n    </ssd:Elements>\n  </ssd:System>\n"
           "  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"" +
           stopTime + "\"/>\n</ssd:SystemStructureDescription>\n";
}

// `s` in single quotes for /bin/sh.
inline std::string quote(const std::string& s) {
    std::string out = "'";
    for (const char c : s) {
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    return out + "'";
}

// Runs a shell command; returns its exit status.
inline int shell(const std::string& command) {
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline std::string readAll(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline void writeText(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
}

inline void writeZip(const fs::path& archive, const std::vector<ZipEntry>& entries) {
    int error = 0;
    zip_t* z = zip_open(archive.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
    if (z == nullptr) {
        throw std::runtime_error("zip_open failed for " + archive.string());
    }
    for (const auto& e : entries) {
        // libzip keeps the buffer until zip_close: copy it into memory it frees itself.
        void* copy = std::malloc(e.data.size() + 1);
        std::memcpy(copy, e.data.data(), e.data.size());
        zip_source_t* src = zip_source_buffer(z, copy, e.data.size(), 1);
        const zip_int64_t index =
            e.name.back() == '/' && e.data.empty()
                ? zip_dir_add(z, e.name.substr(0, e.name.size() - 1).c_str(), ZIP_FL_ENC_UTF_8)
                : zip_file_add(z, e.name.c_str(), src, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE);
        if (index < 0) {
            zip_source_free(src);
            throw std::runtime_error("zip_file_add failed for " + e.name + ": " + zip_strerror(z));
        }
        if (e.name.back() == '/' && e.data.empty()) {
            zip_source_free(src);
        }
        if (e.unixMode) {
            zip_file_set_external_attributes(z, static_cast<zip_uint64_t>(index), 0, ZIP_OPSYS_UNIX,
                                             *e.unixMode << 16);
        }
    }
    if (zip_close(z) != 0) {
        throw std::runtime_error("zip_close failed for " + archive.string());
    }
}

/// `n` letters from xorshift64: text that zip cannot compress much (ratio under 2).
inline std::string incompressible(std::size_t n) {
    std::string s(n, 'a');
    std::uint64_t x = 88172645463325252ull;
    for (char& c : s) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        c = static_cast<char>('a' + x % 26);
    }
    return s;
}

/// Every path below `root` (relative, with a trailing '/' for folders).
inline std::set<std::string> listTree(const fs::path& root) {
    std::set<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        out.insert(fs::relative(e.path(), root).string() + (e.is_directory() ? "/" : ""));
    }
    return out;
}

/// A fresh folder under the system temporary folder, removed afterwards; TMPDIR points to its
/// tmp/ while it lives, so the master's private folders land there.
class Sandbox {
  public:
    explicit Sandbox(const std::string& name) {
        // Unique per process (ctest runs tests in parallel); a space and "%41" in the path
        // check that file URIs are percent-encoded.
        root_ = fs::temp_directory_path() /
                ("cosim-test " + name + " %41-" + std::to_string(::getpid()));
        fs::remove_all(root_);
        fs::create_directories(root_ / "tmp");
        fs::create_directories(root_ / "in");
        const char* old = std::getenv("TMPDIR");
        if (old != nullptr) {
            oldTmp_ = old;
        }
        setenv("TMPDIR", (root_ / "tmp").c_str(), 1);
    }
    ~Sandbox() {
        if (oldTmp_) {
            setenv("TMPDIR", oldTmp_->c_str(), 1);
        } else {
            unsetenv("TMPDIR");
        }
        std::error_code ec;
        fs::remove_all(root_, ec);
    }
    const fs::path& root() const { return root_; }
    fs::path in(const std::string& file) const { return root_ / "in" / file; }
    fs::path tmp() const { return root_ / "tmp"; }

  private:
    fs::path root_;
    std::optional<std::string> oldTmp_;
};

// ---- the test FMUs (tests/cosim/fmus/two_mass.cpp) ----

inline const char* kMassGuid = "{6d1f4a0c-mass-0001}";
inline const char* kCouplerGuid = "{6d1f4a0c-coupler-0001}";

enum class Kind { Mass, Coupler };

struct FmuOptions {
    std::string guid;  ///< empty: the binary's own
    std::string fmiVersion = "2.0";
    std::string binaryPath;  ///< empty: the kind's binary
    std::string extraVariablesXml;
    std::vector<std::string> dropVariables;
    std::string prolog;  ///< text inserted before the root element
};

inline std::string modelDescriptionXml(Kind kind, const FmuOptions& o = {}) {
    const std::string id = kind == Kind::Mass ? "mass" : "coupler";
    const std::string guid =
        !o.guid.empty() ? o.guid : (kind == Kind::Mass ? kMassGuid : kCouplerGuid);
    struct Var {
        const char* name;
        int vr;
        const char* causality;
        const char* variability;
        const char* unit;
        const char* start;
    };
    std::vector<Var> vars;
    if (kind == Kind::Mass) {
        vars = {{"mass", 0, "parameter", "fixed", "kg", "1"},
                {"x0", 1, "parameter", "fixed", "m", "0"},
                {"v0", 2, "parameter", "fixed", "m/s", "0"},
                {"failAt", 3, "parameter", "fixed", "s", "-1"},
                {"force", 4, "input", "continuous", "N", "0"},
                {"x", 5, "output", "continuous", "m", nullptr},
                {"v", 6, "output", "continuous", "m/s", nullptr}};
    } else {
        vars = {{"mass", 0, "parameter", "fixed", "kg", "1"},
                {"x0", 1, "parameter", "fixed", "m", "0"},
                {"v0", 2, "parameter", "fixed", "m/s", "0"},
                {"failAt", 3, "parameter", "fixed", "s", "-1"},
                {"stiffness", 4, "parameter", "fixed", "N/m", "0"},
                {"damping", 5, "parameter", "fixed", "N.s/m", "0"},
                {"x1", 6, "input", "continuous", "m", "0"},
                {"v1", 7, "input", "continuous", "m/s", "0"},
                {"force1", 8, "output", "continuous", "N", nullptr},
                {"x", 9, "output", "continuous", "m", nullptr},
                {"v", 10, "output", "continuous", "m/s", nullptr}};
    }
    std::ostringstream s;
    s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" << o.prolog;
    s << "<fmiModelDescription fmiVersion=\"" << o.fmiVersion << "\" modelName=\"" << id
      << "\" guid=\"" << guid << "\" generationTool=\"cosim tests\">\n";
    s << "  <CoSimulation modelIdentifier=\"" << id
      << "\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"true\" "
         "maxOutputDerivativeOrder=\"1\"/>\n";
    s << "  <DefaultExperiment startTime=\"0\" stopTime=\"1\" stepSize=\"0.001\"/>\n";
    s << "  <ModelVariables>\n";
    for (const auto& v : vars) {
        bool dropped = false;
        for (const auto& d : o.dropVariables) {
            dropped = dropped || d == v.name;
        }
        if (dropped) {
            continue;
        }
        s << "    <ScalarVariable name=\"" << v.name << "\" valueReference=\"" << v.vr
          << "\" causality=\"" << v.causality << "\" variability=\"" << v.variability << "\"";
        if (std::string(v.causality) == "output") {
            s << " initial=\"calculated\"";
        }
        s << "><Real unit=\"" << v.unit << "\"";
        if (v.start != nullptr) {
            s << " start=\"" << v.start << "\"";
        }
        s << "/></ScalarVariable>\n";
    }
    s << o.extraVariablesXml;
    s << "  </ModelVariables>\n  <ModelStructure/>\n</fmiModelDescription>\n";
    return s.str();
}

inline std::string binaryOf(Kind kind) {
    return kind == Kind::Mass ? COSIM_TEST_MASS_SO : COSIM_TEST_COUPLER_SO;
}

/// Entries of a well-formed test FMU.
inline std::vector<ZipEntry> fmuEntries(Kind kind, const FmuOptions& o = {}) {
    const std::string id = kind == Kind::Mass ? "mass" : "coupler";
    return {{"modelDescription.xml", modelDescriptionXml(kind, o), std::nullopt},
            {"binaries/linux64/" + id + ".so",
             readAll(o.binaryPath.empty() ? binaryOf(kind) : o.binaryPath), 0100755u},
            {"resources/marker.txt", "resources are here\n", 0100644u}};
}

inline fs::path makeFmu(const fs::path& file, Kind kind, const FmuOptions& o = {}) {
    writeZip(file, fmuEntries(kind, o));
    return file;
}

// ---- the two-mass system structure (the test FMUs' body and coupler, connected) ----

struct SsdParameter {
    std::string name;
    std::string value;
};

struct TwoMassSsdOptions {
    std::string massSource = "mass.fmu";
    std::string bodyConnectorsXml;  ///< whole lines inside the body's <ssd:Connectors>; empty: none
    std::vector<SsdParameter> bodyParameters;     ///< bound on the body; empty: no binding
    std::vector<SsdParameter> couplerParameters;  ///< bound on the coupler; empty: no binding
    std::string stopTime = "0.5";
};

/// The .ssd text of the two-mass oscillator: body (mass FMU) and coupler connected by x, v and
/// force. The ssc/ssv namespaces are declared only when connectors/parameters are given.
inline std::string twoMassSsdXml(const TwoMassSsdOptions& o = {}) {
    const bool parameters = !o.bodyParameters.empty() || !o.couplerParameters.empty();
    std::ostringstream s;
    s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<ssd:SystemStructureDescription version=\"1.0\" name=\"two-mass\"\n"
         "    xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"";
    if (!o.bodyConnectorsXml.empty()) {
        s << "\n    xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\"";
    }
    if (parameters) {
        s << "\n    xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"";
    }
    s << ">\n  <ssd:System name=\"oscillator\">\n    <ssd:Elements>\n";
    const auto component = [&s](const std::string& name, const std::string& source,
                                const std::string& connectorsXml,
                                const std::vector<SsdParameter>& bound) {
        s << "      <ssd:Component name=\"" << name << "\" source=\"" << source << "\"";
        if (connectorsXml.empty() && bound.empty()) {
            s << "/>\n";
            return;
        }
        s << ">\n";
        if (!connectorsXml.empty()) {
            s << "        <ssd:Connectors>\n" << connectorsXml << "        </ssd:Connectors>\n";
        }
        if (!bound.empty()) {
            s << "        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>\n"
              << "          <ssv:ParameterSet version=\"1.0\" name=\"" << name
              << "\"><ssv:Parameters>\n";
            for (const auto& p : bound) {
                s << "            <ssv:Parameter name=\"" << p.name << "\"><ssv:Real value=\""
                  << p.value << "\"/></ssv:Parameter>\n";
            }
            s << "          </ssv:Parameters></ssv:ParameterSet>\n"
                 "        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>\n";
        }
        s << "      </ssd:Component>\n";
    };
    component("body", o.massSource, o.bodyConnectorsXml, o.bodyParameters);
    component("coupler", "coupler.fmu", "", o.couplerParameters);
    s << "    </ssd:Elements>\n"
         "    <ssd:Connections>\n"
         "      <ssd:Connection startElement=\"body\" startConnector=\"x\" "
         "endElement=\"coupler\" endConnector=\"x1\"/>\n"
         "      <ssd:Connection startElement=\"body\" startConnector=\"v\" "
         "endElement=\"coupler\" endConnector=\"v1\"/>\n"
         "      <ssd:Connection startElement=\"coupler\" startConnector=\"force1\" "
         "endElement=\"body\" endConnector=\"force\"/>\n"
         "    </ssd:Connections>\n"
         "  </ssd:System>\n"
         "  <ssd:DefaultExperiment startTime=\"0\" stopTime=\""
      << o.stopTime << "\"/>\n</ssd:SystemStructureDescription>\n";
    return s.str();
}

/// A sandbox holding the two-mass system: in/mass.fmu, in/coupler.fmu and in/two-mass.ssd.
inline std::unique_ptr<Sandbox> twoMassSandbox(const std::string& name) {
    auto box = std::make_unique<Sandbox>(name);
    makeFmu(box->in("mass.fmu"), Kind::Mass);
    makeFmu(box->in("coupler.fmu"), Kind::Coupler);
    writeText(box->in("two-mass.ssd"), twoMassSsdXml());
    return box;
}

}  // namespace hsuco::test
