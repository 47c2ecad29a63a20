#include "hsuco/import/model_description.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include <fmt/format.h>

#include "hsuco/import/error.hpp"
#include "hsuco/import/xml.hpp"

namespace hsuco {

std::string_view toString(VarType t) {
    switch (t) {
        case VarType::Real:
            return "Real";
        case VarType::Integer:
            return "Integer";
        case VarType::Boolean:
            return "Boolean";
        case VarType::String:
            return "String";
        case VarType::Enumeration:
            return "Enumeration";
    }
    return "?";
}

std::string_view toString(Causality c) {
    switch (c) {
        case Causality::Parameter:
            return "parameter";
        case Causality::CalculatedParameter:
            return "calculatedParameter";
        case Causality::Input:
            return "input";
        case Causality::Output:
            return "output";
        case Causality::Local:
            return "local";
        case Causality::Independent:
            return "independent";
    }
    return "?";
}

std::string_view toString(Variability v) {
    switch (v) {
        case Variability::Constant:
            return "constant";
        case Variability::Fixed:
            return "fixed";
        case Variability::Tunable:
            return "tunable";
        case Variability::Discrete:
            return "discrete";
        case Variability::Continuous:
            return "continuous";
    }
    return "?";
}

const ScalarVariable* ModelDescription::find(std::string_view name) const {
    for (const auto& v : variables) {
        if (v.name == name) {
            return &v;
        }
    }
    return nullptr;
}

const ScalarVariable& ModelDescription::at(std::string_view name) const {
    if (const auto* v = find(name)) {
        return *v;
    }
    throw Error(fmt::format("{}: no variable '{}' in the model description", source, name));
}

const ScalarVariable& ModelDescription::require(std::string_view name, VarType type,
                                                std::initializer_list<Causality> causalities,
                                                const char* unit) const {
    const ScalarVariable& v = at(name);
    if (v.type != type) {
        throw Error(fmt::format("{}: variable '{}' is {}, expected {}", source, name,
                                toString(v.type), toString(type)));
    }
    bool causalityOk = causalities.size() == 0;
    std::string wanted;
    for (Causality c : causalities) {
        causalityOk = causalityOk || v.causality == c;
        wanted += (wanted.empty() ? "" : " or ") + std::string(toString(c));
    }
    if (!causalityOk) {
        throw Error(fmt::format("{}: variable '{}' has causality {}, expected {}", source, name,
                                toString(v.causality), wanted));
    }
    if (unit != nullptr && v.unit != unit) {
        throw Error(fmt::format("{}: variable '{}' has unit '{}', expected '{}'", source, name,
                                v.unit, unit));
    }
    return v;
}

namespace {

// A value quoted in a message: long ones (a 10 MB attribute) are cut, with their size given.
std::string shown(std::string_view text) {
    constexpr std::size_t kShown = 64;
    if (text.size() <= kShown) {
        return fmt::format("\"{}\"", text);
    }
    return fmt::format("\"{}...\" ({} bytes)", text.substr(0, kShown), text.size());
}

// Longer variable names are refused (FMI sets no limit; a name of megabytes is an attack or a
// broken generator, and would flood every message naming the variable).
constexpr std::size_t kMaxNameBytes = 4096;

bool boolAttr(const xmlNode* n, const char* attr, const std::string& source) {
    const auto text = xml::attribute(n, attr);
    if (!text) {
        return false;
    }
    const auto b = xml::toBool(*text);
    if (!b) {
        throw Error(
            fmt::format("{}: attribute {}={} is not a boolean", source, attr, shown(*text)));
    }
    return *b;
}

std::optional<double> realAttr(const xmlNode* n, const char* attr, const std::string& source) {
    const auto text = xml::attribute(n, attr);
    if (!text) {
        return std::nullopt;
    }
    const auto d = xml::toDouble(*text);
    if (!d) {
        throw Error(
            fmt::format("{}: attribute {}={} is not a number (or out of the range of a "
                        "double)",
                        source, attr, shown(*text)));
    }
    return d;
}

// A <DefaultExperiment> value: finite, and (stepSize, tolerance) > 0.
std::optional<double> experimentAttr(const xmlNode* n, const char* attr, const std::string& source,
                                     bool positive) {
    const auto d = realAttr(n, attr, source);
    if (d && (!std::isfinite(*d) || (positive && !(*d > 0.0)))) {
        throw Error(fmt::format("{}: DefaultExperiment {}=\"{}\" must be a finite number{}", source,
                                attr, *d, positive ? " > 0" : ""));
    }
    return d;
}

Causality parseCausality(const std::string& s, const std::string& source, const std::string& var) {
    static const std::pair<const char*, Causality> kTable[] = {
        {"parameter", Causality::Parameter},
        {"calculatedParameter", Causality::CalculatedParameter},
        {"input", Causality::Input},
        {"output", Causality::Output},
        {"local", Causality::Local},
        {"independent", Causality::Independent}};
    for (const auto& [text, c] : kTable) {
        if (s == text) {
            return c;
        }
    }
    throw Error(fmt::format("{}: variable '{}': unknown causality {}", source, var, shown(s)));
}

Variability parseVariability(const std::string& s, const std::string& source,
                             const std::string& var) {
    static const std::pair<const char*, Variability> kTable[] = {
        {"constant", Variability::Constant},
        {"fixed", Variability::Fixed},
        {"tunable", Variability::Tunable},
        {"discrete", Variability::Discrete},
        {"continuous", Variability::Continuous}};
    for (const auto& [text, v] : kTable) {
        if (s == text) {
            return v;
        }
    }
    throw Error(fmt::format("{}: variable '{}': unknown variability {}", source, var, shown(s)));
}

}  // namespace

namespace {

// The <CoSimulation> element's attributes.
CoSimulationCapabilities readCapabilities(const xmlNode* cs, const std::string& source) {
    CoSimulationCapabilities caps;
    caps.modelIdentifier = xml::attribute(cs, "modelIdentifier").value_or("");
    if (caps.modelIdentifier.empty() ||
        caps.modelIdentifier.find_first_of("/\\.") != std::string::npos) {
        throw Error(
            fmt::format("{}: CoSimulation modelIdentifier=\"{}\" is missing or not a plain "
                        "file name",
                        source, caps.modelIdentifier));
    }
    caps.needsExecutionTool = boolAttr(cs, "needsExecutionTool", source);
    caps.canHandleVariableCommunicationStepSize =
        boolAttr(cs, "canHandleVariableCommunicationStepSize", source);
    caps.canInterpolateInputs = boolAttr(cs, "canInterpolateInputs", source);
    if (const auto order = xml::attribute(cs, "maxOutputDerivativeOrder")) {
        const auto v = xml::toInteger(*order);
        if (!v || *v < 0 || *v > 100) {
            throw Error(fmt::format("{}: maxOutputDerivativeOrder=\"{}\" is not a small integer",
                                    source, *order));
        }
        caps.maxOutputDerivativeOrder = static_cast<int>(*v);
    }
    caps.canRunAsynchronuously = boolAttr(cs, "canRunAsynchronuously", source);
    caps.canBeInstantiatedOnlyOncePerProcess =
        boolAttr(cs, "canBeInstantiatedOnlyOncePerProcess", source);
    caps.canNotUseMemoryManagementFunctions =
        boolAttr(cs, "canNotUseMemoryManagementFunctions", source);
    caps.canGetAndSetFMUstate = boolAttr(cs, "canGetAndSetFMUstate", source);
    caps.canSerializeFMUstate = boolAttr(cs, "canSerializeFMUstate", source);
    caps.providesDirectionalDerivative = boolAttr(cs, "providesDirectionalDerivative", source);
    return caps;
}

// One <ScalarVariable> (its name not among `names`, then added): name, value reference, causality,
// variability, type, unit and start.
ScalarVariable readScalarVariable(const xmlNode* n, const std::string& source,
                                  std::set<std::string>& names) {
    ScalarVariable v;
    v.name = xml::attribute(n, "name").value_or("");
    if (v.name.empty()) {
        throw Error(fmt::format("{}: line {}: ScalarVariable without a name", source, n->line));
    }
    if (v.name.size() > kMaxNameBytes) {
        throw Error(fmt::format("{}: line {}: ScalarVariable name {} is longer than {} bytes",
                                source, n->line, shown(v.name), kMaxNameBytes));
    }
    if (!names.insert(v.name).second) {
        throw Error(fmt::format("{}: variable '{}' is declared twice", source, v.name));
    }
    const auto vr = xml::attribute(n, "valueReference");
    const auto vrValue = vr ? xml::toInteger(*vr) : std::nullopt;
    if (!vrValue || *vrValue < 0 || *vrValue > 0xFFFFFFFFll) {
        throw Error(
            fmt::format("{}: variable '{}': missing or bad valueReference", source, v.name));
    }
    v.valueReference = static_cast<fmi2ValueReference>(*vrValue);
    v.causality = parseCausality(xml::attribute(n, "causality").value_or("local"), source, v.name);
    v.variability =
        parseVariability(xml::attribute(n, "variability").value_or("continuous"), source, v.name);
    v.initial = xml::attribute(n, "initial").value_or("");
    v.description = xml::attribute(n, "description").value_or("");
    const xmlNode* typeNode = nullptr;
    for (const xmlNode* c = n->children; c != nullptr; c = c->next) {
        if (c->type == XML_ELEMENT_NODE) {
            typeNode = c;
            break;
        }
    }
    const std::string_view typeName = xml::name(typeNode);
    if (typeName == "Real") {
        v.type = VarType::Real;
        v.unit = xml::attribute(typeNode, "unit").value_or("");
        v.displayUnit = xml::attribute(typeNode, "displayUnit").value_or("");
    } else if (typeName == "Integer") {
        v.type = VarType::Integer;
    } else if (typeName == "Boolean") {
        v.type = VarType::Boolean;
    } else if (typeName == "String") {
        v.type = VarType::String;
    } else if (typeName == "Enumeration") {
        v.type = VarType::Enumeration;
    } else {
        throw Error(
            fmt::format("{}: variable '{}': no type element (Real, Integer, Boolean, "
                        "String or Enumeration)",
                        source, v.name));
    }
    v.start = xml::attribute(typeNode, "start");
    return v;
}

}  // namespace

namespace {
// FMI 2.0 lets variables share a value reference (aliases), but at most one of a set may be set
// from outside (two would silently write each other), and an input and an output of one value
// reference would read back the master's own write: both refused, naming the two variables.
void checkAliases(const std::vector<ScalarVariable>& variables, std::string_view source) {
    using Key = std::pair<VarType, fmi2ValueReference>;
    std::map<Key, std::size_t> settable, inputOutput;
    const auto refuse = [&](std::size_t a, std::size_t b, const char* why) {
        const auto &o = variables[a], &v = variables[b];
        throw Error(
            fmt::format("{}: variables '{}' ({}) and '{}' ({}) share the {} value "
                        "reference {}: {}",
                        source, o.name, toString(o.causality), v.name, toString(v.causality),
                        toString(v.type), v.valueReference, why));
    };
    for (std::size_t i = 0; i < variables.size(); ++i) {
        const ScalarVariable& v = variables[i];
        const Key key(v.type, v.valueReference);
        if (v.causality == Causality::Input || v.causality == Causality::Parameter) {
            if (const auto other = settable.find(key); other != settable.end()) {
                refuse(other->second, i, "an alias set may hold at most one input or parameter");
            }
            settable.emplace(key, i);
        }
        if (v.causality == Causality::Input || v.causality == Causality::Output) {
            if (const auto other = inputOutput.find(key);
                other != inputOutput.end() && variables[other->second].causality != v.causality) {
                refuse(other->second, i, "an input and an output must not be aliases");
            }
            inputOutput.emplace(key, i);
        }
    }
}
}  // namespace

namespace {

// <ModelStructure><Outputs><Unknown index="i" dependencies="j k"/>: 1-based indices into
// <ModelVariables>; a bad index is an error naming the file and the output.
void readOutputDependencies(const xmlNode* ms, std::vector<ScalarVariable>& variables,
                            std::string_view source) {
    const xmlNode* outputs = xml::child(ms, "Outputs");
    if (outputs == nullptr) {
        return;
    }
    auto index = [&](std::string_view text, std::string_view what) {
        const auto i = xml::toInteger(text);
        if (!i || *i < 1 || static_cast<std::size_t>(*i) > variables.size()) {
            throw Error(
                fmt::format("{}: <ModelStructure><Outputs>: {} '{}' is not an index of "
                            "<ModelVariables> (1..{})",
                            source, what, text, variables.size()));
        }
        return static_cast<std::size_t>(*i - 1);
    };
    for (const xmlNode* u = outputs->children; u != nullptr; u = u->next) {
        if (xml::name(u) != "Unknown") {
            continue;
        }
        ScalarVariable& out = variables[index(xml::attribute(u, "index").value_or(""), "index")];
        const auto deps = xml::attribute(u, "dependencies");
        if (!deps) {
            continue;
        }
        std::vector<std::size_t> list;
        std::istringstream words(*deps);
        for (std::string w; words >> w;) {
            list.push_back(index(w, fmt::format("a dependency of '{}'", out.name)));
        }
        out.dependencies = std::move(list);
    }
}

}  // namespace

ModelDescription parseModelDescription(std::string_view text, std::string_view sourceName) {
    const std::string source(sourceName);
    const xml::Document doc = xml::parse(text, source);
    const xmlNode* root = xmlDocGetRootElement(doc.get());
    if (xml::name(root) != "fmiModelDescription") {
        throw Error(
            fmt::format("{}: root element <{}> is not <fmiModelDescription>: not an FMI "
                        "model description",
                        source, xml::name(root)));
    }
    ModelDescription md;
    md.source = source;
    md.fmiVersion = xml::attribute(root, "fmiVersion").value_or("");
    if (md.fmiVersion != "2.0") {
        throw Error(
            fmt::format("{}: fmiVersion=\"{}\": only FMI 2.0 is supported", source, md.fmiVersion));
    }
    md.modelName = xml::attribute(root, "modelName").value_or("");
    md.guid = xml::attribute(root, "guid").value_or("");
    md.description = xml::attribute(root, "description").value_or("");
    md.generationTool = xml::attribute(root, "generationTool").value_or("");
    if (md.guid.empty()) {
        throw Error(fmt::format("{}: missing guid attribute", source));
    }
    const xmlNode* cs = xml::child(root, "CoSimulation");
    if (cs == nullptr) {
        throw Error(fmt::format("{}: no <CoSimulation> element: not a Co-Simulation FMU", source));
    }
    md.coSimulation = readCapabilities(cs, source);

    if (const xmlNode* de = xml::child(root, "DefaultExperiment")) {
        md.defaultExperiment.startTime = experimentAttr(de, "startTime", source, false);
        md.defaultExperiment.stopTime = experimentAttr(de, "stopTime", source, false);
        md.defaultExperiment.tolerance = experimentAttr(de, "tolerance", source, true);
        md.defaultExperiment.stepSize = experimentAttr(de, "stepSize", source, true);
    }

    const xmlNode* mv = xml::child(root, "ModelVariables");
    if (mv == nullptr) {
        throw Error(fmt::format("{}: no <ModelVariables> element", source));
    }
    std::set<std::string> names;
    for (const xmlNode* n = mv->children; n != nullptr; n = n->next) {
        if (xml::name(n) != "ScalarVariable") {
            continue;
        }
        ScalarVariable v = readScalarVariable(n, source, names);
        md.variables.push_back(std::move(v));
    }
    checkAliases(md.variables, source);
    if (const xmlNode* ms = xml::child(root, "ModelStructure")) {
        readOutputDependencies(ms, md.variables, source);
    }
    return md;
}

bool ModelDescription::hasDirectFeedthrough(const ScalarVariable& v) const {
    if (!v.dependencies) {
        return true;
    }
    return std::any_of(v.dependencies->begin(), v.dependencies->end(),
                       [&](std::size_t i) { return variables[i].causality == Causality::Input; });
}

ModelDescription readModelDescription(const std::filesystem::path& file) {
    const std::string text = xml::readFile(file.string(), kMaxModelDescriptionBytes);
    return parseModelDescription(text, file.string());
}

}  // namespace hsuco
