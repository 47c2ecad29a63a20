#!/usr/bin/env python3
"""The semi-active comparison of the paper report's "beyond" section from finished runs: a passive
sweep.csv (hsu-cosim sweep / the default study, e.g. tests/data/default_sweep/sweep.csv) and the
sweep.csv of `hsu-cosim study tools/cosim/studies/semiactive.toml`. Writes semiactive.md (the
section) and fig_semiactive.png into --out. reproduce.py --semiactive runs the study itself.
With --terrain-passive and --terrain-semiactive (the sweep.csv of the studies
tools/cosim/studies/passive_terrain.toml and semiactive_terrain.toml) it adds the random-road
comparison per ISO class (seed means; Wk rms, absorbed power, stop contacts, lift-off) and
fig_semiactive_terrain.png.

Usage: semiactive.py --passive PASSIVE.csv --semiactive STUDY.csv --out DIR
           [--terrain-passive STUDY.csv --terrain-semiactive STUDY.csv]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from paperlib import semiactive  # noqa: E402
from paperlib.vehicle import Sweep, read_sweep_csv  # noqa: E402


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--passive", type=Path, required=True)
    p.add_argument("--semiactive", type=Path, required=True)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--terrain-passive", type=Path)
    p.add_argument("--terrain-semiactive", type=Path)
    args = p.parse_args(argv)
    if (args.terrain_passive is None) != (args.terrain_semiactive is None):
        p.error("--terrain-passive and --terrain-semiactive go together")
    args.out.mkdir(parents=True, exist_ok=True)
    passive = Sweep(read_sweep_csv(args.passive))
    semi = semiactive.read_study_csv(args.semiactive)
    rows = semiactive.compare(passive, semi)
    if not rows:
        print("semiactive.py: no ground velocity in both tables", file=sys.stderr)
        return 1
    semiactive.figure(args.out / "fig_semiactive.png", passive, semi, rows)
    note = (f"Passive: `{args.passive.name}`; semi-active: `{args.semiactive}` "
            f"({len(semi)} points).")
    lines = semiactive.section(rows, "fig_semiactive.png", note)
    if args.terrain_passive is not None:
        tp = semiactive.best_per_roughness(args.terrain_passive, "pre_orifice_m")
        ts = semiactive.best_per_roughness(args.terrain_semiactive, "skyhook_gain")
        semiactive.terrain_figure(args.out / "fig_semiactive_terrain.png", args.terrain_passive,
                                  ts)
        lines += ["On the hull's ISO 8608 random road (terrainMode 3; seed means; passive: "
                  f"`{args.terrain_passive}`, semi-active: `{args.terrain_semiactive}`):", ""]
        lines += semiactive.terrain_table(tp, ts)
        lines += ["", "Figure: `fig_semiactive_terrain.png`.", ""]
    text = "\n".join(lines)
    (args.out / "semiactive.md").write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
