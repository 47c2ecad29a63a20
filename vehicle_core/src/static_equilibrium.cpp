#include "vehicle/static_equilibrium.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace vehicle {

double solveWheelTravel(const std::function<double(double)>& wheelForce, double target,
                        double travelMax, double tolerance) {
    if (!std::isfinite(travelMax) || !(travelMax > 0.0)) {
        throw std::invalid_argument(
            fmt::format("solveWheelTravel: travelMax = {:.17g} m must be > 0", travelMax));
    }
    if (!std::isfinite(tolerance) || !(tolerance > 0.0)) {
        throw std::invalid_argument(
            fmt::format("solveWheelTravel: tolerance = {:.17g} m must be > 0", tolerance));
    }
    double a = 0.0, b = travelMax;
    double fa = wheelForce(a) - target, fb = wheelForce(b) - target;
    if (!std::isfinite(fa) || !std::isfinite(fb)) {
        throw std::invalid_argument("solveWheelTravel: the force law is not finite at the ends");
    }
    if (fa == 0.0)
        return a;
    if (fb == 0.0)
        return b;
    if ((fa > 0.0) == (fb > 0.0)) {
        throw std::invalid_argument(fmt::format(
            "solveWheelTravel: no static point in [0, {:.6g}] m: the force is {:.6g} N at full "
            "rebound and {:.6g} N at full bump, the target {:.6g} N is not between them",
            travelMax, fa + target, fb + target, target));
    }
    for (int iteration = 0; iteration < 200 && (b - a) > tolerance; ++iteration) {
        // secant (regula falsi) step, replaced by bisection when it would not shrink the bracket
        double m = b - fb * (b - a) / (fb - fa);
        if (!(m > a + 0.1 * (b - a) && m < b - 0.1 * (b - a))) {
            m = 0.5 * (a + b);
        }
        const double fm = wheelForce(m) - target;
        if (!std::isfinite(fm)) {
            throw std::invalid_argument(
                fmt::format("solveWheelTravel: the force law is not finite at {:.17g} m", m));
        }
        if (fm == 0.0)
            return m;
        if ((fm > 0.0) == (fa > 0.0)) {
            a = m;
            fa = fm;
        } else {
            b = m;
            fb = fm;
        }
    }
    return std::abs(fa) < std::abs(fb) ? a : b;
}

double staticWheelTravel(const std::function<double(double)>& wheelForce,
                         const VehicleParameters& p) {
    p.validate();
    const double share = p.sprungMass * p.gravity / static_cast<double>(kStations);
    return solveWheelTravel(wheelForce, share, p.wheelTravelMax);
}

}  // namespace vehicle
