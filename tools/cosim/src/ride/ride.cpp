#include "hsuco/ride/ride.hpp"

#include <cmath>

#include <fmt/format.h>

#include "hsuco/import/error.hpp"
#include "hsuco/ride/columns.hpp"
#include "hsuco/ride/sweep.hpp"
#include "hsuco/ride/vehicle.hpp"

namespace hsuco::ride {

namespace fs = std::filesystem;

namespace {
constexpr std::size_t index(Metric m) {
    return static_cast<std::size_t>(m);
}

double metric(const RunResult& r, Metric m) {
    return index(m) < r.metrics.size() ? r.metrics[index(m)]
                                       : std::numeric_limits<double>::quiet_NaN();
}

// The weighted rms of an ok row as the progress line and the optima read it: a NaN cell
// (written "") counts as 0, as the text it was read back from did before.
double rmsOf(const ResultRow& r, std::size_t column) {
    const double v = column < r.values.size() ? r.values[column] : 0.0;
    return std::isnan(v) ? 0.0 : v;
}

class RideView final : public StudyView {
  public:
    RideView(const Study& study, const std::vector<StudyPoint>& points, std::size_t rms,
             std::optional<std::size_t> orifice, std::optional<std::size_t> velocity)
        : study_(study), points_(points), rms_(rms), orifice_(orifice), velocity_(velocity) {}

    bool shape() const { return orifice_ && velocity_ && study_.parameters.size() == 2; }

    std::string label(std::size_t i) const override {
        if (!shape()) {
            return pointLabel(study_, points_, i);
        }
        return fmt::format("pre-orifice {} mm, ground velocity {} m/s",
                           points_[i].values[*orifice_], points_[i].values[*velocity_]);
    }
    std::string progress(const ResultRow& r) const override {
        return fmt::format("rms {:.4f} m/s^2", rmsOf(r, rms_));
    }
    std::vector<File> files(const Rows& rows) const override {
        if (!shape()) {
            return {};
        }
        return {{"optima", "optima.json", optimaJson(sweepOptima(ridePoints(rows)))}};
    }
    std::string table(const Rows& rows) const override {
        if (!shape()) {
            return {};
        }
        const auto points = ridePoints(rows);
        return sweepTable(points, sweepOptima(points));
    }
    std::optional<Figure> figure(const fs::path& dir) const override {
        if (!shape()) {
            return std::nullopt;
        }
        const fs::path png = dir / "ride-sweep.png";
        return Figure{"ride-sweep.png",
                      {"--csv", (dir / "sweep.csv").string(), "--optima",
                       (dir / "optima.json").string(), "--out", png.string()}};
    }

  private:
    std::vector<RidePoint> ridePoints(const Rows& rows) const {
        std::vector<RidePoint> out;
        for (std::size_t i = 0; i < points_.size(); ++i) {
            if (!rows[i]) {
                continue;
            }
            RidePoint p{points_[i].values[*orifice_], points_[i].values[*velocity_], {}};
            // Optima only from finite values: a NaN cell (no such metric) is left out, not 0.
            if (rows[i]->state == ResultRow::State::Ok && rms_ < rows[i]->values.size() &&
                std::isfinite(rows[i]->values[rms_])) {
                p.wkRms_m_s2 = rows[i]->values[rms_];
            }
            out.push_back(p);
        }
        return out;
    }
    const Study& study_;
    const std::vector<StudyPoint>& points_;
    std::size_t rms_;
    std::optional<std::size_t> orifice_, velocity_;
};
}  // namespace

std::shared_ptr<const RunPlugin> plugin() {
    return vehiclePlugin();
}

Study sweepStudy(const SystemStructure& structure, FmuCache& cache, std::vector<double> orifices_mm,
                 std::vector<double> velocities_m_s, const fs::path& file) {
    Study study;
    study.name = "sweep";
    StudyParameter orifice;
    orifice.variable = kPreOrificeVariable;
    orifice.column = kPreOrificeColumn;
    orifice.scale = 1e-3;
    orifice.values = std::move(orifices_mm);
    StudyParameter velocity;
    velocity.variable = kGroundVelocityVariable;
    velocity.column = kGroundVelocityColumn;
    velocity.values = std::move(velocities_m_s);
    for (const auto& c : structure.components) {
        const auto& md = cache.get(c.resolvedSource)->description();
        if (md.find(kPreOrificeVariable) != nullptr) {
            orifice.components.push_back(c.name);
        }
        if (md.find(kGroundVelocityVariable) != nullptr) {
            velocity.components.push_back(c.name);
        }
    }
    if (orifice.components.empty() || velocity.components.empty()) {
        throw Error(fmt::format("{}: a sweep needs components with {} and {}", file.string(),
                                kPreOrificeVariable, kGroundVelocityVariable));
    }
    study.parameters = {orifice, velocity};
    const auto& set = plugin()->metrics();
    for (std::size_t k = 0; k < set.size(); ++k) {
        if (!set[k].byDefault) {
            continue;  // on request only (absorbed_power_w): the sweep's files stay as they were
        }
        study.metrics.push_back({set[k].name, 0, std::nullopt, k, set[k].count});
    }
    return study;
}

std::unique_ptr<StudyView> studyView(const Study& study, const std::vector<StudyPoint>& points) {
    std::optional<std::size_t> orifice, velocity, rms;
    for (std::size_t i = 0; i < study.parameters.size(); ++i) {
        if (study.parameters[i].column == kPreOrificeColumn) {
            orifice = i;
        }
        if (study.parameters[i].column == kGroundVelocityColumn) {
            velocity = i;
        }
    }
    for (std::size_t i = 0; i < study.metrics.size(); ++i) {
        if (study.metrics[i].name == kWkRmsColumn) {
            rms = i;
        }
    }
    if (!rms) {
        return nullptr;
    }
    return std::make_unique<RideView>(study, points, *rms, orifice, velocity);
}

void writeRunSummary(JsonWriter& j, const RunResult& m) {
    const auto travel = m.summary.find(kStaticWheelTravel);
    j.key(kStaticWheelTravel)
        .value(travel != m.summary.end() ? travel->second
                                         : std::numeric_limits<double>::quiet_NaN());
    j.key("weighted_rms_m_s2").value(metric(m, Metric::WkRms));
    j.key("vdv_m_s1_75").value(metric(m, Metric::Vdv));
    j.key("max_abs_accel_m_s2").value(metric(m, Metric::MaxAbsAccel));
    const double contacts = metric(m, Metric::StopContacts);
    j.key("stop_contacts").value(static_cast<long>(std::isfinite(contacts) ? contacts : 0.0));
    j.key("liftoff_fraction").value(metric(m, Metric::Liftoff));
    j.key("cavitation_fraction").value(metric(m, Metric::Cavitation));
}

std::string runSummaryLine(const RunResult& m) {
    const double rms = metric(m, Metric::WkRms);
    return std::isfinite(rms) ? fmt::format("weighted rms at the driver: {:.4f} m/s^2\n", rms)
                              : std::string();
}

}  // namespace hsuco::ride
