#include "hsuco/study/engine.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <optional>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "hsuco/import/error.hpp"
#include "workers.hpp"

namespace hsuco {

using Clock = std::chrono::steady_clock;

// ---- the default point runner: a Runner with the plan's plug-in ----

namespace {
class SystemPointRunner final : public PointRunner {
  public:
    SystemPointRunner(const PointPlan& plan, const std::string& suffix)
        : plan_(plan), runner_(*plan.structure, *plan.cache, plan.sink, plan.plugin, suffix) {}

    std::vector<double> run(const std::vector<Assignment>& assignments,
                            const std::atomic<bool>* cancel) override {
        RunSettings settings = plan_.settings;
        settings.algorithm.cancel = cancel;
        const RunResult result = runner_.run(assignments, settings);
        note_ = result.note();
        return metricValues(result, plan_.metrics);
    }

    std::string note() override { return note_; }

    std::string stuckIn() override {
        System& sys = runner_.system();
        for (std::size_t i = 0; i < sys.size(); ++i) {
            const Instance& inst = sys.instance(i);
            if (inst.inDoStep()) {
                return fmt::format("instance '{}' did not return from fmi2DoStep at t = {} s",
                                   inst.label().empty() ? inst.name() : inst.label(),
                                   inst.doStepTime());
            }
        }
        return {};
    }

  private:
    const PointPlan& plan_;
    Runner runner_;
    std::string note_;
};
}  // namespace

std::unique_ptr<PointRunner> PointPlan::newRunner(const std::string& suffix) const {
    if (makeRunner) {
        return makeRunner(suffix);
    }
    return std::make_unique<SystemPointRunner>(*this, suffix);
}

namespace {

using detail::makeWorkers;
using detail::Workers;

void pause() {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

bool interrupted(const PointPlan& plan) {
    return plan.settings.algorithm.cancel != nullptr && plan.settings.algorithm.cancel->load();
}

// A worker rank: asks rank 0 for points (once per thread, then once per finished point), runs
// them on its threads and sends the rows back, until rank 0 says stop.
void serve(const PointPlan& plan, const ExecOptions& options, Cluster& cluster) {
    const std::unique_ptr<Workers> workers = makeWorkers(plan, options);
    Workers& local = *workers;
    cluster.send(0, Tag::Hello, plan.fingerprint);
    for (std::size_t i = 0; i < local.capacity(); ++i) {
        cluster.send(0, Tag::Request, "");
    }
    bool cancelled = false, bye = false;
    for (;;) {
        bool busy = false;
        int source = 0;
        Tag tag = Tag::Stop;
        std::string data;
        while (cluster.poll(source, tag, data)) {
            busy = true;
            if (tag == Tag::Stop) {
                return;
            }
            if (tag == Tag::Cancel) {
                cancelled = true;
                local.cancelAll();
            } else if (tag == Tag::Point) {
                const std::size_t index = std::stoull(data);
                if (cancelled || index >= plan.points.size()) {
                    ResultRow r;
                    r.index = index;
                    r.error = "interrupted before it started";
                    cluster.send(0, Tag::Result, encodeRow(r, plan.metrics));
                } else {
                    local.submit(index);
                }
            }
        }
        if (!cancelled && interrupted(plan)) {
            cancelled = true;
            local.cancelAll();
        }
        for (const auto& r :
             local.poll([&](const std::string& note) { cluster.send(0, Tag::Note, note); })) {
            busy = true;
            cluster.send(0, cancelled ? Tag::Result : Tag::Request, encodeRow(r, plan.metrics));
        }
        if (cancelled && !bye && local.inFlight() == 0) {
            cluster.send(0, Tag::Bye, "");
            bye = true;
        }
        if (!busy) {
            pause();
        }
    }
}

// Rank 0 (or a process alone): the queue of pending points, handed out to the other ranks'
// requests first and to this rank's own threads; rows go to onResult as they finish; a rank
// that is lost gives its running points back to the queue; an interrupt cancels everything.
class Dispatcher {
  public:
    Dispatcher(const PointPlan& plan, const ExecOptions& options, const std::vector<bool>& done,
               Cluster* cluster, const ExecResult& onResult, const ExecNote& onNote)
        : plan_(plan),
          cluster_(cluster),
          onResult_(onResult),
          onNote_(onNote),
          ranks_(cluster != nullptr ? static_cast<std::size_t>(cluster->size()) : 1),
          workers_(makeWorkers(plan, options)),
          local_(*workers_),
          inFlight_(ranks_),
          waiting_(ranks_, 0),
          alive_(ranks_, true) {
        for (std::size_t i = 0; i < plan.points.size(); ++i) {
            if (!done[i]) {
                pending_.push_back(i);
            }
        }
        remaining_ = pending_.size();
    }

    void run() {
        while (remaining_ > 0) {
            if (!stopping_ && interrupted(plan_)) {
                stop();
            }
            bool busy = handOut();
            for (const auto& r : local_.poll(onNote_)) {
                busy = true;
                handle(r, 0);
            }
            busy = receive() || busy;
            if (stopping_ && stoppedRunning()) {
                break;
            }
            if (!busy) {
                pause();
            }
        }
    }

  private:
    void stop() {
        stopping_ = true;
        stoppedAt_ = Clock::now();
        pending_.clear();
        local_.cancelAll();
        for (std::size_t r = 1; r < ranks_; ++r) {
            if (alive_[r]) {
                cluster_->send(static_cast<int>(r), Tag::Cancel, "");
            }
        }
    }

    // Waiting remote requests first (they asked first), then this rank's idle threads.
    bool handOut() {
        bool busy = false;
        for (std::size_t r = 1; r < ranks_ && !stopping_; ++r) {
            while (alive_[r] && waiting_[r] > 0 && !pending_.empty()) {
                const std::size_t i = pending_.front();
                pending_.pop_front();
                --waiting_[r];
                inFlight_[r].insert(i);
                cluster_->send(static_cast<int>(r), Tag::Point, fmt::format("{}", i));
                busy = true;
            }
        }
        while (!stopping_ && local_.idle() > 0 && !pending_.empty()) {
            const std::size_t i = pending_.front();
            pending_.pop_front();
            inFlight_[0].insert(i);
            local_.submit(i);
            busy = true;
        }
        return busy;
    }

    bool receive() {
        bool busy = false;
        int source = 0;
        Tag tag = Tag::Stop;
        std::string data;
        while (cluster_ != nullptr && cluster_->poll(source, tag, data)) {
            busy = true;
            message(source, tag, data);
        }
        return busy;
    }

    void message(int source, Tag tag, const std::string& data) {
        const auto k = static_cast<std::size_t>(source);
        if (tag == Tag::Hello) {
            if (data != plan_.fingerprint) {
                rankLost(source,
                         "has a different study (files differ between the machines?) and "
                         "gets no points");
            }
        } else if (tag == Tag::Request || tag == Tag::Result) {
            if (!data.empty()) {
                if (const auto r = decodeRow(data)) {
                    handle(*r, source);
                } else if (onNote_) {
                    onNote_(fmt::format("rank {}: malformed result ignored", source));
                }
            }
            if (tag == Tag::Request && alive_[k]) {
                ++waiting_[k];
            }
        } else if (tag == Tag::Fail) {
            rankLost(source, "cannot run points: " + data);
        } else if (tag == Tag::Note) {
            if (onNote_) {
                onNote_(fmt::format("rank {}: {}", source, data));
            }
        } else if (tag == Tag::Bye) {
            rankLost(source, "was interrupted");
        }
    }

    // After an interrupt: done when nothing runs any more, or when a rank does not answer
    // within seconds (mpirun kills the job when a rank dies: write what we have while we can).
    bool stoppedRunning() const {
        bool running = local_.inFlight() > 0;
        for (std::size_t r = 1; r < ranks_; ++r) {
            running = running || (alive_[r] && !inFlight_[r].empty());
        }
        return !running || std::chrono::duration<double>(Clock::now() - stoppedAt_).count() > 3.0;
    }

    void requeue(std::size_t index) {
        pending_.insert(std::lower_bound(pending_.begin(), pending_.end(), index), index);
    }

    void handle(const ResultRow& r, int rank) {
        if (r.index >= plan_.points.size()) {
            return;
        }
        inFlight_[static_cast<std::size_t>(rank)].erase(r.index);
        if (r.state == ResultRow::State::NotRun) {
            if (!stopping_) {
                requeue(r.index);  // a rank that was interrupted alone: another one runs it
            }
            return;
        }
        --remaining_;
        onResult_(r);
    }

    void rankLost(int rank, const std::string& why) {
        const auto k = static_cast<std::size_t>(rank);
        if (!alive_[k]) {
            return;
        }
        alive_[k] = false;
        waiting_[k] = 0;
        const std::size_t n = inFlight_[k].size();
        for (const std::size_t i : inFlight_[k]) {
            requeue(i);
        }
        inFlight_[k].clear();
        if (onNote_) {
            onNote_(stopping_ ? fmt::format("rank {} {}", rank, why)
                              : fmt::format("rank {} {}; its {} running point(s) go to other "
                                            "ranks",
                                            rank, why, n));
        }
    }

    const PointPlan& plan_;
    Cluster* cluster_;
    const ExecResult& onResult_;
    const ExecNote& onNote_;
    std::size_t ranks_;
    std::deque<std::size_t> pending_;
    std::size_t remaining_ = 0;
    // Rank 0 computes too, on its threads, beside the queue (the loop mostly sleeps).
    std::unique_ptr<Workers> workers_;
    Workers& local_;
    std::vector<std::set<std::size_t>> inFlight_;
    std::vector<std::size_t> waiting_;  ///< unanswered requests per rank
    std::vector<bool> alive_;
    bool stopping_ = false;
    Clock::time_point stoppedAt_;
};

}  // namespace

void executePoints(const PointPlan& plan, const ExecOptions& options, const std::vector<bool>& done,
                   Cluster* cluster, const ExecResult& onResult, const ExecNote& onNote) {
    if (cluster != nullptr && cluster->rank() != 0) {
        serve(plan, options, *cluster);
        return;
    }
    Dispatcher(plan, options, done, cluster, onResult, onNote).run();
}

std::vector<ResultRow> runPoints(const PointPlan& plan, const ExecOptions& options,
                                 const ExecResult& onResult, Cluster* cluster) {
    std::vector<ResultRow> rows(plan.points.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        rows[i].index = i;
        rows[i].error = "interrupted before it started";
    }
    executePoints(plan, options, std::vector<bool>(plan.points.size(), false), cluster,
                  [&](const ResultRow& r) {
                      rows[r.index] = r;
                      if (onResult) {
                          onResult(r);
                      }
                  },
                  {});
    return rows;
}

}  // namespace hsuco
