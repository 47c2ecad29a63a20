"""Beyond the paper (issue 17): Fig. 15's question asked on random terrain. The paper used a swept
sine because random terrain "caused problems for the optimization routine"; here the hull runs
on ISO 8608 random roads (terrainMode 3) with common seeds. Two runs through hsu-cosim:
  * a study (orifice x ISO class x speed x seed) collecting the Wk weighted rms and the driver's
    absorbed power (`absorbed_power_w`): which orifice is best on which road, by either measure;
  * `hsu-cosim ride-limit` for 2, 3 and 4 mm: the speed at 6 W absorbed power per roughness.
Settings (duration, seeds, grids) are arguments so the section records what was run."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

CLASSES = {"B": 64e-6, "C": 256e-6, "D": 1024e-6, "E": 4096e-6}


class RunError(RuntimeError):
    pass


@dataclass
class Settings:
    orifices_mm: list[float] = field(default_factory=lambda: [2.0, 3.0, 4.0, 6.0])
    classes: list[str] = field(default_factory=lambda: ["B", "C", "D", "E"])
    speeds_m_s: list[float] = field(default_factory=lambda: [5.0, 10.0])
    seeds: int = 2
    duration_s: float = 20.0
    limit_orifices_mm: list[float] = field(default_factory=lambda: [2.0, 3.0, 4.0])
    # rms over the band 0.01 … 10 cycles/m, m: between classes E (0.064) and G (0.256); on
    # classes B–E the driver stays below 6 W up to 30 m/s (see the section's note)
    limit_rms_m: list[float] = field(default_factory=lambda: [0.075, 0.1, 0.15, 0.2])
    speed_max_m_s: float = 30.0
    threads: int = 2


def study_toml(s: Settings) -> str:
    fmt = lambda v: ", ".join(f"{x:g}" for x in v)  # noqa: E731
    return f"""[study]
name = "random-terrain-fig15"
description = "Fig. 15 on ISO 8608 random roads: orifice x class x speed x seed"

[[parameter]]
variable = "preOrificeDiameter"
column = "pre_orifice_mm"
scale = 0.001
values = [{fmt(s.orifices_mm)}]

[[parameter]]
variable = "hull.terrainRoughness"
column = "roughness_m3"
values = [{fmt([CLASSES[c] for c in s.classes])}]

[[parameter]]
variable = "hull.vehicleSpeed"
column = "speed_m_s"
values = [{fmt(s.speeds_m_s)}]

[[parameter]]
variable = "hull.terrainSeed"
column = "seed"
values = [{fmt(range(1, s.seeds + 1))}]

[set]
terrainMode = 3
sweepDuration = {s.duration_s:g}

[metrics]
collect = ["wk_rms_m_s2", "absorbed_power_w", "vdv_m_s1_75", "stop_contacts"]
"""


def _run(cmd: list[str], out: Path, expect: str) -> float:
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    (out / "hsu-cosim.log").write_text(" ".join(cmd) + "\n" + proc.stdout + proc.stderr)
    if proc.returncode not in (0, 2) or not (out / expect).is_file():
        reason = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        raise RunError(f"{cmd[1]} exited with {proc.returncode}: {reason}")
    return wall


def run_study(cosim: Path, s: Settings, out: Path, fmu_dir: Path) -> float:
    out.mkdir(parents=True, exist_ok=True)
    toml = out / "random_terrain.toml"
    toml.write_text(study_toml(s))
    return _run([str(cosim), "study", str(toml), "--out", str(out / "study"), "--threads",
                 str(s.threads), "--no-plot", "--overwrite", "--fmu-dir", str(fmu_dir)],
                out / "study", "sweep.csv")


def run_ride_limit(cosim: Path, s: Settings, out: Path, fmu_dir: Path) -> float:
    return _run([str(cosim), "ride-limit", "--rms-elevation", ",".join(f"{r:g}" for r in s.limit_rms_m),
                 "--orifice-mm", ",".join(f"{d:g}" for d in s.limit_orifices_mm),
                 "--seeds", str(s.seeds), "--stop-time", f"{s.duration_s:g}",
                 "--speed-max", f"{s.speed_max_m_s:g}", "--threads", str(s.threads),
                 "--out", str(out / "ride-limit"), "--fmu-dir", str(fmu_dir)],
                out / "ride-limit", "ride-limit.csv")


def read_csv(path: Path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _num(text: str) -> float:
    return float(text) if text not in ("", None) else math.nan


def study_means(rows: list[dict]) -> dict[tuple[str, float, float], tuple[float, float]]:
    """(class, speed, orifice) -> (mean Wk rms, mean absorbed power) over the seeds (ok rows)."""
    by_g = {v: k for k, v in CLASSES.items()}
    acc: dict[tuple[str, float, float], list[tuple[float, float]]] = {}
    for r in rows:
        if r["status"] != "ok":
            continue
        g = min(by_g, key=lambda v: abs(v - float(r["roughness_m3"])))
        key = (by_g[g], float(r["speed_m_s"]), float(r["pre_orifice_mm"]))
        acc.setdefault(key, []).append((float(r["wk_rms_m_s2"]), float(r["absorbed_power_w"])))
    return {k: (sum(a for a, _ in v) / len(v), sum(p for _, p in v) / len(v))
            for k, v in acc.items()}


def figure(path: Path, means, s: Settings, limit_rows: list[dict]) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for c in s.classes:
        for u, style in zip(s.speeds_m_s, ["-", "--", ":", "-."]):
            d = [x for x in s.orifices_mm if (c, u, x) in means]
            if not d:
                continue
            axes[0].plot(d, [means[(c, u, x)][0] for x in d], style, marker="o",
                         label=f"class {c}, {u:g} m/s")
            axes[1].semilogy(d, [means[(c, u, x)][1] for x in d], style, marker="o",
                             label=f"class {c}, {u:g} m/s")
    axes[0].set(xlabel="pre-orifice diameter [mm]", ylabel="Wk weighted rms [m/s²]",
                title="Fig. 15 on random terrain: Wk rms")
    axes[1].set(xlabel="pre-orifice diameter [mm]", ylabel="absorbed power [W]",
                title="absorbed power at the driver")
    axes[1].axhline(6.0, color="k", lw=0.8)
    for d in s.limit_orifices_mm:
        pts = sorted((_num(r["rms_elevation_m"]), _num(r["limit_speed_m_s"]), r["iso_class"])
                     for r in limit_rows if float(r["pre_orifice_mm"]) == d and r["limit_speed_m_s"])
        if pts:
            axes[2].plot([p[0] * 1000 for p in pts], [p[1] for p in pts], marker="o",
                         label=f"{d:g} mm")
    axes[2].set(xlabel="rms elevation [mm] (classes by their band rms)",
                ylabel="speed at 6 W [m/s]", title="ride-limited speed")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def section(s: Settings, means, limit_rows: list[dict], study_wall: float, limit_wall: float,
            limit_runs: int, png: str) -> list[str]:
    lines = ["## Beyond the paper: random terrain, absorbed power and the ride-limited speed", "",
             f"Settings: hull `terrainMode` 3 (ISO 8608, w = 2, band 0.01 … 10 cycles/m, 2000 m "
             f"period), {s.duration_s:g} s simulated per run, seeds 1 … {s.seeds} (common to every "
             f"point), orifices {', '.join(f'{d:g}' for d in s.orifices_mm)} mm, classes "
             f"{', '.join(s.classes)}, speeds {', '.join(f'{u:g}' for u in s.speeds_m_s)} m/s; "
             f"everything else the built-in defaults. Study wall time {study_wall:.0f} s, "
             f"ride-limit {limit_wall:.0f} s ({limit_runs} runs), {s.threads} threads on a shared "
             "2-core machine.", "",
             "### Fig. 15's question on random terrain (means over the seeds)", "",
             "| class | speed m/s | " + " | ".join(f"{d:g} mm: Wk / P" for d in s.orifices_mm)
             + " | best by Wk | best by P |",
             "|---|---|" + "---|" * len(s.orifices_mm) + "---|---|"]
    verdict_wk, verdict_p = [], []
    for c in s.classes:
        for u in s.speeds_m_s:
            cells, wk, pw = [], {}, {}
            for d in s.orifices_mm:
                if (c, u, d) in means:
                    a, p = means[(c, u, d)]
                    wk[d], pw[d] = a, p
                    cells.append(f"{a:.3f} / {p:.3g}")
                else:
                    cells.append("failed")
            bw = min(wk, key=wk.get) if wk else math.nan
            bp = min(pw, key=pw.get) if pw else math.nan
            verdict_wk.append(bw)
            verdict_p.append(bp)
            lines.append(f"| {c} | {u:g} | " + " | ".join(cells) + f" | {bw:g} mm | {bp:g} mm |")
    lines += ["", "Wk in m/s², P in W.", "",
              "### Ride-limited speed (6 W) for 2, 3 and 4 mm", "",
              "| class | rms elevation m | orifice mm | limit speed m/s | 95 % interval | Wk rms at the "
              "limit m/s² | status |", "|---|---|---|---|---|---|---|"]
    for r in limit_rows:
        interval = (f"{_num(r['limit_speed_low_m_s']):.2f} … {_num(r['limit_speed_high_m_s']):.2f}"
                    if r["limit_speed_low_m_s"] else "–")
        speed = f"{_num(r['limit_speed_m_s']):.2f}" if r["limit_speed_m_s"] else "–"
        wk = f"{_num(r['wk_rms_m_s2']):.3f}" if r["wk_rms_m_s2"] else "–"
        lines.append(f"| {r['iso_class']} | {_num(r['rms_elevation_m']):.4f} | "
                     f"{_num(r['pre_orifice_mm']):g} | {speed} | {interval} | {wk} | {r['status']} |")
    lines += ["", summary(s, verdict_wk, verdict_p, limit_rows), "", f"![random terrain]({png})", ""]
    return lines, verdict_wk, verdict_p


def summary(s: Settings, best_wk: list[float], best_p: list[float], limit_rows: list[dict]) -> str:
    """The counts behind the verdict: where 3 mm is best, and which setting drives fastest."""
    n = len(best_wk)
    fastest = {}
    for r in limit_rows:
        if r["limit_speed_m_s"]:
            key = r["rms_elevation_m"]
            v = _num(r["limit_speed_m_s"])
            if key not in fastest or v > fastest[key][1]:
                fastest[key] = (_num(r["pre_orifice_mm"]), v)
    fast = "; ".join(f"{_num(k):g} m: {d:g} mm ({v:.2f} m/s)" for k, (d, v) in sorted(
        fastest.items(), key=lambda kv: _num(kv[0])))
    edge = max(s.orifices_mm)
    return (f"Counts: 3 mm has the lowest Wk rms in {sum(1 for b in best_wk if b == 3.0)} of {n} "
            f"class × speed cases and the lowest absorbed power in "
            f"{sum(1 for b in best_p if b == 3.0)} of {n}; the largest orifice of the grid "
            f"({edge:g} mm, the grid's edge) is best by Wk in "
            f"{sum(1 for b in best_wk if b == edge)} and by power in "
            f"{sum(1 for b in best_p if b == edge)}. Highest ride-limited speed per roughness: "
            f"{fast or 'none found'}.")
