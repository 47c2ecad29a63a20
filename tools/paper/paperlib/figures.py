"""The paper's figures as PNG files (matplotlib, no display)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .claims import BAR, PAPER_OPTIMA, Hsu  # noqa: E402
from .rig import RigRun  # noqa: E402
from .vehicle import Sweep, optima  # noqa: E402


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def fig3(path: Path, h: Hsu, table: dict, static_pts: list[dict]) -> Path:
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    y = table["y"]
    a1.plot(y * 1e3, table["m2"], "-", lw=2, label="FMU resources/floating_piston.csv")
    a1.plot(y * 1e3, h.m2_of_y(y), "k--", lw=1, label="Eq. 15, closed form")
    ys = np.array([p["floatingPistonPosition"] for p in static_pts])
    a1.plot(ys * 1e3, h.m20() + np.array([p["transferredMass"] for p in static_pts]), "o", ms=4,
            label="FMU static points (rig mode, x = 0 … x_max)")
    a1.set(xlabel="floating-piston position y (mm), + towards the gas end",
           ylabel="fluid mass in chamber 2, m2 (kg)", title="Fig. 3: m2(y), the Eq. 15 look-up")
    a1.grid(alpha=0.3)
    a1.legend(fontsize=8)
    a2.plot(y * 1e3, table["P2"] / BAR, "-", lw=2, label="FMU table")
    a2.plot(ys * 1e3, np.array([p["p2"] for p in static_pts]) / BAR, "o", ms=4, label="FMU static points")
    a2.set(xlabel="y (mm)", ylabel="P2 = P3 (bar)", title="P2 vs y (gas law, Eq. 13)")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=8)
    return _save(fig, path)


def fig5(path: Path, h: Hsu, table: dict, fmu_pts: dict[float, tuple[np.ndarray, np.ndarray]]) -> Path:
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    dp = np.linspace(0, 300e5, 3001)
    for dv1_mm, (pdp, prv) in sorted(fmu_pts.items()):
        line, = ax.semilogy(dp / BAR, h.rv(dp, dv1_mm * 1e-3), "-", lw=1, label=f"Eqs. 17′/19, dv1 = {dv1_mm:g} mm")
        ax.semilogy(pdp / BAR, prv, ".", ms=2, color=line.get_color(), label=f"FMU rig run, dv1 = {dv1_mm:g} mm")
    keep = table["deltaP"] <= 300e5
    ax.semilogy(table["deltaP"][keep] / BAR, table["Rv"][keep], "k:", lw=1.5,
                label="FMU resources/valve_resistance.csv (default dv1)")
    for p, name in ((h.Psp, "Psp"), (h.P2nd, "P2nd")):
        ax.axvline(p / BAR, color="grey", lw=0.6, ls="--")
        ax.text(p / BAR, ax.get_ylim()[1], f" {name}", va="top", fontsize=8, color="grey")
    ax.set(xlabel="pressure drop ΔP (bar)", ylabel="valve resistance Rv (Pa·s²/kg²)",
           title="Fig. 5: valve resistance vs pressure drop")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return _save(fig, path)


def fig7(path: Path, runs: dict[str, RigRun], spring: tuple[np.ndarray, np.ndarray]) -> Path:
    fig, ax = plt.subplots(figsize=(8, 5.2))
    styles = {"1 Hz, dv1 = 8 mm": ":", "1 Hz, dv1 = 1 mm": "-", "9 Hz, dv1 = 1 mm": "-."}
    for label, run in runs.items():
        s = run.last_cycle()
        ax.plot(run["pistonStroke"][s] * 1e3, run["strutForce"][s] / 1e3, styles.get(label, "-"),
                lw=1.5, label=label)
        cav = run.cavitating[s]
        if cav.any():
            ax.plot(run["pistonStroke"][s][cav] * 1e3, run["strutForce"][s][cav] / 1e3, "r.", ms=2,
                    label=f"{label}: P1 at the cavitation floor")
    ax.plot(spring[0] * 1e3, spring[1] / 1e3, "k--", lw=0.8, label="static spring curve (closed form)")
    ax.set(xlabel="main-piston displacement x (mm)", ylabel="suspension (strut) force P1·ap1 (kN)",
           title="Fig. 7: force–displacement loops (last cycle), x = x_max/2·(1 − cos 2πft)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)


def fig8(path: Path, runs: dict[str, RigRun], knee_u: float, knee_dp_bar: float) -> Path:
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for label, run in runs.items():
        s = run.last_cycle()
        for ax in (a1, a2):
            ax.plot(run["pistonVelocity"][s], run["deltaP"][s] / BAR, "-", lw=1, label=label)
    for ax in (a1, a2):
        ax.plot([knee_u], [knee_dp_bar], "ko", ms=5, label=f"valve lifts: u = {knee_u:.4f} m/s")
        ax.axvline(0.03, color="grey", ls="--", lw=0.6)
        ax.axvline(-0.03, color="grey", ls="--", lw=0.6)
        ax.grid(alpha=0.3)
        ax.set(xlabel="main-piston velocity u (m/s)", ylabel="ΔP = P1 − P2 (bar)")
    a1.set_title("Fig. 8: ΔP vs piston velocity, 1 Hz")
    a2.set(xlim=(-0.06, 0.06), ylim=(-8, 8), title="zoom: |u| < 0.06 m/s (dashed: ±0.03 m/s)")
    a1.legend(fontsize=8)
    return _save(fig, path)


def fig12_13(path: Path, h: Hsu, table: dict, static_pts: list[tuple[float, dict]]) -> Path:
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(13, 4))
    d = np.linspace(0, h.delta_max(), 400)
    th = h.theta_of_delta(d)
    a1.plot(table["delta"], table["x"] * 1e3, lw=2, label="FMU resources/kinematics.csv")
    a1.plot(d, h.x_of_theta(th) * 1e3, "k--", lw=1, label="closed form")
    a1.plot([p[0] for p in static_pts], [p[1]["pistonStroke"] * 1e3 for p in static_pts], "o", ms=4,
            label="FMU pistonStroke (vehicle mode)")
    a1.set(xlabel="wheel travel δ (m)", ylabel="piston travel x (mm)", title="Fig. 12: x(δ)")
    a2.plot(table["delta"], np.degrees(table["theta"]), lw=2, label="FMU table")
    a2.plot(d, np.degrees(th), "k--", lw=1, label="closed form")
    a2.set(xlabel="wheel travel δ (m)", ylabel="arm rotation θ (deg)", title="Fig. 13: θ(δ)")
    a3.plot(table["delta"], table["dxddelta"], lw=2, label="FMU table")
    a3.plot(d, h.lever_of_theta(th), "k--", lw=1, label="Eq. 22")
    a3.plot([p[0] for p in static_pts], [p[1]["leverRatio"] for p in static_pts], "o", ms=4,
            label="FMU leverRatio")
    a3.set(xlabel="wheel travel δ (m)", ylabel="dx/dδ", title="lever ratio (Eq. 22)")
    for ax in (a1, a2, a3):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return _save(fig, path)


def fig15(path: Path, sweep: Sweep, title: str) -> Path:
    fig, ax = plt.subplots(figsize=(7.5, 5))
    opt = optima(sweep)
    for v in sweep.velocities():
        d, a = sweep.curve(v)
        line, = ax.plot(d, a, "o-", ms=4, label=f"{v:g} m/s")
        o = opt[v]
        if not o.at_edge:
            ax.annotate("", xy=(o.orifice_mm, o.rms), xytext=(o.orifice_mm, o.rms * 1.12),
                        arrowprops=dict(arrowstyle="->", color=line.get_color()))
        if v in PAPER_OPTIMA:
            ax.plot([PAPER_OPTIMA[v]], [np.interp(PAPER_OPTIMA[v], d, a)], "x", color=line.get_color(),
                    ms=9, mew=2)
    ax.set(xlabel="damper pre-orifice diameter dv1 (mm)",
           ylabel="ISO 2631-1 Wk weighted rms at the driver (m/s²)", title=title)
    ax.plot([], [], "kx", label="paper's optimum (2, 3, 4 mm)")
    ax.plot([], [], "k", marker=r"$\downarrow$", ls="", label="our optimum (parabola fit)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)
