// The one study engine: runs the points of a plan on worker threads (each with its own
// instances, a per-point watchdog) and, under MPI, on other ranks (rank 0 hands out one point
// at a time); every finished point comes back as a typed ResultRow. `hsu-cosim sweep` and
// `study`, the tests and hsu-bench all run points through executePoints / runPoints.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hsuco/study/cluster.hpp"
#include "hsuco/study/result.hpp"
#include "hsuco/system/run.hpp"

namespace hsuco {

/// Runs points on one worker's instances (made once per worker thread, reused point after
/// point). The default is a Runner with the plan's plug-in.
class PointRunner {
  public:
    virtual ~PointRunner() = default;
    /// The metric values of one point (ResultRow::values); throws on failure. `cancel` stops
    /// the run at its next step.
    virtual std::vector<double> run(const std::vector<Assignment>& assignments,
                                    const std::atomic<bool>* cancel) = 0;
    /// Where a run that does not return is stuck (for the watchdog's message).
    virtual std::string stuckIn() = 0;
    /// A note about the last run that succeeded (ResultRow::error of an Ok row): "ended by
    /// instance 'X' at t = T s" when a component asked to end it; empty otherwise.
    virtual std::string note() { return {}; }
};

/// Everything a rank needs to run points (the same on every rank).
struct PointPlan {
    const SystemStructure* structure = nullptr;
    FmuCache* cache = nullptr;
    std::shared_ptr<LogSink> sink;
    std::shared_ptr<const RunPlugin> plugin;  ///< may be null (no plug-in metrics)
    RunSettings settings;  ///< settings.algorithm.cancel: the interrupt flag (Ctrl-C/SIGTERM)
    std::vector<std::vector<Assignment>> points;
    std::vector<StudyMetric> metrics;  ///< the row's columns (bound by bindStudy)
    std::string fingerprint;           ///< compared between ranks
    /// Makes a worker's runner (argument: the instance-name suffix "@wN"); empty: the default.
    std::function<std::unique_ptr<PointRunner>(const std::string&)> makeRunner;

    std::unique_ptr<PointRunner> newRunner(const std::string& suffix) const;
};

/// Where a rank runs its points: in worker processes (the master re-executing itself, one
/// per thread slot, reused point after point; a crash, abort, exit or hang of an FMU fails
/// only its point) or on threads of this process (trusted FMUs).
enum class Isolation { Process, Thread };

struct ExecOptions {
    std::size_t threads = 1;  ///< per rank: worker threads or worker processes
    Isolation isolation = Isolation::Thread;
    /// Isolation::Process: the command line of worker process `slot` (1, 2, ...). It is
    /// started with a socket to the master as file descriptor 3 and must build the same plan
    /// and call serveWorkerProcess (the app: hsu-cosim itself with its own arguments).
    std::function<std::vector<std::string>(std::size_t slot)> workerCommand;
    double pointTimeout_s = 0.0;  ///< 0: no watchdog
    /// Between the watchdog's cancel and abandoning the point's thread (an fmi2DoStep that
    /// does not return).
    double grace_s = 2.0;
    /// Where the timeout was set (the app: "--point-timeout"), named in a timed-out point's
    /// error as "timed out after S s (<where>)".
    std::string timeoutOption;
    /// The end of a hung point's error: what became of the stuck run.
    std::string abandonedNote = "its thread and instances are abandoned";

    std::string timeoutSource() const {
        return timeoutOption.empty() ? std::string() : " (" + timeoutOption + ")";
    }
};

/// What a rank reports besides results (rank failures, abandoned threads), for rank 0 to print.
using ExecNote = std::function<void(const std::string&)>;
/// Called on rank 0 for every finished point (ok or failed) as it finishes.
using ExecResult = std::function<void(const ResultRow&)>;

/// Runs the points whose `done` is false. On rank 0 (or without a cluster) returns when every
/// point finished, or after an interrupt once the running points were cancelled or abandoned
/// (the not-run points are those without an onResult call). On other ranks: serves rank 0
/// until it says stop.
void executePoints(const PointPlan& plan, const ExecOptions& options, const std::vector<bool>& done,
                   Cluster* cluster, const ExecResult& onResult, const ExecNote& onNote);

/// A worker process's side of Isolation::Process: runs the points the master sends over the
/// socket `fd` on one thread with the watchdog, sends the rows back as exact doubles, until the
/// master closes the socket. Returns the exit code of the worker process.
int serveWorkerProcess(const PointPlan& plan, const ExecOptions& options, int fd, std::size_t slot);

/// executePoints for every point on this process's threads and, with a cluster (rank 0: a
/// SessionCluster whose batch the other ranks serve), the other ranks'; the rows in point order.
std::vector<ResultRow> runPoints(const PointPlan& plan, const ExecOptions& options,
                                 const ExecResult& onResult = {}, Cluster* cluster = nullptr);

}  // namespace hsuco
