// hsu-bench's coupling frontier (issue 20, target 2); see bench_coupling.hpp.
#include "bench_coupling.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include <fmt/format.h>

#include "hsuco/ride/columns.hpp"
#include "hsuco/ride/ride.hpp"

namespace bench {

namespace {

constexpr double kTargetError = 1e-3;  // issue 20: |error| <= 0.1 % at the default step

double cpuNow_s() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Scheme {
    std::string name;
    std::function<void(hsuco::AlgorithmOptions&)> apply;
};

std::vector<Scheme> schemes() {
    using hsuco::Coupling;
    return {
        {"jacobi (issue 7)", [](hsuco::AlgorithmOptions& a) { a.coupling = Coupling::Jacobi; }},
        {"gauss-seidel, .ssd order (hull first)",
         [](hsuco::AlgorithmOptions& a) { a.coupling = Coupling::GaussSeidel; }},
        {"feedthrough-first (default)",
         [](hsuco::AlgorithmOptions& a) { a.coupling = Coupling::FeedthroughFirst; }},
    };
}

std::vector<hsuco::Assignment> assignments(const CouplingBenchInput& in) {
    std::vector<hsuco::Assignment> a = {
        {"hull", "groundVelocityAmplitude", fmt::format("{}", in.groundVelocity_m_s)},
        {"hull", "sweepDuration", fmt::format("{}", in.duration_s)}};
    for (int i = 1; i <= 6; ++i) {
        a.push_back({fmt::format("hsu{}", i), "preOrificeDiameter",
                     fmt::format("{}", in.orifice_mm * 1e-3)});
    }
    return a;
}

struct Cell {
    const Scheme* scheme = nullptr;
    double step_s = 0.0;
    std::unique_ptr<hsuco::Runner> runner;
    double error = 0.0;  // a_w / reference - 1
    double wall_s = 1e300, cpu_s = 1e300;
    std::string failure;
};

// One more timed run of `cell` (the minimum of wall and CPU time kept).
void measure(const CouplingBenchInput& in, Cell& cell) {
    if (!cell.failure.empty()) {
        return;
    }
    hsuco::RunSettings s;
    s.algorithm.step_s = cell.step_s;
    cell.scheme->apply(s.algorithm);
    try {
        const double cpu0 = cpuNow_s();
        const hsuco::RunResult m = cell.runner->run(assignments(in), s);
        cell.cpu_s = std::min(cell.cpu_s, cpuNow_s() - cpu0);
        cell.wall_s = std::min(cell.wall_s, m.wall_s);
        const double rms = m.metrics.at(static_cast<std::size_t>(hsuco::ride::Metric::WkRms));
        cell.error = rms / in.reference_m_s2 - 1.0;
    } catch (const std::exception& e) {
        cell.failure = e.what();
    }
}

std::vector<Cell> makeCells(const CouplingBenchInput& in, hsuco::FmuCache& cache,
                            const std::vector<Scheme>& all) {
    std::vector<Cell> cells;
    for (const Scheme& scheme : all) {
        for (const double h_ms : in.steps_ms) {
            Cell c;
            c.scheme = &scheme;
            c.step_s = h_ms * 1e-3;
            c.runner = std::make_unique<hsuco::Runner>(*in.structure, cache, in.sink,
                                                       hsuco::ride::plugin());
            cells.push_back(std::move(c));
        }
    }
    return cells;
}

const Cell* find(const std::vector<Cell>& cells, const Scheme& scheme, double step_s) {
    for (const Cell& c : cells) {
        if (c.scheme == &scheme && std::fabs(c.step_s - step_s) < 1e-12) {
            return &c;
        }
    }
    return nullptr;
}

void printTable(const std::vector<Cell>& cells, const Cell& old) {
    std::printf(
        "| scheme | step (ms) | error vs monolithic | wall (s) | cpu (s) | wall / old 1 ms | "
        "cpu / old 1 ms |\n|---|---|---|---|---|---|---|\n");
    for (const Cell& c : cells) {
        if (!c.failure.empty()) {
            std::printf("| %s | %g | failed: %s | | | | |\n", c.scheme->name.c_str(),
                        c.step_s * 1e3, c.failure.c_str());
            continue;
        }
        std::printf("| %s | %g | %+.3f %% | %.3f | %.3f | %.2f | %.2f |\n", c.scheme->name.c_str(),
                    c.step_s * 1e3, 100 * c.error, c.wall_s, c.cpu_s, c.wall_s / old.wall_s,
                    c.cpu_s / old.cpu_s);
    }
    std::printf("\n");
}

}  // namespace

CouplingVerdict couplingFrontier(const CouplingBenchInput& in) {
    std::printf(
        "== coupling frontier (%g s sweep, dv1 %g mm, V_g %g m/s; reference a_w %.6f; %d "
        "interleaved repeats, minimum) ==\n",
        in.duration_s, in.orifice_mm, in.groundVelocity_m_s, in.reference_m_s2, in.repeat);
    std::fflush(stdout);
    hsuco::FmuCache cache;
    for (const auto& c : in.structure->components) {
        cache.get(c.resolvedSource);  // unpacked once, before any timed run
    }
    const std::vector<Scheme> all = schemes();
    std::vector<Cell> cells = makeCells(in, cache, all);
    for (int r = 0; r < in.repeat; ++r) {
        for (Cell& c : cells) {
            measure(in, c);
        }
    }
    const double defaultStep_s = hsuco::AlgorithmOptions{}.step_s;
    CouplingVerdict v;
    v.target = "<= 0.1 % at 1 ms, cpu <= 1.05 x old 1 ms";
    const Cell* old = find(cells, all.front(), 1e-3);
    const Cell* best = find(cells, all.back(), defaultStep_s);
    if (old == nullptr || best == nullptr) {
        v.measured = "not run";
        v.absolute = "--steps-ms lacks 1";
        return v;
    }
    printTable(cells, *old);
    v.measured = fmt::format("{:+.3f} %", 100 * best->error);
    v.absolute = fmt::format(
        "{} at {} ms: cpu {:.3f} s, wall {:.3f} s; jacobi (issue 7) at 1 ms: {:+.3f} %, cpu "
        "{:.3f} s, wall {:.3f} s",
        all.back().name, defaultStep_s * 1e3, best->cpu_s, best->wall_s, 100 * old->error,
        old->cpu_s, old->wall_s);
    // "no more cost": the same calls per step; CPU time within the repeats' noise (5 %)
    v.met = best->failure.empty() && std::fabs(best->error) <= kTargetError &&
            best->cpu_s <= 1.05 * old->cpu_s;
    return v;
}

}  // namespace bench
