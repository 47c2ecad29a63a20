#!/usr/bin/env python3
"""Reproduce the paper: Table 1, Figs 3, 5, 7, 8, 12, 13 and 15, and report.md with a claim-by-claim
table "paper says / we get / holds?" (issue 6; the claims are listed in hsu_core/MODEL.md §6 and vehicle_core/MODEL.md §8).

Everything runs through the FMUs: the HSU rig tests and static points through hsu.fmu (FMPy, FMI 2.0
API), the vehicle through the master `hsu-cosim` (six hsu.fmu + hull.fmu). Nothing is tuned here:
the built-in defaults are used unless --trial changes parameters for an extra, labelled comparison.

  build/venv/bin/python tools/paper/reproduce.py --out build/paper            # full Fig. 15 grid
  build/venv/bin/python tools/paper/reproduce.py --out build/paper --quick    # 1 mm grid
  ... --sensitivity        also re-run the Fig. 15 optima with T, the sweep law and U changed
  ... --trial valveSecondStagePressure=3e6   also run the grid with changed parameters

Exit code: 0 when the report was written (with --strict: only when no claim is "no"), 1 with
--strict when some claim does not hold (the report says which), 2 on a usage error, 3 when a run
failed.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from paperlib import claims as C  # noqa: E402
from paperlib import compromise, figures, semiactive, vehicle  # noqa: E402
import random_terrain  # noqa: E402  (tools/paper/random_terrain.py, issue 17)
from paperlib.rig import FmuError, HsuFmu  # noqa: E402
from paperlib.vehicle import SweepError  # noqa: E402

REPO = HERE.parent.parent
VELOCITIES = [0.2, 0.3, 0.4, 0.5]
FULL_GRID = vehicle.grid(1.0, 8.0, 0.5)
QUICK_GRID = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0]
# vehicle_core/MODEL.md §8, the Fig. 15 table of the calibrated defaults (full CVODE implementation, T = 60 s, U = 4 m/s)
PHYSICS_MD_TABLE = {
    1: (0.2595, 0.4252, 0.6346, 0.8313), 2: (0.2570, 0.4045, 0.5979, 0.7920),
    3: (0.2623, 0.3932, 0.5602, 0.7336), 4: (0.2807, 0.4046, 0.5419, 0.6873),
    5: (0.3110, 0.4345, 0.5540, 0.6793), 6: (0.3514, 0.4798, 0.6115, 0.7449),
    8: (0.4994, 0.6630, 0.8452, 0.9535)}
PHYSICS_MD_OPTIMA = {0.2: 1.93, 0.3: 3.00, 0.4: 4.11}
SENS_VELOCITIES = [0.2, 0.3, 0.4]
# One change at a time from the defaults (issue 6): (name, --set settings, windows per velocity).
# None: ±1 mm by 0.5 mm around the paper's optima (2, 3, 4 mm); a window whose minimum is at its
# edge is extended by 1 mm. The shorter sweep uses the guard test's grid; the linear sweep, whose
# optima move up by about 3 mm (vehicle_core/MODEL.md §8), a 1 mm grid from 3 mm at 0.2 and 0.4 m/s (its points
# cost about twice a log sweep's). The sweep duration and the vehicle speed are varied both ways.
SENSITIVITY = [
    ("sweep duration T = 25 s", {"hull.sweepDuration": "25"},
     {0.2: [1.0, 2.0, 3.0, 4.0, 6.0], 0.4: [1.0, 2.0, 3.0, 4.0, 6.0]}),
    ("sweep duration T = 40 s", {"hull.sweepDuration": "40"}, None),
    ("sweep duration T = 90 s", {"hull.sweepDuration": "90"}, None),
    ("linear sweep law", {"hull.sweepLaw": "2"}, {v: [3.0, 4.0, 5.0, 6.0, 7.0, 8.0] for v in (0.2, 0.4)}),
    ("vehicle speed U = 3.5 m/s", {"hull.vehicleSpeed": "3.5"}, None),
    ("vehicle speed U = 4.5 m/s", {"hull.vehicleSpeed": "4.5"}, None),
]


DEFAULTS_SECTION = [
    "## Defaults that moved from the first baseline, and why they are plausible", "",
    "This tool changes no default; it runs the built-in ones. The calibration of hsu_core/MODEL.md §6 and vehicle_core/MODEL.md §8 moved "
    "these from the first baseline (the single-stage valve, Cd = 0.7, U = 10 m/s got Fig. 15 backwards: "
    "3.5, 2.0, 1.0, 1.0 mm):", "",
    "| default | baseline → now | why | physically plausible for a ~60 t tracked vehicle |",
    "|---|---|---|---|",
    "| damper valve | single-stage blow-off (Psp 20 bar) → two-stage (Eq. 17′): soft first stage "
    "(Psp 2 bar, kv 2.5e5 N/m) onto a lift stop h1 = 0.3 mm (bleed 15.1 mm²), stiff second stage from "
    "P2nd = 40 bar (kv2 7.54e5 N/m, hmax 3 mm) | a fixed bleed beside the pre-orifice makes the optimum "
    "orifice grow steeply with V_g (π/4·d² = A*(V_g) − A_b); a lone preloaded blow-off moves it the wrong "
    "way (hsu_core/MODEL.md §6 items 1–3, 5) | bleed + blow-off two-stage valves are the usual construction of "
    "heavy-vehicle dampers and hydro-gas units; 40 bar across the valve at 145 bar static pressure keeps "
    "the rig tests (Fig. 7, 8, Table 1) unchanged |",
    "| Cd (pre-orifice) | 0.7 → 0.61 | small effect (≤ 0.28 mm on the optima, vehicle_core/MODEL.md §8) | the textbook sharp-edged "
    "orifice value, π/(π+2) = 0.611 |",
    "| U (vehicle speed, station delays only) | 10 → 4 m/s | the front–rear delay 4.5 m/U is then about one "
    "pitch/bounce period, which sets how hard the delayed inputs drive the modes that limit large travel "
    "(hsu_core/MODEL.md §6 item 4) | 14 km/h is a normal cross-country speed for a main battle tank on the rough terrains of "
    "Fig. 15 (0.3–0.5 m/s ground velocity amplitude) |", "",
    "How sensitive the Fig. 15 claims are to these choices is in the sensitivity table (U, sweep "
    "duration, sweep law): the calibration holds for the logarithmic sweep only (vehicle_core/MODEL.md §9 Q6).", ""]


def log(msg: str) -> None:
    print(msg, flush=True)


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True, help="output folder (report.md, PNG figures, data)")
    ap.add_argument("--build", type=Path, default=REPO / "build",
                    help="build folder with fmus/ and tools/cosim/hsu-cosim (default: build/)")
    ap.add_argument("--fmu-dir", type=Path, default=None, help="folder of hsu.fmu and hull.fmu (default BUILD/fmus)")
    ap.add_argument("--cosim", type=Path, default=None, help="hsu-cosim binary (default BUILD/tools/cosim/hsu-cosim)")
    ap.add_argument("--threads", type=int, default=2, help="sweep points in parallel (default 2)")
    ap.add_argument("--quick", action="store_true", help=f"Fig. 15 on {QUICK_GRID} mm instead of 1–8 mm by 0.5")
    ap.add_argument("--orifice-mm", type=lambda t: [float(v) for v in t.split(",")], default=None,
                    help="comma-separated Fig. 15 orifice grid, mm (overrides --quick)")
    ap.add_argument("--ground-velocity", type=lambda t: [float(v) for v in t.split(",")],
                    default=VELOCITIES, help="comma-separated ground velocities, m/s (default 0.2,0.3,0.4,0.5)")
    ap.add_argument("--sensitivity", action="store_true",
                    help="re-run the optima at 0.2–0.4 m/s with T = 40/90 s, a linear sweep, U = 3.5/4.5 m/s")
    ap.add_argument("--trial", action="append", default=[], metavar="NAME=VALUE[,NAME=VALUE]",
                    help="extra Fig. 15 grid with changed parameters (hsu-cosim --set names), and its "
                         "optima at U = 3.5 and 4.5 m/s; repeatable")
    ap.add_argument("--trial-curve-only", action="store_true",
                    help="for --trial, only the 0.5 m/s curve (skip the optima at 0.2–0.4 m/s)")
    ap.add_argument("--no-vehicle", action="store_true", help="skip Fig. 15 (HSU claims only)")
    ap.add_argument("--no-optimize", action="store_true",
                    help="the '3 mm is a good compromise' row from the grid alone, without running "
                         "optimize_paper.toml (mean and worst case; skipped with --quick too)")
    ap.add_argument("--semiactive", nargs="?", const=REPO / "tools" / "cosim" / "studies" / "semiactive.toml",
                    type=Path, default=None, metavar="STUDY.toml",
                    help="also the semi-active vehicle (issue 19): run the study (default "
                         "tools/cosim/studies/semiactive.toml, 24 points of 60 s) and compare it "
                         "with the Fig. 15 optima in a 'beyond the paper' section")
    ap.add_argument("--random-terrain", action="store_true",
                    help="also Fig. 15's question on ISO 8608 random terrain and the 6 W ride-limit "
                         "chart for 2, 3, 4 mm (issue 17; random_terrain.py, about 20-40 min on 2 cores)")
    random_terrain.add_settings_args(ap)
    ap.add_argument("--strict", action="store_true", help="exit 1 when a claim does not hold")
    ap.add_argument("--reuse", action="store_true",
                    help="reuse sweeps already in OUT/cache with the same grid, settings and FMUs")
    args = ap.parse_args(argv)
    args.fmu_dir = args.fmu_dir or args.build / "fmus"
    args.cosim = args.cosim or args.build / "tools" / "cosim" / "hsu-cosim"
    if args.threads < 1:
        ap.error("--threads must be at least 1")
    for t in args.trial:
        for kv in t.split(","):
            if "=" not in kv:
                ap.error(f"--trial {t!r}: {kv!r} is not NAME=VALUE")
    if not (args.fmu_dir / "hsu.fmu").is_file():
        ap.error(f"{args.fmu_dir / 'hsu.fmu'}: no such file (build the target hsu_fmu_fmu, or give --fmu-dir)")
    if not args.no_vehicle:
        if not (args.fmu_dir / "hull.fmu").is_file():
            ap.error(f"{args.fmu_dir / 'hull.fmu'}: no such file (build hull_fmu_fmu)")
        if not os.access(args.cosim, os.X_OK):
            ap.error(f"{args.cosim}: no hsu-cosim binary (build the target hsu-cosim, or give --cosim)")
    return args


# ---------------------------------------------------------------------------------------------
# HSU claims (rig and static points through hsu.fmu)
# ---------------------------------------------------------------------------------------------
def hsu_part(fmu: HsuFmu, out: Path) -> tuple[list[C.Claim], dict]:
    h = C.Hsu.from_fmu(fmu)
    x_max = fmu.stroke_max_m()
    d_max = fmu.wheel_travel_max_m()
    claims: list[C.Claim] = []
    info: dict = {"x_max_m": x_max, "delta_max_m": d_max}

    # Table 1
    lo = fmu.static_point(stroke_m=0.0)
    hi = fmu.static_point(stroke_m=x_max)
    ride = fmu.static_point(wheel_travel_m=0.175)
    p_min, p_max = lo["p1"] / C.BAR, hi["p1"] / C.BAR
    claims.append(C.Claim("Table 1", "minimum chamber pressure 75 bar (literature 75.9 bar)",
                          f"{p_min:.1f} bar at full rebound (static, x = 0)",
                          abs(p_min / 75 - 1) <= 0.03, "within 3 %"))
    claims.append(C.Claim("Table 1", "maximum chamber pressure 615 bar (literature 569.1 bar)",
                          f"{p_max:.1f} bar at full bump (static, x = {x_max * 1e3:.1f} mm), "
                          f"{100 * (p_max / 615 - 1):+.1f} %", abs(p_max / 615 - 1) <= 0.03, "within 3 %"))
    load_t = ride["wheelForce"] / C.G / 1e3
    info["ride"] = ride
    claims.append(C.Claim("Table 1", "static wheel load 3.5 t (literature 3.27 t)",
                          f"{load_t:.3f} t from the HSU at δ = 0.175 m (43 % of the "
                          f"{d_max:.3f} m travel)", abs(load_t / 3.5 - 1) <= 0.03,
                          "within 3 %; the vehicle at rest is below"))

    # Fig. 3: the floating-piston table
    fp = fmu.resource_table("floating_piston.csv")
    strokes = np.linspace(0.0, x_max, 13)
    pts = [fmu.static_point(stroke_m=float(x)) for x in strokes]
    ys = np.array([p["floatingPistonPosition"] for p in pts])
    m2_fmu = h.m20() + np.array([p["transferredMass"] for p in pts])
    err_m2 = float(np.max(np.abs(m2_fmu / h.m2_of_y(ys) - 1)))
    err_tab = float(np.max(np.abs(fp["m2"] / h.m2_of_y(fp["y"]) - 1)))
    lin = h.rho0 * h.ap2
    y_neg = fp["y"][fp["y"] < 0]
    slope_neg = np.gradient(h.m2_of_y(y_neg), y_neg)
    slope_tab = np.gradient(fp["m2"], fp["y"])
    slope_bump = float(np.interp(ys[-1], fp["y"], slope_tab))
    figures.fig3(out / "fig03_floating_piston.png", h, fp, pts)
    claims.append(C.Claim("Fig. 3", "m2(y) almost linear for y ≤ 0 (slope ≈ ρ0·ap2)",
                          f"slope within {100 * float(np.max(np.abs(slope_neg / lin - 1))):.1f} % of ρ0·ap2 "
                          f"over y ∈ [{y_neg.min() * 1e3:.0f}, 0] mm", bool(np.max(np.abs(slope_neg / lin - 1)) < 0.05)))
    claims.append(C.Claim("Fig. 3", "steep increase in slope towards the gas end (gas pressure)",
                          f"slope at full bump (y = {ys[-1] * 1e3:.1f} mm) {100 * (slope_bump / lin - 1):+.0f} % "
                          "(hsu_core/MODEL.md §2: +33 %)", slope_bump / lin - 1 > 0.2))
    claims.append(C.Claim("Fig. 3", "the look-up table is Eq. 15",
                          f"FMU table within {100 * err_tab:.1g} %, FMU static points within "
                          f"{100 * err_m2:.1g} % of the closed form", max(err_tab, err_m2) < 1e-3))

    # Fig. 7: loops
    log("  rig: Fig. 7 loops (1 Hz with 1 and 8 mm, 9 Hz with 1, 3 and 8 mm)")
    r1 = fmu.rig(dv1_m=1e-3, freq_Hz=1, cycles=2)
    r8 = fmu.rig(dv1_m=8e-3, freq_Hz=1, cycles=2)
    r9 = fmu.rig(dv1_m=1e-3, freq_Hz=9, cycles=4, step_s=1e-4)
    r93 = fmu.rig(dv1_m=3e-3, freq_Hz=9, cycles=4, step_s=1e-4)
    r98 = fmu.rig(dv1_m=8e-3, freq_Hz=9, cycles=4, step_s=1e-4)
    m1, m8, m9, m93, m98 = (C.loop_metrics(r) for r in (r1, r8, r9, r93, r98))
    info["loops"] = {"1Hz_1mm": m1.__dict__, "1Hz_8mm": m8.__dict__, "9Hz_1mm": m9.__dict__,
                     "9Hz_3mm": m93.__dict__, "9Hz_8mm": m98.__dict__}
    p_spring = np.linspace(h.P0, hi["p1"], 300)
    V10 = h.ap1 * fmu.parameter("oilLength1")
    spring = (C.static_spring_x(h, V10, p_spring), p_spring * h.ap1)
    figures.fig7(out / "fig07_loops.png",
                 {"1 Hz, dv1 = 8 mm": r8, "1 Hz, dv1 = 1 mm": r1, "9 Hz, dv1 = 1 mm": r9}, spring)
    dep = C.departure(r9, r1)
    info["departure"] = dep.__dict__
    claims.append(C.Claim("Fig. 7", "rising-rate (hardening) spring: pressure rises about 8× rebound → bump",
                          f"{p_max / p_min:.1f}×", 6 <= p_max / p_min <= 10))
    claims.append(C.Claim("Fig. 7", "hysteresis: the loop encloses an area (energy dissipated)",
                          f"∮F dx = {m1.area_J / 1e3:.2f} kJ (1 mm), {m8.area_J / 1e3:.2f} kJ (8 mm) per 1 Hz cycle; "
                          f"dissipatedEnergy {m1.energy_J / 1e3:.2f} / {m8.energy_J / 1e3:.2f} kJ",
                          m8.area_J > 0 and abs(m1.area_J / m1.energy_J - 1) < 0.03))
    claims.append(C.Claim("Fig. 7", "1 Hz: the 1 mm loop is larger than the 8 mm loop",
                          f"{m1.area_J / m8.area_J:.2f}× the area (max |ΔP| {m1.max_abs_dp_bar:.1f} vs "
                          f"{m8.max_abs_dp_bar:.1f} bar)", m1.area_J > 1.5 * m8.area_J))
    claims.append(C.Claim("Fig. 7", "1 mm: the loop grows from 1 Hz to 9 Hz",
                          f"{m9.area_J / 1e3:.1f} kJ vs {m1.area_J / 1e3:.1f} kJ "
                          f"(max |ΔP| {m9.max_abs_dp_bar:.0f} vs {m1.max_abs_dp_bar:.0f} bar)",
                          m9.area_J > 1.5 * m1.area_J))
    claims.append(C.Claim("Fig. 7", "9 Hz departs from the 1 Hz curve most in the middle, least at the ends",
                          f"largest at {100 * dep.x_at_max_frac:.0f} % of the stroke; mean "
                          f"{dep.mid_N / 1e3:.0f} kN over the middle third vs {dep.ends_N / 1e3:.0f} kN "
                          "over the outer 12 %", 1 / 3 <= dep.x_at_max_frac <= 2 / 3 and dep.ends_N < 0.5 * dep.mid_N))
    claims.append(C.Claim("Fig. 7", "9 Hz: force ≈ 0 on part of the return stroke (cavitation)",
                          f"P1 at the floor for {100 * m9.cavitating_share:.1f} % of the cycle, "
                          f"{100 * m9.cavitating_on_return:.0f} % of it with the piston moving out",
                          m9.cavitating_share > 0.05 and m9.cavitating_on_return > 0.5))
    claims.append(C.Claim("Fig. 7", "no cavitation at 1 Hz",
                          f"{100 * m1.cavitating_share:.1f} % (1 mm), {100 * m8.cavitating_share:.1f} % (8 mm); "
                          f"min P1 {m1.min_p1_bar:.1f} bar", m1.cavitating_share == 0 and m8.cavitating_share == 0))
    claims.append(C.Claim("Fig. 7", "cavitation more readily with a smaller orifice or a higher frequency",
                          f"9 Hz: {100 * m9.cavitating_share:.1f} / {100 * m93.cavitating_share:.1f} / "
                          f"{100 * m98.cavitating_share:.1f} % of the cycle with 1 / 3 / 8 mm; 0 % at 1 Hz",
                          m9.cavitating_share > m93.cavitating_share > m98.cavitating_share > 0))

    # Fig. 8: dP vs u at 1 Hz, 3 mm (hsu_core/MODEL.md §8 Q3), with 1 mm for comparison
    log("  rig: Fig. 8 (1 Hz, dv1 = 3 and 1 mm, 0.1 ms step)")
    r3 = fmu.rig(dv1_m=3e-3, freq_Hz=1, cycles=2, step_s=1e-4)
    r1f = fmu.rig(dv1_m=1e-3, freq_Hz=1, cycles=2, step_s=1e-4)
    kin = fmu.resource_table("kinematics.csv")
    k = C.knee(r3, lambda x: float(np.interp(x, kin["x"], kin["dxddelta"])))
    info["knee"] = k.__dict__
    # the pre-orifice parabola through the knee, continued to the peak velocity
    para_slope = k.dp_knee_bar * C.BAR * ((k.u_peak / k.u_knee) ** 2 - 1) / (k.u_peak - k.u_knee)
    figures.fig8(out / "fig08_dp_velocity.png", {"dv1 = 3 mm": r3, "dv1 = 1 mm": r1f}, k.u_knee, k.dp_knee_bar)
    claims.append(C.Claim("Fig. 8", "parabolic at low velocity (pre-orifice only)",
                          f"ΔP ∝ u^{k.exponent_below:.2f} between {1.2 * 0.5:.1f} bar (laminar limit) and the knee",
                          1.6 <= k.exponent_below <= 2.4, "dv1 = 3 mm (hsu_core/MODEL.md §8 Q3)"))
    on_piston = 0.015 <= k.u_knee <= 0.06
    on_wheel = 0.015 <= k.v_knee <= 0.06
    claims.append(C.Claim("Fig. 8", "the parabola holds up to about ±0.03 m/s, where the valve opens",
                          f"valve lifts at u = {k.u_knee:.4f} m/s of piston velocity = {k.v_knee:.3f} m/s of "
                          f"wheel velocity (ΔP = {k.dp_knee_bar:.2f} bar = Psp)",
                          True if on_piston else ("partly" if on_wheel else False),
                          "criterion: knee within a factor 2 of 0.03 m/s; 'partly' = met on the "
                          "wheel-velocity axis only, not on the paper's piston-velocity axis "
                          "(hsu_core/MODEL.md §6 anticipates this)"))
    claims.append(C.Claim("Fig. 8", "once the valve opens: nearly linear, much flatter than the parabola",
                          f"mean slope above the knee {k.slope_after / 1e5 / 1e2:.2f} bar per 0.01 m/s = "
                          f"{100 * k.slope_after / para_slope:.0f} % of the pre-orifice parabola's; straight-line "
                          f"fit R² = {k.linear_r2_after:.3f}",
                          k.slope_after < 0.2 * para_slope and k.linear_r2_after > 0.85))

    # Fig. 5: valve resistance
    fig5_pts = {}
    rv_err = 0.0
    for dv1_mm, run in ((1.0, r9), (3.0, r3), (8.0, r98)):
        dp, rv = C.rv_points(run)
        fig5_pts[dv1_mm] = (dp, rv)
        rv_err = max(rv_err, float(np.max(np.abs(rv / h.rv(dp, dv1_mm * 1e-3) - 1))))
    rvt = fmu.resource_table("valve_resistance.csv")
    dv1_default = fmu.parameter("preOrificeDiameter")
    rv_tab_err = float(np.max(np.abs(rvt["Rv"] / h.rv(rvt["deltaP"], dv1_default) - 1)))
    figures.fig5(out / "fig05_valve_resistance.png", h, rvt, fig5_pts)
    rv_lo = h.rv(0.5 * h.Psp, dv1_default)
    rv_hi = h.rv(2000e5, dv1_default)
    stop_dp = h.P2nd + (h.hmax - h.h1) * h.kv2 / (math.pi / 4 * h.dv2**2) if h.h1 >= 0 else \
        h.Psp + h.hmax * h.kv / (math.pi / 4 * h.dv2**2)
    beyond = rvt["deltaP"] >= stop_dp
    flat_after = float(np.ptp(rvt["Rv"][beyond]) / rvt["Rv"][beyond].mean()) if beyond.any() else float("nan")
    claims.append(C.Claim("Fig. 5", "Rv high for ΔP < Psp (pre-orifice only), falling beyond Psp, "
                          "constant once the valve is on its stop",
                          f"dv1 = {dv1_default * 1e3:g} mm: {rv_lo:.3g} below Psp = {h.Psp / C.BAR:g} bar, "
                          f"{rv_hi:.3g} Pa·s²/kg² from {stop_dp / C.BAR:.0f} bar (flat within "
                          f"{100 * flat_after:.1g} %); two-stage valve: a bleed plateau from "
                          f"{(h.Psp + h.h1 * h.kv / (math.pi / 4 * h.dv2**2)) / C.BAR:.1f} to {h.P2nd / C.BAR:g} bar",
                          rv_lo > 10 * rv_hi and flat_after < 1e-6,
                          "the plateau between the stages is the calibrated default (hsu_core/MODEL.md Eq. 17′)"))
    claims.append(C.Claim("Fig. 5", "Rv is Eq. 19 (table computed before the run)",
                          f"FMU table within {100 * rv_tab_err:.2g} %, Rv = ΔP/(ṁ|ṁ|) from the FMU's outputs "
                          f"within {100 * rv_err:.2g} % of Eqs. 17′/19 (1, 3, 8 mm, |ΔP| > 1 bar)",
                          max(rv_tab_err, rv_err) < 0.01))

    # Figs 12, 13: kinematics
    deltas = np.linspace(0.0, d_max, 11)
    kpts = [(float(d), fmu.static_point(wheel_travel_m=float(d))) for d in deltas]
    th = h.theta_of_delta(deltas)
    x_err = max(abs(p["pistonStroke"] - h.x_of_theta(t)) for (_, p), t in zip(kpts, th))
    r_err = max(abs(p["leverRatio"] / h.lever_of_theta(t) - 1) for (_, p), t in zip(kpts, th))
    th_err = float(np.max(np.abs(kin["theta"] - h.theta_of_delta(kin["delta"]))))
    figures.fig12_13(out / "fig12_13_kinematics.png", h, kin, kpts)
    xs = np.array([p["pistonStroke"] for _, p in kpts])
    rs = np.array([p["leverRatio"] for _, p in kpts])
    claims.append(C.Claim("Figs 12, 13", "x(δ) and θ(δ): monotonic, mildly nonlinear look-ups",
                          f"x: 0 → {xs[-1] * 1e3:.1f} mm over δ 0 → {d_max:.3f} m; dx/dδ {rs[0]:.3f} → {rs[-1]:.3f}; "
                          f"θ 0 → {math.degrees(kin['theta'][-1]):.0f}°",
                          bool(np.all(np.diff(xs) > 0) and np.all(np.diff(kin["theta"]) > 0) and rs[-1] < rs[0])))
    claims.append(C.Claim("Figs 12, 13", "the look-ups are the trailing-arm relations (Eqs. 20–27)",
                          f"FMU stroke within {x_err:.1e} m, lever within {100 * r_err:.2g} %, "
                          f"table θ within {math.degrees(th_err):.2g}° of the closed form",
                          x_err < 1e-5 and r_err < 1e-3 and th_err < 1e-4))
    return claims, info


# ---------------------------------------------------------------------------------------------
# Vehicle (hsu-cosim)
# ---------------------------------------------------------------------------------------------
class Runner:
    """Runs sweeps through hsu-cosim, with an on-disk cache keyed by grid, settings and FMUs."""

    def __init__(self, args):
        self.args = args
        self.cache = args.out / "cache"
        self.cache.mkdir(parents=True, exist_ok=True)
        h = hashlib.sha256()
        for f in ("hsu.fmu", "hull.fmu"):
            h.update((args.fmu_dir / f).read_bytes())
        h.update(Path(args.cosim).read_bytes())
        self.fmu_hash = h.hexdigest()[:16]

    def _key(self, kind, spec, settings) -> Path:
        text = json.dumps([kind, spec, sorted(settings.items()), self.fmu_hash])
        return self.cache / f"{kind}-{hashlib.sha256(text.encode()).hexdigest()[:16]}.json"

    def grid(self, orifices, velocities, settings=None) -> vehicle.Sweep:
        settings = dict(settings or {})
        path = self._key("grid", [orifices, velocities], settings)
        if self.args.reuse and path.is_file():
            log(f"  reusing {path.name}")
            return vehicle.load(path)
        s = vehicle.run_sweep(self.args.cosim, path.with_suffix(""), orifices, velocities,
                              threads=self.args.threads, settings=settings, log=log)
        vehicle.save(s, path)
        return s

    def windowed(self, windows: dict[float, list[float]], settings, step_mm: float = 0.5) -> vehicle.Sweep:
        """run_windowed, cached per velocity (a window's extensions included)."""
        total: vehicle.Sweep | None = None
        for v, window in windows.items():
            path = self._key("win1", [v, window, step_mm], settings)
            if self.args.reuse and path.is_file():
                log(f"  reusing {path.name}")
                s = vehicle.load(path)
            else:
                s = vehicle.run_windowed(self.args.cosim, path.with_suffix(""), {v: window},
                                         threads=self.args.threads, settings=settings,
                                         step_mm=step_mm, log=log)
                vehicle.save(s, path)
            total = s if total is None else total.merge(s)
        assert total is not None
        total.settings = dict(settings)
        return total


def windows_around(centres_mm: dict[float, float], velocities) -> dict[float, list[float]]:
    """±1 mm windows by 0.5 mm (run_windowed extends a window whose minimum is at its edge)."""
    w = {}
    for v in velocities:
        c = round(centres_mm[v] * 2) / 2
        w[v] = vehicle.grid(max(1.0, c - 1.0), min(8.0, c + 1.0), 0.5)
    return w


def compare_physics_md(sweep: vehicle.Sweep) -> tuple[list[str], float]:
    rows, worst = [], 0.0
    for d, ref in PHYSICS_MD_TABLE.items():
        cells = []
        for v, r in zip(VELOCITIES, ref):
            try:
                a = sweep.rms_at(d, v)
            except KeyError:
                cells.append("–")
                continue
            dev = a / r - 1
            worst = max(worst, abs(dev))
            cells.append(f"{a:.4f} ({100 * dev:+.1f} %)")
        rows.append(f"| {d} | " + " | ".join(cells) + " |")
    return rows, worst


# ---------------------------------------------------------------------------------------------
# Report
# ---------------------------------------------------------------------------------------------
def claims_table(claims: list[C.Claim]) -> list[str]:
    lines = ["| item | paper says | we get | holds? | criterion / note |", "|---|---|---|---|---|"]
    def cell(text: str) -> str:
        return text.replace("|", "\\|")

    for c in claims:
        lines.append(f"| {c.item} | {cell(c.paper)} | {cell(c.ours)} | {c.verdict} | {cell(c.note)} |")
    return lines


def optima_row(name: str, sweep: vehicle.Sweep, base: dict[float, vehicle.Optimum] | None,
               grid_text: str | None = None) -> str:
    opt = vehicle.optima(sweep)
    cells = []
    for v in SENS_VELOCITIES:
        if v not in opt:
            cells.append("–")
            continue
        o = opt[v]
        s = f"{o.orifice_mm:.2f}" + (" (edge)" if o.at_edge else "")
        if base is not None and v in base:
            s += f" ({o.orifice_mm - base[v].orifice_mm:+.2f})"
        cells.append(s)
    grid_cell = "" if grid_text is None else f"{grid_text} | "
    return f"| {name} | {grid_cell}" + " | ".join(cells) + f" | {sweep.wall_s / 60:.1f} min |"


def main(argv=None) -> int:
    args = parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    t_start = time.monotonic()
    claims: list[C.Claim] = []
    sections: list[str] = []
    log(f"reproduce: HSU claims through {args.fmu_dir / 'hsu.fmu'}")
    try:
        with HsuFmu(args.fmu_dir / "hsu.fmu") as fmu:
            hsu_claims, info = hsu_part(fmu, args.out)
    except FmuError as exc:
        print(f"reproduce: {exc}", file=sys.stderr)
        return 3
    claims += hsu_claims
    t_hsu = time.monotonic() - t_start

    fig15_info: dict = {}
    if not args.no_vehicle:
        runner = Runner(args)
        orifices = args.orifice_mm or (QUICK_GRID if args.quick else FULL_GRID)
        log(f"reproduce: Fig. 15 through {args.cosim} ({len(orifices)} orifices × "
            f"{len(args.ground_velocity)} velocities, {args.threads} threads)")
        try:
            rest = vehicle_at_rest(args)
            main_sweep = runner.grid(orifices, args.ground_velocity)
        except SweepError as exc:
            print(f"reproduce: {exc}", file=sys.stderr)
            return 3
        claims.insert(3, C.Claim("Table 1", "static wheel load 3.5 t: the vehicle at rest",
                                 f"{rest['load_t']:.3f} t per station at δ_s = {rest['delta_m']:.4f} m "
                                 f"({100 * rest['delta_m'] / info['delta_max_m']:.1f} % of travel), found by "
                                 "hsu-cosim's static equilibrium", None,
                                 "equal to ms·g/6 by construction (ms = 6 × 3.5 t, vehicle_core/MODEL.md §9 Q1)"))
        f15 = C.fig15(main_sweep)
        claims += C.fig15_claims(f15)
        try:
            claims = optimized_compromise(args, main_sweep, claims)
        except SweepError as exc:
            print(f"reproduce: {exc}", file=sys.stderr)
            return 3
        figures.fig15(args.out / "fig15_ride_sweep.png", main_sweep,
                      "Fig. 15: weighted rms at the driver (defaults, log sweep 60 s, U = 4 m/s)")
        rows, worst = compare_physics_md(main_sweep)
        fig15_info = {"main": main_sweep, "f15": f15, "rows": rows, "worst": worst}
        failed = main_sweep.failed()
        sections += fig15_section(main_sweep, f15, rows, worst, failed, args)
        base = f15.optima
        if args.sensitivity:
            sections += sensitivity_section(runner, base, main_sweep)
        else:
            sections += ["## Sensitivity of the Fig. 15 optima", "",
                         "**Not run** (opt-in: `--sensitivity`). vehicle_core/MODEL.md §8 gives the figures of its own "
                         "implementation.", ""]
        for t in args.trial:
            settings = dict(kv.split("=", 1) for kv in t.split(","))
            sections += trial_section(runner, settings, orifices, base, args.trial_curve_only)
        if args.semiactive:
            try:
                sections += semiactive_section(args, main_sweep)
            except SweepError as exc:
                print(f"reproduce: {exc}", file=sys.stderr)
                return 3
        if args.random_terrain:
            sections += random_terrain_section(args)
    else:
        sections += ["## Fig. 15", "", "**Not run** (`--no-vehicle`).", ""]

    n_fail = sum(1 for c in claims if c.holds is False)
    report = ["# Reproducing the paper: report", "",
              "Generated by `tools/paper/reproduce.py` "
              f"({'quick grid' if args.quick else 'full grid'}; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, "
              f"{platform.node()}). Everything runs through the FMUs: the HSU through `hsu.fmu` (FMPy, FMI 2.0 "
              "API; rig mode for Figs 5, 7, 8; static points for Table 1 and Figs 3, 12, 13), the vehicle "
              "through `hsu-cosim sweep` (six `hsu.fmu` + `hull.fmu`). Built-in defaults throughout "
              "(hsu_core/MODEL.md §5, vehicle_core/MODEL.md §7); closed forms used for checks are computed here from the FMU's parameter "
              "start values, independently of its code.", "",
              f"**{len([c for c in claims if c.holds is True])} of {len([c for c in claims if c.holds is not None])} "
              f"claims hold, {len([c for c in claims if isinstance(c.holds, str)])} partly, {n_fail} do not.**", "",
              "## Claims", ""] + claims_table(claims) + [""]
    report += ["## Figures", "",
               "| file | content |", "|---|---|",
               "| fig03_floating_piston.png | Fig. 3: m2(y) and P2(y), FMU table, FMU static points, Eq. 15 |",
               "| fig05_valve_resistance.png | Fig. 5: Rv(ΔP) for 1, 3, 8 mm, FMU points and table, Eqs. 17′/19 |",
               "| fig07_loops.png | Fig. 7: loops at 1 Hz (1, 8 mm) and 9 Hz (1 mm), cavitating samples marked |",
               "| fig08_dp_velocity.png | Fig. 8: ΔP vs piston velocity at 1 Hz, 3 mm and 1 mm, knee marked |",
               "| fig12_13_kinematics.png | Figs 12, 13: x(δ), θ(δ) and dx/dδ |",
               "| fig15_ride_sweep.png | Fig. 15: weighted rms vs orifice for 0.2–0.5 m/s |", ""]
    report += hsu_details(info) + sections + DEFAULTS_SECTION
    report += ["## Run", "",
               f"HSU part {t_hsu:.0f} s; total {(time.monotonic() - t_start) / 60:.1f} min wall on "
               f"{os.cpu_count()} cores (machine shared). Command: `{' '.join(sys.argv)}`.", ""]
    (args.out / "report.md").write_text("\n".join(report))
    (args.out / "claims.json").write_text(json.dumps([c.__dict__ for c in claims], indent=1))
    log(f"reproduce: wrote {args.out / 'report.md'} ({n_fail} claim(s) not met)")
    for c in claims:
        if c.holds is False:
            log(f"  not met: {c.item}: {c.paper}: {c.ours}")
    return 1 if (args.strict and n_fail) else 0


def optimized_compromise(args, sweep, claims: list[C.Claim]) -> list[C.Claim]:
    """The "3 mm is a good compromise" row computed by optimize_paper.toml (issue 18): the
    optimised compromise orifice, mean and worst case over the four velocities, against 3 mm on the
    grid. The grid-only row stays with --quick, --no-optimize or other velocities."""
    if args.quick or args.no_optimize or sorted(args.ground_velocity) != VELOCITIES:
        return claims
    study = REPO / "tools" / "cosim" / "studies" / "optimize_paper.toml"
    log(f"reproduce: the compromise orifice through {study.name} (mean and worst case)")
    found = {c: compromise.run_optimize(args.cosim, study, args.out / "cache" / f"optimize_paper_{c}", c,
                                        threads=args.threads, reuse=args.reuse, fmu_dir=args.fmu_dir, log=log)
             for c in ("mean", "max")}
    row = compromise.claim(sweep, VELOCITIES, found["mean"], found["max"])
    return claims if row is None else compromise.replace_row(claims, row)


def semiactive_section(args, main_sweep) -> list[str]:
    """The semi-active study (cached in OUT/cache/semiactive with --reuse) against the passive
    optima of Fig. 15 (paperlib/semiactive.py)."""
    out = args.out / "cache" / "semiactive"
    if args.reuse and (out / "sweep.csv").is_file():
        log(f"  reusing {out / 'sweep.csv'}")
        semi = semiactive.read_study_csv(out / "sweep.csv")
    else:
        log(f"reproduce: semi-active study {args.semiactive} ({args.threads} threads)")
        semi = semiactive.run_study(args.cosim, args.semiactive, out, args.threads, args.fmu_dir)
    rows = semiactive.compare(main_sweep, semi)
    semiactive.figure(args.out / "fig_semiactive.png", main_sweep, semi, rows)
    note = (f"Semi-active: `hsu-cosim study {args.semiactive.name}` ({len(semi)} points); passive: "
            "the Fig. 15 grid above.")
    return semiactive.section(rows, "fig_semiactive.png", note)


def random_terrain_section(args) -> list[str]:
    """Issue 17: random terrain, absorbed power and the ride-limited speed (random_terrain.py;
    cached in OUT/cache/random_terrain with --reuse)."""
    try:
        lines, _ = random_terrain.run_section(args.cosim, args.fmu_dir, args.out,
                                              random_terrain.settings_from(args), args.reuse)
    except random_terrain.RT.RunError as exc:
        return ["## Beyond the paper: random terrain", "", f"**Failed**: {exc}", ""]
    return lines


def vehicle_at_rest(args) -> dict:
    import csv
    import subprocess

    out = args.out / "vehicle_at_rest.csv"
    cmd = [str(args.cosim), "simulate", "--stop-time", "0.5", "--set", "hull.groundVelocityAmplitude=0",
           "--var", "hull.wheelTravel[1]", *sum((["--var", f"hsu{i}.wheelForce"] for i in range(1, 7)), []),
           "--out", str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SweepError(f"hsu-cosim simulate (vehicle at rest) exited with {proc.returncode}: "
                         f"{(proc.stderr.strip().splitlines() or ['no message'])[-1]}")
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    last = [float(v) for v in rows[-1]]
    return {"delta_m": last[1], "load_t": float(np.mean(last[2:8])) / C.G / 1e3}


def hsu_details(info: dict) -> list[str]:
    L = info["loops"]
    k = info["knee"]
    lines = ["## HSU rig details", "",
             f"Full stroke x_max = {info['x_max_m'] * 1e3:.2f} mm, wheel travel {info['delta_max_m']:.4f} m. "
             "Rig input x(t) = x_max/2·(1 − cos 2πft) from the reference state (1 ms step at 1 Hz, 0.1 ms at "
             "9 Hz and for Fig. 8); figures of the last full cycle.", "",
             "| case | ∮F dx (J) | dissipatedEnergy (J) | max \\|ΔP\\| (bar) | P1 min / max (bar) | P1 at the floor | of which on the return stroke |",
             "|---|---|---|---|---|---|---|"]
    for name, m in L.items():
        lines.append(f"| {name.replace('_', ', ')} | {m['area_J']:.0f} | {m['energy_J']:.0f} | "
                     f"{m['max_abs_dp_bar']:.1f} | {m['min_p1_bar']:.1f} / {m['max_p1_bar']:.1f} | "
                     f"{100 * m['cavitating_share']:.1f} % | {100 * m['cavitating_on_return']:.0f} % |")
    lines += ["", "For comparison, tests/data/README.md (independent Python reference): 9203.6 / 2746.0 / 29569.9 J "
              "loop areas, 37.8 % at the floor at 9 Hz with 1 mm; hsu_core/MODEL.md §6: 9.2 kJ, 2.7 kJ, 281 bar, 38 %.", "",
              f"Fig. 8 knee (3 mm, accelerating compression branch): the valve lifts at u = {k['u_knee']:.4f} m/s "
              f"(wheel {k['v_knee']:.4f} m/s), ΔP = {k['dp_knee_bar']:.2f} bar; exponent below the knee "
              f"{k['exponent_below']:.2f}; peak u {k['u_peak']:.4f} m/s. The reference gives 0.0133 m/s "
              "(tests/data/README.md). With 1 mm the valve never closes on the loop (it would crack at "
              "0.0033 m/s quasi-statically), so the paper's Fig. 8 is taken as the 3 mm case (hsu_core/MODEL.md §8 Q3).", ""]
    return lines


def fig15_section(sweep, f15, rows, worst, failed, args) -> list[str]:
    opt = f15.optima
    lines = ["## Fig. 15 (vehicle, built-in defaults)", "",
             f"{len(sweep.points)} points, `hsu-cosim sweep --threads {args.threads}`: "
             f"**{sweep.wall_s / 60:.1f} min wall**, {sweep.cpu_s / 60:.1f} min CPU "
             f"({sweep.cpu_s / max(1, len(sweep.points)):.1f} CPU-s per point; log sweep of {sweep.settings.get('hull.sweepDuration', '60')} s). "
             + (f"Failed points: {', '.join(f'{p.orifice_mm:g} mm/{p.velocity_m_s:g} m/s ({p.status})' for p in failed)}."
                if failed else "No point failed."), "",
             "Weighted rms at the driver (m/s²):", "",
             "| dv1 (mm) | " + " | ".join(f"{v:g} m/s" for v in sweep.velocities()) + " |",
             "|---|" + "---|" * len(sweep.velocities())]
    ds = sorted({p.orifice_mm for p in sweep.points})
    for d in ds:
        cells = []
        for v in sweep.velocities():
            try:
                a = sweep.rms_at(d, v)
                cells.append(f"**{a:.4f}**" if math.isclose(opt[v].grid_orifice_mm, d) else f"{a:.4f}")
            except KeyError:
                cells.append("failed")
        lines.append(f"| {d:g} | " + " | ".join(cells) + " |")
    lines += ["", "Optima (parabola through the smallest point and its neighbours): "
              + ", ".join(f"{v:g} m/s: {o.orifice_mm:.2f} mm" + (" (grid edge)" if o.at_edge else "")
                          for v, o in opt.items())
              + f" (vehicle_core/MODEL.md §8: {', '.join(f'{v:g}: {d:g}' for v, d in PHYSICS_MD_OPTIMA.items())} mm). "
              "3 mm above the optimum: " + ", ".join(f"{v:g}: {100 * e:.1f} %" for v, e in f15.compromise_excess.items())
              + ". 1 mm above the minimum: " + ", ".join(f"{v:g}: {100 * e:.1f} %" for v, e in f15.small_side_excess.items())
              + ".", "",
              "Against vehicle_core/MODEL.md §8's table (its full CVODE implementation), our rms and the deviation:", "",
              "| dv1 (mm) | 0.2 m/s | 0.3 m/s | 0.4 m/s | 0.5 m/s |", "|---|---|---|---|---|"] + rows + [
              "", f"Largest deviation {100 * worst:.1f} %.", "",
              "Stops and lift-off (per point, from sweep.csv): max stop contacts "
              f"{max(p.stop_contacts for p in sweep.points):g}, max lift-off fraction "
              f"{max(p.liftoff_fraction for p in sweep.points):.3f}, max cavitation fraction "
              f"{max(p.cavitation_fraction for p in sweep.points):.3f}.", ""]
    return lines


def sensitivity_section(runner: Runner, base: dict, main_sweep) -> list[str]:
    log("reproduce: sensitivity runs (one change at a time)")
    lines = ["## Sensitivity of the Fig. 15 optima (one change at a time)", "",
             "Each variant re-runs 0.2, 0.3 and 0.4 m/s on a window around the paper's optimum (±1 mm by "
             "0.5 mm unless the grid is given), extended by 1 mm when the minimum sits at the window's edge. "
             "Optimum in mm (shift from the defaults' optimum on the full grid).", "",
             "| variant | grid | 0.2 m/s | 0.3 m/s | 0.4 m/s | wall time |", "|---|---|---|---|---|---|",
             optima_row("defaults (T = 60 s, log, U = 4 m/s)", main_sweep, None, "full")]
    worst = {}
    for name, settings, windows in SENSITIVITY:
        log(f"  {name}")
        if windows is None:
            windows = windows_around(C.PAPER_OPTIMA, SENS_VELOCITIES)
            s = runner.windowed(windows, settings)
            grid_text = "±1 mm by 0.5"
        elif name.startswith("sweep duration"):
            s = runner.grid(windows[0.2], list(windows), settings)
            grid_text = ", ".join(f"{d:g}" for d in windows[0.2]) + " mm"
        else:
            s = runner.windowed(windows, settings, step_mm=1.0)
            grid_text = "1 mm steps from 3 mm"
        lines.append(optima_row(name, s, base, grid_text))
        o = vehicle.optima(s)
        worst[name] = max(abs(o[v].orifice_mm - base[v].orifice_mm) for v in o if v in base)
    lines += ["", "Largest shift per variant: " + ", ".join(f"{k}: {v:.2f} mm" for k, v in worst.items())
              + ". For comparison, vehicle_core/MODEL.md §8 (its implementation) gives "
              "T = 40/90 s ≤ 0.27 mm, U = 3.5: 2.63/3.40/4.17, U = 4.5: 1.74/2.58/3.84, linear sweep: "
              "5.06/5.71/6.13 mm.", ""]
    return lines


def trial_section(runner: Runner, settings: dict, orifices, base, curve_only: bool) -> list[str]:
    """A changed parameter set for the open claim (a flat small-orifice side at 0.5 m/s): the
    0.5 m/s curve on 1–6 mm; only if it is flat, the optima at 0.2–0.4 m/s at U = 4 m/s and at
    U = 4.5 m/s (where vehicle_core/MODEL.md §8's P2nd = 20 bar lost them)."""
    del orifices
    label = ", ".join(f"{k} = {v}" for k, v in settings.items())
    log(f"reproduce: trial {label}")
    s05 = runner.grid([1.0, 2.0, 3.0, 4.0, 5.0, 6.0], [0.5], settings)
    d, a = s05.curve(0.5)
    excess = float(a[0] / a.min() - 1)
    lines = [f"## Trial: {label} (not a default)", "",
             "0.5 m/s: " + ", ".join(f"{x:g} mm {y:.4f}" for x, y in zip(d, a)) + " m/s²; "
             f"1 mm is {100 * excess:.1f} % above the minimum at {d[int(np.argmin(a))]:g} mm "
             f"(defaults: see the Fig. 15 table; flat = within {100 * C.FLAT_TOL:g} %).", ""]
    if excess > C.FLAT_TOL:
        lines += ["Not flat: the optima at 0.2–0.4 m/s were not re-run with this trial.", ""]
        return lines
    if curve_only:
        lines += ["Flat, but the optima at 0.2–0.4 m/s and their robustness to U were **not re-run** "
                  "(`--trial-curve-only`).", ""]
        return lines
    windows = windows_around(C.PAPER_OPTIMA, SENS_VELOCITIES)
    s4 = runner.windowed(windows, settings)
    s45 = runner.windowed(windows, {**settings, "hull.vehicleSpeed": "4.5"})
    f = C.fig15(s4.merge(s05))
    lines += ["| claim | with the trial | holds? |", "|---|---|---|"]
    for c in C.fig15_claims(f):
        lines.append(f"| {c.paper} | {c.ours} | {c.verdict} |")
    lines += ["", "Optima at 0.2–0.4 m/s (shift from the defaults' optima at U = 4 m/s):", "",
              "| variant | 0.2 m/s | 0.3 m/s | 0.4 m/s | wall time |", "|---|---|---|---|---|",
              optima_row(f"{label}, U = 4 m/s", s4, base),
              optima_row(f"{label}, U = 4.5 m/s", s45, base), ""]
    return lines


if __name__ == "__main__":
    sys.exit(main())
