// modelDescription.xml of an FMI 2.0 Co-Simulation FMU, read with libxml2 (no network, no DTD,
// no entity substitution, size-limited).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fmi2/fmi2.h"

namespace hsuco {

enum class VarType { Real, Integer, Boolean, String, Enumeration };
enum class Causality { Parameter, CalculatedParameter, Input, Output, Local, Independent };
enum class Variability { Constant, Fixed, Tunable, Discrete, Continuous };

std::string_view toString(VarType t);
std::string_view toString(Causality c);
std::string_view toString(Variability v);

struct ScalarVariable {
    std::string name;
    fmi2ValueReference valueReference = 0;
    VarType type = VarType::Real;
    Causality causality = Causality::Local;
    Variability variability = Variability::Continuous;
    std::string initial;               ///< "exact", "approx", "calculated" or empty
    std::optional<std::string> start;  ///< start attribute as written
    std::string unit;
    std::string displayUnit;
    std::string description;
    /// Outputs: <ModelStructure><Outputs><Unknown dependencies>, as indices into
    /// ModelDescription::variables (0-based); nullopt when the attribute (or the output's
    /// <Unknown>) is absent, which FMI 2.0 reads as "depends on every input".
    std::optional<std::vector<std::size_t>> dependencies;
};

/// The <CoSimulation> element.
struct CoSimulationCapabilities {
    std::string modelIdentifier;
    bool needsExecutionTool = false;
    bool canHandleVariableCommunicationStepSize = false;
    bool canInterpolateInputs = false;
    int maxOutputDerivativeOrder = 0;
    bool canRunAsynchronuously = false;
    bool canBeInstantiatedOnlyOncePerProcess = false;
    bool canNotUseMemoryManagementFunctions = false;
    bool canGetAndSetFMUstate = false;
    bool canSerializeFMUstate = false;
    bool providesDirectionalDerivative = false;
};

struct DefaultExperiment {
    std::optional<double> startTime, stopTime, tolerance, stepSize;
};

struct ModelDescription {
    std::string source;  ///< where it was read from, for messages
    std::string fmiVersion;
    std::string modelName;
    std::string guid;
    std::string description;
    std::string generationTool;
    CoSimulationCapabilities coSimulation;
    DefaultExperiment defaultExperiment;
    std::vector<ScalarVariable> variables;

    /// nullptr when there is no variable of that name.
    const ScalarVariable* find(std::string_view name) const;
    /// The variable, or hsuco::Error naming the file and the variable.
    const ScalarVariable& at(std::string_view name) const;
    /// The variable, checked for type, causality and (when `unit` is not null) unit; a mismatch
    /// throws hsuco::Error naming the file, the variable, what was expected and what was found.
    /// True when output `v` depends at once on an input (direct feedthrough): its declared
    /// dependencies name an input, or none are declared.
    bool hasDirectFeedthrough(const ScalarVariable& v) const;
    const ScalarVariable& require(std::string_view name, VarType type,
                                  std::initializer_list<Causality> causalities,
                                  const char* unit = nullptr) const;
};

/// Largest modelDescription.xml accepted.
inline constexpr std::size_t kMaxModelDescriptionBytes = 16u << 20;

/// Parses and checks the XML text (FMI 2.0, Co-Simulation, GUID, model identifier, unique names
/// and value references per type). `source` names the file in messages.
ModelDescription parseModelDescription(std::string_view xml, std::string_view source);

/// Reads `file` (at most kMaxModelDescriptionBytes) and parses it.
ModelDescription readModelDescription(const std::filesystem::path& file);

}  // namespace hsuco
