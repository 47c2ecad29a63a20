#include "cosim/run.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "cosim/error.hpp"

namespace cosim {

namespace {
using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

bool hasInput(const ModelDescription& md, const std::string& name) {
    const ScalarVariable* v = md.find(name);
    return v != nullptr && v->causality == Causality::input;
}
}  // namespace

void RunSettings::validate() const {
    algorithm.validate();
    if (stopTime_s && !(*stopTime_s > 0.0)) {
        throw Error(fmt::format("stop time = {} s: must be positive", *stopTime_s));
    }
    if (!(gravity_m_s2 > 0.0)) {
        throw Error(fmt::format("gravity = {} m/s2: must be positive", gravity_m_s2));
    }
}

VehicleLayout VehicleLayout::find(System& system) {
    VehicleLayout layout;
    for (std::size_t i = 0; i < system.size(); ++i) {
        const auto& md = system.instance(i).description();
        if (md.find("staticWheelTravel") != nullptr && hasInput(md, "wheelForce[1]")) {
            if (layout.hull) {
                throw Error(fmt::format(
                    "{}: two hull components ('{}' and '{}')", system.structure().file.string(),
                    system.componentName(*layout.hull), system.componentName(i)));
            }
            layout.hull = i;
        }
    }
    if (!layout.hull) {
        return layout;
    }
    // HSUs in station order: the component connected to wheelForce[k], k = 1, 2, ...
    const std::string& hullName = system.componentName(*layout.hull);
    for (int k = 1;; ++k) {
        const std::string input = fmt::format("wheelForce[{}]", k);
        if (!hasInput(system.instance(*layout.hull).description(), input)) {
            break;
        }
        for (const auto& c : system.structure().connections) {
            if (c.endElement == hullName && c.endConnector == input) {
                const std::size_t hsu = system.indexOf(c.startElement);
                const auto& md = system.instance(hsu).description();
                if (hasInput(md, "wheelTravel") && md.find("wheelForce") != nullptr) {
                    layout.hsus.push_back(hsu);
                }
            }
        }
    }
    return layout;
}

double solveStaticEquilibrium(System& system, const VehicleLayout& layout, double gravity_m_s2) {
    if (!layout.hull || layout.hsus.empty()) {
        throw Error("static equilibrium: the system is not a hull with HSUs");
    }
    Instance& hull = system.instance(*layout.hull);
    const auto& hmd = hull.description();
    const double sprungMass_kg = hull.getReal(
        hmd.require("sprungMass", VarType::Real, {Causality::parameter}, "kg").valueReference);
    if (const ScalarVariable* g = hmd.find("gravity"); g && g->type == VarType::Real) {
        gravity_m_s2 = hull.getReal(g->valueReference);  // the hull's own g, if it has one
    }
    const double target_N = sprungMass_kg * gravity_m_s2 / static_cast<double>(layout.hsus.size());
    const fmi2ValueReference hullStatic =
        hmd.require("staticWheelTravel", VarType::Real, {Causality::parameter}, "m").valueReference;

    struct Unit {
        Instance* instance;
        fmi2ValueReference travel, rate, force;
    };
    std::vector<Unit> units;
    for (const std::size_t i : layout.hsus) {
        Instance& h = system.instance(i);
        const auto& md = h.description();
        units.push_back(
            {&h, md.require("wheelTravel", VarType::Real, {Causality::input}, "m").valueReference,
             md.require("wheelTravelRate", VarType::Real, {Causality::input}, "m/s").valueReference,
             md.require("wheelForce", VarType::Real, {Causality::output}, "N").valueReference});
    }
    // Mean static wheel force of the units at wheel travel delta, minus the target.
    auto residual = [&](double delta_m) {
        double sum = 0.0;
        for (auto& u : units) {
            u.instance->setReal(u.travel, delta_m);
            u.instance->setReal(u.rate, 0.0);
            sum += u.instance->getReal(u.force);
        }
        return sum / static_cast<double>(units.size()) - target_N;
    };
    double d0 = hull.getReal(hullStatic);
    if (!(d0 > 0.0)) {
        d0 = 0.1;
    }
    double d1 = d0 + 0.01;
    double f0 = residual(d0);
    double f1 = residual(d1);
    for (int iteration = 0; iteration < 30; ++iteration) {
        if (std::fabs(f1) <= 1e-9 * target_N) {
            break;
        }
        if (f1 == f0) {
            throw Error(
                fmt::format("static equilibrium: wheelForce does not change with "
                            "wheelTravel near {} m",
                            d1));
        }
        const double d2 = d1 - f1 * (d1 - d0) / (f1 - f0);
        d0 = d1;
        f0 = f1;
        d1 = d2;
        f1 = residual(d1);
    }
    if (!(std::fabs(f1) <= 1e-6 * target_N)) {
        throw Error(
            fmt::format("static equilibrium: no wheel travel gives the static load of "
                        "{:.1f} N (residual {:.3g} N at {} m)",
                        target_N, f1, d1));
    }
    hull.setReal(hullStatic, d1);
    return d1;
}

// ---- Runner ----

Runner::Runner(const SystemStructure& structure, FmuCache& cache, std::shared_ptr<LogSink> sink,
               std::string nameSuffix)
    : structure_(structure),
      cache_(cache),
      sink_(std::move(sink)),
      suffix_(std::move(nameSuffix)),
      system_(std::make_unique<System>(structure_, cache_, sink_, suffix_)) {}

void Runner::recover() {
    try {
        system_->terminate();
        system_->reset();
    } catch (const Error&) {
        // fmi2Fatal or a refused reset: start over with fresh instances
        system_.reset();
        system_ = std::make_unique<System>(structure_, cache_, sink_, suffix_);
    }
}

namespace {

// Sampled during a run: the ride metrics that need the whole time history.
class MetricsCollector {
  public:
    MetricsCollector(System& system, const VehicleLayout& layout) {
        if (layout.hull) {
            hull_ = &system.instance(*layout.hull);
            const auto& md = hull_->description();
            if (const auto* v = md.find("driverAcceleration")) {
                accel_ = v->valueReference;
            }
            for (int k = 1;; ++k) {
                const auto* v = md.find(fmt::format("trackForce[{}]", k));
                if (v == nullptr) {
                    break;
                }
                trackForce_.push_back(v->valueReference);
            }
        }
        for (const std::size_t i : layout.hsus) {
            Instance& h = system.instance(i);
            const auto& md = h.description();
            Unit u{&h, nullptr, nullptr, false};
            if (const auto* v = md.find("cavitating"); v && v->type == VarType::Boolean) {
                u.cavitating = v;
            }
            for (const char* name : {"beyondStop", "stopContact", "inStop", "stopForce"}) {
                if (const auto* v = md.find(name)) {
                    u.stop = v;
                    break;
                }
            }
            // both Boolean (the HSU's cavitating and beyondStop): one fmi2GetBoolean per step
            if (u.cavitating && u.stop && u.stop->type == VarType::Boolean) {
                u.booleanPair = {u.cavitating->valueReference, u.stop->valueReference};
            }
            units_.push_back(u);
        }
    }

    void sample() {
        ++samples_;
        if (hull_ && accel_) {
            maxAbsAccel_ = std::max(maxAbsAccel_, std::fabs(hull_->getReal(*accel_)));
        }
        if (hull_ && !trackForce_.empty()) {
            buffer_.resize(trackForce_.size());
            hull_->getReal(trackForce_, buffer_);
            for (const double f : buffer_) {
                lifted_ += f <= 0.0 ? 1 : 0;
            }
        }
        for (auto& u : units_) {
            std::array<int, 2> pair{};
            if (u.booleanPair) {
                u.instance->getBoolean(*u.booleanPair, pair);
            }
            if (u.cavitating) {
                const bool cav =
                    u.booleanPair ? pair[0] != 0 : u.instance->getAsDouble(*u.cavitating) != 0.0;
                cavitating_ += cav ? 1 : 0;
            }
            if (u.stop) {
                const bool in =
                    u.booleanPair ? pair[1] != 0 : u.instance->getAsDouble(*u.stop) != 0.0;
                stopContacts_ += (in && !u.wasInStop) ? 1 : 0;
                u.wasInStop = in;
            }
        }
    }

    void finish(RunMetrics& m) const {
        if (hull_ && accel_) {
            m.maxAbsAccel_m_s2 = maxAbsAccel_;
        }
        if (hull_ && !trackForce_.empty() && samples_ > 0) {
            m.liftoffFraction =
                static_cast<double>(lifted_) / static_cast<double>(samples_ * trackForce_.size());
        }
        std::size_t withCavitation = 0;
        for (const auto& u : units_) {
            withCavitation += u.cavitating ? 1 : 0;
        }
        if (withCavitation > 0 && samples_ > 0) {
            m.cavitationFraction =
                static_cast<double>(cavitating_) / static_cast<double>(samples_ * withCavitation);
        }
        m.stopContacts = stopContacts_;
    }

  private:
    struct Unit {
        Instance* instance;
        const ScalarVariable* cavitating;
        const ScalarVariable* stop;
        bool wasInStop;
        std::optional<std::array<fmi2ValueReference, 2>> booleanPair{};
    };
    Instance* hull_ = nullptr;
    std::optional<fmi2ValueReference> accel_;
    std::vector<fmi2ValueReference> trackForce_;
    std::vector<double> buffer_;
    std::vector<Unit> units_;
    std::size_t samples_ = 0, lifted_ = 0, cavitating_ = 0;
    long stopContacts_ = 0;
    double maxAbsAccel_ = 0.0;
};

}  // namespace

RunMetrics Runner::run(const std::vector<Assignment>& assignments, const RunSettings& settings,
                       const RunObserver& observer) {
    settings.validate();
    const auto start = Clock::now();
    if (needsReset_) {
        recover();
    }
    needsReset_ = true;
    System& s = *system_;
    RunMetrics metrics;
    const double startTime_s = structure_.startTime.value_or(0.0);
    s.enterInitialization(startTime_s, std::nullopt, assignments);
    const VehicleLayout layout = VehicleLayout::find(s);

    double stop = 1.0;
    if (settings.stopTime_s) {
        stop = *settings.stopTime_s;
    } else if (const ScalarVariable* d =
                   layout.hull ? s.instance(*layout.hull).description().find("sweepDuration")
                               : nullptr) {
        stop = s.instance(*layout.hull).getReal(d->valueReference);
    } else if (structure_.stopTime) {
        stop = *structure_.stopTime;
    } else if (const auto& de = s.instance(0).description().defaultExperiment; de.stopTime) {
        stop = *de.stopTime;
    }
    metrics.stopTime_s = stop;

    if (layout.hull && settings.staticEquilibrium) {
        metrics.staticWheelTravel_m = solveStaticEquilibrium(s, layout, settings.gravity_m_s2);
    }
    s.propagate(3);
    s.exitInitialization(settings.algorithm);

    MetricsCollector collector(s, layout);
    s.run(toTicks(stop, "stop time"), settings.algorithm, [&](Ticks t) {
        collector.sample();
        if (observer) {
            observer(t, s);
        }
    });
    collector.finish(metrics);
    for (std::size_t i = 0; i < s.size(); ++i) {
        for (const auto& v : s.instance(i).description().variables) {
            if (v.causality == Causality::output && v.type == VarType::Real) {
                metrics.finalOutputs.push_back(s.instance(i).getReal(v.valueReference));
            }
        }
    }
    if (layout.hull) {
        Instance& hull = s.instance(*layout.hull);
        const auto& md = hull.description();
        if (const auto* v = md.find("driverWeightedRms")) {
            metrics.wkRms_m_s2 = hull.getReal(v->valueReference);
        }
        if (const auto* v = md.find("driverVdv")) {
            metrics.vdv_m_s1_75 = hull.getReal(v->valueReference);
        }
        // The hull's own counts, at its solver's resolution, replace the sampled ones.
        if (const auto* v = md.find("liftoffFraction"); v && v->causality == Causality::output) {
            metrics.liftoffFraction = hull.getAsDouble(*v);
        }
        if (const auto* v = md.find("stopContacts"); v && v->causality == Causality::output) {
            metrics.stopContacts = std::lround(hull.getAsDouble(*v));
        }
    }
    s.terminate();
    metrics.wall_s = seconds(Clock::now() - start);
    return metrics;
}

// ---- sweep ----

std::vector<SweepOutcome> runSweep(const SystemStructure& structure, FmuCache& cache,
                                   std::shared_ptr<LogSink> sink, const RunSettings& settings,
                                   const std::vector<std::vector<Assignment>>& points,
                                   std::size_t threads, const SweepProgress& progress) {
    settings.validate();
    std::vector<SweepOutcome> outcomes(points.size());
    if (points.empty()) {
        return outcomes;
    }
    threads = std::clamp<std::size_t>(threads, 1, points.size());
    std::atomic<std::size_t> next{0};
    std::mutex progressMutex;
    std::size_t done = 0;
    std::vector<std::string> workerErrors(threads);

    auto work = [&](std::size_t worker) {
        std::unique_ptr<Runner> runner;
        try {
            runner = std::make_unique<Runner>(structure, cache, sink,
                                              threads > 1 ? fmt::format("@w{}", worker + 1) : "");
        } catch (const std::exception& e) {
            workerErrors[worker] = e.what();
        }
        for (std::size_t i = next++; i < points.size(); i = next++) {
            SweepOutcome& out = outcomes[i];
            out.assignments = points[i];
            const auto* cancel = settings.algorithm.cancel;
            if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
                out.error = "interrupted before it started";
            } else if (!runner) {
                out.error = workerErrors[worker];
            } else {
                try {
                    out.metrics = runner->run(points[i], settings);
                    out.ok = true;
                } catch (const std::exception& e) {
                    out.error = e.what();
                }
            }
            if (progress) {
                std::lock_guard lock(progressMutex);
                progress(++done, points.size(), i, out);
            }
        }
    };
    if (threads == 1) {
        work(0);
    } else {
        std::vector<std::thread> pool;
        for (std::size_t w = 0; w < threads; ++w) {
            pool.emplace_back(work, w);
        }
        for (auto& t : pool) {
            t.join();
        }
    }
    return outcomes;
}

std::optional<std::pair<double, double>> parabolaVertex(const double x[3], const double y[3]) {
    // y = a x^2 + b x + c through the three points (Lagrange form, divided differences).
    const double d01 = (y[1] - y[0]) / (x[1] - x[0]);
    const double d12 = (y[2] - y[1]) / (x[2] - x[1]);
    const double a = (d12 - d01) / (x[2] - x[0]);
    if (!(a > 0.0)) {
        return std::nullopt;
    }
    const double b = d01 - a * (x[0] + x[1]);
    const double c = y[0] - a * x[0] * x[0] - b * x[0];
    const double xv = -b / (2.0 * a);
    return std::make_pair(xv, c - b * b / (4.0 * a));
}

Optimum findOptimum(std::vector<std::pair<double, double>> xy) {
    Optimum o;
    xy.erase(std::remove_if(
                 xy.begin(), xy.end(),
                 [](const auto& p) { return !std::isfinite(p.first) || !std::isfinite(p.second); }),
             xy.end());
    if (xy.empty()) {
        return o;
    }
    std::sort(xy.begin(), xy.end());
    std::size_t best = 0;
    for (std::size_t i = 1; i < xy.size(); ++i) {
        if (xy[i].second < xy[best].second) {
            best = i;
        }
    }
    o.gridX = o.x = xy[best].first;
    o.gridY = o.y = xy[best].second;
    if (best == 0 || best + 1 == xy.size()) {
        o.atEdge = true;
        return o;
    }
    const double x[3] = {xy[best - 1].first, xy[best].first, xy[best + 1].first};
    const double y[3] = {xy[best - 1].second, xy[best].second, xy[best + 1].second};
    if (const auto v = parabolaVertex(x, y)) {
        o.x = v->first;
        o.y = v->second;
        o.fitted = true;
    }
    return o;
}

}  // namespace cosim
