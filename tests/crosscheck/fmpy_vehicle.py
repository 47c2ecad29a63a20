#!/usr/bin/env python3
"""The vehicle run (six HSU FMUs and one hull FMU) driven by a plain FMPy loop, as an independent
check of the project's master `hsu-cosim simulate`. Prints the final driverWeightedRms of the
hull and the wall time as JSON.

The wiring is written here from the public names of interfaces.md, not read from ride.ssd:
  hull.wheelTravel[i]     -> hsu<i>.wheelTravel
  hull.wheelTravelRate[i] -> hsu<i>.wheelTravelRate
  hsu<i>.wheelForce       -> hull.wheelForce[i]          i = 1..6
Parameter bindings can be taken from the .ssd (--ssd) so that both masters start from the same
parameters; the stepping, initialisation and time keeping are those of fmpy_master.py.

Usage: fmpy_vehicle.py --hsu build/fmus/hsu.fmu --hull build/fmus/hull.fmu [--ssd ride.ssd]
                       [--step 0.001] [--stop-time T] [--orifice-mm D] [--ground-velocity V]
                       [--set [COMP.]NAME=VALUE]... [--coupling jacobi|gauss-seidel]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fmpy_master import Master, MasterError, read_ssd, to_ticks  # noqa: E402

STATIONS = 6
HSU = [f"hsu{i}" for i in range(1, STATIONS + 1)]
HULL = "hull"

def parse_set(text: str) -> tuple[str, str, str]:
    """[COMP.]NAME=VALUE; without a component the name is looked up on the hull (as the
    project's master does for `simulate --set`)."""
    name, eq, value = text.partition("=")
    if not eq or not name:
        raise MasterError(f"--set '{text}': expected [COMPONENT.]VARIABLE=VALUE")
    head, dot, tail = name.partition(".")
    if dot and "[" not in head:
        return head, tail, value
    return HULL, name, value


def vehicle_assignments(args) -> list[tuple[str, str, str]]:
    out = list(read_ssd(args.ssd, require_fmus=False).parameters) if args.ssd else []
    if args.orifice_mm is not None:
        out += [(c, "preOrificeDiameter", repr(args.orifice_mm * 1e-3)) for c in HSU]
    if args.ground_velocity is not None:
        out.append((HULL, "groundVelocityAmplitude", repr(args.ground_velocity)))
    out += [parse_set(s) for s in args.set or []]
    return out


def build(master: Master, args) -> None:
    if args.ssd:
        order = [name for name, _ in read_ssd(args.ssd, require_fmus=False).components]
    else:
        order = [HULL] + HSU
    if sorted(order) != sorted([HULL] + HSU):
        raise MasterError(f"{args.ssd}: expected components {[HULL] + HSU}, found {order}")
    for name in order:
        master.add_component(name, args.hull if name == HULL else args.hsu)
    for i, hsu in enumerate(HSU, start=1):
        master.connect(HULL, f"wheelTravel[{i}]", hsu, "wheelTravel")
        master.connect(HULL, f"wheelTravelRate[{i}]", hsu, "wheelTravelRate")
        master.connect(hsu, "wheelForce", HULL, f"wheelForce[{i}]")


def run(args) -> dict:
    with Master() as master:
        build(master, args)
        h_ticks = to_ticks(args.step, "step")
        stop_ticks = to_ticks(args.stop_time, "stop time")
        start = time.perf_counter()
        master.enter_initialization(0.0, args.stop_time, vehicle_assignments(args))
        master.propagate(args.init_passes)
        master.exit_initialization(not args.no_extrapolation)
        master.run(
            stop_ticks,
            h_ticks,
            coupling=args.coupling,
            order=args.order.split(",") if args.order else None,
            extrapolate=not args.no_extrapolation,
        )
        wall = time.perf_counter() - start
        result = {
            "master": "fmpy",
            "coupling": args.coupling,
            "extrapolation": not args.no_extrapolation,
            "step_s": args.step,
            "stop_time_s": master.now_ticks / 1e9,
            "driverWeightedRms": master.get_real(HULL, "driverWeightedRms"),
            "wall_time_s": wall,
        }
        for extra in ("driverVdv", "heave", "pitch"):
            if extra in master.component(HULL).fmu.variables:
                result[extra] = master.get_real(HULL, extra)
        return result


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--hsu", required=True, help="hsu.fmu")
    p.add_argument("--hull", required=True, help="hull.fmu")
    p.add_argument("--ssd", help="take the parameter bindings (and component order) from this .ssd")
    p.add_argument("--step", type=float, default=1e-3, help="communication step, s (default 1 ms)")
    p.add_argument("--stop-time", type=float, required=True, help="stop time, s")
    p.add_argument("--orifice-mm", type=float, help="preOrificeDiameter of every HSU, mm")
    p.add_argument("--ground-velocity", type=float, help="hull groundVelocityAmplitude, m/s")
    p.add_argument("--set", action="append", metavar="[COMP.]NAME=VALUE")
    p.add_argument("--coupling", choices=["jacobi", "gauss-seidel"], default="jacobi")
    p.add_argument("--order", help="Gauss-Seidel order, comma-separated component names")
    p.add_argument("--no-extrapolation", action="store_true",
                   help="do not pass output derivatives to inputs (plain zero-order hold)")
    p.add_argument("--init-passes", type=int, default=1,
                   help="output-to-input passes in initialisation mode")
    args = p.parse_args(argv)
    if not args.step > 0 or not args.stop_time > 0:
        p.error("--step and --stop-time must be positive")
    try:
        result = run(args)
    except (MasterError, OSError, ValueError) as e:
        print(f"fmpy_vehicle.py: {e}", file=sys.stderr)
        return 2
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
