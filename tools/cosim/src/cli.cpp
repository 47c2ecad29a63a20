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

#include "cosim/engine.hpp"
#include "cosim/error.hpp"
#include "cosim/fmu.hpp"
#include "cosim/report.hpp"
#include "cosim/run.hpp"
#include "cosim/study.hpp"
#include "cosim/system.hpp"
#include "cosim/xml.hpp"

#ifndef HSU_COSIM_RIDE_SSD
#define HSU_COSIM_RIDE_SSD ""
#endif
#ifndef HSU_COSIM_DEFAULT_STUDY
#define HSU_COSIM_DEFAULT_STUDY ""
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
        values = linearRange(start, stop, step, fmt::format("{}: '{}'", what, text));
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
    if (!exeDir.empty() && fs::is_regular_file(exeDir / "ride_sweep.toml", ec)) {
        inst.defaultStudy = exeDir / "ride_sweep.toml";
    } else {
        inst.defaultStudy = HSU_COSIM_DEFAULT_STUDY;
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

// ---- sweep and study: one engine ----

struct StudyRunOptions {
    std::size_t threads = 0;  ///< per rank; 0: all cores (1 per rank under MPI)
    std::string outDir;
    bool noPlot = false;
    bool resume = false;
    double pointTimeout_s = 0.0;
    std::string command;  ///< "sweep" or "study"
};

std::string compactList(const std::vector<std::size_t>& v) {
    std::string out;
    for (std::size_t i = 0; i < v.size(); ++i) {
        std::size_t j = i;
        while (j + 1 < v.size() && v[j + 1] == v[j] + 1) {
            ++j;
        }
        out += (out.empty() ? "" : ",") +
               (j > i ? fmt::format("{}-{}", v[i], v[j]) : fmt::format("{}", v[i]));
        i = j;
    }
    return out;
}

// Runs a bound study: the points on this rank's threads (and the other ranks under MPI), the
// journal, then (rank 0) sweep.csv, optima.json, sweep.json, the table and the figure.
int runStudy(const Installation& inst, const fs::path& systemFile, const LoadedSystem& loaded,
             FmuCache& cache, const Study& study, const std::vector<Assignment>& common,
             const RunSettings& settings, StudyRunOptions ro, Cluster* cluster, std::FILE* out,
             std::FILE* err, const std::shared_ptr<LogSink>& sink) {
    const bool root = cluster == nullptr || cluster->rank() == 0;
    const int ranks = cluster != nullptr ? cluster->size() : 1;
    const auto points = studyPoints(study, common);

    // Column header and the fingerprint of what the rows depend on (not threads or ranks).
    std::vector<std::string> columns;
    for (const auto& p : study.parameters) {
        columns.push_back(p.column);
    }
    for (const auto& m : study.metrics) {
        columns.push_back(m.name);
    }
    columns.push_back("status");
    Journal::Fingerprint fp;
    fp.emplace_back("system", fs::absolute(systemFile).string());
    for (const auto& c : loaded.structure.components) {
        fp.emplace_back("fmu " + c.name, cache.get(c.resolvedSource)->description().guid);
    }
    fp.emplace_back("step_s", number(settings.algorithm.step_s));
    fp.emplace_back("coupling",
                    settings.algorithm.coupling == Coupling::jacobi ? "jacobi" : "gauss-seidel");
    fp.emplace_back("order", fmt::format("{}", fmt::join(settings.algorithm.order, ",")));
    fp.emplace_back("extrapolate_inputs", settings.algorithm.extrapolateInputs ? "yes" : "no");
    fp.emplace_back("static_equilibrium", settings.staticEquilibrium ? "yes" : "no");
    fp.emplace_back("stop_time_s",
                    settings.stopTime_s ? number(*settings.stopTime_s) : std::string("default"));
    fp.emplace_back("columns", fmt::format("{}", fmt::join(columns, ",")));
    fp.emplace_back("points", fmt::format("{}", points.size()));
    for (std::size_t i = 0; i < points.size(); ++i) {
        std::string a;
        for (const auto& x : points[i].assignments) {
            a += fmt::format("{}{}.{}={}", a.empty() ? "" : ";", x.component, x.variable, x.value);
        }
        fp.emplace_back(fmt::format("point {}", i), a);
    }

    PointPlan plan;
    plan.structure = &loaded.structure;
    plan.cache = &cache;
    plan.sink = sink;
    plan.settings = settings;
    for (const auto& p : points) {
        plan.points.push_back(p.assignments);
    }
    plan.metrics = study.metrics;
    plan.fingerprint = Journal::text(fp);

    if (ro.threads == 0) {
        ro.threads = cluster != nullptr ? 1 : std::max(1u, std::thread::hardware_concurrency());
    }
    ExecOptions eo;
    eo.threads = std::min<std::size_t>(ro.threads, std::max<std::size_t>(1, points.size()));
    eo.pointTimeout_s = ro.pointTimeout_s;
    if (!root) {
        executePoints(plan, eo, {}, cluster, {}, {});
        return 0;
    }

    // Ride-sweep shape: the table, optima.json and the figure of Fig. 15.
    std::optional<std::size_t> orificeCol, velocityCol, rmsCol;
    for (std::size_t i = 0; i < study.parameters.size(); ++i) {
        if (study.parameters[i].column == "pre_orifice_mm") {
            orificeCol = i;
        }
        if (study.parameters[i].column == "ground_velocity_m_s") {
            velocityCol = i;
        }
    }
    for (std::size_t i = 0; i < study.metrics.size(); ++i) {
        if (study.metrics[i].name == "wk_rms_m_s2") {
            rmsCol = i;
        }
    }
    const bool ride = orificeCol && velocityCol && rmsCol && study.parameters.size() == 2;
    auto label = [&](std::size_t i) {
        if (ride) {
            return fmt::format("pre-orifice {} mm, ground velocity {} m/s",
                               points[i].values[*orificeCol], points[i].values[*velocityCol]);
        }
        std::string s = fmt::format("point {} (", i);
        for (std::size_t k = 0; k < study.parameters.size(); ++k) {
            s += fmt::format("{}{} = {}", k ? ", " : "", study.parameters[k].column,
                             number(points[i].values[k]));
        }
        return s + ")";
    };

    const fs::path dir(ro.outDir);
    std::error_code ec;
    fs::create_directories(dir, ec);
    Journal journal(dir / "journal.tsv", fp, ro.resume, points.size());
    std::vector<std::optional<PointResult>> results(points.size());
    std::vector<bool> done(points.size(), false);
    for (const auto& [i, r] : journal.previous()) {
        results[i] = r;
        done[i] = true;
    }
    const std::size_t resumed = journal.previous().size();
    const std::size_t toRun = points.size() - resumed;
    if (ro.resume) {
        std::fputs(fmt::format("resume: {} of {} points already in {}, {} to run\n", resumed,
                               points.size(), (dir / "journal.tsv").string(), toRun)
                       .c_str(),
                   err);
    }

    const bool tty = isatty(fileno(err)) != 0;
    const auto started = Clock::now();
    std::size_t finished = 0;
    auto onResult = [&](const PointResult& r) {
        journal.append(r);
        results[r.index] = r;
        ++finished;
        const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
        const double eta =
            elapsed / static_cast<double>(finished) * static_cast<double>(toRun - finished);
        if (tty) {
            const int width = 30;
            const int filled = static_cast<int>(width * finished / toRun);
            std::fputs(fmt::format("\r[{}{}] {}/{} {:3}%  elapsed {}  ETA {} ",
                                   std::string(static_cast<std::size_t>(filled), '#'),
                                   std::string(static_cast<std::size_t>(width - filled), '.'),
                                   finished, toRun, 100 * finished / toRun, duration(elapsed),
                                   finished == toRun ? duration(0) : duration(eta))
                           .c_str(),
                       err);
            if (finished == toRun) {
                std::fputs("\n", err);
            }
        } else {
            std::string what = "failed: " + r.error;
            if (r.state == PointResult::State::ok) {
                what = rmsCol ? fmt::format("rms {:.4f} m/s^2",
                                            std::strtod(r.cells[*rmsCol].c_str(), nullptr))
                              : "ok";
            }
            std::fputs(fmt::format("point {}/{}: {}: {} (elapsed {}, ETA {})\n", finished, toRun,
                                   label(r.index), what, duration(elapsed), duration(eta))
                           .c_str(),
                       err);
        }
        std::fflush(err);
    };
    auto onNote = [&](const std::string& note) {
        std::fputs(fmt::format("{}hsu-cosim: {}\n", tty ? "\n" : "", note).c_str(), err);
        std::fflush(err);
    };
    if (toRun > 0) {
        executePoints(plan, eo, done, cluster, onResult, onNote);
    }
    const double wall = std::chrono::duration<double>(Clock::now() - started).count();

    // sweep.csv: every finished point in point order (all of them unless interrupted).
    std::vector<std::size_t> notRun;
    std::string csv = fmt::format("{}\n", fmt::join(columns, ","));
    std::vector<RidePoint> ridePoints;
    std::vector<SweepOutcome> outcomes;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (!results[i]) {
            notRun.push_back(i);
            continue;
        }
        const auto& r = *results[i];
        for (const double v : points[i].values) {
            csv += number(v) + ",";
        }
        if (r.state == PointResult::State::ok && r.cells.size() == study.metrics.size()) {
            for (const auto& c : r.cells) {
                csv += c + ",";
            }
            csv += "ok\n";
        } else {
            csv += std::string(study.metrics.size(), ',') + csvField("failed: " + r.error) + "\n";
        }
        if (ride) {
            ridePoints.push_back({points[i].values[*orificeCol], points[i].values[*velocityCol]});
            SweepOutcome o;
            o.ok = r.state == PointResult::State::ok;
            o.error = r.error;
            if (o.ok) {
                o.metrics.wkRms_m_s2 = std::strtod(r.cells[*rmsCol].c_str(), nullptr);
            }
            outcomes.push_back(std::move(o));
        }
    }
    writeTextFile(dir / "sweep.csv", csv);
    std::vector<VelocityOptimum> optima;
    if (ride) {
        optima = sweepOptima(ridePoints, outcomes);
        writeTextFile(dir / "optima.json", optimaJson(optima));
    }
    JsonWriter j;
    j.beginObject();
    j.key("command").value(ro.command);
    if (!study.file.empty()) {
        j.key("study").value(fs::absolute(study.file).string());
    }
    j.key("system").value(fs::absolute(systemFile).string());
    writeFmusJson(j, loaded.structure, cache);
    writeAssignmentsJson(j, common);
    writeAlgorithmJson(j, settings);
    j.key("threads").value(eo.threads);
    j.key("ranks").value(ranks);
    j.key("point_timeout_s").value(ro.pointTimeout_s);
    j.key("points").value(points.size());
    j.key("resumed_points").value(resumed);
    j.key("not_run").beginArray();
    for (const std::size_t i : notRun) {
        j.value(i);
    }
    j.endArray();
    j.key("wall_time_s").value(wall);
    j.endObject();
    writeTextFile(dir / "sweep.json", j.str());

    if (ride) {
        std::fputs(sweepTable(ridePoints, outcomes, optima).c_str(), out);
    }
    std::fputs(fmt::format("{} points ({} run now) on {} rank(s) x {} thread(s) in {:.1f} s wall "
                           "time\n",
                           points.size(), finished, ranks, eo.threads, wall)
                   .c_str(),
               out);
    std::fputs(fmt::format("table:  {}\n", (dir / "sweep.csv").string()).c_str(), out);
    if (ride) {
        std::fputs(fmt::format("optima: {}\n", (dir / "optima.json").string()).c_str(), out);
    }
    if (!notRun.empty()) {
        std::fputs(fmt::format("hsu-cosim: interrupted: {} of {} points did not run (points {}); "
                               "sweep.csv holds the {} finished; run the same command with "
                               "--resume to do the rest\n",
                               notRun.size(), points.size(), compactList(notRun),
                               points.size() - notRun.size())
                       .c_str(),
                   err);
        return 130;
    }
    int rc = 0;
    if (ride && !ro.noPlot) {
        const fs::path png = dir / "ride-sweep.png";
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
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (results[i]->state != PointResult::State::ok) {
            if (failed++ == 0) {
                first = fmt::format("{}: {}", label(i), results[i]->error);
            }
        }
    }
    if (failed > 0) {
        std::fputs(fmt::format("hsu-cosim: {} of {} points failed; first: {}\n", failed,
                               points.size(), first)
                       .c_str(),
                   err);
        rc = 2;
    }
    return rc;
}

// The components that have a variable (for the sweep's two quantities).
int commandSweep(const std::optional<std::string>& systemFile, const CommonOptions& o,
                 const std::string& orificeList, const std::string& velocityList,
                 const StudyRunOptions& ro, Cluster* cluster, std::FILE* out, std::FILE* err) {
    const Installation inst = Installation::detect();
    const fs::path file = systemFile ? fs::path(*systemFile) : inst.rideSsd;
    const LoadedSystem loaded = loadSystem(file, searchDirs(inst, o));
    FmuCache cache;
    auto sink = std::make_shared<LogSink>(err, o.verbose ? fmi2OK : fmi2Warning);
    const RunSettings settings = o.settings(1);
    const auto common = expandSets(loaded.structure, cache, o.sets);

    Study study;
    study.name = "sweep";
    StudyParameter orifice;
    orifice.variable = "preOrificeDiameter";
    orifice.column = "pre_orifice_mm";
    orifice.scale = 1e-3;
    orifice.values = parseList(orificeList, "--orifice-mm");
    StudyParameter velocity;
    velocity.variable = "groundVelocityAmplitude";
    velocity.column = "ground_velocity_m_s";
    velocity.values = parseList(velocityList, "--ground-velocity");
    for (const auto& c : loaded.structure.components) {
        const auto& md = cache.get(c.resolvedSource)->description();
        if (md.find("preOrificeDiameter") != nullptr) {
            orifice.components.push_back(c.name);
        }
        if (md.find("groundVelocityAmplitude") != nullptr) {
            velocity.components.push_back(c.name);
        }
    }
    if (orifice.components.empty() || velocity.components.empty()) {
        throw Error(
            fmt::format("{}: a sweep needs components with preOrificeDiameter and "
                        "groundVelocityAmplitude",
                        file.string()));
    }
    study.parameters = {orifice, velocity};
    for (const auto& m : Study::rideMetrics()) {
        study.metrics.push_back({m, 0, std::nullopt});
    }
    return runStudy(inst, file, loaded, cache, study, common, settings, ro, cluster, out, err,
                    sink);
}

int commandStudy(const std::optional<std::string>& studyFile, const CommonOptions& o,
                 const StudyRunOptions& ro, Cluster* cluster, std::FILE* out, std::FILE* err) {
    const Installation inst = Installation::detect();
    const fs::path sfile = studyFile ? fs::path(*studyFile) : inst.defaultStudy;
    Study study = readStudy(sfile);
    const fs::path file = study.system ? *study.system : inst.rideSsd;
    const LoadedSystem loaded = loadSystem(file, searchDirs(inst, o));
    FmuCache cache;
    bindStudy(study, loaded.structure, cache);
    auto sink = std::make_shared<LogSink>(err, o.verbose ? fmi2OK : fmi2Warning);
    CommonOptions oo = o;
    if (!oo.stopTime_s && study.stopTime_s) {
        oo.stopTime_s = study.stopTime_s;
    }
    if (study.step_s && o.step_s == CommonOptions{}.step_s) {
        oo.step_s = *study.step_s;
    }
    const RunSettings settings = oo.settings(1);
    std::vector<std::string> sets;
    for (const auto& s : study.set) {
        sets.push_back(s.name + "=" + s.value);
    }
    sets.insert(sets.end(), o.sets.begin(), o.sets.end());
    const auto common = expandSets(loaded.structure, cache, sets);
    return runStudy(inst, file, loaded, cache, study, common, settings, ro, cluster, out, err,
                    sink);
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
    StudyRunOptions sweepRun;
    sweepRun.command = "sweep";
    sweepRun.outDir = "out/sweep";
    auto* sweep =
        app.add_subcommand("sweep", "the ride sweep: orifice x ground velocity (Fig. 15)");
    sweep->add_option("system", sweepSystem, "SYSTEM.ssd or .ssp (default: the built-in vehicle)");
    sweep->add_option("--orifice-mm", orifices, "pre-orifice diameters, mm (default 1:8:0.5)");
    sweep->add_option("--ground-velocity", velocities,
                      "ground velocity amplitudes, m/s (default 0.2,0.3,0.4,0.5)");
    auto addRunOptions = [](CLI::App* cmd, StudyRunOptions& ro) {
        cmd->add_option("--threads", ro.threads,
                        "points in parallel per process (default: all cores; 1 per rank under "
                        "mpirun)");
        cmd->add_option("--out", ro.outDir, "output folder (default out/" + ro.command + ")");
        cmd->add_flag("--no-plot", ro.noPlot, "do not draw ride-sweep.png");
        cmd->add_flag("--resume", ro.resume,
                      "run only the points missing from OUT/journal.tsv (an interrupted run "
                      "of the same grid and settings)");
        cmd->add_option("--point-timeout", ro.pointTimeout_s,
                        "seconds a point may run before it is failed (default 0: no limit)")
            ->check(CLI::NonNegativeNumber);
    };
    addRunOptions(sweep, sweepRun);
    sweepOptions.add(sweep);

    CommonOptions studyOptions;
    std::optional<std::string> studyFile;
    StudyRunOptions studyRun;
    studyRun.command = "study";
    studyRun.outDir = "out/study";
    auto* study = app.add_subcommand(
        "study",
        "a study file (TOML): parameters over any FMU variable, lists, ranges, Latin "
        "hypercube, metrics");
    study->add_option("file", studyFile,
                      "STUDY.toml (default: the shipped ride_sweep.toml, the paper's grid)");
    addRunOptions(study, studyRun);
    studyOptions.add(study);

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
        if (*sweep || *study) {
            std::unique_ptr<Cluster> cluster = Cluster::fromEnvironment();
            if (cluster == nullptr && !Cluster::available() &&
                (std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr ||
                 std::getenv("PMI_SIZE") != nullptr)) {
                throw Error(
                    "started by mpirun, but this hsu-cosim was built without MPI "
                    "(configure with HSU_WITH_MPI=ON and libopenmpi-dev installed)");
            }
            if (cluster != nullptr && cluster->rank() != 0) {
                // A worker rank: errors go to rank 0 (which reports them), not to the screen.
                try {
                    return *sweep ? commandSweep(sweepSystem, sweepOptions, orifices, velocities,
                                                 sweepRun, cluster.get(), out, err)
                                  : commandStudy(studyFile, studyOptions, studyRun, cluster.get(),
                                                 out, err);
                } catch (const std::exception& e) {
                    // Rank 0 reports it and runs the points elsewhere; its exit code is the
                    // job's (a non-zero one here would make mpirun call the job failed).
                    cluster->send(0, 6, e.what());  // engine's kFail
                    return 0;
                }
            }
            return *sweep
                       ? commandSweep(sweepSystem, sweepOptions, orifices, velocities, sweepRun,
                                      cluster.get(), out, err)
                       : commandStudy(studyFile, studyOptions, studyRun, cluster.get(), out, err);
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
