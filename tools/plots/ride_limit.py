#!/usr/bin/env python3
"""The ride-limit chart of `hsu-cosim ride-limit`: the speed at which the driver's absorbed
power reaches the limit against the terrain's rms elevation, one curve per pre-orifice
diameter, with the seeds' 95 % Student-t interval as error bars (ride-limit.csv)."""
import argparse
import csv
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--csv", required=True, help="ride-limit.csv")
    ap.add_argument("--limit", type=float, default=6.0, help="the power limit, W (title)")
    ap.add_argument("--out", required=True, help="PNG to write")
    a = ap.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("ride_limit.py: matplotlib is missing (install python3-matplotlib, set "
                 "HSU_PYTHON to a Python that has it, or pass --no-plot)")
    curves = {}
    with open(a.csv, newline="") as f:
        for row in csv.DictReader(f):
            if not row["limit_speed_m_s"]:
                continue
            d = float(row["pre_orifice_mm"])
            v = float(row["limit_speed_m_s"])
            lo = float(row["limit_speed_low_m_s"]) if row["limit_speed_low_m_s"] else v
            hi = float(row["limit_speed_high_m_s"]) if row["limit_speed_high_m_s"] else v
            label = row["iso_class"]
            curves.setdefault(d, []).append((float(row["rms_elevation_m"]), v, lo, hi, label))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for d in sorted(curves):
        pts = sorted(curves[d])
        x = [p[0] * 1000.0 for p in pts]
        y = [p[1] for p in pts]
        err = [[p[1] - p[2] for p in pts], [p[3] - p[1] for p in pts]]
        ax.errorbar(x, y, yerr=err, marker="o", capsize=3, label=f"pre-orifice {d:g} mm")
        for p, xi, yi in zip(pts, x, y):
            if p[4]:
                ax.annotate(p[4], (xi, yi), textcoords="offset points", xytext=(4, 4),
                            fontsize=8)
    ax.set_xlabel("rms elevation of the terrain [mm]")
    ax.set_ylabel("speed at the limit [m/s]")
    ax.set_title(f"Ride-limited speed: {a.limit:g} W absorbed power at the driver")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
