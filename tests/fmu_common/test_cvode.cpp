#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fmu/cvode_integrator.hpp"
#include "fmu/error.hpp"

using namespace fmu;

namespace {

// x'' + 2ζω x' + ω² x = 0, x(0) = 1, x'(0) = 0: closed form for ζ < 1.
struct Oscillator {
    double omega = 3.0, zeta = 0.1;
    double x(double t) const {
        const double wd = omega * std::sqrt(1 - zeta * zeta);
        return std::exp(-zeta * omega * t) *
               (std::cos(wd * t) + zeta * omega / wd * std::sin(wd * t));
    }
    void rhs(double, std::span<const double> s, std::span<double> d) const {
        d[0] = s[1];
        d[1] = -omega * omega * s[0] - 2 * zeta * omega * s[1];
    }
};

}  // namespace

TEST(FmuCommonCvode, DenseAndBandMatchTheClosedForm) {
    const Oscillator osc;
    for (const bool band : {false, true}) {
        for (const bool analyticJacobian : {false, true}) {
            IntegratorOptions o;
            o.relativeTolerance = 1e-10;
            o.absoluteTolerance = 1e-12;
            if (band) {
                o.linearSolver = LinearSolverKind::Band;
                o.upperBandwidth = o.lowerBandwidth = 1;
            }
            CvodeIntegrator::Jacobian jac;
            if (analyticJacobian) {
                jac = [&](double, std::span<const double>, std::span<const double>,
                          JacobianRef& J) {
                    J.set(0, 1, 1.0);
                    J.set(1, 0, -osc.omega * osc.omega);
                    J.set(1, 1, -2 * osc.zeta * osc.omega);
                };
            }
            std::vector<std::string> messages;
            CvodeIntegrator cv(
                2, o, [&](double t, auto x, auto d) { osc.rhs(t, x, d); }, jac,
                [&](bool, const std::string& m) { messages.push_back(m); });
            std::vector<double> x{1.0, 0.0};
            cv.reinit(0.0, x);
            for (int k = 1; k <= 100; ++k) {
                const double t = 0.05 * k;
                cv.advanceTo(t, x);
                EXPECT_EQ(cv.time(), t);  // exactly the communication point
                ASSERT_NEAR(x[0], osc.x(t), 2e-8) << "t=" << t << " band=" << band;
            }
            EXPECT_TRUE(messages.empty());
        }
    }
}

TEST(FmuCommonCvode, ReinitRestartsFromTheGivenState) {
    IntegratorOptions o;
    o.relativeTolerance = 1e-10;
    o.absoluteTolerance = 1e-14;
    // x' = -x
    CvodeIntegrator cv(1, o, [](double, auto x, auto d) { d[0] = -x[0]; }, {}, {});
    std::vector<double> x{1.0};
    cv.reinit(0.0, x);
    cv.advanceTo(1.0, x);
    EXPECT_NEAR(x[0], std::exp(-1.0), 1e-9);
    x[0] = 2.0;  // a jump
    cv.reinit(1.0, x);
    cv.advanceTo(2.0, x);
    EXPECT_NEAR(x[0], 2.0 * std::exp(-1.0), 2e-9);
}

TEST(FmuCommonCvode, TooMuchWorkIsRecoverableWithCvodesFlagAndMessageRouted) {
    IntegratorOptions o;
    o.maxSteps = 3;
    std::vector<std::string> messages;
    CvodeIntegrator cv(
        1, o, [](double t, auto, auto d) { d[0] = std::cos(100 * t); }, {},
        [&](bool, const std::string& m) { messages.push_back(m); });
    std::vector<double> x{0.0};
    cv.reinit(0.0, x);
    try {
        cv.advanceTo(10.0, x);
        FAIL() << "no failure";
    } catch (const IntegrationError& e) {
        EXPECT_TRUE(e.recoverable());
        EXPECT_NE(std::string(e.what()).find("CV_TOO_MUCH_WORK"), std::string::npos) << e.what();
        // CVODE's own message ("mxstep steps taken before reaching tout") is in the error
        EXPECT_NE(std::string(e.what()).find("mxstep"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(messages.empty());  // errors are not sent twice (and never to stderr)
    EXPECT_FALSE(cv.initialised());
}

TEST(FmuCommonCvode, RhsFailuresMapToRecoverableOrNot) {
    IntegratorOptions o;
    std::vector<double> x{1.0};
    CvodeIntegrator soft(1, o, [](double, auto, auto) -> void { throw Discard("cannot here"); }, {},
                         {});
    soft.reinit(0.0, x);
    try {
        soft.advanceTo(1.0, x);
        FAIL();
    } catch (const IntegrationError& e) {
        EXPECT_TRUE(e.recoverable());
        EXPECT_NE(std::string(e.what()).find("cannot here"), std::string::npos) << e.what();
    }
    CvodeIntegrator hard(1, o, [](double, auto, auto) -> void { throw Error("broken"); }, {}, {});
    hard.reinit(0.0, x);
    try {
        hard.advanceTo(1.0, x);
        FAIL();
    } catch (const IntegrationError& e) {
        EXPECT_FALSE(e.recoverable());
        EXPECT_NE(std::string(e.what()).find("broken"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("CV_"), std::string::npos) << e.what();
    }
}

TEST(FmuCommonCvode, OptionsValidateNamesFieldValueAndLimit) {
    IntegratorOptions o;
    o.relativeTolerance = 0.0;
    try {
        o.validate(2);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("relativeTolerance"), std::string::npos);
    }
    o = {};
    o.linearSolver = LinearSolverKind::Band;
    o.upperBandwidth = 5;
    EXPECT_THROW(o.validate(2), Error);
    o = {};
    o.maxOrder = 6;
    EXPECT_THROW(o.validate(2), Error);
}
