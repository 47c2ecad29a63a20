#!/usr/bin/env python3
"""Unit tests of tools/paper's analysis on synthetic data with closed-form answers (no FMU):
the parabola optimum, the Fig. 15 verdicts, the loop area and the departure location, the
semi-active comparison.

  build/venv/bin/python tests/paper/test_analysis.py          (ctest PaperAnalysis)
"""

from __future__ import annotations

import math
import sys
import unittest
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tools" / "paper"))

from paperlib import claims as C  # noqa: E402
from paperlib import vehicle as V  # noqa: E402
from paperlib.rig import RigRun  # noqa: E402


def sweep_of(curves: dict[float, tuple[list[float], list[float]]]) -> V.Sweep:
    pts = [V.SweepPoint(d, v, a, 0, 0, 0, "ok") for v, (ds, rs) in curves.items() for d, a in zip(ds, rs)]
    return V.Sweep(points=pts)


class ParabolaOptimum(unittest.TestCase):
    def test_vertex_of_an_exact_parabola(self):
        d = np.arange(1.0, 8.01, 0.5)
        for d0 in (1.93, 3.0, 4.11, 5.4):
            a = 0.3 + 0.02 * (d - d0) ** 2
            o = V.parabola_optimum(d, a, 0.3)
            self.assertFalse(o.at_edge)
            self.assertAlmostEqual(o.orifice_mm, d0, places=9)
            self.assertAlmostEqual(o.rms, 0.3, places=12)

    def test_minimum_at_the_grid_edge(self):
        d = np.arange(1.0, 6.01, 1.0)
        o = V.parabola_optimum(d, 1.0 + d, 0.5)  # rising: smallest at 1 mm
        self.assertTrue(o.at_edge)
        self.assertEqual(o.orifice_mm, 1.0)
        o = V.parabola_optimum(d, 10.0 - d, 0.5)
        self.assertTrue(o.at_edge)
        self.assertEqual(o.orifice_mm, 6.0)

    def test_failed_points_are_left_out(self):
        s = sweep_of({0.2: ([1, 2, 3, 4], [0.5, 0.2, float("nan"), 0.4])})
        d, a = s.curve(0.2)
        self.assertEqual(list(d), [1, 2, 4])

    def test_grid(self):
        self.assertEqual(V.grid(1.0, 8.0, 0.5)[:3], [1.0, 1.5, 2.0])
        self.assertEqual(len(V.grid(1.0, 8.0, 0.5)), 15)


class Fig15Verdicts(unittest.TestCase):
    def curves(self, optima_mm, flat_small=False):
        d = list(np.arange(1.0, 8.01, 0.5))
        out = {}
        for v, d0 in optima_mm.items():
            a = [0.5 + 0.01 * (x - d0) ** 2 for x in d]
            if flat_small and v == 0.5:
                a = [0.5 if x <= d0 else 0.5 + 0.01 * (x - d0) ** 2 for x in d]
            out[v] = (d, a)
        return out

    def test_paper_like_curves_hold(self):
        f = C.fig15(sweep_of(self.curves({0.2: 2.1, 0.3: 3.0, 0.4: 3.9, 0.5: 5.0}, flat_small=True)))
        verdicts = [c.holds for c in C.fig15_claims(f)]
        self.assertTrue(all(verdicts), C.fig15_claims(f))

    def test_backwards_trend_fails(self):
        # the baseline's wrong-way shift (hsu_core/MODEL.md §6): 3.5, 2.0, 1.0 mm
        f = C.fig15(sweep_of(self.curves({0.2: 3.5, 0.3: 2.0, 0.4: 1.2})))
        claims = {c.paper: c.holds for c in C.fig15_claims(f)}
        self.assertFalse(claims["the optimum moves to larger orifices as the terrain gets rougher"])
        self.assertFalse(claims["optimum orifice at 0.2 m/s: 2 mm"])

    def test_steep_small_orifice_side_is_not_flat(self):
        f = C.fig15(sweep_of(self.curves({0.5: 5.0})))
        claims = {c.paper: c.holds for c in C.fig15_claims(f)}
        # 1 mm: 0.5 + 0.16 = 32 % above the minimum
        self.assertAlmostEqual(f.small_side_excess[0.5], 0.32, places=9)
        self.assertFalse(claims["0.5 m/s: flat on the small-orifice side, a wide range acceptable"])
        self.assertTrue(claims["0.5 m/s: no minimum (none below 4 mm)"])

    def test_clear_minimum_below_4mm_at_0_5_fails(self):
        f = C.fig15(sweep_of(self.curves({0.5: 2.0})))
        claims = {c.paper: c.holds for c in C.fig15_claims(f)}
        self.assertFalse(claims["0.5 m/s: no minimum (none below 4 mm)"])


class LoopArea(unittest.TestCase):
    def ellipse_run(self, a_m=0.04, b_N=1e5, f=2.0, step=1e-4, cycles=2):
        t = np.arange(int(round(cycles / f / step)) + 1) * step
        ph = 2 * math.pi * f * t
        x = a_m * (1 - np.cos(ph))
        u = a_m * 2 * math.pi * f * np.sin(ph)
        F = 3e5 + b_N * np.sin(ph)  # higher force while moving in: a clockwise loop in (x, F)
        zeros = np.zeros_like(t)
        sig = {"pistonStroke": x, "pistonVelocity": u, "strutForce": F, "deltaP": zeros,
               "p1": F / 0.0113, "dissipatedEnergy": zeros}
        return RigRun(dv1_m=1e-3, freq_Hz=f, step_s=step, t=t, signals=sig,
                      cavitating=np.zeros_like(t, dtype=bool)), a_m, b_N

    def test_area_of_an_ellipse(self):
        run, a, b = self.ellipse_run()
        m = C.loop_metrics(run)
        self.assertAlmostEqual(m.area_J / (math.pi * a * b), 1.0, places=5)

    def test_departure_is_largest_at_mid_stroke_for_an_ellipse(self):
        run, a, b = self.ellipse_run()
        slow, _, _ = self.ellipse_run(b_N=0.0)  # no hysteresis: a flat line
        d = C.departure(run, slow)
        self.assertAlmostEqual(d.x_at_max_frac, 0.5, delta=0.01)
        self.assertAlmostEqual(d.max_N, b, delta=1e-3 * b)


class ClosedForms(unittest.TestCase):
    def hsu(self, h1=0.3e-3):
        return C.Hsu(P0=75e5, rho0=860, Ke=1.2e9, gamma=1.4, ap1=0.0113, ap2=0.0113, V20=3.4e-4,
                     V30=1.13e-3, Cd=0.61, Cd_s=0.7, dv2=0.016, Psp=2e5, kv=2.5e5, h1=h1, P2nd=40e5,
                     kv2=7.54e5, hmax=3e-3, Rw=0.5, c=0.1, alpha_r=math.radians(40),
                     theta_max=math.radians(50), eta=math.radians(115))

    def test_valve_lift_limits(self):
        h = self.hsu()
        a_s = math.pi / 4 * 0.016**2
        self.assertEqual(float(h.lift(1e5)), 0.0)
        self.assertAlmostEqual(float(h.lift(2e5 + 0.1e-3 * 2.5e5 / a_s)), 0.1e-3, places=12)
        self.assertAlmostEqual(float(h.lift(30e5)), 0.3e-3, places=12)  # on the first stop
        self.assertAlmostEqual(float(h.lift(1000e5)), 3e-3, places=12)
        self.assertAlmostEqual(float(self.hsu(h1=-1).lift(20e5)), (18e5) * a_s / 2.5e5, places=12)

    def test_rv_below_crack_is_the_pre_orifice(self):
        h = self.hsu()
        a1 = math.pi / 4 * 3e-3**2
        self.assertAlmostEqual(float(h.rv(1e5, 3e-3)) * 2 * 860 * (0.61 * a1) ** 2, 1.0, places=12)

    def test_kinematics_end_points(self):
        h = self.hsu()
        self.assertAlmostEqual(float(h.theta_of_delta(h.delta_max())), math.radians(50), places=12)
        self.assertAlmostEqual(float(h.x_of_theta(0.0)), 0.0, places=15)
        # lever ratio = dx/ddelta by finite differences
        d = 0.2
        e = 1e-6
        fd = (h.x_of_theta(h.theta_of_delta(d + e)) - h.x_of_theta(h.theta_of_delta(d - e))) / (2 * e)
        self.assertAlmostEqual(float(h.lever_of_theta(h.theta_of_delta(d))), float(fd), places=7)



class OptimizedCompromise(unittest.TestCase):
    """paperlib/compromise: 3 mm on the grid against the optimised compromises of
    optimize_paper.toml (mean and worst case), with answers computed by hand."""

    def test_row_from_both_optima(self):
        from paperlib import compromise as K
        # 3 mm: 0.30, 0.40, 0.55, 0.75 -> mean 0.5, worst 0.75
        sweep = sweep_of({v: ([2.0, 3.0, 4.0], [a + 0.1, a, a - 0.01]) for v, a in
                          {0.2: 0.30, 0.3: 0.40, 0.4: 0.55, 0.5: 0.75}.items()})
        mean = K.Compromise("mean", 3.9, 0.48, 9, "xtol_rel reached", 1.0)
        worst = K.Compromise("max", 4.7, 0.70, 17, "xtol_rel reached", 1.0)
        row = K.claim(sweep, [0.2, 0.3, 0.4, 0.5], mean, worst)
        self.assertIn("3 mm +4.2 %", row.ours)   # 0.5 / 0.48
        self.assertIn("3 mm +7.1 %", row.ours)   # 0.75 / 0.70
        self.assertIn("3.90 mm", row.ours)
        self.assertTrue(row.holds)
        self.assertFalse(K.claim(sweep, [0.2, 0.3, 0.4, 0.5], mean,
                                 K.Compromise("max", 4.7, 0.68, 17, "", 1.0)).holds)  # +10.3 %
        self.assertIsNone(K.claim(sweep_of({0.3: ([2.0, 4.0], [0.4, 0.41])}), [0.3], mean, worst))
        old = [C.Claim("Fig. 15", K.PAPER, "grid", True), C.Claim("Fig. 8", "x", "y", True)]
        self.assertEqual(K.replace_row(old, row), [row, old[1]])
        self.assertEqual(K.replace_row(old[1:], row), [old[1], row])


class SemiActiveComparison(unittest.TestCase):
    """paperlib/semiactive.compare: per velocity the best passive grid point and the best
    semi-active point, on tables whose answers are read off by eye."""

    def test_best_points_and_change(self):
        from paperlib import semiactive as S
        passive = sweep_of({0.3: ([2, 3, 4], [0.45, 0.40, 0.42]), 0.5: ([4, 5], [0.72, 0.70])})
        semi = [S.SemiPoint(2, 0.1, 0.3, 0.36, 0, 0.0, "ok"),
                S.SemiPoint(3, 0.1, 0.3, 0.32, 1, 0.01, "ok"),
                S.SemiPoint(3, 0.3, 0.3, 0.30, 2, 0.0, "failed"),  # failed: ignored
                S.SemiPoint(3, 0.1, 0.5, 0.77, 0, 0.0, "ok")]
        rows = S.compare(passive, semi)
        self.assertEqual([r.velocity_m_s for r in rows], [0.3, 0.5])
        self.assertEqual(rows[0].passive_mm, 3)
        self.assertEqual(rows[0].best.rms, 0.32)
        self.assertAlmostEqual(rows[0].change, 0.32 / 0.40 - 1, places=15)
        self.assertEqual(rows[0].on_off.rms, 0.36)
        self.assertEqual(rows[1].passive_mm, 5)
        self.assertGreater(rows[1].change, 0)  # worse than passive there
        self.assertIsNone(rows[1].on_off)
        self.assertEqual(len(S.table(rows)), 4)


if __name__ == "__main__":
    unittest.main(verbosity=2)
