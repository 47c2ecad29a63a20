// The coupling error–cost frontier of hsu-bench (issue 20, target 2): communication step ×
// coupling scheme → weighted-rms error at the driver vs the monolithic tight reference, and the
// wall/CPU time against today's scheme at 1 ms.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "hsuco/system/run.hpp"

namespace bench {

struct CouplingBenchInput {
    const hsuco::SystemStructure* structure = nullptr;
    std::shared_ptr<hsuco::LogSink> sink;
    double duration_s = 10.0;  ///< simulated time of each run
    double orifice_mm = 3.0;
    double groundVelocity_m_s = 0.3;
    int repeat = 3;               ///< timed repeats per cell (minimum used)
    double reference_m_s2 = 0.0;  ///< monolithic tight reference at this point
    std::vector<double> steps_ms = {0.5, 1.0, 2.0, 4.0};
};

/// One line of hsu-bench's summary table.
struct CouplingVerdict {
    std::string measured, absolute, target;
    bool met = false;
};

/// Prints the frontier table and returns the target's verdict: the default scheme at 1 ms
/// within 0.1 % of the reference at no more wall time than the old scheme at 1 ms.
CouplingVerdict couplingFrontier(const CouplingBenchInput& in);

}  // namespace bench
