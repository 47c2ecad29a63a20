// Ride metrics against closed forms for a sine and a burst.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "vehicle/ride_metrics.hpp"

namespace {

TEST(VehicleCoreRideMetrics, SineClosedForms) {
    const double amplitude = 2.0, f = 5.0, dt = 1e-4, duration = 10.0;  // 50 whole periods
    std::vector<double> a;
    for (int k = 0; k < static_cast<int>(duration / dt); ++k) {
        a.push_back(amplitude * std::sin(2.0 * std::numbers::pi * f * k * dt));
    }
    const auto m = vehicle::rideMetrics(a, dt);
    EXPECT_NEAR(m.rms, amplitude / std::sqrt(2.0), 1e-6);
    // ∫ A⁴ sin⁴ dt = A⁴·3T/8
    EXPECT_NEAR(m.vdv, amplitude * std::pow(3.0 * duration / 8.0, 0.25), 1e-6);
    EXPECT_NEAR(m.peak, amplitude, 1e-6);
    EXPECT_NEAR(m.crestFactor, std::sqrt(2.0), 1e-5);
    // a 1 s window holds 5 whole periods once it is full
    EXPECT_NEAR(m.mtvv, amplitude / std::sqrt(2.0), 1e-3);
}

TEST(VehicleCoreRideMetrics, BurstGivesMtvvAboveRms) {
    const double dt = 1e-3;
    std::vector<double> a(20000, 0.0);  // 20 s
    for (int k = 5000; k < 6000; ++k)
        a[k] = 3.0;  // a 1 s burst of 3 m/s²
    const auto m = vehicle::rideMetrics(a, dt);
    EXPECT_NEAR(m.rms, 3.0 * std::sqrt(1.0 / 20.0), 1e-9);
    EXPECT_NEAR(m.mtvv, 3.0, 1e-9);
    EXPECT_NEAR(m.vdv, 3.0, 1e-9);  // (3⁴·1 s)^¼
    EXPECT_NEAR(m.crestFactor, 3.0 / m.rms, 1e-12);
    const auto running = vehicle::runningRms(a, dt, 1.0);
    EXPECT_NEAR(running[5499], 3.0 * std::sqrt(0.5), 1e-9);  // window half full
    EXPECT_NEAR(running[7000], 0.0, 1e-9);
}

TEST(VehicleCoreRideMetrics, AccumulatorMatchesBatch) {
    vehicle::RideMetricsAccumulator acc;
    std::vector<double> a;
    for (int k = 0; k < 1000; ++k) {
        const double v = std::cos(0.01 * k) * (1.0 + 0.001 * k);
        a.push_back(v);
        acc.add(v, 0.01);
    }
    const auto m = vehicle::rideMetrics(a, 0.01);
    EXPECT_DOUBLE_EQ(acc.rms(), m.rms);
    EXPECT_DOUBLE_EQ(acc.vdv(), m.vdv);
    EXPECT_DOUBLE_EQ(acc.peak(), m.peak);
    acc.reset();
    EXPECT_EQ(acc.rms(), 0.0);
}

TEST(VehicleCoreRideMetrics, RejectsBadInput) {
    const std::vector<double> a{1.0, 2.0};
    EXPECT_THROW((void)vehicle::rideMetrics(a, 0.0), std::invalid_argument);
    EXPECT_THROW((void)vehicle::rideMetrics(std::vector<double>{}, 0.1), std::invalid_argument);
    EXPECT_THROW((void)vehicle::runningRms(a, 0.1, 0.01), std::invalid_argument);
}

}  // namespace
