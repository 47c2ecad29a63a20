#!/usr/bin/env python3
"""Checks the two independent masters of this folder (fmpy_master.py and libcosim through
libcosim_ride.py) and, when given, the project's hsu-cosim on a system with a closed-form
answer: oscillator.ssd, a mass (m = 2 kg, x0 = 0.1 m) on a spring-damper (k = 200 N/m,
c = 4 N·s/m) split across the two test FMUs of tests/fmu_common.

Exact: x(t) = x0·e^(−ζωt)·(cos ωd·t + ζω/ωd·sin ωd·t), ω = √(k/m) = 10 rad/s, ζ = 0.1.

Checks (exit code 1 on any failure, else 77 when libcosimpy or the FMUs are missing):
 1. libcosim and FMPy, both plain Jacobi with zero-order-hold inputs, agree to 1e-9 of x0 at
    every one of a few stop times (same scheme, two implementations).
 2. The zero-order-hold Jacobi error against the exact x(T) is first order in h: halving h
    halves it (ratio in [1.7, 2.3]); with first-derivative extrapolation it is second order
    (ratio in [3.4, 4.6]) and below 1e-3·x0 at h = 1 ms.
 3. hsu-cosim simulate oscillator.ssd (when --cosim is given) gives the FMPy loop's x(T) with
    the same coupling and initialisation (3 passes) to 1e-12·x0: the same algorithm on the
    same FMUs must give the same numbers.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from fmpy_master import master_from_ssd, read_ssd, to_ticks  # noqa: E402

SKIP = 77
M, K, C, X0 = 2.0, 200.0, 4.0, 0.1


def exact_x(t: float) -> float:
    w = math.sqrt(K / M)
    z = C / (2.0 * math.sqrt(K * M))
    wd = w * math.sqrt(1.0 - z * z)
    return X0 * math.exp(-z * w * t) * (math.cos(wd * t) + z * w / wd * math.sin(wd * t))


def fmpy_x(system, step: float, stop: float, extrapolate: bool) -> float:
    with master_from_ssd(system) as m:
        m.enter_initialization(0.0, None, system.parameters)
        m.propagate(3)
        m.exit_initialization(extrapolate)
        m.run(to_ticks(stop, "stop"), to_ticks(step, "step"), extrapolate=extrapolate)
        return m.get_real("body", "x")


def libcosim_x(ssd: str, fmu_dir: str, step: float, stop: float) -> float:
    import libcosim_ride

    args = argparse.Namespace(ssd=ssd, fmu_dir=fmu_dir, step=step, stop_time=stop, keep=False)
    return libcosim_ride.run(args, assignments=[], reads=[("body", "x")])["body.x"]


def cosim_x(exe: str, ssd: str, fmu_dir: str, step: float, stop: float, extrapolate: bool) -> float:
    with tempfile.TemporaryDirectory(prefix="xcheck-osc-") as tmp:
        out = os.path.join(tmp, "out.csv")
        cmd = [exe, "simulate", ssd, "--fmu-dir", fmu_dir, "--stop-time", repr(stop), "--step",
               repr(step), "--out", out, "--output-interval", repr(stop), "--coupling", "jacobi"]
        if not extrapolate:
            cmd.append("--no-extrapolation")
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
        with open(out, newline="") as f:
            rows = list(csv.DictReader(f))
        return float(rows[-1]["body.x [m]"])


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--fmu-dir", required=True, help="folder with mass.fmu and spring.fmu")
    p.add_argument("--cosim", help="hsu-cosim executable (optional check 3)")
    args = p.parse_args(argv)
    ssd = os.path.join(HERE, "oscillator.ssd")
    for f in ("mass.fmu", "spring.fmu"):
        if not os.path.isfile(os.path.join(args.fmu_dir, f)):
            print(f"SKIP: {f} not built in {args.fmu_dir}")
            return SKIP
    system = read_ssd(ssd, [args.fmu_dir])
    failures = []

    def check(ok: bool, what: str) -> None:
        print(("ok   " if ok else "FAIL ") + what)
        if not ok:
            failures.append(what)

    # 1. libcosim vs FMPy, same scheme
    libcosim_missing = None
    try:
        import libcosimpy  # noqa: F401
    except ImportError as e:
        libcosim_missing = f"libcosimpy cannot be imported ({e})"
        print(f"SKIP libcosim: {libcosim_missing}")
    for stop in (0.25, 1.0, 2.0) if libcosim_missing is None else ():
        a = fmpy_x(system, 1e-3, stop, extrapolate=False)
        b = libcosim_x(ssd, args.fmu_dir, 1e-3, stop)
        check(abs(a - b) <= 1e-9 * X0, f"T = {stop} s: FMPy x = {a:.12g}, libcosim x = {b:.12g}")

    # 2. order of the coupling error against the closed form
    stop = 1.0
    exact = exact_x(stop)
    for extrapolate, lo, hi in ((False, 1.7, 2.3), (True, 3.4, 4.6)):
        e1 = abs(fmpy_x(system, 2e-3, stop, extrapolate) - exact)
        e2 = abs(fmpy_x(system, 1e-3, stop, extrapolate) - exact)
        ratio = e1 / e2 if e2 > 0 else float("inf")
        label = "extrapolated" if extrapolate else "zero-order hold"
        check(lo <= ratio <= hi, f"{label}: error {e1:.3g} (h = 2 ms) / {e2:.3g} (h = 1 ms) = {ratio:.2f}")
        if extrapolate:
            check(e2 < 1e-3 * X0, f"extrapolated error at h = 1 ms: {e2:.3g} m < 1e-4 m")

    # 3. the project's master on the same system
    if args.cosim:
        for extrapolate in (False, True):
            a = fmpy_x(system, 1e-3, stop, extrapolate)
            b = cosim_x(args.cosim, ssd, args.fmu_dir, 1e-3, stop, extrapolate)
            check(abs(a - b) <= 1e-12 * X0,
                  f"hsu-cosim ({'extrapolated' if extrapolate else 'zero-order hold'}): "
                  f"x = {b:.12g}, FMPy x = {a:.12g}")

    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    if libcosim_missing is not None:
        print(f"the other checks passed; reporting SKIP because {libcosim_missing}")
        return SKIP
    return 0


if __name__ == "__main__":
    sys.exit(main())
