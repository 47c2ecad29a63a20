// Binding a study to a system: every name checked against the system's variables and the
// plug-in's metric set, the nearest valid name on a mismatch.
#include <algorithm>
#include <map>
#include <set>

#include <fmt/format.h>

#include "hsuco/import/error.hpp"
#include "hsuco/study/study.hpp"

namespace hsuco {

namespace {

bool settable(const ScalarVariable& v) {
    return v.causality == Causality::Parameter || v.causality == Causality::Input;
}

struct Names {
    std::vector<std::string> all;  // candidates for "nearest"
};

std::string nearest(const std::string& name, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t d = SIZE_MAX;
    for (const auto& c : candidates) {
        const std::size_t e = editDistance(name, c);
        if (e < d) {
            d = e;
            best = c;
        }
    }
    return best;
}

// Components that take `name` (COMPONENT.VARIABLE or a bare VARIABLE), as --set resolves it;
// empty when none.
std::vector<std::string> resolve(const std::string& name, const SystemStructure& structure,
                                 FmuCache& cache, bool (*ok)(const ScalarVariable&)) {
    std::vector<std::string> out;
    const auto dot = name.find('.');
    if (dot != std::string::npos && structure.find(name.substr(0, dot)) != nullptr) {
        const auto* c = structure.find(name.substr(0, dot));
        const auto* v = cache.get(c->resolvedSource)->description().find(name.substr(dot + 1));
        if (v != nullptr && ok(*v)) {
            out.push_back(c->name);
        }
        return out;
    }
    for (const auto& c : structure.components) {
        const auto* v = cache.get(c.resolvedSource)->description().find(name);
        if (v != nullptr && ok(*v)) {
            out.push_back(c.name);
        }
    }
    return out;
}

std::vector<std::string> candidates(const SystemStructure& structure, FmuCache& cache,
                                    bool (*ok)(const ScalarVariable&)) {
    std::set<std::string> names;
    for (const auto& c : structure.components) {
        for (const auto& v : cache.get(c.resolvedSource)->description().variables) {
            if (ok(v)) {
                names.insert(c.name + "." + v.name);
                names.insert(v.name);
            }
        }
    }
    return {names.begin(), names.end()};
}

bool realOutput(const ScalarVariable& v) {
    return v.causality == Causality::Output && v.type == VarType::Real;
}

// "study.toml:12: parameter 'x' is not a settable variable of the system '...'; nearest: 'y'".
Error unknownName(const Study& study, const SystemStructure& structure, std::size_t line,
                  const std::string& what, const std::string& name,
                  const std::vector<std::string>& names) {
    return Error(fmt::format("{}: {} '{}' is not a {} of the system '{}'; nearest: '{}'",
                             study.where(line), what, name,
                             what == "metric" ? "metric or Real output" : "settable variable",
                             structure.file.string(), nearest(name, names)));
}

// Parameters and [set]: settable variables; parameters Real or Integer.
void bindSettable(Study& study, const SystemStructure& structure, FmuCache& cache) {
    const auto settableNames = candidates(structure, cache, settable);
    for (auto& p : study.parameters) {
        p.components = resolve(p.variable, structure, cache, settable);
        if (p.components.empty()) {
            throw unknownName(study, structure, p.line, "parameter", p.variable, settableNames);
        }
        for (const auto& c : p.components) {
            const auto* comp = structure.find(c);
            const auto dot = p.variable.find('.');
            const std::string var =
                dot != std::string::npos && structure.find(p.variable.substr(0, dot)) != nullptr
                    ? p.variable.substr(dot + 1)
                    : p.variable;
            const auto* v = cache.get(comp->resolvedSource)->description().find(var);
            if (v->type != VarType::Real && v->type != VarType::Integer) {
                throw Error(fmt::format("{}: parameter '{}': {}.{} is {}, not Real or Integer",
                                        study.where(p.line), p.variable, c, var,
                                        toString(v->type)));
            }
        }
    }
    for (const auto& s : study.set) {
        if (resolve(s.name, structure, cache, settable).empty()) {
            throw unknownName(study, structure, s.line, "[set] name", s.name, settableNames);
        }
    }
}

// Metrics: the plug-in's set, or COMPONENT.VARIABLE of a Real output (its final value).
void bindMetrics(Study& study, const SystemStructure& structure, FmuCache& cache,
                 const std::vector<MetricInfo>& metricSet) {
    if (study.metrics.empty()) {
        for (const auto& m : metricSet) {
            if (m.byDefault) {
                study.metrics.push_back({m.name, 0, std::nullopt, std::nullopt, false});
            }
        }
    }
    std::vector<std::string> metricNames;
    for (const auto& m : metricSet) {
        metricNames.push_back(m.name);
    }
    std::map<std::string, std::size_t> finalIndex;
    std::size_t k = 0;
    for (const auto& c : structure.components) {
        for (const auto& v : cache.get(c.resolvedSource)->description().variables) {
            if (realOutput(v)) {
                metricNames.push_back(c.name + "." + v.name);
                finalIndex[c.name + "." + v.name] = k;
                ++k;
            }
        }
    }
    for (auto& m : study.metrics) {
        const auto own = std::find_if(metricSet.begin(), metricSet.end(),
                                      [&](const MetricInfo& x) { return x.name == m.name; });
        if (own != metricSet.end()) {
            m.pluginMetric = static_cast<std::size_t>(own - metricSet.begin());
            m.count = own->count;
            continue;
        }
        const auto it = finalIndex.find(m.name);
        if (it == finalIndex.end()) {
            throw unknownName(study, structure, m.line, "metric", m.name, metricNames);
        }
        m.finalOutput = it->second;
    }
}

}  // namespace

void bindStudy(Study& study, const SystemStructure& structure, FmuCache& cache,
               const std::vector<MetricInfo>& metricSet) {
    bindSettable(study, structure, cache);
    bindMetrics(study, structure, cache, metricSet);
    for (const auto& m : study.metrics) {
        for (const auto& p : study.parameters) {
            if (p.column == m.name) {
                throw Error(
                    fmt::format("{}: '{}' is both a parameter column (line {}) and a "
                                "metric",
                                study.where(m.line), m.name, p.line));
            }
        }
    }
}

std::string nearestSettableName(const std::string& name, const SystemStructure& structure,
                                FmuCache& cache) {
    return nearest(name, candidates(structure, cache, settable));
}

}  // namespace hsuco
