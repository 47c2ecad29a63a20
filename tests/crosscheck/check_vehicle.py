#!/usr/bin/env python3
"""Cross-checks of the project's master on the vehicle (tools/cosim/ride.ssd: six hsu.fmu and one
hull.fmu; or ride-semiactive.ssd, with a controller.fmu too): the final driverWeightedRms of `hsu-cosim simulate` against
  1. the FMPy loop of fmpy_vehicle.py (same FMUs, same step, same coupling order, same
     initialisation, input extrapolation as hsu-cosim's default): within --tolerance (1 %, the
     issue's figure) and, since it is the same algorithm, within --same-algorithm-tolerance
     (1e-6); its static wheel travel (same secant iteration) to 1e-12 m;
  2. libcosim running the same .ssd through libcosimpy (libcosim_ride.py), same step: within
     --tolerance of hsu-cosim's default run, and within --same-algorithm-tolerance of
     `hsu-cosim --no-extrapolation` (libcosim holds its inputs over a step).
Prints one JSON line per run (with wall times), then ok/FAIL lines with the wall-time ratios to
hsu-cosim. Exit code 1 on a failed check, 77 (ctest SKIP) when libcosimpy is missing and only
the libcosim check was asked for (with --check both, the FMPy check still counts).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import fmpy_vehicle  # noqa: E402
import libcosim_ride  # noqa: E402

SKIP = 77


def cosim_run(args, extrapolate: bool = True) -> dict:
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
        if not extrapolate:
            cmd.append("--no-extrapolation")
        # libcosim's comparison (held inputs) is Jacobi, as libcosim is
        cmd += ["--coupling", args.coupling if extrapolate else "jacobi"]
        start = time.perf_counter()
        cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        r = subprocess.run(cmd, capture_output=True, text=True)
        process_wall = time.perf_counter() - start
        cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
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
            "process_cpu_time_s": cpu,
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
    p.add_argument("--same-algorithm-tolerance", type=float, default=1e-6,
                   help="relative, between masters running the same algorithm (default 1e-6)")
    p.add_argument("--coupling", choices=["feedthrough-first", "jacobi", "gauss-seidel"],
                   default="feedthrough-first",
                   help="for hsu-cosim and the FMPy loop (libcosim is always Jacobi); "
                        "feedthrough-first (hsu-cosim's default) is run by the FMPy loop as "
                        "Gauss-Seidel with every component but the hull first, in .ssd order: the "
                        "order hsu-cosim derives from the FMUs' ModelStructure (wheelForce and "
                        "the controller's commands depend at once on their inputs, the hull's "
                        "connected outputs are states)")
    p.add_argument("--check", choices=["fmpy", "libcosim", "both"], default="both")
    args = p.parse_args(argv)
    args.hsu = os.path.join(args.fmu_dir, "hsu.fmu")
    args.hull = os.path.join(args.fmu_dir, "hull.fmu")
    # the semi-active vehicle (ride-semiactive.ssd) has a controller component
    names = [n for n, _ in fmpy_vehicle.read_ssd(args.ssd, require_fmus=False).components]
    args.controller = (os.path.join(args.fmu_dir, "controller.fmu")
                       if fmpy_vehicle.CONTROLLER in names else None)
    for f in (args.hsu, args.hull) + ((args.controller,) if args.controller else ()):
        if not os.path.isfile(f):
            print(f"FAIL: {f} not built")
            return 1

    failures = []

    def compare(name: str, ours: dict, theirs: dict, limit: float) -> None:
        a, b = ours["driverWeightedRms"], theirs["driverWeightedRms"]
        rel = abs(b - a) / abs(a) if a != 0 else float("inf")
        ok = rel <= limit
        print(f"{'ok  ' if ok else 'FAIL'} {name}: driverWeightedRms {b:.10g} vs hsu-cosim "
              f"{a:.10g} m/s2, relative difference {rel:.2e} (limit {limit:g}); wall time "
              f"{theirs['wall_time_s']:.2f} s vs {ours['wall_time_s']:.2f} s "
              f"(ratio {theirs['wall_time_s'] / ours['wall_time_s']:.2f}); CPU time "
              f"{theirs['process_cpu_time_s']:.2f} s vs {ours['process_cpu_time_s']:.2f} s "
              f"(ratio {theirs['process_cpu_time_s'] / ours['process_cpu_time_s']:.2f})")
        if not ok:
            failures.append(name)

    ours = cosim_run(args, extrapolate=True)
    print(json.dumps(ours))
    if args.check in ("fmpy", "both"):
        fmpy_args = dict(vars(args))
        order = None
        if args.coupling == "feedthrough-first":
            fmpy_args["coupling"] = "gauss-seidel"
            order = ",".join([n for n in names if n != "hull"] + ["hull"])
        v = argparse.Namespace(**fmpy_args, order=order, no_extrapolation=False, init_passes=3,
                               no_static=False)
        cpu0 = time.process_time()
        r = fmpy_vehicle.run(v)
        r["process_cpu_time_s"] = time.process_time() - cpu0
        print(json.dumps(r))
        if ours.get("static_wheel_travel_m") is not None:
            d = abs(r["static_wheel_travel_m"] - ours["static_wheel_travel_m"])
            ok = d <= 1e-12
            print(f"{'ok  ' if ok else 'FAIL'} static wheel travel: FMPy {r['static_wheel_travel_m']!r} m, "
                  f"hsu-cosim {ours['static_wheel_travel_m']!r} m")
            if not ok:
                failures.append("static wheel travel")
        compare(f"FMPy loop ({args.coupling}, extrapolated)", ours, r, args.tolerance)
        # the same algorithm on the same FMUs: nothing but rounding may differ
        compare("FMPy loop, same-algorithm bound", ours, r, args.same_algorithm_tolerance)
    if args.check in ("libcosim", "both"):
        try:
            import libcosimpy  # noqa: F401
        except ImportError as e:
            print(f"SKIP libcosim: libcosimpy cannot be imported ({e})")
            return SKIP if args.check == "libcosim" else (1 if failures else 0)
        v = argparse.Namespace(**vars(args), keep=False, no_static=False)
        cpu0 = time.process_time()
        r = libcosim_ride.run(v)
        r["process_cpu_time_s"] = time.process_time() - cpu0
        print(json.dumps(r))
        # libcosim holds inputs over a step; hsu-cosim extrapolates them by default
        compare("libcosim vs hsu-cosim (extrapolated)", ours, r, args.tolerance)
        held = cosim_run(args, extrapolate=False)
        print(json.dumps(held))
        compare("libcosim vs hsu-cosim --no-extrapolation, same-algorithm bound", held, r,
                args.same_algorithm_tolerance)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
