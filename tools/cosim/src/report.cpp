#include "cosim/report.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include <fmt/format.h>

#include "cosim/error.hpp"

namespace cosim {

namespace fs = std::filesystem;

// ---- JSON ----

std::string jsonEscape(std::string_view s) {
    std::string out;
    for (const unsigned char c : s) {
        switch (c) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\r':
                out += "\\r";
                break;
            case '\t':
                out += "\\t";
                break;
            default:
                if (c < 0x20) {
                    out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
                } else {
                    out += static_cast<char>(c);
                }
        }
    }
    return out;
}

void JsonWriter::newline() {
    out_ += '\n';
    out_.append(static_cast<std::size_t>(2 * depth_), ' ');
}

void JsonWriter::separator() {
    if (afterKey_) {
        afterKey_ = false;
        return;
    }
    if (!first_.empty()) {
        if (!first_.back()) {
            out_ += ",";
        }
        first_.back() = false;
        newline();
    }
}

JsonWriter& JsonWriter::beginObject() {
    separator();
    out_ += "{";
    first_.push_back(true);
    ++depth_;
    return *this;
}

JsonWriter& JsonWriter::endObject() {
    --depth_;
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) {
        newline();
    }
    out_ += "}";
    if (first_.empty()) {
        out_ += "\n";
    }
    return *this;
}

JsonWriter& JsonWriter::beginArray() {
    separator();
    out_ += "[";
    first_.push_back(true);
    ++depth_;
    return *this;
}

JsonWriter& JsonWriter::endArray() {
    --depth_;
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) {
        newline();
    }
    out_ += "]";
    return *this;
}

JsonWriter& JsonWriter::key(std::string_view k) {
    separator();
    out_ += '"';
    out_ += jsonEscape(k);
    out_ += "\": ";
    afterKey_ = true;
    return *this;
}

JsonWriter& JsonWriter::value(std::string_view s) {
    separator();
    out_ += '"';
    out_ += jsonEscape(s);
    out_ += '"';
    return *this;
}

JsonWriter& JsonWriter::value(double d) {
    separator();
    out_ += std::isfinite(d) ? fmt::format("{}", d) : "null";
    return *this;
}

JsonWriter& JsonWriter::value(long long i) {
    separator();
    out_ += fmt::format("{}", i);
    return *this;
}

JsonWriter& JsonWriter::value(bool b) {
    separator();
    out_ += b ? "true" : "false";
    return *this;
}

JsonWriter& JsonWriter::null() {
    separator();
    out_ += "null";
    return *this;
}

// ---- CSV and files ----

std::string csvField(std::string_view s) {
    if (s.find_first_of(",\"\n\r") == std::string_view::npos) {
        return std::string(s);
    }
    std::string out = "\"";
    for (const char c : s) {
        out += c == '"' ? std::string("\"\"") : std::string(1, c);
    }
    return out + "\"";
}

std::string number(double d) {
    return std::isnan(d) ? std::string() : fmt::format("{}", d);
}

void writeTextFile(const fs::path& file, const std::string& text) {
    std::error_code ec;
    if (file.has_parent_path()) {
        fs::create_directories(file.parent_path(), ec);
    }
    const fs::path tmp = file.string() + ".part";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) {
            throw Error(fmt::format("{}: cannot open for writing", file.string()));
        }
        out << text;
        if (!out) {
            throw Error(fmt::format("{}: write failed", file.string()));
        }
    }
    fs::rename(tmp, file, ec);
    if (ec) {
        throw Error(fmt::format("{}: cannot write ({})", file.string(), ec.message()));
    }
}

// ---- sweep outputs ----

namespace {
std::string oneLine(std::string s) {
    for (char& c : s) {
        if (c == '\n' || c == '\r') {
            c = ' ';
        }
    }
    return s;
}
}  // namespace

std::string sweepCsv(const std::vector<RidePoint>& points,
                     const std::vector<SweepOutcome>& outcomes) {
    std::string out =
        "pre_orifice_mm,ground_velocity_m_s,wk_rms_m_s2,vdv_m_s1_75,max_abs_accel_m_s2,"
        "stop_contacts,liftoff_fraction,cavitation_fraction,status\n";
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto& p = points[i];
        const auto& o = outcomes[i];
        const auto& m = o.metrics;
        out += fmt::format("{},{},", number(p.preOrifice_mm), number(p.groundVelocity_m_s));
        if (o.ok) {
            out += fmt::format("{},{},{},{},{},{},ok\n", number(m.wkRms_m_s2),
                               number(m.vdv_m_s1_75), number(m.maxAbsAccel_m_s2), m.stopContacts,
                               number(m.liftoffFraction), number(m.cavitationFraction));
        } else {
            out += ",,,,,," + csvField("failed: " + oneLine(o.error)) + "\n";
        }
    }
    return out;
}

std::vector<VelocityOptimum> sweepOptima(const std::vector<RidePoint>& points,
                                         const std::vector<SweepOutcome>& outcomes) {
    std::map<double, std::vector<std::pair<double, double>>> byVelocity;
    std::vector<double> order;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const double v = points[i].groundVelocity_m_s;
        if (!byVelocity.contains(v)) {
            order.push_back(v);
        }
        auto& list = byVelocity[v];
        if (outcomes[i].ok) {
            list.emplace_back(points[i].preOrifice_mm, outcomes[i].metrics.wkRms_m_s2);
        }
    }
    std::vector<VelocityOptimum> result;
    for (const double v : order) {
        const auto& list = byVelocity[v];
        result.push_back({v, findOptimum(list), list.size()});
    }
    return result;
}

std::string optimaJson(const std::vector<VelocityOptimum>& optima) {
    JsonWriter j;
    j.beginObject();
    j.key("description")
        .value(
            "optimum pre-orifice diameter per ground velocity: vertex of the parabola through "
            "the smallest weighted rms and its two neighbours on the grid");
    j.key("optima").beginArray();
    for (const auto& o : optima) {
        j.beginObject();
        j.key("ground_velocity_m_s").value(o.groundVelocity_m_s);
        j.key("pre_orifice_mm").value(o.optimum.x);
        j.key("wk_rms_m_s2").value(o.optimum.y);
        j.key("grid_pre_orifice_mm").value(o.optimum.gridX);
        j.key("grid_wk_rms_m_s2").value(o.optimum.gridY);
        j.key("fitted").value(o.optimum.fitted);
        j.key("at_grid_edge").value(o.optimum.atEdge);
        j.key("points").value(o.points);
        j.endObject();
    }
    j.endArray();
    j.endObject();
    return j.str();
}

std::string sweepTable(const std::vector<RidePoint>& points,
                       const std::vector<SweepOutcome>& outcomes,
                       const std::vector<VelocityOptimum>& optima) {
    std::vector<double> velocities, orifices;
    std::map<std::pair<double, double>, std::size_t> at;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (std::find(velocities.begin(), velocities.end(), points[i].groundVelocity_m_s) ==
            velocities.end()) {
            velocities.push_back(points[i].groundVelocity_m_s);
        }
        if (std::find(orifices.begin(), orifices.end(), points[i].preOrifice_mm) ==
            orifices.end()) {
            orifices.push_back(points[i].preOrifice_mm);
        }
        at[{points[i].preOrifice_mm, points[i].groundVelocity_m_s}] = i;
    }
    std::string out = "Weighted rms acceleration at the driver (ISO 2631-1 Wk), m/s^2\n";
    out += fmt::format("{:>10}", "dv1 (mm)");
    for (const double v : velocities) {
        out += fmt::format("  {:>10}", fmt::format("{} m/s", v));
    }
    out += "\n";
    for (const double d : orifices) {
        out += fmt::format("{:>10}", d);
        for (const double v : velocities) {
            const auto it = at.find({d, v});
            std::string cell = "-";
            if (it != at.end()) {
                const auto& o = outcomes[it->second];
                cell = o.ok ? fmt::format("{:.4f}", o.metrics.wkRms_m_s2) : "failed";
            }
            out += fmt::format("  {:>10}", cell);
        }
        out += "\n";
    }
    out += "Optimum pre-orifice (parabola through the smallest value and its neighbours):\n";
    for (const auto& o : optima) {
        if (std::isnan(o.optimum.x)) {
            out += fmt::format("  {} m/s: no successful point\n", o.groundVelocity_m_s);
        } else {
            out +=
                fmt::format("  {} m/s: {:.2f} mm (rms {:.4f} m/s^2){}\n", o.groundVelocity_m_s,
                            o.optimum.x, o.optimum.y,
                            o.optimum.atEdge ? ", at the edge of the grid: no minimum inside" : "");
        }
    }
    return out;
}

// ---- time series ----

CsvRecorder::CsvRecorder(System& system, std::vector<Column> columns, Ticks interval)
    : system_(system), columns_(std::move(columns)), interval_(interval) {
    if (interval_ <= 0) {
        throw Error("output interval must be positive");
    }
    text_ = "time [s]";
    for (const auto& c : columns_) {
        const std::string unit = c.variable->unit.empty() ? "1" : c.variable->unit;
        text_ += ',';
        text_ += csvField(
            fmt::format("{}.{} [{}]", system_.componentName(c.component), c.variable->name, unit));
    }
    text_ += "\n";
}

void CsvRecorder::sample(Ticks t) {
    if (started_ && t < next_) {
        return;
    }
    if (!started_) {
        started_ = true;
        next_ = t;
    }
    while (next_ <= t) {
        next_ += interval_;
    }
    text_ += number(toSeconds(t));
    for (const auto& c : columns_) {
        text_ += ',';
        text_ += number(system_.instance(c.component).getAsDouble(*c.variable));
    }
    text_ += "\n";
}

std::vector<CsvRecorder::Column> CsvRecorder::allOutputs(System& system) {
    std::vector<Column> columns;
    for (std::size_t i = 0; i < system.size(); ++i) {
        for (const auto& v : system.instance(i).description().variables) {
            if (v.causality == Causality::output && v.type != VarType::String) {
                columns.push_back({i, &v});
            }
        }
    }
    return columns;
}

std::vector<CsvRecorder::Column> CsvRecorder::byName(System& system,
                                                     const std::vector<std::string>& names) {
    std::vector<Column> columns;
    for (const auto& name : names) {
        const auto dot = name.find('.');
        if (dot == std::string::npos) {
            throw Error(fmt::format("output variable '{}': expected COMPONENT.VARIABLE", name));
        }
        const std::size_t c = system.indexOf(name.substr(0, dot));
        const auto& md = system.instance(c).description();
        const ScalarVariable& v = md.at(name.substr(dot + 1));
        if (v.type == VarType::String) {
            throw Error(fmt::format("output variable '{}' is a String", name));
        }
        columns.push_back({c, &v});
    }
    return columns;
}

}  // namespace cosim
