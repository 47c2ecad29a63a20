#!/usr/bin/env python3
"""A third independent master: Ecos (PyPI ecospy, pinned in tools/requirements.txt; its native
library needs Debian's libtbb12) runs the shipped ride.ssp as it is (the .ssd's parameter sets,
no static equilibrium, fixed step, every input held over the step) and its hull's
driverWeightedRms at the stop time is compared with `hsu-cosim simulate --no-equilibrium
--no-extrapolation` on the same .ssp, the same algorithm: Jacobi with held inputs.

Ecos loads and unloads an FMU's shared library while instances of it live; before the FMUs were
linked -z nodelete, three of the six HSUs of ride.ssp went to fmi2Fatal ("out of memory") and
the rms came out 42-86 % too high. Ecos reports FMU errors only in its debug log, so the check
also asks every HSU's wheelForce to be finite at the end.

Prints JSON; exits 1 when the relative difference exceeds --tolerance, 77 (ctest SKIP) when
ecospy or its native library cannot be loaded.

Usage: ecos_ride.py --cosim build/tools/cosim/hsu-cosim --ssp build/tools/cosim/ride.ssp
                    [--step 0.001] [--stop-time 2] [--tolerance 1e-6]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time


def run_cosim(args) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "ride.csv")
        cmd = [args.cosim, "simulate", args.ssp, "--step", repr(args.step), "--stop-time",
               repr(args.stop_time), "--no-equilibrium", "--no-extrapolation", "--coupling", "jacobi",
               "--out", out]
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{run.stdout}\n{run.stderr}")
        with open(os.path.join(tmp, "ride.json")) as f:
            return float(json.load(f)["weighted_rms_m_s2"])


def run_ecos(args) -> dict:
    from ecospy import EcosLib, EcosSimulation  # noqa: import here, skipped when missing

    EcosLib.set_log_level("warn")
    start = time.perf_counter()
    sim = EcosSimulation(ssp_path=args.ssp, step_size=args.step)
    try:
        sim.init()
        sim.step_until(args.stop_time)
        result = {
            "time_s": sim.get_time(),
            "driverWeightedRms": sim.get_real("hull::driverWeightedRms"),
            "wheelForce": [sim.get_real(f"hsu{i}::wheelForce") for i in range(1, 7)],
        }
        sim.terminate()
    finally:
        sim.free()
    result["wall_time_s"] = time.perf_counter() - start
    return result


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cosim", required=True, help="the hsu-cosim executable")
    p.add_argument("--ssp", required=True, help="ride.ssp (the .ssd with both FMUs inside)")
    p.add_argument("--step", type=float, default=1e-3)
    p.add_argument("--stop-time", type=float, default=2.0)
    p.add_argument("--tolerance", type=float, default=1e-6, help="relative, on the rms")
    args = p.parse_args()
    try:
        import ecospy  # noqa: F401
    except (ImportError, OSError) as e:
        print(f"SKIP: ecospy cannot be loaded ({e}); tools/setup.sh installs it and libtbb12")
        return 77
    ecos = run_ecos(args)
    cosim = run_cosim(args)
    rel = abs(ecos["driverWeightedRms"] - cosim) / abs(cosim)
    report = {"stop_time_s": args.stop_time, "step_s": args.step,
              "ecos_driverWeightedRms": ecos["driverWeightedRms"],
              "hsu_cosim_driverWeightedRms": cosim, "relative_difference": rel,
              "ecos_time_s": ecos["time_s"], "ecos_wall_time_s": ecos["wall_time_s"]}
    print(json.dumps(report, indent=2))
    failures = []
    if abs(ecos["time_s"] - args.stop_time) > 1e-9 * max(1.0, args.stop_time):
        failures.append(f"Ecos stopped at t = {ecos['time_s']}, not {args.stop_time}")
    if not all(math.isfinite(f) and f > 0 for f in ecos["wheelForce"]):
        failures.append(f"an HSU's wheelForce under Ecos is not a finite load: {ecos['wheelForce']}")
    if not rel <= args.tolerance:
        failures.append(f"Ecos and hsu-cosim differ by {rel:.3g} relative (> {args.tolerance:g})")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
