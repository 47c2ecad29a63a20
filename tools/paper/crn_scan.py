#!/usr/bin/env python3
"""Common random numbers on the vehicle (issue 18): a 1-D scan of a random-terrain objective over
the pre-orifice diameter, once with the same road seeds at every orifice (common random numbers,
what `hsu-cosim optimize` does with `seeds` and `seed_variable`) and once with fresh seeds per
orifice (what an optimiser sees without them). At every orifice one `hsu-cosim study` runs both
seed sets at once (4 points with the default 2 seeds). The objective at an orifice is the mean
over its seeds of the final value of the metric (default `hull.driverAbsorbedPower`, W).

Writes into --out: crn_scan.csv (orifice, both objectives, every seed's value), crn_scan.png (both
curves) and crn_scan.md (the table and the interior local minima of each curve, a point below
both neighbours). Each orifice's study folder is kept under --out; a finished one is read back
instead of re-run, so an interrupted scan continues where it stopped.

  build/venv/bin/python tools/paper/crn_scan.py --out build/crn_scan --threads 2
  ... --iso-roughness 1024e-6 --speed 8 --stop-time 20 --seeds 1,2 --orifice-mm 2:14:1

Exit code 0 when the files were written, 2 on a usage error, 3 when hsu-cosim failed.
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent.parent


def grid(text: str) -> list[float]:
    lo, hi, step = (float(v) for v in text.split(":"))
    if not (step > 0 and hi >= lo):
        raise argparse.ArgumentTypeError(f"--orifice-mm '{text}': expected LO:HI:STEP, HI >= LO, STEP > 0")
    n = int(round((hi - lo) / step))
    return [round(lo + i * step, 9) for i in range(n + 1)]


def seeds(text: str) -> list[int]:
    values = [int(v) for v in text.split(",")]
    if not values or any(v < 0 or v >= 1000 for v in values):
        raise argparse.ArgumentTypeError(f"--seeds '{text}': expected seeds in 0 … 999 (fresh seeds add 1000 per orifice)")
    return values


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True, help="output folder")
    ap.add_argument("--cosim", type=Path, default=REPO / "build" / "tools" / "cosim" / "hsu-cosim",
                    help="hsu-cosim binary (default build/tools/cosim/hsu-cosim)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--orifice-mm", type=grid, default=grid("2:14:1"), help="LO:HI:STEP, mm (default 2:14:1)")
    ap.add_argument("--seeds", type=seeds, default=[1, 2], help="common seeds, comma-separated (default 1,2)")
    ap.add_argument("--iso-roughness", type=float, default=1024e-6,
                    help="hull.terrainRoughness Gd(n0), m³ (default 1024e-6, ISO 8608 class D)")
    ap.add_argument("--speed", type=float, default=8.0, help="hull.vehicleSpeed, m/s (default 8)")
    ap.add_argument("--stop-time", type=float, default=20.0, help="simulated s per point (default 20)")
    ap.add_argument("--metric", default="hull.driverAbsorbedPower",
                    help="a metric of hsu-cosim study (default hull.driverAbsorbedPower)")
    return ap.parse_args(argv)


def study_text(args, orifice_mm: float, seed_values: list[int]) -> str:
    return "\n".join([
        "[study]", f'name = "crn-scan-{orifice_mm:g}mm"', "[settings]", f"stop_time = {args.stop_time!r}",
        "[set]", "terrainMode = 3", "rmsStartTime = 2.0", f"terrainRoughness = {args.iso_roughness!r}",
        f"vehicleSpeed = {args.speed!r}", f"preOrificeDiameter = {orifice_mm * 1e-3!r}",
        "[[parameter]]", 'variable = "hull.terrainSeed"', 'column = "seed"',
        f"values = [{', '.join(str(s) for s in seed_values)}]",
        "[metrics]", f'collect = ["{args.metric}", "stop_contacts"]', ""])


def run_orifice(args, i: int, orifice_mm: float) -> dict[int, float]:
    """The metric per seed at one orifice: the common seeds and this orifice's fresh ones."""
    fresh = [s + 1000 * (i + 1) for s in args.seeds]
    folder = args.out / f"orifice_{orifice_mm:g}mm"
    table = folder / "sweep.csv"
    if not table.exists():
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "study.toml").write_text(study_text(args, orifice_mm, args.seeds + fresh))
        cmd = [str(args.cosim), "study", str(folder / "study.toml"), "--out", str(folder), "--threads",
               str(args.threads), "--no-plot", "--overwrite"]
        print(f"crn_scan: {orifice_mm:g} mm: {' '.join(cmd)}", flush=True)
        if subprocess.run(cmd, stdout=subprocess.DEVNULL).returncode != 0:
            sys.exit(f"crn_scan.py: hsu-cosim failed at {orifice_mm:g} mm (its output: {folder})")
    values = {}
    with open(table, newline="", encoding="utf-8") as f:
        for row in csv.DictReader(f):
            if row["status"] != "ok":
                sys.exit(f"crn_scan.py: {table}: seed {row['seed']}: {row['status']}")
            values[int(float(row["seed"]))] = float(row[args.metric])
    return values


def local_minima(xs: list[float], ys: list[float]) -> list[float]:
    return [xs[k] for k in range(1, len(ys) - 1) if ys[k] < ys[k - 1] and ys[k] < ys[k + 1]]


def figure(path: Path, args, xs, crn, fresh) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.0, 4.2), dpi=130)
    ax.plot(xs, crn, "o-", color="tab:blue", ms=4, label=f"common seeds {args.seeds}")
    ax.plot(xs, fresh, "s--", color="tab:orange", ms=4, label="fresh seeds per orifice")
    for m in local_minima(xs, crn):
        ax.axvline(m, color="tab:blue", lw=0.6, alpha=0.5)
    for m in local_minima(xs, fresh):
        ax.axvline(m, color="tab:orange", lw=0.6, alpha=0.5, ls=":")
    ax.set_xlabel("pre-orifice diameter [mm]")
    ax.set_ylabel(f"{args.metric}, mean over {len(args.seeds)} seeds")
    ax.set_title(f"Gd(n0) = {args.iso_roughness:g} m³, U = {args.speed:g} m/s, {args.stop_time:g} s per road; "
                 "vertical lines: local minima", fontsize=8)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)


def main(argv=None) -> int:
    args = parse_args(argv)
    if not args.cosim.exists():
        print(f"crn_scan.py: --cosim {args.cosim}: no such file (build the target hsu-cosim)", file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    xs, crn, fresh, rows = args.orifice_mm, [], [], []
    for i, d in enumerate(xs):
        v = run_orifice(args, i, d)
        common = [v[s] for s in args.seeds]
        new = [v[s + 1000 * (i + 1)] for s in args.seeds]
        crn.append(sum(common) / len(common))
        fresh.append(sum(new) / len(new))
        rows.append([d, crn[-1], fresh[-1]] + common + new)
    with open(args.out / "crn_scan.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["pre_orifice_mm", "crn", "fresh"] + [f"seed_{s}" for s in args.seeds]
                   + [f"fresh_{k + 1}" for k in range(len(args.seeds))])
        w.writerows(rows)
    figure(args.out / "crn_scan.png", args, xs, crn, fresh)
    m_crn, m_fresh = local_minima(xs, crn), local_minima(xs, fresh)
    lines = [f"{args.metric} (mean over {len(args.seeds)} roads of {args.stop_time:g} s), ISO 8608 "
             f"Gd(n0) = {args.iso_roughness:g} m³ at {args.speed:g} m/s:", "",
             "| orifice [mm] | common seeds | fresh seeds |", "|---|---|---|"]
    lines += [f"| {d:g} | {c:.5g} | {n:.5g} |" for d, c, n in zip(xs, crn, fresh)]
    lines += ["", f"Interior local minima: common seeds {len(m_crn)} ({', '.join(f'{m:g}' for m in m_crn)} mm), "
              f"fresh seeds {len(m_fresh)} ({', '.join(f'{m:g}' for m in m_fresh)} mm)."]
    (args.out / "crn_scan.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
