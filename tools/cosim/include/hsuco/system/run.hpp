// One run of a system from initialisation to the stop time, with what a plug-in adds to it
// (an initialiser in initialisation mode, a default stop time, a metric set sampled at every
// step). The master itself knows no model: the vehicle is one such plug-in (hsuco/ride/).
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hsuco/system/system.hpp"

namespace hsuco {

/// How a run is set up and stepped.
struct RunSettings {
    AlgorithmOptions algorithm;
    /// Stop time; when absent: the plug-in's default (the vehicle: the hull's sweepDuration),
    /// else the .ssd's DefaultExperiment, else the first FMU's DefaultExperiment, else 1 s.
    std::optional<double> stopTime_s;
    /// Run the plug-in's initialiser in initialisation mode (the vehicle: static equilibrium;
    /// --no-equilibrium turns it off).
    bool initialise = true;
    /// False: algorithm.step_s is only a fallback; the run uses the smallest DefaultExperiment
    /// stepSize of the components (Runner::resolve).
    bool stepGiven = true;
    /// Tolerance passed to fmi2SetupExperiment; when absent, a single FMU's DefaultExperiment
    /// tolerance (a system of several FMUs: none).
    std::optional<double> tolerance;

    void validate() const;
};

/// One metric of a plug-in's metric set: its column name and its value before any sample
/// (NaN: "the system has no such output"), and whether it is a count (written as an integer).
struct MetricInfo {
    std::string name;
    double initial = std::numeric_limits<double>::quiet_NaN();
    bool count = false;
    /// In the set a study without [metrics] (and the sweep preset) collects; false: only on
    /// request, so adding a metric does not change the default files.
    bool byDefault = true;
};

/// What one run measured, as numbers.
struct RunResult {
    double stopTime_s = 0.0;
    double wall_s = 0.0;
    /// The plug-in's metrics, in the order of RunPlugin::metrics() (empty without a plug-in).
    std::vector<double> metrics;
    /// Every Real output of every component at the stop time, in system order.
    std::vector<double> finalOutputs;
    /// Other values a plug-in reports about the run (the vehicle: its static wheel travel).
    std::map<std::string, double> summary;
    /// Set when a component asked the simulation to end (fmi2Terminated after fmi2Discard):
    /// the run stopped there (stopTime_s is its last successful time) and is not a failure.
    std::optional<Ending> ending;
    /// "ended by instance 'X' at t = T s" when `ending`, else empty.
    std::string note() const;
};

/// A plug-in bound to one run of a system it recognised.
class RunSession {
  public:
    virtual ~RunSession() = default;
    /// The stop time the model asks for when none is given (nullopt: no opinion).
    virtual std::optional<double> defaultStopTime() = 0;
    /// Called in initialisation mode (after the assignments) when RunSettings::initialise.
    virtual void initialise(RunResult& result) = 0;
    /// Called after initialisation and after every step.
    virtual void sample() = 0;
    /// Called at the stop time: writes the metrics into result.metrics.
    virtual void finish(RunResult& result) = 0;
};

/// What a plug-in adds to runs: its metric set, and a session for each run of a system it
/// recognises.
class RunPlugin {
  public:
    virtual ~RunPlugin() = default;
    virtual const std::vector<MetricInfo>& metrics() const = 0;
    /// A session for this run, or nullptr when the system is not one of the plug-in's. Called
    /// in initialisation mode, after the assignments.
    virtual std::unique_ptr<RunSession> attach(System& system) const = 0;
};

/// Called after initialisation and after every step with the time and the system.
using RunObserver = std::function<void(TimePoint, System&)>;

/// Owns one System (one instance per component) and runs it again and again: every run
/// starts from fmi2Reset, so a run's result does not depend on the runs before it.
class Runner {
  public:
    Runner(const SystemStructure& structure, FmuCache& cache, std::shared_ptr<LogSink> sink,
           std::shared_ptr<const RunPlugin> plugin = {}, std::string nameSuffix = {});
    /// Runs once with these extra assignments (after the .ssd's). Throws hsuco::Error /
    /// StepError on failure; the runner stays usable (it resets, or re-instantiates).
    RunResult run(const std::vector<Assignment>& assignments, const RunSettings& settings,
                  const RunObserver& observer = {});
    /// The settings a run uses: without a given step, the smallest DefaultExperiment stepSize
    /// of the components (else settings.algorithm.step_s); for a single FMU without a
    /// tolerance, its DefaultExperiment tolerance.
    RunSettings resolve(RunSettings settings) const;
    /// The start time: the .ssd's DefaultExperiment, else a single FMU's, else 0 s.
    double startTime() const;
    System& system() { return *system_; }
    const RunPlugin* plugin() const { return plugin_.get(); }

  private:
    void recover();
    void warnFixedStepComponents(const RunSettings& settings);
    double stopTime(const RunSettings& settings, RunSession* session);
    const SystemStructure& structure_;
    FmuCache& cache_;
    std::shared_ptr<LogSink> sink_;
    std::shared_ptr<const RunPlugin> plugin_;
    std::string suffix_;
    std::unique_ptr<System> system_;
    bool needsReset_ = false;
    bool warned_ = false;
};

}  // namespace hsuco
