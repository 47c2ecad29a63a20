// hsu-monolithic: one or more ride sweep points with the monolithic reference model (one ODE,
// one CVODE). Prints one CSV row per point (the columns of hsu-cosim's sweep.csv that it has).
//
//   hsu-monolithic [--orifice-mm LIST] [--ground-velocity LIST] [--stop-time T]
//                  [--sweep-duration T] [--vehicle-speed U] [--rtol R] [--atol A] [--exact]
//                  [--set NAME=VALUE]...
// LIST: "1,2,3" or START:STOP:STEP. --set takes an HSU parameter by its FMU name (SI units).
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "monolithic/ride_model.hpp"

namespace {

std::vector<double> parseList(const std::string& text, const char* what) {
    std::vector<double> values;
    auto number = [&](const std::string& s) {
        std::size_t used = 0;
        double v = 0.0;
        try {
            v = std::stod(s, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != s.size() || !std::isfinite(v)) {
            throw std::invalid_argument(fmt::format("{}: '{}' is not a number", what, s));
        }
        return v;
    };
    if (const auto a = text.find(':'); a != std::string::npos) {
        const auto b = text.find(':', a + 1);
        if (b == std::string::npos) {
            throw std::invalid_argument(
                fmt::format("{}: '{}': expected START:STOP:STEP", what, text));
        }
        const double start = number(text.substr(0, a));
        const double stop = number(text.substr(a + 1, b - a - 1));
        const double step = number(text.substr(b + 1));
        if (!(step > 0.0) || stop < start || (stop - start) / step > 1e5) {
            throw std::invalid_argument(fmt::format(
                "{}: '{}': need STEP > 0, STOP >= START, at most 1e5 values", what, text));
        }
        const long n = std::lround(std::floor((stop - start) / step + 1e-9));
        for (long i = 0; i <= n; ++i) {
            values.push_back(start + static_cast<double>(i) * step);
        }
        return values;
    }
    std::size_t from = 0;
    while (from <= text.size()) {
        const auto comma = text.find(',', from);
        const auto end = comma == std::string::npos ? text.size() : comma;
        values.push_back(number(text.substr(from, end - from)));
        if (comma == std::string::npos) {
            break;
        }
        from = comma + 1;
    }
    return values;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Monolithic reference of the ride sweep: hull, six HSUs and the Wk filter in one "
        "CVODE instance"};
    std::string orifices = "3", velocities = "0.3";
    double stopTime = std::nan(""), sweepDuration = std::nan(""), speed = std::nan("");
    monolithic::RunSettings settings;
    bool exact = false;
    std::vector<std::string> sets;
    app.add_option("--orifice-mm", orifices, "pre-orifice diameters dv1, mm (LIST)");
    app.add_option("--ground-velocity", velocities, "ground-velocity amplitudes V_g, m/s (LIST)");
    app.add_option("--stop-time", stopTime, "stop time, s (default: the sweep duration)");
    app.add_option("--sweep-duration", sweepDuration, "sweep duration T, s (default 60)");
    app.add_option("--vehicle-speed", speed, "vehicle speed U, m/s (default 4)");
    app.add_option("--rtol", settings.relativeTolerance, "CVODE relative tolerance");
    app.add_option("--atol", settings.absoluteTolerance, "CVODE absolute tolerance");
    app.add_option("--max-order", settings.maxOrder, "CVODE BDF order limit, 1..5 (default 5)");
    bool dqJacobian = false;
    app.add_flag("--dq-jacobian", dqJacobian,
                 "CVODE's difference-quotient Jacobian instead of the model's own");
    app.add_flag("--exact", exact, "exact HSU relations instead of the look-up tables");
    app.add_option("--set", sets, "HSU parameter NAME=VALUE (FMU name, SI units)");
    CLI11_PARSE(app, argc, argv);
    settings.analyticJacobian = !dqJacobian;

    try {
        settings.stopTime_s = stopTime;
        hsu::HsuParameters hp;
        for (const auto& s : sets) {
            const auto eq = s.find('=');
            const hsu::ParameterField* f =
                eq == std::string::npos ? nullptr : hsu::findParameterField(s.substr(0, eq));
            if (f == nullptr) {
                throw std::invalid_argument("--set '" + s + "': expected NAME=VALUE with NAME an " +
                                            "HSU parameter");
            }
            hp.*(f->member) = parseList(s.substr(eq + 1), "--set").at(0);
        }
        vehicle::VehicleParameters vp;
        if (!std::isnan(sweepDuration)) {
            vp.sweepDuration = sweepDuration;
        }
        if (!std::isnan(speed)) {
            vp.vehicleSpeed = speed;
        }
        const hsu::HsuModelOptions options =
            exact ? hsu::HsuModelOptions{} : monolithic::RideModel::tableOptions();
        std::puts(
            "pre_orifice_mm,ground_velocity_m_s,wk_rms_m_s2,vdv_m_s1_75,static_wheel_travel_m,"
            "steps,rhs_evaluations,wall_s");
        for (const double v : parseList(velocities, "--ground-velocity")) {
            for (const double d : parseList(orifices, "--orifice-mm")) {
                hp.preOrificeDiameter = d * 1e-3;
                vp.groundVelocityAmplitude = v;
                const monolithic::RideModel model(hp, vp, options);
                const monolithic::RunResult r = model.run(settings);
                std::fputs(fmt::format("{},{},{:.9g},{:.9g},{:.9g},{},{},{:.3f}\n", d, v,
                                       r.wkRms_m_s2, r.vdv_m_s1_75, r.staticWheelTravel_m, r.steps,
                                       r.rhsEvaluations, r.wall_s)
                               .c_str(),
                           stdout);
                std::fflush(stdout);
            }
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hsu-monolithic: %s\n", e.what());
        return 1;
    }
    return 0;
}
