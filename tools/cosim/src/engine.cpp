#include "cosim/engine.hpp"

#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "cosim/error.hpp"
#include "cosim/report.hpp"

namespace cosim {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// ---- results as text ----

namespace {
std::string flat(std::string s) {
    for (char& c : s) {
        if (c == '\t' || c == '\n' || c == '\r') {
            c = ' ';
        }
    }
    return s;
}

std::vector<std::string_view> splitTabs(std::string_view s) {
    std::vector<std::string_view> out;
    while (true) {
        const auto t = s.find('\t');
        out.push_back(s.substr(0, t));
        if (t == std::string_view::npos) {
            return out;
        }
        s.remove_prefix(t + 1);
    }
}

const char* stateName(PointResult::State s) {
    switch (s) {
        case PointResult::State::ok:
            return "ok";
        case PointResult::State::failed:
            return "failed";
        case PointResult::State::notRun:
            break;
    }
    return "not-run";
}
}  // namespace

std::string encodeResult(const PointResult& r) {
    std::string out = fmt::format("R\t{}\t{}\t{}", r.index, stateName(r.state), r.cells.size());
    for (const auto& c : r.cells) {
        out += '\t';
        out += flat(c);
    }
    out += '\t';
    out += flat(r.error);
    return out;
}

std::optional<PointResult> decodeResult(std::string_view line) {
    const auto f = splitTabs(line);
    if (f.size() < 5 || f[0] != "R") {
        return std::nullopt;
    }
    auto integer = [](std::string_view s) -> std::optional<std::size_t> {
        if (s.empty() || s.size() > 18 ||
            s.find_first_not_of("0123456789") != std::string_view::npos) {
            return std::nullopt;
        }
        return static_cast<std::size_t>(std::stoull(std::string(s)));
    };
    const auto index = integer(f[1]);
    const auto n = integer(f[3]);
    if (!index || !n || f.size() != 5 + *n) {
        return std::nullopt;
    }
    PointResult r;
    r.index = *index;
    if (f[2] == "ok") {
        r.state = PointResult::State::ok;
    } else if (f[2] == "failed") {
        r.state = PointResult::State::failed;
    } else if (f[2] == "not-run") {
        r.state = PointResult::State::notRun;
    } else {
        return std::nullopt;
    }
    for (std::size_t i = 0; i < *n; ++i) {
        r.cells.emplace_back(f[4 + i]);
    }
    r.error = std::string(f.back());
    return r;
}

std::vector<std::string> metricCells(const RunMetrics& m, const std::vector<StudyMetric>& metrics) {
    std::vector<std::string> cells;
    for (const auto& x : metrics) {
        if (x.finalOutput) {
            cells.push_back(*x.finalOutput < m.finalOutputs.size()
                                ? number(m.finalOutputs[*x.finalOutput])
                                : std::string());
        } else if (x.name == "wk_rms_m_s2") {
            cells.push_back(number(m.wkRms_m_s2));
        } else if (x.name == "vdv_m_s1_75") {
            cells.push_back(number(m.vdv_m_s1_75));
        } else if (x.name == "max_abs_accel_m_s2") {
            cells.push_back(number(m.maxAbsAccel_m_s2));
        } else if (x.name == "stop_contacts") {
            cells.push_back(fmt::format("{}", m.stopContacts));
        } else if (x.name == "liftoff_fraction") {
            cells.push_back(number(m.liftoffFraction));
        } else if (x.name == "cavitation_fraction") {
            cells.push_back(number(m.cavitationFraction));
        } else {
            throw Error(fmt::format("metric '{}' is not bound to the system", x.name));
        }
    }
    return cells;
}

// ---- worker threads with a watchdog ----

namespace {

// One worker thread and what the watchdog needs to see of it. Shared with the thread, which
// may outlive the pool when it is abandoned (an fmi2DoStep that never returns).
struct Slot {
    std::size_t id = 0;
    std::atomic<bool> cancel{false};
    std::atomic<bool> timedOut{false};
    std::atomic<bool> abandoned{false};
    std::thread thread;
    // Guarded by the pool's mutex:
    std::optional<std::size_t> current;
    Clock::time_point started;
    Clock::time_point cancelledAt;
    Runner* runner = nullptr;
};

struct Shared {
    std::mutex mutex;
    std::condition_variable wake;
    std::deque<std::size_t> queue;
    std::vector<PointResult> finished;
    bool stop = false;
};

class LocalWorkers {
  public:
    LocalWorkers(const PointPlan& plan, const ExecOptions& options)
        : plan_(plan), options_(options), shared_(std::make_shared<Shared>()) {
        for (std::size_t i = 0; i < std::max<std::size_t>(1, options.threads); ++i) {
            addSlot();
        }
    }
    ~LocalWorkers() {
        {
            std::lock_guard lock(shared_->mutex);
            shared_->stop = true;
            shared_->queue.clear();
        }
        shared_->wake.notify_all();
        for (auto& s : slots_) {
            s->cancel = true;
            if (s->thread.joinable()) {
                s->thread.join();
            }
        }
    }
    LocalWorkers(const LocalWorkers&) = delete;
    LocalWorkers& operator=(const LocalWorkers&) = delete;

    std::size_t capacity() const { return slots_.size(); }
    std::size_t inFlight() const { return inFlight_; }
    std::size_t idle() const { return slots_.size() - std::min(inFlight_, slots_.size()); }

    void submit(std::size_t index) {
        {
            std::lock_guard lock(shared_->mutex);
            shared_->queue.push_back(index);
            ++inFlight_;
        }
        shared_->wake.notify_one();
    }

    void cancelAll() {
        std::vector<std::size_t> dropped;
        {
            std::lock_guard lock(shared_->mutex);
            dropped.assign(shared_->queue.begin(), shared_->queue.end());
            shared_->queue.clear();
            for (const std::size_t i : dropped) {
                PointResult r;
                r.index = i;
                r.error = "interrupted before it started";
                shared_->finished.push_back(std::move(r));
            }
        }
        for (auto& s : slots_) {
            s->cancel = true;
        }
    }

    /// Finished points since the last call; runs the watchdog.
    std::vector<PointResult> poll(const ExecNote& note) {
        std::vector<PointResult> out;
        std::vector<std::shared_ptr<Slot>> abandon;
        {
            std::lock_guard lock(shared_->mutex);
            out.swap(shared_->finished);
            inFlight_ -= std::min(inFlight_, out.size());
            const auto now = Clock::now();
            for (auto& s : slots_) {
                if (!s->current || options_.pointTimeout_s <= 0.0) {
                    continue;
                }
                const double running = std::chrono::duration<double>(now - s->started).count();
                if (!s->timedOut && running > options_.pointTimeout_s) {
                    s->timedOut = true;
                    s->cancel = true;  // a run that still steps stops at its next step
                    s->cancelledAt = now;
                } else if (s->timedOut &&
                           std::chrono::duration<double>(now - s->cancelledAt).count() >
                               options_.grace_s) {
                    abandon.push_back(s);
                }
            }
            for (auto& s : abandon) {
                // The thread is stuck inside the FMU: no way to stop it from here. Record the
                // point as failed, leave the thread and its instances (never freed, library
                // never unloaded) and start a fresh worker in its place.
                PointResult r;
                r.index = *s->current;
                r.state = PointResult::State::failed;
                std::string where = "the FMU call did not return";
                if (s->runner != nullptr) {
                    System& sys = s->runner->system();
                    for (std::size_t i = 0; i < sys.size(); ++i) {
                        const Instance& inst = sys.instance(i);
                        if (inst.inDoStep()) {
                            where = fmt::format(
                                "instance '{}' did not return from fmi2DoStep at t = {} s",
                                inst.label().empty() ? inst.name() : inst.label(),
                                inst.doStepTime());
                            break;
                        }
                    }
                }
                r.error = fmt::format(
                    "timed out after {} s (--point-timeout): {}; its thread and instances "
                    "are abandoned",
                    options_.pointTimeout_s, where);
                out.push_back(std::move(r));
                s->abandoned = true;
                s->current.reset();
                --inFlight_;
            }
        }
        for (auto& s : abandon) {
            s->thread.detach();
            slots_.erase(std::find(slots_.begin(), slots_.end(), s));
            if (note) {
                note(
                    fmt::format("watchdog: point {}: worker thread {} abandoned (stuck in an "
                                "FMU call); a new worker takes its place",
                                out.back().index, s->id));
            }
            addSlot();
        }
        return out;
    }

  private:
    void addSlot() {
        auto slot = std::make_shared<Slot>();
        slot->id = nextId_++;
        const std::string suffix = fmt::format("@w{}", slot->id + 1);
        slot->thread =
            std::thread([plan = plan_, options = options_, shared = shared_, slot,
                         suffix]() mutable { work(plan, options, *shared, *slot, suffix); });
        slots_.push_back(std::move(slot));
    }

    static void work(const PointPlan& plan, const ExecOptions& options, Shared& shared, Slot& slot,
                     const std::string& suffix) {
        (void)options;
        std::unique_ptr<Runner> runner;
        std::string runnerError;
        try {
            runner = std::make_unique<Runner>(*plan.structure, *plan.cache, plan.sink, suffix);
        } catch (const std::exception& e) {
            runnerError = e.what();
        }
        RunSettings settings = plan.settings;
        const std::atomic<bool>* interrupt = plan.settings.algorithm.cancel;
        settings.algorithm.cancel = &slot.cancel;
        std::unique_lock lock(shared.mutex);
        for (;;) {
            shared.wake.wait(lock, [&] { return shared.stop || !shared.queue.empty(); });
            if (shared.stop) {
                break;
            }
            const std::size_t index = shared.queue.front();
            shared.queue.pop_front();
            slot.current = index;
            slot.started = Clock::now();
            slot.runner = runner.get();
            slot.timedOut = false;
            slot.cancel = interrupt != nullptr && interrupt->load();
            lock.unlock();

            PointResult r;
            r.index = index;
            if (slot.cancel) {
                r.error = "interrupted before it started";
            } else if (!runner) {
                r.state = PointResult::State::failed;
                r.error = runnerError;
            } else {
                try {
                    r.cells = metricCells(runner->run(plan.points[index], settings), plan.metrics);
                    r.state = PointResult::State::ok;
                } catch (const std::exception& e) {
                    if (slot.timedOut) {
                        r.state = PointResult::State::failed;
                        r.error = fmt::format("timed out after {} s (--point-timeout): {}",
                                              options.pointTimeout_s, e.what());
                    } else if (slot.cancel) {
                        r.error = e.what();  // interrupted: not run
                    } else {
                        r.state = PointResult::State::failed;
                        r.error = e.what();
                    }
                }
            }
            lock.lock();
            if (slot.abandoned) {
                break;  // the watchdog gave up on this thread and reported the point
            }
            slot.current.reset();
            shared.finished.push_back(std::move(r));
        }
    }

    PointPlan plan_;
    ExecOptions options_;
    std::shared_ptr<Shared> shared_;
    std::vector<std::shared_ptr<Slot>> slots_;
    std::size_t inFlight_ = 0;
    std::size_t nextId_ = 0;
};

// Message tags between ranks.
enum Tag : int {
    kHello = 1,    // worker -> 0: fingerprint
    kRequest = 2,  // worker -> 0: "give me a point"; data: a finished result, or empty
    kResult = 3,   // worker -> 0: a result, no request
    kPoint = 4,    // 0 -> worker: the index of a point to run
    kCancel = 5,   // 0 -> worker: interrupted, cancel what runs
    kFail = 6,     // worker -> 0: this rank cannot run points (reason)
    kBye = 7,      // worker -> 0: interrupted here, no more points
    kStop = 8,     // 0 -> worker: done (Cluster::finish)
    kNote = 9,     // worker -> 0: a message for the user (watchdog)
};

void pause() {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

bool interrupted(const PointPlan& plan) {
    return plan.settings.algorithm.cancel != nullptr && plan.settings.algorithm.cancel->load();
}

void serve(const PointPlan& plan, const ExecOptions& options, Cluster& cluster) {
    LocalWorkers local(plan, options);
    cluster.send(0, kHello, plan.fingerprint);
    for (std::size_t i = 0; i < local.capacity(); ++i) {
        cluster.send(0, kRequest, "");
    }
    bool cancelled = false, bye = false;
    for (;;) {
        bool busy = false;
        int source = 0, tag = 0;
        std::string data;
        while (cluster.poll(source, tag, data)) {
            busy = true;
            if (tag == kStop) {
                return;
            }
            if (tag == kCancel) {
                cancelled = true;
                local.cancelAll();
            } else if (tag == kPoint) {
                const std::size_t index = std::stoull(data);
                if (cancelled || index >= plan.points.size()) {
                    PointResult r;
                    r.index = index;
                    r.error = "interrupted before it started";
                    cluster.send(0, kResult, encodeResult(r));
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
             local.poll([&](const std::string& note) { cluster.send(0, kNote, note); })) {
            busy = true;
            cluster.send(0, cancelled ? kResult : kRequest, encodeResult(r));
        }
        if (cancelled && !bye && local.inFlight() == 0) {
            cluster.send(0, kBye, "");
            bye = true;
        }
        if (!busy) {
            pause();
        }
    }
}

}  // namespace

void executePoints(const PointPlan& plan, const ExecOptions& options, const std::vector<bool>& done,
                   Cluster* cluster, const ExecResult& onResult, const ExecNote& onNote) {
    if (cluster != nullptr && cluster->rank() != 0) {
        serve(plan, options, *cluster);
        return;
    }
    const int ranks = cluster != nullptr ? cluster->size() : 1;
    std::deque<std::size_t> pending;
    for (std::size_t i = 0; i < plan.points.size(); ++i) {
        if (!done[i]) {
            pending.push_back(i);
        }
    }
    std::size_t remaining = pending.size();
    // Rank 0 computes too, on its threads, beside the queue (the loop below mostly sleeps).
    LocalWorkers local(plan, options);
    std::vector<std::set<std::size_t>> inFlight(static_cast<std::size_t>(ranks));
    std::vector<std::size_t> waiting(static_cast<std::size_t>(ranks), 0);  // unanswered requests
    std::vector<bool> alive(static_cast<std::size_t>(ranks), true);
    bool stopping = false;
    Clock::time_point stoppedAt;
    auto requeue = [&](std::size_t index) {
        pending.insert(std::lower_bound(pending.begin(), pending.end(), index), index);
    };
    auto handle = [&](const PointResult& r, int rank) {
        if (r.index >= plan.points.size()) {
            return;
        }
        inFlight[static_cast<std::size_t>(rank)].erase(r.index);
        if (r.state == PointResult::State::notRun) {
            if (!stopping) {
                requeue(r.index);  // a rank that was interrupted alone: another one runs it
            }
            return;
        }
        --remaining;
        onResult(r);
    };
    auto rankLost = [&](int rank, const std::string& why) {
        const auto k = static_cast<std::size_t>(rank);
        if (!alive[k]) {
            return;
        }
        alive[k] = false;
        waiting[k] = 0;
        const std::size_t n = inFlight[k].size();
        for (const std::size_t i : inFlight[k]) {
            requeue(i);
        }
        inFlight[k].clear();
        if (onNote) {
            onNote(stopping ? fmt::format("rank {} {}", rank, why)
                            : fmt::format("rank {} {}; its {} running point(s) go to other "
                                          "ranks",
                                          rank, why, n));
        }
    };
    while (remaining > 0) {
        bool busy = false;
        if (!stopping && interrupted(plan)) {
            stopping = true;
            stoppedAt = Clock::now();
            pending.clear();
            local.cancelAll();
            for (int r = 1; r < ranks; ++r) {
                if (alive[static_cast<std::size_t>(r)]) {
                    cluster->send(r, kCancel, "");
                }
            }
        }
        // Hand out: waiting remote requests first (they asked first), then local threads.
        for (int r = 1; r < ranks && !stopping; ++r) {
            const auto k = static_cast<std::size_t>(r);
            while (alive[k] && waiting[k] > 0 && !pending.empty()) {
                const std::size_t i = pending.front();
                pending.pop_front();
                --waiting[k];
                inFlight[k].insert(i);
                cluster->send(r, kPoint, fmt::format("{}", i));
                busy = true;
            }
        }
        while (!stopping && local.idle() > 0 && !pending.empty()) {
            const std::size_t i = pending.front();
            pending.pop_front();
            inFlight[0].insert(i);
            local.submit(i);
            busy = true;
        }
        for (const auto& r : local.poll(onNote)) {
            busy = true;
            handle(r, 0);
        }
        int source = 0, tag = 0;
        std::string data;
        while (cluster != nullptr && cluster->poll(source, tag, data)) {
            busy = true;
            const auto k = static_cast<std::size_t>(source);
            if (tag == kHello) {
                if (data != plan.fingerprint) {
                    rankLost(source,
                             "has a different study (files differ between the machines?) and "
                             "gets no points");
                }
            } else if (tag == kRequest || tag == kResult) {
                if (!data.empty()) {
                    if (const auto r = decodeResult(data)) {
                        handle(*r, source);
                    } else if (onNote) {
                        onNote(fmt::format("rank {}: malformed result ignored", source));
                    }
                }
                if (tag == kRequest && alive[k]) {
                    ++waiting[k];
                }
            } else if (tag == kFail) {
                rankLost(source, "cannot run points: " + data);
            } else if (tag == kNote) {
                if (onNote) {
                    onNote(fmt::format("rank {}: {}", source, data));
                }
            } else if (tag == kBye) {
                rankLost(source, "was interrupted");
            }
        }
        if (stopping) {
            bool running = local.inFlight() > 0;
            for (int r = 1; r < ranks; ++r) {
                running = running || (alive[static_cast<std::size_t>(r)] &&
                                      !inFlight[static_cast<std::size_t>(r)].empty());
            }
            // A rank that does not answer within seconds is gone (mpirun kills the job when
            // a rank dies): write what we have while we still can.
            if (!running || std::chrono::duration<double>(Clock::now() - stoppedAt).count() > 3.0) {
                break;
            }
        }
        if (!busy) {
            pause();
        }
    }
}

// ---- journal ----

std::string Journal::text(const Fingerprint& f) {
    std::string out;
    for (const auto& [k, v] : f) {
        out += fmt::format("F\t{}\t{}\n", flat(k), flat(v));
    }
    return out;
}

Journal::Journal(const fs::path& file, const Fingerprint& fingerprint, bool resume,
                 std::size_t points)
    : file_(file) {
    const std::string header = "hsu-cosim journal 1\n";
    if (resume) {
        std::error_code ec;
        if (!fs::is_regular_file(file, ec)) {
            throw Error(
                fmt::format("--resume: {} does not exist (no interrupted run in this "
                            "folder)",
                            file.string()));
        }
        std::FILE* in = std::fopen(file.c_str(), "rb");
        if (in == nullptr) {
            throw Error(
                fmt::format("--resume: cannot read {}: {}", file.string(), std::strerror(errno)));
        }
        std::string text;
        char buf[65536];
        for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, in)) > 0;) {
            text.append(buf, n);
        }
        std::fclose(in);
        if (text.rfind(header, 0) != 0) {
            throw Error(fmt::format("--resume: {} is not a hsu-cosim journal", file.string()));
        }
        std::map<std::string, std::string> old;
        std::vector<std::string> oldKeys;
        std::size_t pos = header.size();
        while (pos < text.size()) {
            const auto nl = text.find('\n', pos);
            if (nl == std::string::npos) {
                break;  // a line cut short by a kill: that point runs again
            }
            const std::string_view line(text.data() + pos, nl - pos);
            pos = nl + 1;
            if (line.rfind("F\t", 0) == 0) {
                const auto t = line.find('\t', 2);
                if (t != std::string_view::npos) {
                    const std::string key(line.substr(2, t - 2));
                    old[key] = std::string(line.substr(t + 1));
                    oldKeys.push_back(key);
                }
            } else if (const auto r = decodeResult(line);
                       r && r->index < points && r->state != PointResult::State::notRun) {
                previous_[r->index] = *r;
            }
        }
        // Name what differs.
        std::vector<std::string> diffs;
        std::size_t pointDiffs = 0;
        std::string firstPoint;
        std::map<std::string, std::string> now(fingerprint.begin(), fingerprint.end());
        for (const auto& [k, v] : fingerprint) {
            const auto it = old.find(k);
            const std::string was = it == old.end() ? "(none)" : it->second;
            if (was != flat(v)) {
                if (k.rfind("point ", 0) == 0) {
                    if (pointDiffs++ == 0) {
                        firstPoint = fmt::format("{}: '{}' then, '{}' now", k, was, v);
                    }
                } else {
                    diffs.push_back(fmt::format("{}: '{}' then, '{}' now", k, was, v));
                }
            }
        }
        for (const auto& k : oldKeys) {
            if (!now.contains(k) && k.rfind("point ", 0) == 0) {
                if (pointDiffs++ == 0) {
                    firstPoint = fmt::format("{}: '{}' then, none now", k, old[k]);
                }
            } else if (!now.contains(k)) {
                diffs.push_back(fmt::format("{}: '{}' then, none now", k, old[k]));
            }
        }
        if (pointDiffs > 0) {
            diffs.push_back(fmt::format("{} point(s) differ, first {}", pointDiffs, firstPoint));
        }
        if (!diffs.empty()) {
            throw Error(
                fmt::format("--resume: {} was written for another study or settings "
                            "(run without --resume to start over): {}",
                            file.string(), fmt::join(diffs, "; ")));
        }
        out_ = std::fopen(file.c_str(), "ab");
    } else {
        std::error_code ec;
        fs::create_directories(file.parent_path(), ec);
        out_ = std::fopen(file.c_str(), "wb");
        if (out_ != nullptr) {
            std::fputs((header + text(fingerprint)).c_str(), out_);
            std::fflush(out_);
        }
    }
    if (out_ == nullptr) {
        throw Error(fmt::format("{}: cannot write ({})", file.string(), std::strerror(errno)));
    }
}

Journal::~Journal() {
    if (out_ != nullptr) {
        std::fclose(out_);
    }
}

void Journal::append(const PointResult& r) {
    const std::string line = encodeResult(r) + "\n";
    if (std::fwrite(line.data(), 1, line.size(), out_) != line.size() || std::fflush(out_) != 0) {
        throw Error(fmt::format("{}: cannot write ({})", file_.string(), std::strerror(errno)));
    }
}

}  // namespace cosim
