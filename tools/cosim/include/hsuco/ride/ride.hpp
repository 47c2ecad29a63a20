// The ride plug-in's public header: the one header of hsuco/ride/ that code outside ride/
// includes, and only app/ does (it wires the plug-in into the generic commands).
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hsuco/ride/ride_limit.hpp"  // the ride-limit command
#include "hsuco/ride/terrain.hpp"     // the terrain command
#include "hsuco/study/study.hpp"
#include "hsuco/study/table.hpp"
#include "hsuco/study/writers.hpp"
#include "hsuco/system/run.hpp"

namespace hsuco::ride {

/// The vehicle as a run plug-in (static equilibrium, hull stop time, the six ride metrics).
std::shared_ptr<const RunPlugin> plugin();

/// The `sweep` preset: pre-orifice diameters (mm) x ground velocity amplitudes (m/s) over every
/// component that has the variable, collecting the whole metric set. hsuco::Error naming
/// `file` when the system has no such components.
Study sweepStudy(const SystemStructure& structure, FmuCache& cache, std::vector<double> orifices_mm,
                 std::vector<double> velocities_m_s, const std::filesystem::path& file);

/// The ride view of a study that collects the weighted rms (its progress lines) and, when the
/// study has the ride-sweep shape, its optima.json, table and figure; nullptr otherwise.
std::unique_ptr<StudyView> studyView(const Study& study, const std::vector<StudyPoint>& points);

/// `simulate`'s metadata: the static wheel travel and the ride metrics of one run.
void writeRunSummary(JsonWriter& j, const RunResult& result);
/// `simulate`'s printed line on the ride ("" when the system has no weighted rms).
std::string runSummaryLine(const RunResult& result);

}  // namespace hsuco::ride
