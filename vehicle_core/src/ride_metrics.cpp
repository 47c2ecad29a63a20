#include "vehicle/ride_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace vehicle {
namespace {

void checkStep(const char* where, double dt) {
    if (!std::isfinite(dt) || !(dt > 0.0)) {
        throw std::invalid_argument(
            fmt::format("{}: dt = {:.17g} s must be finite and > 0", where, dt));
    }
}

}  // namespace

std::vector<double> runningRms(std::span<const double> signal, double dt, double tau) {
    checkStep("runningRms", dt);
    if (!std::isfinite(tau) || !(tau >= dt)) {
        throw std::invalid_argument(fmt::format(
            "runningRms: tau = {:.17g} s must be finite and >= dt = {:.17g} s", tau, dt));
    }
    const auto window = static_cast<std::size_t>(std::llround(tau / dt));
    std::vector<double> out(signal.size());
    double sum = 0.0;  // Σ a² over the window
    for (std::size_t k = 0; k < signal.size(); ++k) {
        sum += signal[k] * signal[k];
        if (k >= window) {
            sum -= signal[k - window] * signal[k - window];
        }
        out[k] = std::sqrt(std::max(0.0, sum) * dt / tau);
    }
    return out;
}

RideMetrics rideMetrics(std::span<const double> signal, double dt, double tau) {
    checkStep("rideMetrics", dt);
    if (signal.empty()) {
        throw std::invalid_argument("rideMetrics: the signal is empty");
    }
    RideMetricsAccumulator acc;
    for (double a : signal) {
        acc.add(a, dt);
    }
    RideMetrics m;
    m.rms = acc.rms();
    m.vdv = acc.vdv();
    m.peak = acc.peak();
    m.crestFactor = m.rms > 0.0 ? m.peak / m.rms : 0.0;
    if (tau <= dt * static_cast<double>(signal.size())) {
        const auto running = runningRms(signal, dt, tau);
        m.mtvv = *std::max_element(running.begin(), running.end());
    } else {
        m.mtvv = std::sqrt(acc.rms() * acc.rms() * acc.duration() / tau);
    }
    return m;
}

void RideMetricsAccumulator::add(double a, double dt) {
    checkStep("RideMetricsAccumulator::add", dt);
    const double a2 = a * a;
    duration_ += dt;
    integralA2_ += a2 * dt;
    integralA4_ += a2 * a2 * dt;
    peak_ = std::max(peak_, std::abs(a));
}

void RideMetricsAccumulator::reset() {
    *this = RideMetricsAccumulator{};
}

double RideMetricsAccumulator::rms() const {
    return duration_ > 0.0 ? std::sqrt(integralA2_ / duration_) : 0.0;
}

double RideMetricsAccumulator::vdv() const {
    return std::pow(integralA4_, 0.25);
}

}  // namespace vehicle
