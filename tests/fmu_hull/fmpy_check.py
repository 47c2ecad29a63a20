#!/usr/bin/env python3
"""FMPy checks of hull.fmu: the archive holds the model description, the binary and the
documentation; `fmpy validate` finds no problem; and `fmpy simulate` with the wheel forces at
their start value (the static load ms·g/6) and flat ground stays at rest.

Usage: fmpy_check.py path/to/hull.fmu
"""
import os
import subprocess
import sys
import tempfile
import zipfile

import numpy as np


def main() -> int:
    fmu = sys.argv[1]
    with zipfile.ZipFile(fmu) as archive:
        names = set(archive.namelist())
    missing = [n for n in ("modelDescription.xml", "binaries/linux64/hull.so",
                           "documentation/index.html") if n not in names]
    if missing:
        print("FAIL: the archive lacks", missing)
        return 1
    fmpy = [sys.executable, "-m", "fmpy.cli"]
    validate = subprocess.run(fmpy + ["validate", fmu], capture_output=True, text=True)
    print(validate.stdout.strip(), validate.stderr.strip())
    if validate.returncode != 0 or "No problems found" not in validate.stdout:
        print("FAIL: fmpy validate reported problems")
        return 1

    failures = 0
    g = 9.81
    for start_values in (["terrainMode", "2"], ["groundVelocityAmplitude", "0"]):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "out.csv")
            variables = ["heave", "pitch", "driverAcceleration", "driverWeightedRms",
                         "wheelTravel[1]", "wheelTravel[6]"]
            cmd = fmpy + ["simulate", fmu, "--stop-time", "5", "--output-interval", "0.01",
                          "--start-values", *start_values, "--output-variables", *variables,
                          "--output-file", out]
            sim = subprocess.run(cmd, capture_output=True, text=True)
            if sim.returncode != 0:
                print("FAIL: fmpy simulate", " ".join(start_values), sim.stdout, sim.stderr)
                failures += 1
                continue
            data = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
            worst = {
                "heave": np.max(np.abs(data["heave"])),
                "pitch": np.max(np.abs(data["pitch"])),
                "driverAcceleration": np.max(np.abs(data["driverAcceleration"])),
                "wheelTravel[1] - 0.175": np.max(np.abs(data["wheelTravel[1]"] - 0.175)),
                "wheelTravel[6] - 0.175": np.max(np.abs(data["wheelTravel[6]"] - 0.175)),
            }
            print(f"fmpy simulate {' '.join(start_values)}: {len(data)} rows, max |.| =",
                  {k: float(v) for k, v in worst.items()})
            ok = (worst["heave"] < 1e-9 and worst["pitch"] < 1e-9
                  and worst["driverAcceleration"] < 1e-6 * g
                  and worst["wheelTravel[1] - 0.175"] < 1e-9
                  and worst["wheelTravel[6] - 0.175"] < 1e-9)
            if not ok:
                print("FAIL: the hull moved")
                failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
