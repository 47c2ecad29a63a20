// Running the points of a sweep or study: worker threads with a per-point watchdog, a journal
// of finished points (resume), and the MPI work queue (rank 0 hands out one point at a time,
// every rank computes on its threads, results go back to rank 0).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cosim/run.hpp"
#include "cosim/study.hpp"

namespace cosim {

/// What became of one point. `cells` are the metric columns of its sweep.csv row, as written
/// (shortest round-trip numbers), so a row read back from the journal or received from another
/// rank is byte-identical to one computed here.
struct PointResult {
    enum class State { ok, failed, notRun };
    std::size_t index = 0;
    State state = State::notRun;
    std::vector<std::string> cells;
    std::string error;  ///< one line (failed, notRun)
};

/// One line of text (tab-separated, no line break), and back; nullopt for a malformed line.
std::string encodeResult(const PointResult& r);
std::optional<PointResult> decodeResult(std::string_view line);

/// The metric cells of a run, in the order of `metrics`.
std::vector<std::string> metricCells(const RunMetrics& m, const std::vector<StudyMetric>& metrics);

/// Everything a rank needs to run points (the same on every rank).
struct PointPlan {
    const SystemStructure* structure = nullptr;
    FmuCache* cache = nullptr;
    std::shared_ptr<LogSink> sink;
    RunSettings settings;  ///< settings.algorithm.cancel: the interrupt flag (Ctrl-C/SIGTERM)
    std::vector<std::vector<Assignment>> points;
    std::vector<StudyMetric> metrics;
    std::string fingerprint;  ///< compared between ranks
};

/// A communicator: one process per rank (MPI), or none. Tags are the engine's.
class Cluster {
  public:
    virtual ~Cluster() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    virtual void send(int dest, int tag, const std::string& data) = 0;
    /// A waiting message, if any (does not block).
    virtual bool poll(int& source, int& tag, std::string& data) = 0;
    /// Rank 0: tells every rank to stop; other ranks: waits for that. Then MPI_Finalize.
    virtual void finish() = 0;

    /// The MPI communicator when this process was started by mpirun/srun (and the build has
    /// MPI), else nullptr.
    static std::unique_ptr<Cluster> fromEnvironment();
    /// Whether this build has MPI.
    static bool available();
};

struct ExecOptions {
    std::size_t threads = 1;      ///< per rank
    double pointTimeout_s = 0.0;  ///< 0: no watchdog
    /// Between the watchdog's cancel and abandoning the point's thread (an fmi2DoStep that
    /// does not return).
    double grace_s = 2.0;
};

/// What a rank reports besides results (rank failures, abandoned threads), for rank 0 to print.
using ExecNote = std::function<void(const std::string&)>;
/// Called on rank 0 for every finished point (ok or failed) as it finishes.
using ExecResult = std::function<void(const PointResult&)>;

/// Runs the points whose `done` is false. On rank 0 (or without a cluster) returns when every
/// point finished, or after an interrupt once the running points were cancelled or abandoned
/// (the not-run points are those without an onResult call). On other ranks: serves rank 0
/// until it says stop.
void executePoints(const PointPlan& plan, const ExecOptions& options, const std::vector<bool>& done,
                   Cluster* cluster, const ExecResult& onResult, const ExecNote& onNote);

/// Journal of finished points (DIR/journal.tsv): the study's fingerprint (key = value lines),
/// then one line per finished point, flushed as it finishes. A resume checks the fingerprint
/// and names every difference.
class Journal {
  public:
    using Fingerprint = std::vector<std::pair<std::string, std::string>>;
    /// resume = false: starts a new journal (replacing an old one). resume = true: reads the
    /// old one (cosim::Error if it is missing or was written for another study).
    Journal(const std::filesystem::path& file, const Fingerprint& fingerprint, bool resume,
            std::size_t points);
    ~Journal();
    Journal(const Journal&) = delete;
    Journal& operator=(const Journal&) = delete;
    /// Points finished in an earlier run (resume), by index.
    const std::map<std::size_t, PointResult>& previous() const { return previous_; }
    void append(const PointResult& r);
    static std::string text(const Fingerprint& f);

  private:
    std::filesystem::path file_;
    std::FILE* out_ = nullptr;
    std::map<std::size_t, PointResult> previous_;
};

}  // namespace cosim
