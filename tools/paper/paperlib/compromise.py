"""The paper's "3 mm is a good compromise" (Fig. 15) against the compromise orifice that
`hsu-cosim optimize tools/cosim/studies/optimize_paper.toml` finds (issue 18): one orifice for the
four ground velocities, minimising the mean weighted rms (`combine = "mean"`) and the worst one
(`--combine max`). 3 mm's mean and worst rms come from the Fig. 15 grid (same FMUs, same 60 s log
sweep); the claim holds when 3 mm is within the tolerance of both optimised compromises.
"""

from __future__ import annotations

import json
import math
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .claims import COMPROMISE_MM, COMPROMISE_TOL, Claim
from .vehicle import Sweep, SweepError

ITEM = "Fig. 15"
PAPER = "3 mm is a good compromise over all terrains"


@dataclass
class Compromise:
    """One optimize.json of optimize_paper.toml: the orifice, its objective, evaluations, wall time."""
    combine: str          # "mean" or "max"
    orifice_mm: float
    objective: float      # m/s², the mean or the worst weighted rms at the optimum
    evaluations: int
    stop_reason: str
    wall_s: float


def read_result(folder: Path) -> Compromise:
    """Compromise from DIR/optimize.json (and DIR/run.json's wall time, when there)."""
    j = json.loads((folder / "optimize.json").read_text())
    run = folder / "run.json"
    wall = json.loads(run.read_text()).get("wall_time_s", math.nan) if run.is_file() else math.nan
    return Compromise(j["settings"]["combine"], float(j["optimum"]["pre_orifice_mm"]), float(j["objective"]),
                      int(j["evaluations"]), str(j["stop_reason"]), float(wall))


def run_optimize(cosim: Path, study: Path, out: Path, combine: str, *, threads: int, reuse: bool,
                 fmu_dir: Path | None = None, log=print) -> Compromise:
    """`hsu-cosim optimize STUDY --combine COMBINE` into OUT (read back when --reuse and finished)."""
    if reuse and (out / "optimize.json").is_file():
        log(f"  reusing {out / 'optimize.json'}")
        return read_result(out)
    out.mkdir(parents=True, exist_ok=True)
    cmd = [str(cosim), "optimize", str(study), "--combine", combine, "--threads", str(threads),
           "--out", str(out), "--no-plot", "--overwrite"]
    if fmu_dir is not None:
        cmd += ["--fmu-dir", str(fmu_dir)]
    log("  $ " + " ".join(cmd))
    t0 = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    (out / "hsu-cosim.log").write_text(proc.stdout + "\n--- stderr ---\n" + proc.stderr)
    if proc.returncode != 0 or not (out / "optimize.json").is_file():
        reason = (proc.stderr.strip().splitlines() or ["no message"])[-1]
        raise SweepError(f"hsu-cosim optimize --combine {combine} exited with {proc.returncode}: {reason}")
    result = read_result(out)
    if math.isnan(result.wall_s):
        result.wall_s = time.monotonic() - t0
    return result


def at_compromise(sweep: Sweep, velocities) -> tuple[float, float] | None:
    """(mean, worst) weighted rms of the grid's 3 mm points over the velocities; None without one."""
    values = []
    for v in velocities:
        d, a = sweep.curve(v)
        i3 = np.isclose(d, COMPROMISE_MM)
        if not i3.any():
            return None
        values.append(float(a[i3][0]))
    return float(np.mean(values)), float(max(values))


def claim(sweep: Sweep, velocities, mean: Compromise, worst: Compromise) -> Claim | None:
    """The row: 3 mm's mean and worst rms above the optimised compromises; None when the grid has
    no 3 mm point at every velocity."""
    at3 = at_compromise(sweep, velocities)
    if at3 is None:
        return None
    excess_mean = at3[0] / mean.objective - 1
    excess_worst = at3[1] / worst.objective - 1
    ours = (f"optimize_paper.toml (BOBYQA over {', '.join(f'{v:g}' for v in velocities)} m/s): least mean rms at "
            f"{mean.orifice_mm:.2f} mm ({mean.objective:.4f} m/s², {mean.evaluations} evaluations), 3 mm "
            f"+{100 * excess_mean:.1f} %; least worst case at {worst.orifice_mm:.2f} mm ({worst.objective:.4f} "
            f"m/s², {worst.evaluations} evaluations), 3 mm +{100 * excess_worst:.1f} %")
    holds = max(excess_mean, excess_worst) <= COMPROMISE_TOL
    return Claim(ITEM, PAPER, ours, holds,
                 f"within {100 * COMPROMISE_TOL:g} % of both optimised compromises (mean and worst case)")


def replace_row(claims: list[Claim], row: Claim) -> list[Claim]:
    """claims with the grid's compromise row replaced by `row` (appended when there was none)."""
    out = [row if (c.item, c.paper) == (ITEM, PAPER) else c for c in claims]
    return out if row in out else out + [row]
