#include "cosim/cli.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <thread>

#include <fmt/format.h>

#include "cosim/error.hpp"
#include "cosim/fmu.hpp"
#include "cosim/report.hpp"
#include "cosim/run.hpp"
#include "cosim/system.hpp"
#include "cosim/xml.hpp"

#ifndef HSU_COSIM_RIDE_SSD
#define HSU_COSIM_RIDE_SSD ""
#endif
#ifndef HSU_COSIM_FMU_DIR
#define HSU_COSIM_FMU_DIR ""
#endif
#ifndef HSU_COSIM_PYTHON
#define HSU_COSIM_PYTHON "python3"
#endif
#ifndef HSU_COSIM_PLOT_SCRIPT
#define HSU_COSIM_PLOT_SCRIPT ""
#endif

extern char** environ;

namespace cosim {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// ---- system loading ----

LoadedSystem loadSystem(const fs::path& file, const std::vector<fs::path>& searchDirs) {
    LoadedSystem loaded;
    const std::string ext = file.extension().string();
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
        throw Error(fmt::format("{}: no such file", file.string()));
    }
    if (ext == ".fmu") {
        SsdComponent c;
        c.source = file.string();
        c.resolvedSource = fs::absolute(file, ec);
        // The component takes the model identifier as its name; read it without loading.
        {
            TempDir probe("hsu-cosim-probe");
            extractZip(file, probe.path());
            const fs::path md = probe.path() / "modelDescription.xml";
            if (!fs::is_regular_file(md, ec)) {
                throw Error(
                    fmt::format("{}: entry 'modelDescription.xml' is missing", file.string()));
            }
            const auto text = xml::readFile(md.string(), kMaxModelDescriptionBytes);
            c.name = parseModelDescription(text, file.string() + ": modelDescription.xml")
                         .coSimulation.modelIdentifier;
        }
        loaded.structure.file = file;
        loaded.structure.name = c.name;
        loaded.structure.systemName = c.name;
        loaded.structure.components.push_back(std::move(c));
        loaded.singleFmu = true;
    } else if (ext == ".ssp") {
        loaded.unpacked.emplace("hsu-cosim-ssp");
        extractZip(file, loaded.unpacked->path());
        const fs::path ssd = loaded.unpacked->path() / "SystemStructure.ssd";
        if (!fs::is_regular_file(ssd, ec)) {
            throw Error(fmt::format("{}: entry 'SystemStructure.ssd' is missing", file.string()));
        }
        const std::string text = xml::readFile(ssd.string(), kMaxSsdBytes);
        loaded.structure = parseSsd(text, file.string() + ": SystemStructure.ssd",
                                    loaded.unpacked->path(), searchDirs);
    } else {
        loaded.structure = readSsd(file, searchDirs);
    }
    return loaded;
}

std::vector<double> parseList(const std::string& text, const char* what) {
    std::vector<double> values;
    auto number = [&](std::string_view s) {
        const auto d = xml::toDouble(s);
        if (!d || !std::isfinite(*d)) {
            throw Error(fmt::format("{}: '{}' is not a number", what, s));
        }
        return *d;
    };
    if (text.find(':') != std::string::npos) {
        const auto a = text.find(':');
        const auto b = text.find(':', a + 1);
        if (b == std::string::npos) {
            throw Error(fmt::format("{}: '{}': expected START:STOP:STEP", what, text));
        }
        const double start = number(std::string_view(text).substr(0, a));
        const double stop = number(std::string_view(text).substr(a + 1, b - a - 1));
        const double step = number(std::string_view(text).substr(b + 1));
        if (!(step > 0.0) || stop < start) {
            throw Error(fmt::format("{}: '{}': need STEP > 0 and STOP >= START", what, text));
        }
        const long n = std::lround(std::floor((stop - start) / step + 1e-9));
        if (n > 100000) {
            throw Error(fmt::format("{}: '{}' has too many values", what, text));
        }
        for (long i = 0; i <= n; ++i) {
            // integer index times step: no accumulated rounding, and 1.5 stays 1.5
            values.push_back(std::round((start + static_cast<double>(i) * step) * 1e12) / 1e12);
        }
    } else {
        std::string_view rest = text;
        while (true) {
            const auto comma = rest.find(',');
            values.push_back(number(rest.substr(0, comma)));
            if (comma == std::string_view::npos) {
                break;
            }
            rest.remove_prefix(comma + 1);
        }
    }
    if (values.empty()) {
        throw Error(fmt::format("{}: empty list", what));
    }
    return values;
}

Installation Installation::detect() {
    Installation inst;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    const fs::path exeDir = ec ? fs::path() : exe.parent_path();
    if (!exeDir.empty() && fs::is_regular_file(exeDir / "ride.ssd", ec)) {
        inst.rideSsd = exeDir / "ride.ssd";
    } else {
        inst.rideSsd = HSU_COSIM_RIDE_SSD;
    }
    if (const char* dir = std::getenv("HSU_FMU_DIR"); dir != nullptr && *dir != '\0') {
        inst.fmuDirs.emplace_back(dir);
    }
    if (std::string(HSU_COSIM_FMU_DIR).size() > 0) {
        inst.fmuDirs.emplace_back(HSU_COSIM_FMU_DIR);
    }
    const char* python = std::getenv("HSU_PYTHON");
    inst.python = (python != nullptr && *python != '\0') ? python : HSU_COSIM_PYTHON;
    const char* script = std::getenv("HSU_PLOT_SCRIPT");
    if (script != nullptr && *script != '\0') {
        inst.plotScript = script;
    } else if (!exeDir.empty() && fs::is_regular_file(exeDir / "ride_sweep.py", ec)) {
        inst.plotScript = exeDir / "ride_sweep.py";
    } else {
        inst.plotScript = HSU_COSIM_PLOT_SCRIPT;
    }
    return inst;
}

namespace {

// Ctrl-C / SIGTERM: the only process-wide state of the master. The handler only sets the flag
// (and restores the default action, so a second Ctrl-C kills at once); runs poll it between
// steps and unwind, so the private temporary folders are removed.
std::atomic<bool>& interruptFlag() {
    static std::atomic<bool> flag{false};
    return flag;
}

extern "C" void onInterrupt(int signal) {
    interruptFlag().store(true);
    std::signal(signal, SIG_DFL);
}

class InterruptGuard {
  public:
    InterruptGuard() {
        interruptFlag().store(false);
        oldInt_ = std::signal(SIGINT, onInterrupt);
        oldTerm_ = std::signal(SIGTERM, onInterrupt);
    }
    ~InterruptGuard() {
        std::signal(SIGINT, oldInt_);
        std::signal(SIGTERM, oldTerm_);
    }
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;
    bool interrupted() const { return interruptFlag().load(); }

  private:
    void (*oldInt_)(int) = SIG_DFL;
    void (*oldTerm_)(int) = SIG_DFL;
};

// Runs a program with arguments (no shell), waits, returns its exit status.
int spawnAndWait(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const auto& a : argv) {
        args.push_back(const_cast<char*>(a.c_str()));
    }
    args.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ);
    if (rc != 0) {
        throw Error(fmt::format("cannot start '{}': {}", argv[0], std::strerror(rc)));
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) {
            throw Error(fmt::format("waiting for '{}' failed: {}", argv[0], std::strerror(errno)));
        }
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string duration(double s) {
    if (!std::isfinite(s) || s < 0) {
        return "--:--";
    }
    const long total = std::lround(s);
    return total >= 3600 ? fmt::format("{}:{:02}:{:02}", total / 3600, total / 60 % 60, total % 60)
                         : fmt::format("{:02}:{:02}", total / 60, total % 60);
}

struct CommonOptions {
    double step_s = 1e-3;
    std::optional<double> stopTime_s;
    std::vector<std::string> sets;
    std::string coupling = "jacobi";
    std::vector<std::string> order;
    bool noExtrapolation = false;
    bool noEquilibrium = false;
    bool verbose = false;
    std::vector<std::string> fmuDirs;

    void add(CLI::App* app) {
        app->add_option("--step", step_s, "communication step, s (default 0.001)");
        app->add_option("--stop-time", stopTime_s,
                        "stop time, s (default: the hull's sweepDuration, else the system's)");
        app->add_option("--set", sets,
                        "NAME=VALUE start value or parameter; NAME is COMPONENT.VARIABLE, or a "
                        "bare VARIABLE for every component that has it")
            ->take_all();
        app->add_option("--coupling", coupling, "jacobi (default) or gauss-seidel")
            ->check(CLI::IsMember({"jacobi", "gauss-seidel"}));
        app->add_option("--order", order,
                        "Gauss-Seidel order, comma-separated component names (default: .ssd order)")
            ->delimiter(',');
        app->add_flag("--no-extrapolation", noExtrapolation,
                      "hold inputs constant over a step (no fmi2SetRealInputDerivatives)");
        app->add_flag("--no-equilibrium", noEquilibrium,
                      "skip the static-equilibrium initialisation of the vehicle");
        app->add_flag("--verbose", verbose, "print every FMU log message (also OK status)");
        app->add_option("--fmu-dir", fmuDirs, "folder to look for component sources in");
    }

    RunSettings settings(std::size_t stepThreads) const {
        RunSettings s;
        s.algorithm.step_s = step_s;
        s.algorithm.coupling =
            coupling == "gauss-seidel" ? Coupling::gaussSeidel : Coupling::jacobi;
        s.algorithm.order = order;
        s.algorithm.extrapolateInputs = !noExtrapolation;
        s.algorithm.threads = stepThreads;
        s.stopTime_s = stopTime_s;
        s.staticEquilibrium = !noEquilibrium;
        s.algorithm.cancel = &interruptFlag();
        s.validate();
        return s;
    }
};

// Expands --set arguments: COMPONENT.VARIABLE=VALUE as is, VARIABLE=VALUE to every component
// that has the variable (a single FMU's component by default).
std::vector<Assignment> expandSets(const SystemStructure& structure, FmuCache& cache,
                                   const std::vector<std::string>& sets) {
    std::vector<Assignment> out;
    for (const auto& text : sets) {
        const auto eq = text.find('=');
        const std::string name = eq == std::string::npos ? text : text.substr(0, eq);
        const auto dot = name.find('.');
        if (dot != std::string::npos && structure.find(name.substr(0, dot)) != nullptr) {
            out.push_back(parseAssignment(text));
            continue;
        }
        bool any = false;
        for (const auto& c : structure.components) {
            const auto fmu = cache.get(c.resolvedSource);
            if (fmu->description().find(name) != nullptr) {
                out.push_back(parseAssignment(text, c.name));
                any = true;
            }
        }
        if (!any) {
            throw Error(fmt::format("--set {}: no component has a variable '{}'", text, name));
        }
    }
    return out;
}

void writeFmusJson(JsonWriter& j, const SystemStructure& s, FmuCache& cache) {
    j.key("components").beginArray();
    for (const auto& c : s.components) {
        const auto fmu = cache.get(c.resolvedSource);
        j.beginObject();
        j.key("name").value(c.name);
        j.key("fmu").value(c.resolvedSource.string());
        j.key("guid").value(fmu->description().guid);
        j.key("model_identifier").value(fmu->description().coSimulation.modelIdentifier);
        j.key("parameters").beginObject();
        for (const auto& p : c.parameters) {
            j.key(p.name).value(p.value);
        }
        j.endObject();
        j.endObject();
    }
    j.endArray();
}

void writeAlgorithmJson(JsonWriter& j, const RunSettings& s) {
    j.key("step_s").value(s.algorithm.step_s);
    j.key("coupling").value(s.algorithm.coupling == Coupling::jacobi ? "jacobi" : "gauss-seidel");
    j.key("extrapolate_inputs").value(s.algorithm.extrapolateInputs);
    j.key("static_equilibrium").value(s.staticEquilibrium);
}

void writeAssignmentsJson(JsonWriter& j, const std::vector<Assignment>& a) {
    j.key("set").beginArray();
    for (const auto& x : a) {
        j.beginObject();
        j.key("component").value(x.component);
        j.key("variable").value(x.variable);
        j.key("value").value(x.value);
        j.endObject();
    }
    j.endArray();
}

std::vector<fs::path> searchDirs(const Installation& inst, const CommonOptions& o) {
    std::vector<fs::path> dirs(o.fmuDirs.begin(), o.fmuDirs.end());
    dirs.insert(dirs.end(), inst.fmuDirs.begin(), inst.fmuDirs.end());
    return dirs;
}

// ---- info ----

int commandInfo(const std::string& file, std::FILE* out) {
    const auto fmu = Fmu::load(file);
    const auto& md = fmu->description();
    const auto& cs = md.coSimulation;
    auto flag = [](bool b) { return b ? "true" : "false"; };
    std::string text;
    text += fmt::format("File:             {}\n", fs::absolute(file).string());
    text += fmt::format("FMI version:      {}\n", md.fmiVersion);
    text += fmt::format("Model name:       {}\n", md.modelName);
    text += fmt::format("GUID:             {}\n", md.guid);
    text += fmt::format("Model identifier: {} (Co-Simulation)\n", cs.modelIdentifier);
    if (!md.generationTool.empty()) {
        text += fmt::format("Generation tool:  {}\n", md.generationTool);
    }
    if (!md.description.empty()) {
        text += fmt::format("Description:      {}\n", md.description);
    }
    text += "Capabilities:\n";
    text +=
        fmt::format("  needsExecutionTool                     {}\n", flag(cs.needsExecutionTool));
    text += fmt::format("  canHandleVariableCommunicationStepSize {}\n",
                        flag(cs.canHandleVariableCommunicationStepSize));
    text +=
        fmt::format("  canInterpolateInputs                   {}\n", flag(cs.canInterpolateInputs));
    text +=
        fmt::format("  maxOutputDerivativeOrder               {}\n", cs.maxOutputDerivativeOrder);
    text += fmt::format("  canRunAsynchronuously                  {}\n",
                        flag(cs.canRunAsynchronuously));
    text += fmt::format("  canBeInstantiatedOnlyOncePerProcess    {}\n",
                        flag(cs.canBeInstantiatedOnlyOncePerProcess));
    text += fmt::format("  canNotUseMemoryManagementFunctions     {}\n",
                        flag(cs.canNotUseMemoryManagementFunctions));
    text +=
        fmt::format("  canGetAndSetFMUstate                   {}\n", flag(cs.canGetAndSetFMUstate));
    text +=
        fmt::format("  canSerializeFMUstate                   {}\n", flag(cs.canSerializeFMUstate));
    text += fmt::format("  providesDirectionalDerivative          {}\n",
                        flag(cs.providesDirectionalDerivative));
    const auto& de = md.defaultExperiment;
    if (de.startTime || de.stopTime || de.stepSize || de.tolerance) {
        text += "Default experiment:";
        if (de.startTime)
            text += fmt::format(" start {} s", *de.startTime);
        if (de.stopTime)
            text += fmt::format(", stop {} s", *de.stopTime);
        if (de.stepSize)
            text += fmt::format(", step {} s", *de.stepSize);
        if (de.tolerance)
            text += fmt::format(", tolerance {}", *de.tolerance);
        text += "\n";
    }
    text += fmt::format("Variables ({}):\n", md.variables.size());
    std::size_t width = 4;
    for (const auto& v : md.variables) {
        width = std::max(width, v.name.size());
    }
    text += fmt::format("  {:<{}}  {:>6}  {:<11}  {:<19}  {:<11}  {:<12}  {}\n", "name", width,
                        "vr", "type", "causality", "variability", "unit", "start");
    for (const auto& v : md.variables) {
        std::string unit = v.unit;
        if (!v.displayUnit.empty() && v.displayUnit != v.unit) {
            unit += " (" + v.displayUnit + ")";
        }
        text += fmt::format("  {:<{}}  {:>6}  {:<11}  {:<19}  {:<11}  {:<12}  {}\n", v.name, width,
                            v.valueReference, toString(v.type), toString(v.causality),
                            toString(v.variability), unit, v.start.value_or(""));
    }
    std::fputs(text.c_str(), out);
    return 0;
}

// ---- simulate ----

int commandSimulate(const std::optional<std::string>& systemFile, const CommonOptions& o,
                    const std::string& outFile, double outputInterval_s,
                    const std::vector<std::string>& variables, std::size_t stepThreads,
                    std::FILE* out, std::FILE* err) {
    const Installation inst = Installation::detect();
    const fs::path file = systemFile ? fs::path(*systemFile) : inst.rideSsd;
    const LoadedSystem loaded = loadSystem(file, searchDirs(inst, o));
    FmuCache cache;
    auto sink = std::make_shared<LogSink>(err, o.verbose ? fmi2OK : fmi2Warning);
    const RunSettings settings = o.settings(stepThreads);
    const auto assignments = expandSets(loaded.structure, cache, o.sets);

    Runner runner(loaded.structure, cache, sink);
    const Ticks interval = std::max<Ticks>(toTicks(outputInterval_s, "--output-interval"),
                                           toTicks(settings.algorithm.step_s, "--step"));
    std::unique_ptr<CsvRecorder> recorder;
    const auto started = Clock::now();
    RunMetrics m = runner.run(assignments, settings, [&](Ticks t, System& s) {
        if (!recorder) {
            auto columns =
                variables.empty() ? CsvRecorder::allOutputs(s) : CsvRecorder::byName(s, variables);
            recorder = std::make_unique<CsvRecorder>(s, std::move(columns), interval);
        }
        recorder->sample(t);
    });
    const double wall = std::chrono::duration<double>(Clock::now() - started).count();
    writeTextFile(outFile, recorder ? recorder->text() : std::string());

    fs::path meta = fs::path(outFile).replace_extension(".json");
    JsonWriter j;
    j.beginObject();
    j.key("command").value("simulate");
    j.key("system").value(fs::absolute(file).string());
    writeFmusJson(j, loaded.structure, cache);
    writeAssignmentsJson(j, assignments);
    writeAlgorithmJson(j, settings);
    j.key("start_time_s").value(loaded.structure.startTime.value_or(0.0));
    j.key("stop_time_s").value(m.stopTime_s);
    j.key("output_interval_s").value(toSeconds(interval));
    j.key("wall_time_s").value(wall);
    j.key("static_wheel_travel_m").value(m.staticWheelTravel_m);
    j.key("weighted_rms_m_s2").value(m.wkRms_m_s2);
    j.key("vdv_m_s1_75").value(m.vdv_m_s1_75);
    j.key("max_abs_accel_m_s2").value(m.maxAbsAccel_m_s2);
    j.key("stop_contacts").value(m.stopContacts);
    j.key("liftoff_fraction").value(m.liftoffFraction);
    j.key("cavitation_fraction").value(m.cavitationFraction);
    j.key("csv").value(fs::absolute(outFile).string());
    j.endObject();
    writeTextFile(meta, j.str());

    std::fputs(
        fmt::format("simulated {} s in {:.2f} s wall time ({} step {} s, {})\n", m.stopTime_s, wall,
                    settings.algorithm.coupling == Coupling::jacobi ? "Jacobi" : "Gauss-Seidel",
                    settings.algorithm.step_s,
                    settings.algorithm.extrapolateInputs ? "input extrapolation" : "inputs held")
            .c_str(),
        out);
    if (std::isfinite(m.wkRms_m_s2)) {
        std::fputs(fmt::format("weighted rms at the driver: {:.4f} m/s^2\n", m.wkRms_m_s2).c_str(),
                   out);
    }
    std::fputs(fmt::format("time series: {}\nmetadata:    {}\n", outFile, meta.string()).c_str(),
               out);
    return 0;
}

// ---- sweep ----

int commandSweep(const std::optional<std::string>& systemFile, const CommonOptions& o,
                 const std::string& orificeList, const std::string& velocityList,
                 std::size_t threads, const std::string& outDir, bool noPlot, std::FILE* out,
                 std::FILE* err) {
    const Installation inst = Installation::detect();
    const fs::path file = systemFile ? fs::path(*systemFile) : inst.rideSsd;
    const LoadedSystem loaded = loadSystem(file, searchDirs(inst, o));
    FmuCache cache;
    auto sink = std::make_shared<LogSink>(err, o.verbose ? fmi2OK : fmi2Warning);
    const RunSettings settings = o.settings(1);
    const auto common = expandSets(loaded.structure, cache, o.sets);
    const auto orifices = parseList(orificeList, "--orifice-mm");
    const auto velocities = parseList(velocityList, "--ground-velocity");

    // Which components take the two sweep variables.
    std::vector<std::string> orificeComponents, velocityComponents;
    for (const auto& c : loaded.structure.components) {
        const auto& md = cache.get(c.resolvedSource)->description();
        if (md.find("preOrificeDiameter") != nullptr) {
            orificeComponents.push_back(c.name);
        }
        if (md.find("groundVelocityAmplitude") != nullptr) {
            velocityComponents.push_back(c.name);
        }
    }
    if (orificeComponents.empty() || velocityComponents.empty()) {
        throw Error(
            fmt::format("{}: a sweep needs components with preOrificeDiameter and "
                        "groundVelocityAmplitude",
                        file.string()));
    }
    std::vector<RidePoint> points;
    std::vector<std::vector<Assignment>> assignments;
    for (const double v : velocities) {
        for (const double d : orifices) {
            points.push_back({d, v});
            std::vector<Assignment> a = common;
            for (const auto& c : orificeComponents) {
                a.push_back({c, "preOrificeDiameter", fmt::format("{}", d * 1e-3)});
            }
            for (const auto& c : velocityComponents) {
                a.push_back({c, "groundVelocityAmplitude", fmt::format("{}", v)});
            }
            assignments.push_back(std::move(a));
        }
    }
    if (threads == 0) {
        threads = std::max(1u, std::thread::hardware_concurrency());
    }
    const bool tty = isatty(fileno(err)) != 0;
    const auto started = Clock::now();
    auto progress = [&](std::size_t done, std::size_t total, std::size_t index,
                        const SweepOutcome& outcome) {
        const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
        const double eta = elapsed / static_cast<double>(done) * static_cast<double>(total - done);
        const auto& p = points[index];
        if (tty) {
            const int width = 30;
            const int filled = static_cast<int>(width * done / total);
            std::fputs(fmt::format("\r[{}{}] {}/{} {:3}%  elapsed {}  ETA {} ",
                                   std::string(static_cast<std::size_t>(filled), '#'),
                                   std::string(static_cast<std::size_t>(width - filled), '.'), done,
                                   total, 100 * done / total, duration(elapsed),
                                   done == total ? duration(0) : duration(eta))
                           .c_str(),
                       err);
            if (done == total) {
                std::fputs("\n", err);
            }
        } else {
            std::fputs(
                fmt::format("point {}/{}: pre-orifice {} mm, ground velocity {} m/s: {} "
                            "(elapsed {}, ETA {})\n",
                            done, total, p.preOrifice_mm, p.groundVelocity_m_s,
                            outcome.ok ? fmt::format("rms {:.4f} m/s^2", outcome.metrics.wkRms_m_s2)
                                       : "failed: " + outcome.error,
                            duration(elapsed), duration(eta))
                    .c_str(),
                err);
        }
        std::fflush(err);
    };
    const auto outcomes =
        runSweep(loaded.structure, cache, sink, settings, assignments, threads, progress);
    const double wall = std::chrono::duration<double>(Clock::now() - started).count();
    const bool interrupted = interruptFlag().load();

    const fs::path dir(outDir);
    const auto optima = sweepOptima(points, outcomes);
    writeTextFile(dir / "sweep.csv", sweepCsv(points, outcomes));
    writeTextFile(dir / "optima.json", optimaJson(optima));
    JsonWriter j;
    j.beginObject();
    j.key("command").value("sweep");
    j.key("system").value(fs::absolute(file).string());
    writeFmusJson(j, loaded.structure, cache);
    writeAssignmentsJson(j, common);
    writeAlgorithmJson(j, settings);
    j.key("threads").value(threads);
    j.key("points").value(points.size());
    j.key("wall_time_s").value(wall);
    j.endObject();
    writeTextFile(dir / "sweep.json", j.str());

    std::fputs(sweepTable(points, outcomes, optima).c_str(), out);
    std::fputs(fmt::format("{} points on {} thread(s) in {:.1f} s wall time\n", points.size(),
                           threads, wall)
                   .c_str(),
               out);
    std::fputs(fmt::format("table:  {}\noptima: {}\n", (dir / "sweep.csv").string(),
                           (dir / "optima.json").string())
                   .c_str(),
               out);
    if (interrupted) {
        std::fputs("hsu-cosim: interrupted: the files hold the points finished so far\n", err);
        return 130;
    }
    int rc = 0;
    if (!noPlot) {
        const fs::path png = dir / "ride-sweep.png";
        std::error_code ec;
        if (inst.python.find('/') != std::string::npos && !fs::exists(inst.python, ec)) {
            throw Error(
                fmt::format("cannot draw {}: Python '{}' not found (run tools/setup.sh "
                            "BUILD_DIR, or set HSU_PYTHON)",
                            png.string(), inst.python));
        }
        if (!fs::is_regular_file(inst.plotScript, ec)) {
            throw Error(
                fmt::format("cannot draw {}: plot script '{}' not found (set "
                            "HSU_PLOT_SCRIPT)",
                            png.string(), inst.plotScript.string()));
        }
        const int status = spawnAndWait({inst.python, inst.plotScript.string(), "--csv",
                                         (dir / "sweep.csv").string(), "--optima",
                                         (dir / "optima.json").string(), "--out", png.string()});
        if (status != 0) {
            throw Error(fmt::format("cannot draw {}: {} {} exited with status {}", png.string(),
                                    inst.python, inst.plotScript.string(), status));
        }
        std::fputs(fmt::format("figure: {}\n", png.string()).c_str(), out);
    }
    std::size_t failed = 0;
    std::string first;
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
        if (!outcomes[i].ok) {
            if (failed++ == 0) {
                first = fmt::format("pre-orifice {} mm, ground velocity {} m/s: {}",
                                    points[i].preOrifice_mm, points[i].groundVelocity_m_s,
                                    outcomes[i].error);
            }
        }
    }
    if (failed > 0) {
        std::fputs(fmt::format("hsu-cosim: {} of {} points failed; first: {}\n", failed,
                               outcomes.size(), first)
                       .c_str(),
                   err);
        rc = 2;
    }
    return rc;
}

}  // namespace

int runCli(int argc, char** argv, std::FILE* out, std::FILE* err) {
    CLI::App app{"hsu-cosim: co-simulation master for the HSU and hull FMUs (FMI 2.0 CS, SSP 1.0)"};
    app.require_subcommand(1);

    std::string infoFile;
    auto* info =
        app.add_subcommand("info", "FMI version, GUID, identifier, capabilities, variables");
    info->add_option("file", infoFile, "FMU file")->required();

    CommonOptions simOptions;
    std::optional<std::string> simSystem;
    std::string simOut = "out/simulate.csv";
    double outputInterval = 0.01;
    std::vector<std::string> simVariables;
    std::size_t stepThreads = 1;
    auto* simulate = app.add_subcommand(
        "simulate", "run a system (.ssd/.ssp; default: the built-in vehicle) or a single FMU");
    simulate->add_option("system", simSystem, "SYSTEM.ssd, SYSTEM.ssp or FILE.fmu");
    simulate->add_option("--out", simOut, "CSV time series (metadata: same name, .json)");
    simulate->add_option("--output-interval", outputInterval, "s between CSV rows (default 0.01)");
    simulate->add_option("--var", simVariables,
                         "COMPONENT.VARIABLE to record (repeatable; default: every output)");
    simulate->add_option("--step-threads", stepThreads,
                         "threads for the parallel fmi2DoStep calls of Jacobi (default 1)");
    simOptions.add(simulate);

    CommonOptions sweepOptions;
    std::optional<std::string> sweepSystem;
    std::string orifices = "1:8:0.5";
    std::string velocities = "0.2,0.3,0.4,0.5";
    std::size_t threads = 0;
    std::string sweepOut = "out/sweep";
    bool noPlot = false;
    auto* sweep =
        app.add_subcommand("sweep", "the ride sweep: orifice x ground velocity (Fig. 15)");
    sweep->add_option("system", sweepSystem, "SYSTEM.ssd or .ssp (default: the built-in vehicle)");
    sweep->add_option("--orifice-mm", orifices, "pre-orifice diameters, mm (default 1:8:0.5)");
    sweep->add_option("--ground-velocity", velocities,
                      "ground velocity amplitudes, m/s (default 0.2,0.3,0.4,0.5)");
    sweep->add_option("--threads", threads, "points in parallel (default: all cores)");
    sweep->add_option("--out", sweepOut, "output folder (default out/sweep)");
    sweep->add_flag("--no-plot", noPlot, "do not draw ride-sweep.png");
    sweepOptions.add(sweep);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) {
            std::fputs(app.help().c_str(), out);
            return 0;
        }
        std::fputs(fmt::format("hsu-cosim: error: {}\n", e.what()).c_str(), err);
        return 64;
    }
    try {
        const InterruptGuard guard;
        if (*info) {
            return commandInfo(infoFile, out);
        }
        if (*simulate) {
            return commandSimulate(simSystem, simOptions, simOut, outputInterval, simVariables,
                                   stepThreads, out, err);
        }
        if (*sweep) {
            return commandSweep(sweepSystem, sweepOptions, orifices, velocities, threads, sweepOut,
                                noPlot, out, err);
        }
    } catch (const std::exception& e) {
        std::string line = e.what();
        for (char& c : line) {
            if (c == '\n') {
                c = ' ';
            }
        }
        std::fputs(fmt::format("hsu-cosim: error: {}\n", line).c_str(), err);
        return 1;
    }
    return 0;
}

}  // namespace cosim
