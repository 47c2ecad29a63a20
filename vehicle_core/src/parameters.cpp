#include "vehicle/parameters.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace vehicle {
namespace {

[[noreturn]] void fail(const std::string& field, double value, const std::string& limit) {
    throw std::invalid_argument(
        fmt::format("VehicleParameters.{} = {:.17g} is invalid: {}", field, value, limit));
}

void requirePositive(const char* field, double value) {
    if (!std::isfinite(value) || !(value > 0.0)) {
        fail(field, value, "must be finite and > 0");
    }
}

void requireNonNegative(const char* field, double value) {
    if (!std::isfinite(value) || value < 0.0) {
        fail(field, value, "must be finite and >= 0");
    }
}

}  // namespace

void VehicleParameters::validate() const {
    requirePositive("sprungMass", sprungMass);
    requirePositive("pitchInertia", pitchInertia);
    requirePositive("unsprungMass", unsprungMass);
    requirePositive("trackStiffness", trackStiffness);
    requireNonNegative("trackDamping", trackDamping);
    requirePositive("gravity", gravity);
    requirePositive("wheelTravelMax", wheelTravelMax);

    for (std::size_t i = 0; i < kStations; ++i) {
        if (!std::isfinite(stationPosition[i])) {
            fail(fmt::format("stationPosition[{}]", i + 1), stationPosition[i], "must be finite");
        }
        if (i > 0 && !(stationPosition[i] < stationPosition[i - 1])) {
            fail(fmt::format("stationPosition[{}]", i + 1), stationPosition[i],
                 fmt::format("stations must be ordered front to rear (strictly below "
                             "stationPosition[{}] = {:.17g})",
                             i, stationPosition[i - 1]));
        }
    }
    // One staticWheelTravel for every station needs equal static loads, i.e. no static pitch
    // moment: Σ l_i = 0 (physics.md §5). An unbalanced layout is refused rather than guessed.
    double sumL = 0.0;
    double sumAbsL = 0.0;
    for (double l : stationPosition) {
        sumL += l;
        sumAbsL += std::abs(l);
    }
    if (std::abs(sumL) > 1e-9 * sumAbsL) {
        fail("stationPosition (sum)", sumL,
             "the station positions must sum to 0 (centre of gravity at the stations' mean): "
             "with one staticWheelTravel the static loads are equal only then");
    }
    const double front = stationPosition.front();
    const double rear = stationPosition.back();
    if (!std::isfinite(driverPosition) || driverPosition > front || driverPosition < rear) {
        fail("driverPosition", driverPosition,
             fmt::format("the driver must sit on the hull, between the rear station ({:.17g} m) "
                         "and the front station ({:.17g} m)",
                         rear, front));
    }
    if (!std::isfinite(staticWheelTravel) || staticWheelTravel < 0.0 ||
        staticWheelTravel > wheelTravelMax) {
        fail("staticWheelTravel", staticWheelTravel,
             fmt::format("must lie in [0, wheelTravelMax = {:.17g}] m", wheelTravelMax));
    }

    if (terrainMode != TerrainMode::sweptSine && terrainMode != TerrainMode::external) {
        fail("terrainMode", static_cast<int>(terrainMode),
             "must be 1 (swept sine) or 2 (external)");
    }
    requireNonNegative("groundVelocityAmplitude", groundVelocityAmplitude);
    if (!inPhaseTerrain) {
        requirePositive("vehicleSpeed", vehicleSpeed);
    }
    requirePositive("sweepStartFrequency", sweepStartFrequency);
    if (!std::isfinite(sweepStopFrequency) || !(sweepStopFrequency > sweepStartFrequency)) {
        fail("sweepStopFrequency", sweepStopFrequency,
             fmt::format("must be finite and > sweepStartFrequency = {:.17g} Hz",
                         sweepStartFrequency));
    }
    requirePositive("sweepDuration", sweepDuration);
    if (sweepLaw != SweepLaw::logarithmic && sweepLaw != SweepLaw::linear) {
        fail("sweepLaw", static_cast<int>(sweepLaw), "must be 1 (logarithmic) or 2 (linear)");
    }
    requireNonNegative("rmsStartTime", rmsStartTime);
}

}  // namespace vehicle
