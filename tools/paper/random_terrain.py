#!/usr/bin/env python3
"""Beyond the paper (issue 17), on its own: Fig. 15's question on ISO 8608 random terrain and the
ride-limit chart for 2, 3 and 4 mm, through hsu-cosim (paperlib/random_terrain.py). Writes
OUT/random_terrain.md (the report section, also added by `reproduce.py --random-terrain`),
OUT/fig_random_terrain.png, OUT/random_terrain.json (settings, wall times) and the runs' tables
under OUT/cache/random_terrain/.

  build/venv/bin/python tools/paper/random_terrain.py --out build/paper --build build
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from paperlib import random_terrain as RT  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


def floats(text: str) -> list[float]:
    return [float(v) for v in text.split(",")]


def add_settings_args(ap: argparse.ArgumentParser) -> None:
    d = RT.Settings()
    ap.add_argument("--rt-orifice-mm", type=floats, default=d.orifices_mm,
                    help="orifice grid of the random-terrain Fig. 15, mm (default 2,3,4,6)")
    ap.add_argument("--rt-speeds", type=floats, default=d.speeds_m_s,
                    help="vehicle speeds, m/s (default 5,10)")
    ap.add_argument("--rt-seeds", type=int, default=d.seeds, help="terrain seeds (default 2)")
    ap.add_argument("--rt-duration", type=float, default=d.duration_s,
                    help="simulated seconds per run (default 20)")


def settings_from(args) -> RT.Settings:
    return RT.Settings(orifices_mm=args.rt_orifice_mm, speeds_m_s=args.rt_speeds,
                       seeds=args.rt_seeds, duration_s=args.rt_duration, threads=args.threads)


def run_section(cosim: Path, fmu_dir: Path, out: Path, s: RT.Settings, reuse: bool = False):
    """Runs (or, with reuse, reads) both parts; writes the figure; returns the section lines."""
    cache = out / "cache" / "random_terrain"
    meta_file = cache / "walls.json"
    if reuse and meta_file.is_file() and (cache / "ride-limit" / "ride-limit.csv").is_file():
        walls = json.loads(meta_file.read_text())
    else:
        walls = {"study_s": RT.run_study(cosim, s, cache, fmu_dir),
                 "ride_limit_s": RT.run_ride_limit(cosim, s, cache, fmu_dir)}
        meta_file.write_text(json.dumps(walls))
    means = RT.study_means(RT.read_csv(cache / "study" / "sweep.csv"))
    limit_rows = RT.read_csv(cache / "ride-limit" / "ride-limit.csv")
    runs = json.loads((cache / "ride-limit" / "run.json").read_text())["runs"]
    RT.figure(out / "fig_random_terrain.png", means, s, limit_rows)
    lines, best_wk, best_p = RT.section(s, means, limit_rows, walls["study_s"],
                                        walls["ride_limit_s"], runs, "fig_random_terrain.png")
    return lines, {"settings": s.__dict__, "walls": walls, "best_by_wk_mm": best_wk,
                   "best_by_power_mm": best_p}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--build", type=Path, default=REPO / "build")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--reuse", action="store_true", help="reuse the tables in OUT/cache")
    add_settings_args(ap)
    args = ap.parse_args(argv)
    cosim = args.build / "tools" / "cosim" / "hsu-cosim"
    fmu_dir = args.build / "fmus"
    args.out.mkdir(parents=True, exist_ok=True)
    try:
        lines, meta = run_section(cosim, fmu_dir, args.out, settings_from(args), args.reuse)
    except RT.RunError as exc:
        print(f"random_terrain: {exc}", file=sys.stderr)
        return 3
    (args.out / "random_terrain.md").write_text("\n".join(lines) + "\n")
    (args.out / "random_terrain.json").write_text(json.dumps(meta, indent=1))
    print(f"random_terrain: wrote {args.out / 'random_terrain.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
