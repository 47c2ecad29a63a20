// The optimiser: NLopt asks for the objective at x; one evaluation is the scenarios x seeds
// as one batch of points through the study engine (this rank's threads and, under MPI, the
// other ranks'), journalled point by point; a resumed run reads an evaluation's points back
// instead of running them (NLopt is deterministic: it asks for the same x again).
#include <nlopt.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "hsuco/import/error.hpp"
#include "hsuco/study/optimize.hpp"
#include "hsuco/study/session.hpp"
#include "hsuco/study/writers.hpp"

namespace hsuco {

namespace {

std::string xText(const std::vector<double>& x) {
    std::string s;
    for (const double v : x) {
        s += s.empty() ? "" : " ";
        s += number(v);
    }
    return s;
}

}  // namespace

Optimizer::Optimizer(const OptimizeSpec& spec, PointPlan base, std::vector<Assignment> common,
                     ExecOptions exec, Cluster* cluster)
    : spec_(spec),
      base_(std::move(base)),
      common_(std::move(common)),
      exec_(std::move(exec)),
      cluster_(cluster) {
    base_.metrics = spec.study.metrics;
    exec_.threads = std::max<std::size_t>(1, std::min(exec_.threads, spec.pointsPerEvaluation()));
}

std::vector<std::vector<Assignment>> Optimizer::points(const std::vector<double>& x,
                                                       std::size_t evaluation) const {
    std::vector<std::vector<Assignment>> out;
    const std::size_t seeds = std::max<std::size_t>(1, spec_.seeds.size());
    for (const auto& s : spec_.scenarios) {
        for (std::size_t k = 0; k < seeds; ++k) {
            std::vector<Assignment> a = common_;
            for (const auto& p : s.set) {
                appendAssignments(p, p.values.front(), a);
            }
            if (spec_.seedVariable) {
                // Common random numbers: the same seeds at every evaluation; fresh_seeds (for
                // comparison only) shifts them by 1000 per evaluation.
                const auto shift =
                    spec_.freshSeeds ? 1000 * static_cast<std::int64_t>(evaluation) : 0;
                appendAssignments(*spec_.seedVariable, static_cast<double>(spec_.seeds[k] + shift),
                                  a);
            }
            for (std::size_t i = 0; i < x.size(); ++i) {
                appendAssignments(spec_.variables[i].parameter, x[i], a);
            }
            out.push_back(std::move(a));
        }
    }
    return out;
}

PointPlan Optimizer::plan(const std::vector<double>& x, std::size_t evaluation) const {
    PointPlan p = base_;
    p.points = points(x, evaluation);
    p.fingerprint = fmt::format("{}evaluation {}: {}\n", base_.fingerprint, evaluation, xText(x));
    return p;
}

Evaluation Optimizer::evaluate(const std::vector<double>& x, std::size_t evaluation,
                               Journal* journal) const {
    const PointPlan p = plan(x, evaluation);
    const std::size_t n = p.points.size();
    std::vector<ResultRow> rows(n);
    std::vector<bool> done(n, false);
    std::size_t resumed = 0;
    for (std::size_t j = 0; j < n; ++j) {
        rows[j].index = j;
        rows[j].error = "interrupted before it started";
        if (journal == nullptr) {
            continue;
        }
        if (const auto it = journal->previous().find(evaluation * n + j);
            it != journal->previous().end()) {
            rows[j] = it->second;
            rows[j].index = j;
            done[j] = true;
            ++resumed;
        }
    }
    if (resumed < n) {
        std::unique_ptr<SessionCluster> session;
        if (cluster_ != nullptr) {
            noteRanks(*cluster_, fmt::format("eval {} {}", evaluation, xText(x)));
            session = std::make_unique<SessionCluster>(*cluster_, evaluation);
        }
        executePoints(
            p, exec_, done, session.get(),
            [&](const ResultRow& r) {
                rows[r.index] = r;
                if (journal != nullptr) {
                    ResultRow g = r;
                    g.index = evaluation * n + r.index;
                    journal->append(g);
                }
            },
            [&](const std::string& text) {
                if (onNote) {
                    onNote(text);
                }
            });
        if (cluster_ != nullptr) {
            noteRanks(*cluster_, "end");
        }
    }
    Evaluation e = combine(evaluation, x, rows);
    e.resumed = resumed;
    return e;
}

Evaluation Optimizer::combine(std::size_t evaluation, const std::vector<double>& x,
                              const std::vector<ResultRow>& rows) const {
    Evaluation e;
    e.index = evaluation;
    e.x = x;
    const std::size_t seeds = std::max<std::size_t>(1, spec_.seeds.size());
    const std::size_t metrics = spec_.study.metrics.size();
    const std::size_t obj = spec_.metricIndex(spec_.objective);
    double weights = 0.0, sum = 0.0;
    e.worst = -std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < spec_.scenarios.size(); ++s) {
        std::vector<double> mean(metrics, 0.0);
        for (std::size_t k = 0; k < seeds; ++k) {
            const ResultRow& r = rows[s * seeds + k];
            e.interrupted = e.interrupted || r.state == ResultRow::State::NotRun;
            if (r.state != ResultRow::State::Ok && e.error.empty()) {
                e.error = fmt::format(
                    "scenario '{}'{}: {}", spec_.scenarios[s].name,
                    spec_.seeds.empty() ? std::string() : fmt::format(" seed {}", spec_.seeds[k]),
                    r.state == ResultRow::State::NotRun ? "not run (interrupted)" : r.error);
            }
            for (std::size_t m = 0; m < metrics && r.state == ResultRow::State::Ok; ++m) {
                mean[m] += r.values[m] / static_cast<double>(seeds);
            }
        }
        if (e.error.empty() && !std::isfinite(mean[obj])) {
            e.error = fmt::format(
                "scenario '{}': the objective '{}' is not a finite number "
                "(the system does not compute it?)",
                spec_.scenarios[s].name, spec_.objective);
        }
        weights += spec_.scenarios[s].weight;
        sum += spec_.scenarios[s].weight * mean[obj];
        e.worst = std::max(e.worst, mean[obj]);
        e.scenarioMean.push_back(std::move(mean));
    }
    e.mean = sum / weights;
    e.objective = spec_.combine == Combine::Mean ? e.mean : e.worst;
    for (const auto& c : spec_.constraints) {
        const std::size_t m = spec_.metricIndex(c.metric);
        double worst = -std::numeric_limits<double>::infinity();
        for (const auto& sm : e.scenarioMean) {
            worst = std::max(worst, sm[m]);
        }
        e.constraints.push_back(worst);
    }
    e.ok = e.error.empty();
    return e;
}

namespace {

struct RunState {
    const Optimizer* optimizer;
    const OptimizeSpec* spec;
    Journal* journal;
    const std::function<void(const Evaluation&)>* onEvaluation;
    OptimizeResult* result;
    nlopt_opt opt;
};

bool feasible(const OptimizeSpec& spec, const Evaluation& e) {
    for (std::size_t i = 0; i < spec.constraints.size(); ++i) {
        if (e.constraints[i] > spec.constraints[i].max) {
            return false;
        }
    }
    return e.ok;
}

// The evaluation at x: the last one if NLopt asks again (a constraint after the objective).
const Evaluation* evaluationAt(RunState& st, const double* xp, unsigned n) {
    const std::vector<double> x(xp, xp + n);
    auto& h = st.result->history;
    if (!h.empty() && h.back().x == x) {
        return &h.back();
    }
    if (h.size() >= st.spec->maxEvaluations) {
        nlopt_force_stop(st.opt);
        return nullptr;
    }
    Evaluation next = st.optimizer->evaluate(x, h.size(), st.journal);
    if (next.interrupted) {  // incomplete: its finished points are in the journal
        st.result->interrupted = true;
        st.result->stopReason = "interrupted";
        nlopt_force_stop(st.opt);
        return nullptr;
    }
    h.push_back(std::move(next));
    const Evaluation& e = h.back();
    if (*st.onEvaluation) {
        (*st.onEvaluation)(e);
    }
    if (!e.ok) {
        st.result->failed = true;
        st.result->stopReason = e.error;
        nlopt_force_stop(st.opt);
        return nullptr;
    }
    if (feasible(*st.spec, e) &&
        (!st.result->best || e.objective < h[*st.result->best].objective)) {
        st.result->best = h.size() - 1;
    }
    return &e;
}

double objectiveAt(unsigned n, const double* x, double* /*grad*/, void* data) {
    const Evaluation* e = evaluationAt(*static_cast<RunState*>(data), x, n);
    return e != nullptr ? e->objective : HUGE_VAL;
}

struct ConstraintData {
    RunState* state;
    std::size_t index;
};

double constraintAt(unsigned n, const double* x, double* /*grad*/, void* data) {
    auto* c = static_cast<ConstraintData*>(data);
    const Evaluation* e = evaluationAt(*c->state, x, n);
    return e != nullptr ? e->constraints[c->index] - c->state->spec->constraints[c->index].max
                        : HUGE_VAL;
}

std::string resultText(nlopt_result r) {
    switch (r) {
        case NLOPT_SUCCESS:
            return "success";
        case NLOPT_STOPVAL_REACHED:
            return "stopval reached";
        case NLOPT_FTOL_REACHED:
            return "ftol_rel reached";
        case NLOPT_XTOL_REACHED:
            return "xtol_rel reached";
        case NLOPT_MAXEVAL_REACHED:
            return "max_evaluations reached";
        case NLOPT_MAXTIME_REACHED:
            return "max time reached";
        case NLOPT_ROUNDOFF_LIMITED:
            return "roundoff limited";
        case NLOPT_FORCED_STOP:
            return "forced stop";
        default:
            return fmt::format("NLopt failure ({})", nlopt_result_to_string(r));
    }
}

}  // namespace

OptimizeResult Optimizer::run(Journal* journal,
                              const std::function<void(const Evaluation&)>& onEvaluation) {
    OptimizeResult result;
    const auto n = static_cast<unsigned>(spec_.variables.size());
    const std::unique_ptr<nlopt_opt_s, void (*)(nlopt_opt)> opt(
        nlopt_create(nlopt_algorithm_from_string(spec_.algorithm.c_str()), n), nlopt_destroy);
    std::vector<double> lower, upper, x;
    for (const auto& v : spec_.variables) {
        lower.push_back(v.lower);
        upper.push_back(v.upper);
        x.push_back(v.start);
    }
    RunState st{this, &spec_, journal, &onEvaluation, &result, opt.get()};
    nlopt_srand(1);  // the stochastic algorithms (CRS2, ISRES): the same run every time
    nlopt_set_lower_bounds(opt.get(), lower.data());
    nlopt_set_upper_bounds(opt.get(), upper.data());
    nlopt_set_maxeval(opt.get(), static_cast<int>(spec_.maxEvaluations));
    nlopt_set_xtol_rel(opt.get(), spec_.xtolRel);
    nlopt_set_ftol_rel(opt.get(), spec_.ftolRel);
    nlopt_set_min_objective(opt.get(), objectiveAt, &st);
    std::vector<ConstraintData> cd;
    for (std::size_t i = 0; i < spec_.constraints.size(); ++i) {
        cd.push_back({&st, i});
    }
    for (auto& c : cd) {
        nlopt_add_inequality_constraint(opt.get(), constraintAt, &c, 0.0);
    }
    double f = 0.0;
    const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &f);
    if (result.stopReason.empty()) {
        result.stopReason = result.history.size() >= spec_.maxEvaluations && r == NLOPT_FORCED_STOP
                                ? resultText(NLOPT_MAXEVAL_REACHED)
                                : resultText(r);
    }
    return result;
}

void Optimizer::serve() const {
    serveSessions(
        *cluster_, "eval", [this](std::size_t evaluation, std::istream& in, Cluster& batch) {
            std::vector<double> x;
            for (std::string v; in >> v;) {
                double d = 0.0;
                std::from_chars(v.data(), v.data() + v.size(), d);  // number()'s text, exactly
                x.push_back(d);
            }
            executePoints(plan(x, evaluation), exec_, {}, &batch, {}, {});
        });
}

void Optimizer::finish() const {
    if (cluster_ != nullptr) {
        noteRanks(*cluster_, "done");
    }
}

}  // namespace hsuco
