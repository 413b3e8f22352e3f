#!/usr/bin/python3
"""Plot the timeseries.csv of `asmesh simulate` to a PNG.

    /usr/bin/python3 tools/plot_timeseries.py timeseries.csv [-o OUT.png]
        [--theory D] [--theory-angle DEG] [--title TEXT] [--dpi N]

Three panels against time: the deformation D = (L - B)/(L + B) of the first
drop (equivalent ellipsoid, and from the surface extent), with a small-
deformation value as a dashed line (--theory); the inclination angle of the
major axis (with --theory-angle); the relative volume change of the smooth
surface and of the polyhedron, with the node count on a second axis.

Needs Python 3 with numpy and matplotlib (Debian: python3-matplotlib).
"""

import argparse
import csv
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REQUIRED = ("time", "deformation", "angle_deg", "vertices", "volume_change")


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError("%s is empty" % path)
    header = rows[0]
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise ValueError("%s lacks the column(s) %s" % (path, ", ".join(missing)))
    if len(rows) < 2:
        raise ValueError("%s has no data rows" % path)
    data = {}
    for k, name in enumerate(header):
        try:
            data[name] = np.array([float(r[k]) for r in rows[1:]])
        except (ValueError, IndexError) as e:
            raise ValueError("%s: column %s: %s" % (path, name, e))
    return data


def main(argv=None):
    ap = argparse.ArgumentParser(description="Plot asmesh simulate's timeseries.csv")
    ap.add_argument("csv", help="timeseries.csv")
    ap.add_argument("-o", "--output", help="PNG file (default: deformation.png beside the CSV)")
    ap.add_argument("--theory", type=float, help="small-deformation D, drawn dashed")
    ap.add_argument("--theory-angle", type=float, help="small-deformation angle, degrees")
    ap.add_argument("--title", default=None)
    ap.add_argument("--dpi", type=int, default=150)
    args = ap.parse_args(argv)
    try:
        d = read_csv(args.csv)
    except (OSError, ValueError) as e:
        print("plot_timeseries: %s" % e, file=sys.stderr)
        return 1
    out = args.output or os.path.join(os.path.dirname(args.csv) or ".", "deformation.png")
    t = d["time"]

    fig, axes = plt.subplots(3, 1, figsize=(7.5, 8.5), sharex=True,
                             gridspec_kw={"height_ratios": [2.2, 1.2, 1.2]})
    ax = axes[0]
    ax.plot(t, d["deformation"], color="C0", lw=1.6, label="D, equivalent ellipsoid")
    if "deformation_extent" in d:
        ax.plot(t, d["deformation_extent"], color="C1", lw=1.0, ls="-.",
                label="D, surface extent")
    if args.theory is not None:
        ax.axhline(args.theory, color="k", ls="--", lw=1.0,
                   label="small-deformation theory %.4f" % args.theory)
    ax.set_ylabel("D = (L - B) / (L + B)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=9)
    ax.text(0.01, 0.97, "final D = %.4f at t = %.3g" % (d["deformation"][-1], t[-1]),
            transform=ax.transAxes, va="top", fontsize=9)

    ax = axes[1]
    # the axes of a nearly spherical drop (D of the mesh alone) are noise
    shaped = d["deformation"] > 5e-3
    ax.plot(t[shaped], d["angle_deg"][shaped], color="C2", lw=1.3,
            label="major axis (where D > 0.005)")
    if args.theory_angle is not None:
        ax.axhline(args.theory_angle, color="k", ls="--", lw=1.0,
                   label="small-deformation theory %.1f deg" % args.theory_angle)
    ax.set_ylabel("angle (deg)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)

    ax = axes[2]
    ax.plot(t, d["volume_change"], color="C3", lw=1.2, label="dV/V0, smooth surface")
    if "volume_change_polyhedron" in d:
        ax.plot(t, d["volume_change_polyhedron"], color="C3", lw=0.8, ls=":",
                label="dV/V0, polyhedron")
    ax.set_ylabel("volume change")
    ax.set_xlabel("time (mu a / sigma)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax2 = ax.twinx()
    ax2.plot(t, d["vertices"], color="0.5", lw=0.8)
    ax2.set_ylabel("nodes N", color="0.4")

    if args.title:
        fig.suptitle(args.title, fontsize=12)
    fig.tight_layout()
    fig.savefig(out, dpi=args.dpi)
    print("wrote %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
