#include "vehicle/hull_model.hpp"

#include <algorithm>

namespace vehicle {

HullState::Vector HullState::toVector() const {
    Vector v{};
    v[0] = heave;
    v[1] = pitch;
    v[2 + kStations] = heaveRate;
    v[3 + kStations] = pitchRate;
    for (std::size_t i = 0; i < kStations; ++i) {
        v[2 + i] = wheel[i];
        v[4 + kStations + i] = wheelRate[i];
    }
    return v;
}

HullState HullState::fromVector(const double* v) {
    HullState x;
    x.heave = v[0];
    x.pitch = v[1];
    x.heaveRate = v[2 + kStations];
    x.pitchRate = v[3 + kStations];
    for (std::size_t i = 0; i < kStations; ++i) {
        x.wheel[i] = v[2 + i];
        x.wheelRate[i] = v[4 + kStations + i];
    }
    return x;
}

HullModel::HullModel(const VehicleParameters& parameters) : parameters_(parameters) {
    parameters_.validate();
    const auto& p = parameters_;
    staticWheelForce_ = p.sprungMass * p.gravity / static_cast<double>(kStations);
    staticTrackForce_ = staticWheelForce_ + p.unsprungMass * p.gravity;
}

WheelTravel HullModel::wheelTravel(const HullState& x) const {
    const auto& p = parameters_;
    WheelTravel w;
    for (std::size_t i = 0; i < kStations; ++i) {
        const double l = p.stationPosition[i];
        w.travel[i] = p.staticWheelTravel + x.wheel[i] - (x.heave + l * x.pitch);
        w.rate[i] = x.wheelRate[i] - (x.heaveRate + l * x.pitchRate);
    }
    return w;
}

HullResponse HullModel::evaluate(const HullState& x, const StationArray& fs,
                                 const GroundInput& ground) const {
    const auto& p = parameters_;
    HullResponse r;
    double sumForce = 0.0;   // Σ fs_i, N
    double sumMoment = 0.0;  // Σ fs_i·l_i, N·m
    for (std::size_t i = 0; i < kStations; ++i) {
        sumForce += fs[i];
        sumMoment += fs[i] * p.stationPosition[i];

        const double ft = staticTrackForce_ + p.trackStiffness * (ground.height[i] - x.wheel[i]) +
                          p.trackDamping * (ground.rate[i] - x.wheelRate[i]);
        r.trackForce[i] = std::max(0.0, ft);
        r.liftedOff[i] = ft <= 0.0 ? 1.0 : 0.0;
        // (30) mu·z̈_ui = Ft_i − fs_i − mu·g
        r.derivative.wheelRate[i] = (r.trackForce[i] - fs[i]) / p.unsprungMass - p.gravity;
        r.derivative.wheel[i] = x.wheelRate[i];
    }
    // (28) ms·z̈_s = Σ fs_i − ms·g,   (29) Is·θ̈ = Σ fs_i·l_i
    r.heaveAcceleration = sumForce / p.sprungMass - p.gravity;
    r.pitchAcceleration = sumMoment / p.pitchInertia;
    r.driverAcceleration = r.heaveAcceleration + p.driverPosition * r.pitchAcceleration;

    r.derivative.heave = x.heaveRate;
    r.derivative.pitch = x.pitchRate;
    r.derivative.heaveRate = r.heaveAcceleration;
    r.derivative.pitchRate = r.pitchAcceleration;
    return r;
}

StopContactCounter::StopContactCounter(double wheelTravelMax) : wheelTravelMax_(wheelTravelMax) {}

void StopContactCounter::update(const StationArray& travel) {
    for (std::size_t i = 0; i < kStations; ++i) {
        const bool out = travel[i] < 0.0 || travel[i] > wheelTravelMax_;
        if (out && !outside_[i]) {
            ++contacts_;
        }
        outside_[i] = out;
    }
}

void StopContactCounter::reset() {
    outside_.fill(false);
    contacts_ = 0;
}

}  // namespace vehicle
