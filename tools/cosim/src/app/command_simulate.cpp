#include <chrono>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "hsuco/app/common.hpp"
#include "hsuco/app/options.hpp"
#include "hsuco/app/recorder.hpp"
#include "hsuco/import/error.hpp"
#include "hsuco/ride/ride.hpp"
#include "hsuco/study/files.hpp"

namespace hsuco {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {
// FILE.json: the system, its FMUs, the settings and the run's summary.
std::string metadataJson(const fs::path& file, const LoadedSystem& loaded, FmuCache& cache,
                         const std::vector<Assignment>& assignments, const RunSettings& settings,
                         const RunResult& m, double interval_s, double wall,
                         const std::string& outFile, const std::vector<std::string>& unconnected) {
    JsonWriter j;
    j.beginObject();
    j.key("command").value("simulate");
    j.key("system").value(fs::absolute(file).string());
    writeFmusJson(j, loaded.structure, cache);
    writeAssignmentsJson(j, assignments);
    writeUnconnectedJson(j, unconnected);
    writeAlgorithmJson(j, settings);
    j.key("start_time_s").value(loaded.structure.startTime.value_or(0.0));
    j.key("stop_time_s").value(m.stopTime_s);
    j.key("output_interval_s").value(interval_s);
    j.key("wall_time_s").value(wall);
    ride::writeRunSummary(j, m);
    if (settings.tolerance) {
        j.key("tolerance").value(*settings.tolerance);
    }
    if (m.ending) {
        j.key("ended_by").beginObject();
        j.key("instance").value(m.ending->instance);
        j.key("time_s").value(m.ending->time_s);
        j.endObject();
        j.key("note").value(m.note());
    }
    j.key("csv").value(fs::absolute(outFile).string());
    j.endObject();
    return j.str();
}

// The run, recorded; on a failure the rows recorded up to it are written to the CSV file
// before the error goes on.
RunResult recordedRun(Runner& runner, const std::vector<Assignment>& assignments,
                      const RunSettings& settings, std::unique_ptr<CsvRecorder>& recorder,
                      Duration interval, const SimulateOptions& so, std::FILE* err) {
    try {
        return runner.run(assignments, settings, [&](TimePoint t, System& s) {
            if (!recorder) {
                auto columns = so.variables.empty() ? CsvRecorder::allOutputs(s)
                                                    : CsvRecorder::byName(s, so.variables);
                recorder = std::make_unique<CsvRecorder>(s, std::move(columns), interval);
            }
            recorder->sample(t);
        });
    } catch (const Error&) {
        if (recorder) {
            writeTextFile(so.out, recorder->text());
            std::fputs(fmt::format("time series up to the failure: {}\n", so.out).c_str(), err);
        }
        throw;
    }
}
}  // namespace

int commandSimulate(const SimulateOptions& so, const Console& io) {
    const CommonOptions& o = so.common;
    const auto& systemFile = so.system;
    const std::string& outFile = so.out;
    std::FILE* out = io.out;
    std::FILE* err = io.err;
    const Installation inst = Installation::detect();
    const fs::path file = systemFile ? fs::path(*systemFile) : inst.rideSsd;
    const LoadedSystem loaded = loadSystem(file, searchDirs(inst, o));
    FmuCache cache;
    auto sink = std::make_shared<LogSink>(err, o.verbose ? fmi2OK : fmi2Warning);
    const auto assignments = expandSets(loaded.structure, cache, o.sets);
    const auto unconnected = checkUnconnected(loaded, cache, o);
    const fs::path meta = fs::path(outFile).replace_extension(".json");
    // Before the run: the folder writable, neither file a link, FIFO, device or folder.
    requireWritableFolder(fs::absolute(outFile).parent_path(), "--out");
    refuseNonRegularFile(outFile, "--out");
    refuseNonRegularFile(meta, "--out");

    Runner runner(loaded.structure, cache, sink, ride::plugin());
    const RunSettings settings = runner.resolve(o.settings(so.stepThreads));
    const Duration interval = std::max(toDuration(so.outputInterval_s, "--output-interval"),
                                       toDuration(settings.algorithm.step_s, "--step"));
    std::unique_ptr<CsvRecorder> recorder;
    const auto started = Clock::now();
    const RunResult m = recordedRun(runner, assignments, settings, recorder, interval, so, err);
    const double wall = std::chrono::duration<double>(Clock::now() - started).count();
    if (m.ending && recorder && runner.system().size() == 1) {
        recorder->finish(toTimePoint(m.stopTime_s, "end time"));  // its last successful time
    }
    writeTextFile(outFile, recorder ? recorder->text() : std::string());

    writeTextFile(meta, metadataJson(file, loaded, cache, assignments, settings, m,
                                     toSeconds(interval), wall, outFile, unconnected));
    std::fputs(
        fmt::format("simulated {} s in {:.2f} s wall time ({} step {} s, {})\n", m.stopTime_s, wall,
                    toString(settings.algorithm.coupling), settings.algorithm.step_s,
                    settings.algorithm.extrapolateInputs ? "input extrapolation" : "inputs held")
            .c_str(),
        out);
    if (m.ending) {
        std::fputs(
            fmt::format("{} (it asked to end the simulation: fmi2Terminated)\n", m.note()).c_str(),
            out);
    }
    std::fputs(ride::runSummaryLine(m).c_str(), out);
    std::fputs(fmt::format("time series: {}\nmetadata:    {}\n", outFile, meta.string()).c_str(),
               out);
    return 0;
}

}  // namespace hsuco
