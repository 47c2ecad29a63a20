// The CVODE wrapper the monolithic reference integrates with (fmu::CvodeIntegrator from
// fmu_src/common): per-state absolute tolerances, checked against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fmu/cvode_integrator.hpp"
#include "fmu/error.hpp"

namespace {

// x1' = -x1, x2' = -1000 (x2 - cos t): exp(-t) and a stiff follower of cos t.
void rhs(double t, std::span<const double> x, std::span<double> dxdt) {
    dxdt[0] = -x[0];
    dxdt[1] = -1000.0 * (x[1] - std::cos(t));
}

TEST(MonolithicSolver, PerStateAbsoluteTolerancesMeetTheClosedForm) {
    fmu::IntegratorOptions o;
    o.relativeTolerance = 1e-8;
    o.absoluteTolerances = {1e-12, 1e-6};  // a tight and a loose state
    fmu::CvodeIntegrator cvode(2, o, rhs, {}, {});
    std::vector<double> x = {1.0, 1.0};
    cvode.reinit(0.0, x);
    cvode.advanceTo(2.0, x);
    EXPECT_NEAR(x[0], std::exp(-2.0), 1e-7);
    // quasi-steady x2 = cos t + sin t / 1000 + O(1e-6), within the loose tolerance's reach
    EXPECT_NEAR(x[1], std::cos(2.0) + std::sin(2.0) / 1000.0, 1e-4);
}

TEST(MonolithicSolver, PerStateAbsoluteTolerancesAreValidated) {
    fmu::IntegratorOptions o;
    o.absoluteTolerances = {1e-8};  // one value for two states
    EXPECT_THROW(o.validate(2), fmu::Error);
    o.absoluteTolerances = {1e-8, 0.0};
    EXPECT_THROW(o.validate(2), fmu::Error);
    o.absoluteTolerances = {1e-8, 1e-6};
    EXPECT_NO_THROW(o.validate(2));
}

}  // namespace
