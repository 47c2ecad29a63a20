// ISO 2631-1:1997 ride metrics of a (frequency-weighted) acceleration signal a_w(t):
//   rms          a_w = [1/T ∫ a_w² dt]^½                         (6.1, Eq. 1)
//   running rms  a_w(t0) = [1/τ ∫_{t0−τ}^{t0} a_w² dt]^½, τ = 1 s (6.3.1, Eq. 2)
//   MTVV         max over t0 of the running rms                  (6.3.1, Eq. 3)
//   VDV          [∫ a_w⁴ dt]^¼, m/s^1.75                          (6.3.2, Eq. 5)
//   crest factor max |a_w| / rms                                  (6.2.1)
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace vehicle {

struct RideMetrics {
    double rms = 0.0;          ///< m/s²
    double vdv = 0.0;          ///< m/s^1.75
    double peak = 0.0;         ///< max |a_w|, m/s²
    double crestFactor = 0.0;  ///< peak/rms, 1 (0 for a zero signal)
    double mtvv = 0.0;         ///< maximum transient vibration value, m/s²
};

/// Running rms with a rectangular window τ over a signal sampled every dt (s): each output is
/// [1/τ · Σ a² dt] over the last round(τ/dt) samples (fewer at the start, still divided by τ).
[[nodiscard]] std::vector<double> runningRms(std::span<const double> signal, double dt,
                                             double tau = 1.0);

/// All metrics of a signal sampled every dt (s), integration by the rectangle rule.
[[nodiscard]] RideMetrics rideMetrics(std::span<const double> signal, double dt, double tau = 1.0);

/// Streaming rms, VDV and peak, for signals too long to keep (one sample at a time).
class RideMetricsAccumulator {
  public:
    void add(double a, double dt);
    void reset();
    [[nodiscard]] double duration() const { return duration_; }
    [[nodiscard]] double rms() const;
    [[nodiscard]] double vdv() const;
    [[nodiscard]] double peak() const { return peak_; }

  private:
    double duration_ = 0.0;    // s
    double integralA2_ = 0.0;  // ∫ a² dt, m²/s³
    double integralA4_ = 0.0;  // ∫ a⁴ dt, m⁴/s⁷
    double peak_ = 0.0;
};

}  // namespace vehicle
