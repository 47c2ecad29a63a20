#!/usr/bin/env python3
"""Guard test of Fig. 15's main result on a reduced grid, through the master and the FMUs:
`hsu-cosim sweep` on 1, 2, 3, 4, 6 mm at 0.2 and 0.4 m/s with a shorter log sweep (default 25 s).

The paper: the optimum orifice is 2 mm at 0.2 m/s and 4 mm at 0.4 m/s, i.e. it moves to a larger
orifice (less damping) on rougher terrain. The test asserts an interior minimum at both velocities,
the direction and size of the shift (at least 1 mm larger at 0.4 m/s), each optimum within 1 mm of
the paper's, and 3 mm within 10 % of the optimum (the paper's compromise).

  build/venv/bin/python tests/paper/test_fig15_reduced.py --cosim build/tools/cosim/hsu-cosim \\
      --fmu-dir build/fmus --out /tmp/fig15            (ctest PaperFig15Reduced)
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tools" / "paper"))

from paperlib import vehicle as V  # noqa: E402

ORIFICES_MM = [1.0, 2.0, 3.0, 4.0, 6.0]
VELOCITIES = [0.2, 0.4]
PAPER = {0.2: 2.0, 0.4: 4.0}
ARGS = argparse.Namespace()


class ReducedFig15(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        out = ARGS.out or Path(tempfile.mkdtemp(prefix="paper_fig15_"))
        cls.sweep = V.run_sweep(ARGS.cosim, out, ORIFICES_MM, VELOCITIES, threads=ARGS.threads,
                                settings={"hull.sweepDuration": f"{ARGS.sweep_duration:g}"},
                                fmu_dir=ARGS.fmu_dir)
        cls.opt = V.optima(cls.sweep)
        for v in VELOCITIES:
            d, a = cls.sweep.curve(v)
            print(f"  {v:g} m/s: " + ", ".join(f"{x:g} mm {y:.4f}" for x, y in zip(d, a))
                  + f" -> optimum {cls.opt[v].orifice_mm:.2f} mm", file=sys.stderr)
        print(f"  {len(cls.sweep.points)} points in {cls.sweep.wall_s:.0f} s wall", file=sys.stderr)

    def test_every_point_ran(self):
        self.assertEqual(len(self.sweep.points), len(ORIFICES_MM) * len(VELOCITIES))
        self.assertEqual(self.sweep.failed(), [])

    def test_interior_minimum_at_both_velocities(self):
        for v in VELOCITIES:
            self.assertFalse(self.opt[v].at_edge, f"{v} m/s: minimum at the grid edge {self.opt[v]}")

    def test_optimum_moves_to_a_larger_orifice_on_rougher_terrain(self):
        shift = self.opt[0.4].orifice_mm - self.opt[0.2].orifice_mm
        self.assertGreaterEqual(shift, 1.0, f"optima {self.opt[0.2].orifice_mm:.2f} -> "
                                            f"{self.opt[0.4].orifice_mm:.2f} mm (paper: 2 -> 4 mm)")

    def test_optima_near_the_papers(self):
        for v, d in PAPER.items():
            self.assertLessEqual(abs(self.opt[v].orifice_mm - d), 1.0, self.opt[v])

    def test_3mm_is_a_good_compromise(self):
        for v in VELOCITIES:
            a3 = self.sweep.rms_at(3.0, v)
            self.assertLessEqual(a3 / self.opt[v].rms - 1, 0.10, f"{v} m/s: 3 mm {a3:.4f}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--cosim", type=Path, default=REPO / "build" / "tools" / "cosim" / "hsu-cosim")
    ap.add_argument("--fmu-dir", type=Path, default=REPO / "build" / "fmus")
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--sweep-duration", type=float, default=25.0)
    ARGS, rest = ap.parse_known_args(namespace=ARGS)
    if not ARGS.cosim.is_file():
        print(f"test_fig15_reduced: {ARGS.cosim}: no such file", file=sys.stderr)
        sys.exit(2)
    unittest.main(argv=[sys.argv[0], *rest], verbosity=2)
