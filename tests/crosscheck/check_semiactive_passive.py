#!/usr/bin/env python3
"""The semi-active vehicle with the passive law against the passive vehicle (issue 19), through
hsu-cosim simulate, 2 s of the sweep at 1 ms, the driver's weighted rms:

1. semiActive = false on ride-semiactive.ssd with a moving command (controller.controlLaw = 3,
   the continuous skyhook) against ride.ssd at the same orifice, on the shipped tables: within
   1e-9 relative (bit for bit: the HSU reads no command and restarts nothing without semiActive).
2. semiActive = true with the passive law (controlLaw = 1, passiveDiameter = the orifice) against
   ride.ssd, both on the exact relations (useLookupTables = false: the semi-active valve is the
   exact law, the same function at a constant diameter): within --tolerance (default 5e-4). The
   semi-active HSU integrates one more state (the actuator, at rest); its tolerances scaled by
   sqrt(2/3) give CVODE the passive error norm to rounding, and what remains is the vehicle's
   sensitivity to a rounding-level change, printed beside as the passive vehicle's own spread
   under a one-ulp change of the orifice (measured Dec 17: passive law 3.9e-5 / 8.0e-5 / 7.6e-5
   at 2 / 3 / 5 mm, one-ulp spread 8.2e-5 / 1.1e-5 / 3.2e-4; hsu_core/MODEL.md §2).

Usage: check_semiactive_passive.py --cosim hsu-cosim --fmu-dir build/fmus --ssd-dir tools/cosim
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile


def rms(cosim, ssd, fmu_dir, sets, tmp, name):
    out = os.path.join(tmp, name + ".csv")
    cmd = [cosim, "simulate", ssd, "--fmu-dir", fmu_dir, "--stop-time", "2", "--out", out,
           "--output-interval", "1000", "--set", "hull.sweepDuration=2"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: {r.stderr.strip()}")
    with open(os.path.join(tmp, name + ".json")) as f:
        return json.load(f)["weighted_rms_m_s2"]


def report(ok, text):
    print(f"{'ok  ' if ok else 'FAIL'} {text}")
    return 0 if ok else 1


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cosim", required=True)
    p.add_argument("--fmu-dir", required=True)
    p.add_argument("--ssd-dir", required=True)
    p.add_argument("--tolerance", type=float, default=5e-4)
    args = p.parse_args()
    ride = os.path.join(args.ssd_dir, "ride.ssd")
    semi = os.path.join(args.ssd_dir, "ride-semiactive.ssd")
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        def run(ssd, sets, name):
            return rms(args.cosim, ssd, args.fmu_dir, sets, tmp, name)

        d = repr(3e-3)
        passive = run(ride, [f"preOrificeDiameter={d}"], "tables")
        off = run(semi, ["semiActive=false", f"preOrificeDiameter={d}",
                         "controller.controlLaw=3"], "off")
        rel = abs(off - passive) / passive
        failures += report(rel <= 1e-9, f"3 mm, semiActive = false, skyhook commands: {off!r} "
                                        f"against ride.ssd {passive!r} m/s2, relative {rel:.2e} "
                                        "(limit 1e-9)")
        exact = "useLookupTables=false"
        for mm in (2.0, 3.0, 5.0):
            d = mm * 1e-3
            passive = run(ride, [exact, f"preOrificeDiameter={d!r}"], f"p{mm}")
            ulp = run(ride, [exact, f"preOrificeDiameter={math.nextafter(d, 1.0)!r}"], f"u{mm}")
            law = run(semi, [exact, "controller.controlLaw=1",
                             f"controller.passiveDiameter={d!r}"], f"s{mm}")
            rel = abs(law - passive) / passive
            spread = abs(ulp - passive) / passive
            failures += report(rel <= args.tolerance,
                               f"{mm:g} mm: passive {passive:.10g}, semi-active passive law "
                               f"{law:.10g} m/s2, relative {rel:.2e} (limit {args.tolerance:g}; "
                               f"the passive vehicle's one-ulp spread {spread:.2e})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
