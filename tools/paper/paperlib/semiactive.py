"""Beyond the paper (issue 19): the semi-active vehicle (tools/cosim/ride-semiactive.ssd) against
the passive one. The semi-active side is an `hsu-cosim study` over the controller's law and gain
(tools/cosim/studies/semiactive.toml); the passive side is the Fig. 15 sweep (the best orifice
per ground velocity). Compared per ground velocity: the ISO 2631-1 Wk weighted rms at the driver,
with the stop contacts and the lift-off fraction beside it."""

from __future__ import annotations

import csv
import math
import subprocess
from dataclasses import dataclass
from pathlib import Path

from .vehicle import Sweep, SweepError, optima

LAW_NAMES = {1: "passive", 2: "on-off skyhook", 3: "continuous skyhook", 4: "groundhook",
             5: "hybrid"}


@dataclass
class SemiPoint:
    law: int
    gain: float
    velocity_m_s: float
    rms: float
    stop_contacts: float
    liftoff_fraction: float
    status: str

    @property
    def label(self) -> str:
        name = LAW_NAMES.get(self.law, f"law {self.law}")
        return name if self.law in (1, 2) else f"{name}, gain {self.gain:g}"


def read_study_csv(path: Path) -> list[SemiPoint]:
    """sweep.csv of `hsu-cosim study semiactive.toml` (columns of tools/cosim/README.md)."""
    out = []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            def num(key: str) -> float:
                text = row.get(key, "")
                return float(text) if text not in ("", None) else math.nan
            law = num("control_law")  # no column: semiactive.toml's [set] continuous skyhook
            out.append(SemiPoint(int(law) if math.isfinite(law) else 3, num("skyhook_gain"),
                                 num("ground_velocity_m_s"), num("wk_rms_m_s2"),
                                 num("stop_contacts"), num("liftoff_fraction"),
                                 row.get("status", "ok")))
    return out


def run_study(cosim: Path, study: Path, out: Path, threads: int, fmu_dir: Path) -> list[SemiPoint]:
    """One `hsu-cosim study STUDY --out OUT`; its sweep.csv read back."""
    out.mkdir(parents=True, exist_ok=True)
    cmd = [str(cosim), "study", str(study), "--out", str(out), "--threads", str(threads),
           "--no-plot", "--fmu-dir", str(fmu_dir)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    (out / "hsu-cosim.log").write_text(proc.stdout + proc.stderr)
    if proc.returncode != 0 or not (out / "sweep.csv").is_file():
        reason = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        raise SweepError(f"hsu-cosim study exited with {proc.returncode}: {reason}")
    return read_study_csv(out / "sweep.csv")


@dataclass
class Row:
    velocity_m_s: float
    passive_mm: float          # best grid orifice
    passive_fit_mm: float      # parabola vertex (Fig. 15's optimum)
    passive_rms: float         # at the best grid orifice
    passive_stops: float
    passive_liftoff: float
    best: SemiPoint            # the semi-active point with the smallest rms at this velocity
    on_off: SemiPoint | None   # the on-off skyhook (no gain), for comparison

    @property
    def change(self) -> float:
        return self.best.rms / self.passive_rms - 1.0


def compare(passive: Sweep, semi: list[SemiPoint]) -> list[Row]:
    rows = []
    fitted = optima(passive)
    for v in passive.velocities():
        grid = [p for p in passive.points if math.isclose(p.velocity_m_s, v) and p.status == "ok"]
        here = [p for p in semi if math.isclose(p.velocity_m_s, v) and p.status == "ok"
                and math.isfinite(p.rms)]
        if not grid or not here:
            continue
        bp = min(grid, key=lambda p: p.rms)
        best = min(here, key=lambda p: p.rms)
        on_off = next((p for p in here if p.law == 2), None)
        rows.append(Row(v, bp.orifice_mm, fitted[v].orifice_mm, bp.rms, bp.stop_contacts,
                        bp.liftoff_fraction, best, on_off))
    return rows


def table(rows: list[Row]) -> list[str]:
    out = ["| ground velocity (m/s) | best passive orifice (mm) | passive Wk rms (m/s²) | "
           "stop contacts | lift-off | best semi-active law | semi-active Wk rms (m/s²) | change | "
           "stop contacts | lift-off | on-off skyhook Wk rms (m/s²) |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        on_off = f"{r.on_off.rms:.4f}" if r.on_off else "–"
        out.append(f"| {r.velocity_m_s:g} | {r.passive_mm:g} (fit {r.passive_fit_mm:.2f}) | "
                   f"{r.passive_rms:.4f} | {r.passive_stops:g} | {r.passive_liftoff:.2%} | "
                   f"{r.best.label} | {r.best.rms:.4f} | {100 * r.change:+.1f} % | "
                   f"{r.best.stop_contacts:g} | {r.best.liftoff_fraction:.2%} | {on_off} |")
    return out


def figure(path: Path, passive: Sweep, semi: list[SemiPoint], rows: list[Row]) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    v = [r.velocity_m_s for r in rows]
    a1.plot(v, [r.passive_rms for r in rows], "ko-", lw=2, label="passive, best orifice per velocity")
    labels = sorted({(p.law, p.gain if p.law not in (1, 2) else 0.0) for p in semi})
    for law, gain in labels:
        pts = sorted((p for p in semi if p.law == law and (law in (1, 2) or p.gain == gain)
                      and p.status == "ok"), key=lambda p: p.velocity_m_s)
        seen: dict[float, SemiPoint] = {}
        for p in pts:
            seen.setdefault(p.velocity_m_s, p)
        pts = list(seen.values())
        a1.plot([p.velocity_m_s for p in pts], [p.rms for p in pts], ".--",
                label=pts[0].label if pts else f"law {law}")
    a1.set(xlabel="ground velocity amplitude (m/s)", ylabel="Wk weighted rms at the driver (m/s²)",
           title="Passive (best orifice) vs semi-active laws")
    a1.grid(alpha=0.3)
    a1.legend(fontsize=7)
    a2.bar([str(x) for x in v], [100 * r.change for r in rows], color="tab:green")
    for i, r in enumerate(rows):
        a2.annotate(r.best.label, (i, 100 * r.change), ha="center", va="top", fontsize=7,
                    xytext=(0, -4), textcoords="offset points")
    a2.set(xlabel="ground velocity amplitude (m/s)", ylabel="best semi-active vs best passive (%)",
           title="Change of the Wk rms")
    a2.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def section(rows: list[Row], figure_name: str, study_note: str) -> list[str]:
    out = ["## Beyond the paper: semi-active damping (issue 19)", "",
           "The paper's motivation is that the unit's damping \"can be varied dynamically\"; its study "
           "stops at a fixed orifice. Here the same vehicle with a controllable pre-orifice "
           "(`tools/cosim/ride-semiactive.ssd`: HSU `semiActive`, actuator τ = 10 ms, 1–8 mm, and the "
           "controller FMU; fmu_src/README.md) against the best fixed orifice of the Fig. 15 sweep at "
           f"each ground velocity. {study_note}", ""]
    out += table(rows) + ["", f"Figure: `{figure_name}`.", ""]
    return out


# ---- random terrain (hull terrainMode 3): passive orifice grid against semi-active gains -------

@dataclass
class TerrainRow:
    roughness_m3: float        # ISO 8608 Gd(n0)
    design: float              # orifice (m) or skyhook gain of the best design
    seeds: int
    rms: float                 # means over the seeds
    absorbed_power_w: float
    stop_contacts: float
    liftoff_fraction: float


ISO_CLASSES = {16e-6: "A", 64e-6: "B", 256e-6: "C", 1024e-6: "D", 4096e-6: "E"}


def terrain_class(roughness_m3: float) -> str:
    for g, name in ISO_CLASSES.items():
        if math.isclose(g, roughness_m3, rel_tol=1e-6):
            return name
    return f"Gd(n0) {roughness_m3:g} m³"


def best_per_roughness(path: Path, design_column: str) -> list[TerrainRow]:
    """A study's sweep.csv over (design, seed, roughness): per roughness the design whose mean
    weighted rms over the seeds is smallest, with its seed means (points that failed: skipped)."""
    groups: dict[tuple[float, float], list[dict]] = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row.get("status", "ok") != "ok":
                continue
            key = (float(row["roughness_m3"]), float(row[design_column]))
            groups.setdefault(key, []).append(row)

    def mean(rows: list[dict], column: str) -> float:
        return sum(float(r[column]) for r in rows) / len(rows)

    best: dict[float, TerrainRow] = {}
    for (g, design), rows in sorted(groups.items()):
        cand = TerrainRow(g, design, len(rows), mean(rows, "wk_rms_m_s2"),
                          mean(rows, "hull.driverAbsorbedPower"), mean(rows, "stop_contacts"),
                          mean(rows, "liftoff_fraction"))
        if g not in best or cand.rms < best[g].rms:
            best[g] = cand
    return [best[g] for g in sorted(best)]


def terrain_table(passive: list[TerrainRow], semi: list[TerrainRow]) -> list[str]:
    out = ["| ISO class | best passive orifice (mm) | passive Wk rms (m/s²) | absorbed power (W) | "
           "stop contacts | lift-off | best skyhook gain | semi-active Wk rms (m/s²) | change | "
           "absorbed power (W) | change | stop contacts | lift-off |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    by_g = {s.roughness_m3: s for s in semi}
    for p in passive:
        s = by_g.get(p.roughness_m3)
        if s is None:
            continue
        out.append(f"| {terrain_class(p.roughness_m3)} | {1e3 * p.design:g} | {p.rms:.4f} | "
                   f"{p.absorbed_power_w:.4f} | {p.stop_contacts:g} | {p.liftoff_fraction:.3%} | "
                   f"{s.design:g} | {s.rms:.4f} | {100 * (s.rms / p.rms - 1):+.1f} % | "
                   f"{s.absorbed_power_w:.4f} | "
                   f"{100 * (s.absorbed_power_w / p.absorbed_power_w - 1):+.1f} % | "
                   f"{s.stop_contacts:g} | {s.liftoff_fraction:.3%} |")
    return out


def terrain_figure(path: Path, passive_csv: Path, semi: list[TerrainRow]) -> Path:
    """Seed-mean Wk rms and absorbed power of the passive orifice grid per ISO class, with the
    best semi-active gain as a horizontal line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups: dict[float, dict[float, list[dict]]] = {}
    with open(passive_csv, newline="") as f:
        for row in csv.DictReader(f):
            if row.get("status", "ok") == "ok":
                g = float(row["roughness_m3"])
                groups.setdefault(g, {}).setdefault(float(row["pre_orifice_m"]), []).append(row)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, column, label in ((axes[0], "wk_rms_m_s2", "Wk weighted rms at the driver (m/s²)"),
                              (axes[1], "hull.driverAbsorbedPower", "absorbed power (W)")):
        for i, (g, by_d) in enumerate(sorted(groups.items())):
            color = f"C{i}"
            d = sorted(by_d)
            ax.plot([1e3 * x for x in d],
                    [sum(float(r[column]) for r in by_d[x]) / len(by_d[x]) for x in d], "o-",
                    color=color, label=f"passive, class {terrain_class(g)}")
            s = next((s for s in semi if math.isclose(s.roughness_m3, g)), None)
            if s is not None:
                value = s.rms if column == "wk_rms_m_s2" else s.absorbed_power_w
                ax.axhline(value, color=color, ls="--",
                           label=f"skyhook gain {s.design:g}, class {terrain_class(g)}")
        ax.set(xlabel="pre-orifice diameter (mm)", ylabel=label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_title("ISO 8608 random road: passive orifice vs semi-active")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
