#!/usr/bin/env python3
"""Cross-checks of the project's master on the vehicle (tools/cosim/ride.ssd: six hsu.fmu and one
hull.fmu): the final driverWeightedRms of `hsu-cosim simulate` against
  1. the FMPy loop of fmpy_vehicle.py (same FMUs, same step, same coupling order, same
     initialisation), within --tolerance (default 1 %);
  2. libcosim running the same .ssd through libcosimpy (libcosim_ride.py), same step, within
     --tolerance.
Prints one JSON line per master (with wall times and the ratios to hsu-cosim), then ok/FAIL
lines. Exit code 1 on a failed check, 77 (ctest SKIP) when libcosimpy is missing and only the
libcosim check was asked for.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import fmpy_vehicle  # noqa: E402
import libcosim_ride  # noqa: E402

SKIP = 77


def cosim_run(args) -> dict:
    """hsu-cosim simulate SSD with the options of `args`; the weighted rms and the wall time from
    the metadata JSON it writes next to its CSV."""
    with tempfile.TemporaryDirectory(prefix="xcheck-veh-") as tmp:
        out = os.path.join(tmp, "out.csv")
        cmd = [args.cosim, "simulate", args.ssd, "--fmu-dir", args.fmu_dir, "--step", repr(args.step),
               "--out", out, "--output-interval", "1000"]
        if args.stop_time is not None:
            cmd += ["--stop-time", repr(args.stop_time)]
        for s in cosim_sets(args):
            cmd += ["--set", s]
        start = time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, text=True)
        process_wall = time.perf_counter() - start
        if r.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
        with open(os.path.join(tmp, "out.json")) as f:
            meta = json.load(f)
        return {
            "master": "hsu-cosim",
            "command": " ".join(cmd),
            "driverWeightedRms": meta["weighted_rms_m_s2"],
            "static_wheel_travel_m": meta.get("static_wheel_travel_m"),
            "stop_time_s": meta.get("stop_time_s"),
            "wall_time_s": meta["wall_time_s"],
            "process_wall_time_s": process_wall,
        }


def cosim_sets(args) -> list[str]:
    """The vehicle options as hsu-cosim --set arguments, in the order fmpy_vehicle applies them
    (--set as given, then the orifice and the ground velocity)."""
    out = list(args.set or [])
    for c, v, value in fmpy_vehicle.option_assignments(args):
        out.append(f"{c}.{v}={value}")
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cosim", required=True, help="the hsu-cosim executable")
    p.add_argument("--ssd", required=True, help="tools/cosim/ride.ssd")
    p.add_argument("--fmu-dir", required=True, help="folder with hsu.fmu and hull.fmu")
    fmpy_vehicle.add_vehicle_options(p)
    p.add_argument("--tolerance", type=float, default=0.01, help="relative, default 0.01")
    p.add_argument("--check", choices=["fmpy", "libcosim", "both"], default="both")
    args = p.parse_args(argv)
    args.hsu = os.path.join(args.fmu_dir, "hsu.fmu")
    args.hull = os.path.join(args.fmu_dir, "hull.fmu")
    for f in (args.hsu, args.hull):
        if not os.path.isfile(f):
            print(f"FAIL: {f} not built")
            return 1

    failures = []

    def compare(name: str, ours: float, theirs: float) -> None:
        rel = abs(theirs - ours) / abs(ours) if ours != 0 else float("inf")
        ok = rel <= args.tolerance
        print(f"{'ok  ' if ok else 'FAIL'} {name}: driverWeightedRms {theirs:.6g} vs hsu-cosim "
              f"{ours:.6g} m/s2 (relative difference {rel:.2e}, limit {args.tolerance:g})")
        if not ok:
            failures.append(name)

    ours = cosim_run(args)
    print(json.dumps(ours))
    if args.check in ("fmpy", "both"):
        v = argparse.Namespace(**vars(args), coupling="jacobi", order=None, no_extrapolation=False,
                               init_passes=3, no_static=False)
        r = fmpy_vehicle.run(v)
        r["wall_time_ratio_to_hsu_cosim"] = r["wall_time_s"] / ours["wall_time_s"]
        print(json.dumps(r))
        compare("FMPy loop", ours["driverWeightedRms"], r["driverWeightedRms"])
    if args.check in ("libcosim", "both"):
        try:
            import libcosimpy  # noqa: F401
        except ImportError as e:
            print(f"SKIP libcosim: libcosimpy cannot be imported ({e})")
            return SKIP if args.check == "libcosim" else (1 if failures else 0)
        v = argparse.Namespace(**vars(args), keep=False, no_static=False)
        r = libcosim_ride.run(v)
        r["wall_time_ratio_to_hsu_cosim"] = r["wall_time_s"] / ours["wall_time_s"]
        print(json.dumps(r))
        compare("libcosim", ours["driverWeightedRms"], r["driverWeightedRms"])
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
