// Reading and binding the [optimize] table of a study file (the rest of the file as
// readStudy reads it): every value checked, every name against NLopt and the system, before
// any run.
#include <nlopt.h>

#include <map>
#include <memory>

#include "hsuco/study/optimize.hpp"
#include "toml_reader.hpp"

namespace hsuco {

namespace fs = std::filesystem;

std::optional<Combine> combineFromName(const std::string& name) {
    if (name == "mean") {
        return Combine::Mean;
    }
    if (name == "max") {
        return Combine::Max;
    }
    return std::nullopt;
}

const char* combineName(Combine c) {
    return c == Combine::Mean ? "mean" : "max";
}

std::size_t OptimizeSpec::metricIndex(const std::string& name) const {
    for (std::size_t i = 0; i < study.metrics.size(); ++i) {
        if (study.metrics[i].name == name) {
            return i;
        }
    }
    throw Error(fmt::format("{}: metric '{}' is not collected", study.where(0), name));
}

namespace {

// Short names of the derivative-free algorithms; any other NLopt name (e.g. "LN_PRAXIS")
// works as NLopt spells it.
const std::map<std::string, std::string, std::less<>> kAlgorithmAliases = {
    {"bobyqa", "LN_BOBYQA"},     {"nelder-mead", "LN_NELDERMEAD"},
    {"sbplx", "LN_SBPLX"},       {"cobyla", "LN_COBYLA"},
    {"praxis", "LN_PRAXIS"},     {"direct", "GN_DIRECT"},
    {"direct-l", "GN_DIRECT_L"}, {"crs2", "GN_CRS2_LM"},
    {"isres", "GN_ISRES"},       {"orig-direct-l", "GN_ORIG_DIRECT_L"}};

double unusedConstraint(unsigned, const double*, double*, void*) {
    return 0.0;
}

class OptimizeReader : public TomlReader {
  public:
    explicit OptimizeReader(OptimizeSpec& spec)
        : TomlReader(spec.study.file.string(),
                     [&spec](std::size_t line) { return spec.study.where(line); }),
          o_(spec) {}

    void read(const toml::table& root) {
        if (const auto* p = root.get("parameter")) {
            fail(*p,
                 "[[parameter]] is for grid studies (hsu-cosim study); the variables of an "
                 "optimisation are [[optimize.variable]]");
        }
        const auto* t = table(root, "optimize", "[optimize]");
        onlyKeys(*t,
                 {"algorithm", "objective", "combine", "max_evaluations", "xtol_rel", "ftol_rel",
                  "seeds", "seed_variable", "fresh_seeds", "variable", "scenario", "constraint"},
                 "[optimize]");
        const toml::node& where = *root.get("optimize");
        readObjective(*t, where);
        readStopping(*t);
        readVariables(*t, where);
        readScenarios(*t);
        readSeeds(*t, where);
        readConstraints(*t);
        readAlgorithm(*t, where);
    }

  private:
    void readObjective(const toml::table& t, const toml::node& where) {
        const auto* n = t.get("objective");
        if (n == nullptr) {
            fail(where,
                 "[optimize] objective is missing: name a metric of the run's metric set or a Real "
                 "output (\"COMPONENT.VARIABLE\", its final value)");
        }
        o_.objective = string(*n, "[optimize] objective");
        o_.objectiveLine = lineOf(*n);
        if (o_.objective.empty()) {
            fail(*n, "[optimize] objective names no metric");
        }
        if (const auto* c = t.get("combine")) {
            const auto v = combineFromName(string(*c, "[optimize] combine"));
            if (!v) {
                fail(*c, fmt::format("[optimize] combine: '{}': expected \"mean\" (weighted) or "
                                     "\"max\" (the worst case)",
                                     *c->value<std::string>()));
            }
            o_.combine = *v;
        }
    }

    void readStopping(const toml::table& t) {
        if (const auto* n = t.get("max_evaluations")) {
            o_.maxEvaluations =
                static_cast<std::size_t>(integer(*n, "[optimize] max_evaluations", 1, 100000));
        }
        for (const auto& [key, field] :
             {std::pair{"xtol_rel", &o_.xtolRel}, std::pair{"ftol_rel", &o_.ftolRel}}) {
            if (const auto* n = t.get(key)) {
                *field = number(*n, fmt::format("[optimize] {}", key));
                if (*field < 0.0) {
                    fail(*n, fmt::format("[optimize] {} must not be negative", key));
                }
            }
        }
    }

    const toml::array& tables(const toml::node& n, const std::string& what) const {
        const auto* arr = n.as_array();
        if (arr == nullptr || arr->empty() || !arr->is_array_of_tables()) {
            fail(n, fmt::format("{}: expected [[{}]] tables", what, what));
        }
        return *arr;
    }

    void readVariables(const toml::table& t, const toml::node& where) {
        const auto* n = t.get("variable");
        if (n == nullptr) {
            fail(where, "[optimize]: no [[optimize.variable]] to optimise");
        }
        for (const auto& node : tables(*n, "optimize.variable")) {
            const auto& v = *node.as_table();
            const std::string what = fmt::format("variable {}", o_.variables.size() + 1);
            onlyKeys(v, {"variable", "column", "scale", "bounds", "start"}, what);
            OptimizeVariable x;
            x.parameter.variable = required(v, node, "variable", what);
            x.parameter.line = lineOf(*v.get("variable"));
            x.parameter.column = x.parameter.variable;
            if (const auto* c = v.get("column")) {
                x.parameter.column = string(*c, what + ": column");
            }
            if (const auto* s = v.get("scale")) {
                x.parameter.scale = number(*s, what + ": scale");
                if (x.parameter.scale == 0.0) {
                    fail(*s, what + ": scale must not be zero");
                }
            }
            readBounds(v, node, what + " ('" + x.parameter.variable + "')", x);
            for (const auto& other : o_.variables) {
                if (other.parameter.variable == x.parameter.variable ||
                    other.parameter.column == x.parameter.column) {
                    fail(node, fmt::format("{}: '{}' is already optimised (line {})", what,
                                           x.parameter.variable, other.parameter.line));
                }
            }
            o_.variables.push_back(std::move(x));
        }
    }

    std::string required(const toml::table& t, const toml::node& where, const char* key,
                         const std::string& what) const {
        const auto* n = t.get(key);
        if (n == nullptr) {
            fail(where, fmt::format("{}: '{}' is missing", what, key));
        }
        return string(*n, fmt::format("{}: {}", what, key));
    }

    void readBounds(const toml::table& v, const toml::node& node, const std::string& what,
                    OptimizeVariable& x) const {
        const auto* b = v.get("bounds");
        const auto* arr = b != nullptr ? b->as_array() : nullptr;
        if (arr == nullptr || arr->size() != 2) {
            fail(b != nullptr ? *b : node, what + ": bounds: expected [LOWER, UPPER]");
        }
        x.lower = number(*arr->get(0), what + ": bounds");
        x.upper = number(*arr->get(1), what + ": bounds");
        if (!(x.upper > x.lower)) {
            fail(*b, fmt::format("{}: bounds reversed or empty: [{}, {}] (need LOWER < UPPER)",
                                 what, x.lower, x.upper));
        }
        const auto* s = v.get("start");
        if (s == nullptr) {
            fail(node, what + ": 'start' is missing");
        }
        x.start = number(*s, what + ": start");
        if (x.start < x.lower || x.start > x.upper) {
            fail(*s, fmt::format("{}: start {} is outside its bounds [{}, {}]", what, x.start,
                                 x.lower, x.upper));
        }
    }

    void readScenarios(const toml::table& t) {
        const auto* n = t.get("scenario");
        if (n == nullptr) {
            o_.scenarios.push_back({"all", 1.0, {}, 0});  // the [set] values alone
            return;
        }
        for (const auto& node : tables(*n, "optimize.scenario")) {
            const auto& s = *node.as_table();
            const std::string what = fmt::format("scenario {}", o_.scenarios.size() + 1);
            onlyKeys(s, {"name", "weight", "set"}, what);
            OptimizeScenario sc;
            sc.line = lineOf(node);
            sc.name = required(s, node, "name", what);
            if (const auto* w = s.get("weight")) {
                sc.weight = number(*w, what + ": weight");
                if (!(sc.weight > 0.0)) {
                    fail(*w, what + ": weight must be positive");
                }
            }
            if (const auto* set = table(s, "set", what + ": set")) {
                for (const auto& [k, v] : *set) {
                    StudyParameter p;
                    p.variable = std::string(k.str());
                    p.column = p.variable;
                    p.line = lineOf(v);
                    p.values = {number(v, fmt::format("{}: set {}", what, p.variable))};
                    sc.set.push_back(std::move(p));
                }
            }
            for (const auto& other : o_.scenarios) {
                if (other.name == sc.name) {
                    fail(node, fmt::format("{}: name '{}' is used twice", what, sc.name));
                }
            }
            o_.scenarios.push_back(std::move(sc));
        }
    }

    void readSeeds(const toml::table& t, const toml::node& where) {
        if (const auto* f = t.get("fresh_seeds")) {
            if (!f->is_boolean()) {
                fail(*f, "[optimize] fresh_seeds: expected true or false");
            }
            o_.freshSeeds = *f->value<bool>();
        }
        const auto* s = t.get("seeds");
        const auto* v = t.get("seed_variable");
        if ((s == nullptr) != (v == nullptr)) {
            fail(where,
                 "[optimize]: 'seeds' and 'seed_variable' go together (the seed values "
                 "and the FMU variable that takes them)");
        }
        if (s == nullptr) {
            return;
        }
        const auto* arr = s->as_array();
        if (arr == nullptr || arr->empty()) {
            fail(*s, "[optimize] seeds: expected a non-empty list of integers");
        }
        for (const auto& x : *arr) {
            o_.seeds.push_back(integer(x, "[optimize] seeds", 0, INT32_MAX));
        }
        StudyParameter p;
        p.variable = string(*v, "[optimize] seed_variable");
        p.column = "seed";
        p.line = lineOf(*v);
        o_.seedVariable = p;
    }

    void readConstraints(const toml::table& t) {
        const auto* n = t.get("constraint");
        if (n == nullptr) {
            return;
        }
        for (const auto& node : tables(*n, "optimize.constraint")) {
            const auto& c = *node.as_table();
            const std::string what = fmt::format("constraint {}", o_.constraints.size() + 1);
            onlyKeys(c, {"metric", "max"}, what);
            OptimizeConstraint x;
            x.metric = required(c, node, "metric", what);
            x.line = lineOf(*c.get("metric"));
            const auto* m = c.get("max");
            if (m == nullptr) {
                fail(node, what + ": 'max' is missing (the metric's bound, worst scenario)");
            }
            x.max = number(*m, what + ": max");
            o_.constraints.push_back(std::move(x));
        }
    }

    void readAlgorithm(const toml::table& t, const toml::node& where) {
        const auto* n = t.get("algorithm");
        if (n == nullptr) {
            fail(where,
                 "[optimize] algorithm is missing (e.g. \"bobyqa\", \"nelder-mead\", "
                 "\"direct-l\", or an NLopt name such as \"LN_SBPLX\")");
        }
        const std::string name = string(*n, "[optimize] algorithm");
        const auto alias = kAlgorithmAliases.find(name);
        o_.algorithm = alias != kAlgorithmAliases.end() ? alias->second : name;
        const nlopt_algorithm a = nlopt_algorithm_from_string(o_.algorithm.c_str());
        if (static_cast<int>(a) < 0) {
            std::vector<std::string> known;
            for (const auto& [k, v] : kAlgorithmAliases) {
                known.push_back(k);
            }
            fail(*n, fmt::format("[optimize] algorithm '{}' is not an NLopt algorithm (known: "
                                 "{}, or NLopt's own names such as LN_SBPLX)",
                                 name, fmt::join(known, ", ")));
        }
        if (o_.algorithm[1] == 'D') {
            fail(*n, fmt::format("[optimize] algorithm '{}' needs gradients, which a "
                                 "simulation does not give: use a derivative-free one (LN_*, "
                                 "GN_*)",
                                 name));
        }
        checkConstraintsSupported(a, *n, name);
    }

    // NLopt itself says whether the algorithm takes inequality constraints.
    void checkConstraintsSupported(nlopt_algorithm a, const toml::node& n,
                                   const std::string& name) const {
        if (o_.constraints.empty()) {
            return;
        }
        const std::unique_ptr<nlopt_opt_s, void (*)(nlopt_opt)> opt(
            nlopt_create(a, static_cast<unsigned>(o_.variables.size())), nlopt_destroy);
        if (opt == nullptr || nlopt_add_inequality_constraint(opt.get(), unusedConstraint, nullptr,
                                                              0.0) != NLOPT_SUCCESS) {
            fail(n, fmt::format("[optimize] algorithm '{}' takes no constraints (line {}): use "
                                "\"cobyla\" or \"isres\"",
                                name, o_.constraints.front().line));
        }
    }

    OptimizeSpec& o_;
};

void addMetric(Study& study, const std::string& name, std::size_t line) {
    for (const auto& m : study.metrics) {
        if (m.name == name) {
            return;
        }
    }
    study.metrics.push_back({name, line, std::nullopt, std::nullopt, false});
}

}  // namespace

OptimizeSpec readOptimizeStudy(const fs::path& file) {
    OptimizeSpec spec;
    spec.study = readStudy(file);
    if (!spec.study.optimize) {
        throw Error(fmt::format("{}: no [optimize] table (a grid study: run hsu-cosim study)",
                                file.string()));
    }
    toml::table root;
    try {
        root = toml::parse_file(file.string());
    } catch (const toml::parse_error& e) {  // readStudy parsed it already; for completeness
        throw Error(fmt::format("{}:{}: {}", file.string(), e.source().begin.line,
                                std::string(e.description())));
    }
    OptimizeReader(spec).read(root);
    return spec;
}

void bindOptimize(OptimizeSpec& spec, const SystemStructure& structure, FmuCache& cache,
                  const std::vector<MetricInfo>& metricSet) {
    if (spec.study.metrics.empty()) {  // no [metrics]: the plug-in's set, then ours
        for (const auto& m : metricSet) {
            if (m.byDefault) {
                addMetric(spec.study, m.name, 0);
            }
        }
    }
    addMetric(spec.study, spec.objective, spec.objectiveLine);
    for (const auto& c : spec.constraints) {
        addMetric(spec.study, c.metric, c.line);
    }
    // Bound as a grid study's parameters would be (settable, Real or Integer, components).
    Study probe = spec.study;
    for (const auto& v : spec.variables) {
        probe.parameters.push_back(v.parameter);
    }
    for (const auto& s : spec.scenarios) {
        probe.parameters.insert(probe.parameters.end(), s.set.begin(), s.set.end());
    }
    if (spec.seedVariable) {
        probe.parameters.push_back(*spec.seedVariable);
    }
    bindStudy(probe, structure, cache, metricSet);
    spec.study.metrics = probe.metrics;
    std::size_t k = 0;
    for (auto& v : spec.variables) {
        v.parameter.components = probe.parameters[k++].components;
    }
    for (auto& s : spec.scenarios) {
        for (auto& p : s.set) {
            p.components = probe.parameters[k++].components;
        }
    }
    if (spec.seedVariable) {
        spec.seedVariable->components = probe.parameters[k].components;
    }
}

}  // namespace hsuco
