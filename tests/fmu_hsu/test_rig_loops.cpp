// The paper's rig tests (Figs 7 and 8) through the FMI API only: hsu.fmu in rig mode, driven by
// the stroke x(t) = x_max/2 (1 - cos 2 pi f t) of the recorded loops in tests/data/ (written by an
// independent Python implementation, tests/reference/hsu_reference.py; see tests/data/README.md),
// stepped with fmi2DoStep at 1 ms. Each loop must match the recording to within 1 % of its force
// range at every sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "hsu_fmu_fixture.hpp"

using hsu_test::Csv;
using hsu_test::Hsu;

namespace {

constexpr double kStep_s = 1e-3;
constexpr double kPi = 3.14159265358979323846;

struct Loop {
    std::vector<double> t, x, u, force, p1, deltaP, energy;
    std::vector<int> cavitating;
};

// Runs hsu.fmu over the recorded input. Within each step the stroke is the straight line between
// the recorded samples (input derivative = secant slope), so both sides see the same x(t_k).
Loop runRig(const Csv& ref, double dv1_m) {
    const auto t = ref.column("t_s"), x = ref.column("x_m"), u = ref.column("u_m_s");
    Hsu hsu("rig");
    Loop out;
    EXPECT_EQ(hsu.setBoolean("rigMode", true), fmi2OK);
    EXPECT_EQ(hsu.setReal("preOrificeDiameter", dv1_m), fmi2OK);
    EXPECT_EQ(hsu.enterInit(), fmi2OK);
    EXPECT_EQ(hsu.setReal("stroke", x[0]), fmi2OK);
    EXPECT_EQ(hsu.setReal("strokeRate", u[0]), fmi2OK);
    EXPECT_EQ(hsu.exitInit(), fmi2OK) << hsu.sink.all();
    auto record = [&](std::size_t k) {
        out.t.push_back(t[k]);
        out.x.push_back(x[k]);
        out.u.push_back(u[k]);
        out.force.push_back(hsu.real("strutForce"));
        out.p1.push_back(hsu.real("p1"));
        out.deltaP.push_back(hsu.real("deltaP"));
        out.energy.push_back(hsu.real("dissipatedEnergy"));
        out.cavitating.push_back(hsu.boolean("cavitating") ? 1 : 0);
    };
    record(0);
    for (std::size_t k = 0; k + 1 < t.size(); ++k) {
        EXPECT_EQ(hsu.setReal("stroke", x[k]), fmi2OK);
        EXPECT_EQ(hsu.setReal("strokeRate", u[k]), fmi2OK);
        EXPECT_EQ(hsu.setDerivative("stroke", (x[k + 1] - x[k]) / (t[k + 1] - t[k])), fmi2OK);
        const fmi2Status s = hsu.step(t[k], t[k + 1] - t[k]);
        if (s != fmi2OK) {
            ADD_FAILURE() << "fmi2DoStep at t = " << t[k] << ": " << s << "\n" << hsu.sink.all();
            break;
        }
        record(k + 1);
    }
    return out;
}

double range(const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return *hi - *lo;
}

// Indices of the last full cycle [(n-1)/f, n/f] of a run of n cycles.
std::pair<std::size_t, std::size_t> lastCycle(const std::vector<double>& t, double f_Hz) {
    const double end = std::floor(t.back() * f_Hz + 1e-6) / f_Hz;
    const double begin = end - 1.0 / f_Hz;
    std::size_t i0 = 0, i1 = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        if (t[k] <= begin + 1e-9)
            i0 = k;
        if (t[k] <= end + 1e-9)
            i1 = k;
    }
    return {i0, i1};
}

// Loop area: the closed integral of F dx over [i0, i1] (trapezoids), J.
double loopArea(const std::vector<double>& F, const std::vector<double>& x, std::size_t i0,
                std::size_t i1) {
    double w = 0.0;
    for (std::size_t k = i0; k < i1; ++k)
        w += 0.5 * (F[k] + F[k + 1]) * (x[k + 1] - x[k]);
    return w;
}

double cavitatingShare(const std::vector<int>& cav, std::size_t i0, std::size_t i1) {
    int n = 0;
    for (std::size_t k = i0; k < i1; ++k)
        n += cav[k];
    return static_cast<double>(n) / static_cast<double>(i1 - i0);
}

struct Case {
    const char* file;
    double dv1_m, f_Hz;
};

const Case kCases[] = {{"rig_1hz_dv1_1mm.csv", 1e-3, 1.0},
                       {"rig_1hz_dv1_8mm.csv", 8e-3, 1.0},
                       {"rig_9hz_dv1_1mm.csv", 1e-3, 9.0},
                       {"rig_1hz_dv1_3mm.csv", 3e-3, 1.0}};

struct Recorded {
    Csv ref;
    Loop fmu;
};

const Recorded& recorded(std::size_t i) {
    static std::vector<Recorded> all = [] {
        std::vector<Recorded> r;
        for (const Case& c : kCases) {
            Csv ref = hsu_test::readCsv(std::string(HSU_TEST_DATA_DIR) + "/" + c.file);
            Loop fmu = runRig(ref, c.dv1_m);
            r.push_back({std::move(ref), std::move(fmu)});
        }
        return r;
    }();
    return all[i];
}

class HsuFmuRigLoop : public ::testing::TestWithParam<std::size_t> {};

}  // namespace

TEST_P(HsuFmuRigLoop, MatchesTheRecordedLoopWithinOnePercentOfItsForceRange) {
    const Case& c = kCases[GetParam()];
    const Recorded& r = recorded(GetParam());
    const auto F = r.ref.column("strutForce_N");
    const auto dP = r.ref.column("deltaP_Pa");
    ASSERT_EQ(r.fmu.force.size(), F.size()) << "the run stopped early";
    const double forceRange = range(F);
    double worst = 0.0, worstDeltaP = 0.0, tWorst = 0.0;
    for (std::size_t k = 0; k < F.size(); ++k) {
        const double e = std::abs(r.fmu.force[k] - F[k]) / forceRange;
        if (e > worst) {
            worst = e;
            tWorst = r.ref.rows[k][0];
        }
        worstDeltaP = std::max(worstDeltaP, std::abs(r.fmu.deltaP[k] - dP[k]) / range(dP));
    }
    std::cout << c.file << ": max |F_fmu - F_ref| = " << 100 * worst << " % of " << forceRange / 1e3
              << " kN (at t = " << tWorst << " s); deltaP: " << 100 * worstDeltaP
              << " % of its range\n";
    RecordProperty("max_force_error_percent", std::to_string(100 * worst));
    EXPECT_LT(worst, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Recorded, HsuFmuRigLoop, ::testing::Values(0u, 1u, 2u, 3u),
                         [](const auto& info) {
                             std::string n = kCases[info.param].file;
                             n = n.substr(0, n.find('.'));
                             std::replace(n.begin(), n.end(), '_', 'x');
                             return n;
                         });

// Fig. 7: a smaller orifice and a higher frequency make fatter loops. The loop area is the work
// of the strut over the last full cycle; it must also equal the FMU's own dissipatedEnergy
// output over that cycle and the recording's, within the 3 % that the rho0 convention of the
// dissipation allows (tests/data/README.md).
TEST(HsuFmuFig7, LoopOrderingAndEnergies) {
    double area[4];
    for (std::size_t i = 0; i < 4; ++i) {
        const Recorded& r = recorded(i);
        const auto [i0, i1] = lastCycle(r.fmu.t, kCases[i].f_Hz);
        area[i] = loopArea(r.fmu.force, r.fmu.x, i0, i1);
        const double energy = r.fmu.energy[i1] - r.fmu.energy[i0];
        const auto E = r.ref.column("dissipatedEnergy_J");
        const double refEnergy = E[i1] - E[i0];
        std::cout << kCases[i].file << ": loop area " << area[i] << " J, dissipated " << energy
                  << " J (reference " << refEnergy << " J)\n";
        EXPECT_NEAR(energy, refEnergy, 0.01 * refEnergy) << kCases[i].file;
        EXPECT_NEAR(area[i], energy, 0.03 * energy) << kCases[i].file;
    }
    EXPECT_GT(area[0], 2.0 * area[1]) << "1 Hz: the 1 mm loop must be much fatter than the 8 mm";
    EXPECT_GT(area[2], 2.0 * area[0]) << "1 mm: the 9 Hz loop must be fatter than the 1 Hz";
}

// Fig. 7: P1 sits at the cavitation floor on part of the 9 Hz return stroke, never at 1 Hz.
TEST(HsuFmuFig7, CavitationOnTheNineHertzReturnStrokeOnly) {
    for (std::size_t i = 0; i < 4; ++i) {
        const Recorded& r = recorded(i);
        const auto [i0, i1] = lastCycle(r.fmu.t, kCases[i].f_Hz);
        const double share = cavitatingShare(r.fmu.cavitating, i0, i1);
        std::vector<int> refCav;
        for (double c : r.ref.column("cavitating"))
            refCav.push_back(c > 0.5 ? 1 : 0);
        const double refShare = cavitatingShare(refCav, i0, i1);
        std::cout << kCases[i].file << ": cavitating " << 100 * share << " % of the last cycle "
                  << "(reference " << 100 * refShare << " %)\n";
        if (kCases[i].f_Hz > 5.0) {
            EXPECT_GT(share, 0.25);
            EXPECT_NEAR(share, refShare, 0.03);
            // it sets in on the return stroke (u < 0); the void left in chamber 1 is only
            // closed again early in the next compression stroke
            for (std::size_t k = i0 + 1; k < i1; ++k) {
                if (r.fmu.cavitating[k] && !r.fmu.cavitating[k - 1]) {
                    EXPECT_LT(r.fmu.u[k], 0.0) << "onset at t = " << r.fmu.t[k];
                }
            }
        } else {
            EXPECT_EQ(share, 0.0);
        }
    }
}

// Fig. 8 (1 Hz, dv1 = 3 mm): deltaP against the piston velocity is parabolic until the valve's
// first stage cracks at valveCrackPressure (2 bar), then much flatter.
TEST(HsuFmuFig8, KneeWhereTheValveOpens) {
    const Recorded& r = recorded(3);
    const Loop& L = r.fmu;
    const auto refDp = r.ref.column("deltaP_Pa");
    // accelerating compression branch of the second cycle: t in [1.0, 1.25] s
    auto crack = [&](const std::vector<double>& dp) {
        for (std::size_t k = 0; k < L.t.size(); ++k) {
            if (L.t[k] >= 1.0 && L.t[k] <= 1.25 && dp[k] >= 2e5)
                return L.u[k];
        }
        return -1.0;
    };
    const double uKnee = crack(L.deltaP), uKneeRef = crack(refDp);
    std::cout << "Fig. 8 knee: valve cracks at u = " << uKnee << " m/s (reference " << uKneeRef
              << " m/s)\n";
    ASSERT_GT(uKneeRef, 0.0);
    EXPECT_NEAR(uKnee, uKneeRef, 0.15 * uKneeRef);
    // Quasi-static pre-orifice-only parabola dP = (rho/2) (ap1 u / (Cd pi/4 dv1^2))^2 (closed
    // form): at u = 0.1 m/s the open valve must give far less.
    const double ap1 = kPi / 4 * 0.12 * 0.12, a0 = 0.61 * kPi / 4 * 3e-3 * 3e-3;
    const double parabola = 0.5 * 860.0 * std::pow(ap1 * 0.1 / a0, 2);
    double dpAt01 = 0.0;
    for (std::size_t k = 0; k < L.t.size(); ++k) {
        if (L.t[k] >= 1.0 && L.t[k] <= 1.25 && L.u[k] >= 0.1) {
            dpAt01 = L.deltaP[k];
            break;
        }
    }
    std::cout << "deltaP(u = 0.1 m/s) = " << dpAt01 / 1e5 << " bar; pre-orifice parabola "
              << parabola / 1e5 << " bar\n";
    EXPECT_GT(dpAt01, 2e5);
    EXPECT_LT(dpAt01, 0.2 * parabola);
}
