#!/usr/bin/python3
"""Runs the paper's mesh examples (examples/paper.c) and draws their figures.

    /usr/bin/python3 tools/paper_figures.py [--bin BUILD/examples/example_paper]
        [--out out/paper] [--quick] [--skip-run] [--only sphere,particle,strain,gap]

For each example it runs `example_paper COMMAND --out OUT/COMMAND` (its table
also goes to OUT/COMMAND/COMMAND.txt) and renders, into the same directory:

  sphere/    sphere_a0.3.png, sphere_a0.2.png          (meshes, level-3 input)
  particle/  particle_a0.2.png, particle_a0.2_valence.png   (Fig. 1 a, b)
  strain/    strain_fig2.png (Fig. 2: (a) the mesh at each stage, major axis
             D; (b) normalised tension (l - l0)/l0 of the edges against the
             midpoint's z / D), strain_final.png
  gap/       gap_hH.png (close-up of the lower sphere's gap-facing cap),
             gap_hH_profile.png (edge length against the distance from the
             axis, with alpha L of eq. 5-8 on the exact spheres)
  tip/       tip.txt only (the table of `example_paper tip`)

Needs numpy and matplotlib (Debian: python3-matplotlib); uses
tools/plot_mesh.py for the mesh pictures.
"""

import argparse
import csv
import math
import os
import subprocess
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.collections  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import plot_mesh  # noqa: E402

PY = sys.executable or "/usr/bin/python3"


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else {}


def plot_mesh_png(mesh, out, *extra):
    subprocess.run([PY, os.path.join(HERE, "plot_mesh.py"), mesh, "-o", out] + list(extra),
                   check=True)


def run_example(binary, cmd, out, quick):
    os.makedirs(out, exist_ok=True)
    args = [binary, cmd, "--out", out] + (["--quick"] if quick else [])
    print("== %s" % " ".join(args), flush=True)
    proc = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    sys.stdout.write(proc.stdout)
    with open(os.path.join(out, cmd + ".txt"), "w") as f:
        f.write("$ %s\n%s" % (" ".join(args), proc.stdout))
    if proc.returncode != 0:
        print("paper_figures: %s exited with %d" % (cmd, proc.returncode), file=sys.stderr)
    return proc.returncode


# ----------------------------------------------------------------- figures --

def fig_sphere(d):
    for alpha in ("0.3", "0.2"):
        m = os.path.join(d, "sphere_a%s.off" % alpha)
        if os.path.exists(m):
            plot_mesh_png(m, os.path.join(d, "sphere_a%s.png" % alpha), "--color-by", "valence",
                          "--title", "Sphere restructured at alpha = %s" % alpha)


def fig_particle(d):
    m = os.path.join(d, "particle_a0.2.off")
    view = ["--closeup", "--closeup-radius", "0.4", "--elev", "20", "--azim", "-80"]
    plot_mesh_png(m, os.path.join(d, "particle_a0.2.png"), *view, "--title",
                  "Fig. 1 (ours): adaptive mesh on the particle, alpha = 0.2")
    plot_mesh_png(m, os.path.join(d, "particle_a0.2_valence.png"), "--color-by", "valence",
                  *view, "--title",
                  "Coordination numbers of the adaptive mesh, alpha = 0.2")


def draw_flat(ax, verts, tris, elev, azim, dy=0.0, colour="#c4d3e6", lw=0.25):
    """Orthographic flat-shaded drawing of a closed mesh on a 2D axes (the
    screen's right and up as x and y, shifted by dy): front faces only,
    painter's order, thin edges."""
    eye, right, up = plot_mesh.view_frame(elev, azim)
    p = verts[tris]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    front = n @ eye > 0
    p, n = p[front], n[front]
    order = np.argsort(p.mean(axis=1) @ eye)
    p, n = p[order], n[order]
    key = 0.62 * eye + 0.62 * up - 0.48 * right
    key /= np.linalg.norm(key)
    shade = 0.35 + 0.65 * np.clip(n @ key, 0, None)
    base = np.array(matplotlib.colors.to_rgb(colour))
    xy = np.stack([p @ right, p @ up + dy], axis=2)
    coll = matplotlib.collections.PolyCollection(
        xy, facecolors=np.clip(base[None, :] * shade[:, None], 0, 1),
        edgecolors=(0.1, 0.12, 0.16, 0.6), linewidths=lw)
    ax.add_collection(coll)


def fig_strain(d):
    stages = read_csv(os.path.join(d, "strain_stages.csv"))
    n = len(stages["stage"])
    Dmax = stages["D"].max()
    fig = plt.figure(figsize=(10, 1.0 * n + 4.8))
    top = 1.0 - 0.45 / fig.get_figheight()
    height_a = (1.0 * n) / fig.get_figheight()
    axa = fig.add_axes([0.0, top - height_a, 1.0, height_a])
    spacing = 1.25 * 2.0       # the initial sphere's diameter, with a margin
    for k in range(n):
        verts, tris, _ = plot_mesh.read_mesh(os.path.join(d, "strain_stage_%d.off" % k))
        verts = verts[:, [2, 0, 1]]          # major axis (z) to the screen's right
        draw_flat(axa, verts, tris, 15.0, -90.0, dy=-k * spacing)
        axa.text(-0.5 * Dmax - 0.25, -k * spacing, "D = %.2f\nN = %d" % (stages["D"][k],
                                                                         stages["N"][k]),
                 fontsize=9, va="center", ha="right")
    axa.set_xlim(-0.5 * Dmax - 1.6, 0.5 * Dmax + 0.2)
    axa.set_ylim(-(n - 0.5) * spacing, 0.5 * spacing)
    axa.set_aspect("equal")
    axa.set_axis_off()
    fig.text(0.01, top + 0.005, "(a)", fontsize=12)
    ax = fig.add_axes([0.10, 0.08, 0.86, 3.3 / fig.get_figheight()])
    cmap = plt.get_cmap("viridis")
    for k in range(n):
        t = read_csv(os.path.join(d, "strain_tension_%d.csv" % k))
        c = cmap(k / max(1, n - 1) * 0.9)
        ax.plot(t["z_over_D"], t["tension"], ".", ms=1.5, color=c, alpha=0.35)
        edges = np.linspace(-0.5, 0.5, 21)
        idx = np.digitize(t["z_over_D"], edges) - 1
        mid = 0.5 * (edges[1:] + edges[:-1])
        mean = np.array([t["tension"][idx == i].mean() if np.any(idx == i) else np.nan
                         for i in range(len(mid))])
        ax.plot(mid, mean, "-", color=c, lw=1.8,
                label="D = %.2f, N = %d, tip kmax = %.1f" % (stages["D"][k], stages["N"][k],
                                                             stages["kmax"][k]))
    ax.axhline(0.0, color="0.4", lw=0.8)
    ax.set_xlim(-0.5, 0.5)
    ax.set_xlabel("z / D  (edge midpoint along the major axis; D = tip-to-tip length)")
    ax.set_ylabel("normalised tension (l - l0) / l0")
    ax.legend(fontsize=8, loc="upper center", ncol=2, frameon=False)
    fig.text(0.01, 0.08 + 3.3 / fig.get_figheight(), "(b)", fontsize=12)
    fig.suptitle("Fig. 2 (ours): sphere in axisymmetric strain, alpha = 0.3", fontsize=12,
                 y=0.999, va="top")
    out = os.path.join(d, "strain_fig2.png")
    fig.savefig(out, dpi=160, facecolor="white")
    plt.close(fig)
    print("wrote %s" % out)
    plot_mesh_png(os.path.join(d, "strain_final.off"), os.path.join(d, "strain_final.png"),
                  "--closeup", "--elev", "15", "--azim", "-60", "--title",
                  "Sphere in axisymmetric strain at tip curvature ~25, alpha = 0.3")


def binned(x, y, bins):
    idx = np.digitize(x, bins) - 1
    return np.array([y[idx == i].mean() if np.any(idx == i) else np.nan
                     for i in range(len(bins) - 1)])


def fig_gap(d):
    for name in sorted(os.listdir(d)):
        if not (name.startswith("gap_h") and name.endswith("_edges.csv")):
            continue
        stem = name[:-len("_edges.csv")]
        h = float(stem[len("gap_h"):])
        e = read_csv(os.path.join(d, name))
        alpha, c2 = e["alpha"][0], e["c2"][0]
        plot_mesh_png(os.path.join(d, stem + "_surface0.off"), os.path.join(d, stem + ".png"),
                      "--closeup-at", "0,0,%g" % (-0.5 * h), "--closeup-radius",
                      "%g" % max(0.1, 1.2 * math.sqrt(h)), "--elev", "20", "--title",
                      "Lower sphere at gap h = %g (c2 = %g): whole and gap close-up" % (h, c2))
        sel = (e["surface"] == 0) & (e["z"] > -1.0 - 0.5 * h)   # gap-facing hemisphere
        fig, ax = plt.subplots(figsize=(7, 4.6))
        ax.plot(e["rho"][sel], e["l"][sel], ".", ms=2, color="#3a7cc9", alpha=0.5,
                label="edge length l (lower sphere)")
        bins = np.linspace(0, 1, 41)
        mid = 0.5 * (bins[1:] + bins[:-1])
        ax.plot(mid, binned(e["rho"][sel], e["l"][sel], bins), "o-", ms=3, color="#1b4f9c",
                label="mean l in rho bins")
        ax.plot(mid, binned(e["rho"][sel], e["l0"][sel], bins), "s-", ms=2.5, color="#f4a259",
                lw=1, label="mean l0 of the edges (A.4, the library's l0')")
        ax.plot(mid, binned(e["rho"][sel], e["alpha_L"][sel], bins), "--", color="0.3", lw=1,
                label="mean alpha L at the edges' nodes (library, eq. 5-8)")
        th = np.linspace(0, math.pi / 2, 2000)
        dist = np.sqrt(np.sin(th) ** 2 + (2 + h - np.cos(th)) ** 2)
        g = dist - 1
        L2 = c2 * np.sqrt(0.5 * g)
        # The facing weight of src/remesh/length_scale.hpp: c = -n . n' of the
        # two surfaces' normals, full from 30 degrees, zero from 90
        # (smoothstep), and L = L - w max(0, L - L2) with L = min(L0, L1) = 1.
        c = ((2 + h) * np.cos(th) - 1) / dist
        t = np.clip(c / math.cos(math.pi / 6), 0, 1)
        w = t * t * (3 - 2 * t)
        L = 1.0 - w * np.maximum(0.0, 1.0 - L2)
        ax.plot(np.sin(th), alpha * L, "-", color="#d7301f", lw=1.5,
                label="alpha L, eq. 5-8 with the facing weight, on the exact spheres")
        ax.set_xlabel("rho: distance of the edge midpoint from the axis")
        ax.set_ylabel("edge length")
        ax.set_title("Two unit spheres at gap h = %g, c2 = %g, alpha = %g" % (h, c2, alpha))
        ax.set_xlim(0, 1)
        ax.set_ylim(0, None)
        ax.legend(fontsize=8, frameon=False)
        fig.tight_layout()
        out = os.path.join(d, stem + "_profile.png")
        fig.savefig(out, dpi=160)
        plt.close(fig)
        print("wrote %s" % out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default="build/examples/example_paper")
    ap.add_argument("--out", default="out/paper")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--skip-run", action="store_true", help="only draw, from existing output")
    ap.add_argument("--only", default="sphere,particle,strain,gap,tip")
    args = ap.parse_args()
    figs = {"sphere": fig_sphere, "particle": fig_particle, "strain": fig_strain,
            "gap": fig_gap, "tip": lambda d: None}
    status = 0
    for cmd in args.only.split(","):
        d = os.path.join(args.out, cmd)
        if not args.skip_run:
            rc = run_example(args.bin, cmd, d, args.quick)
            if rc == 1:            # an error: nothing complete to draw
                status = 1
                continue
            status = status or rc
        figs[cmd](d)
    return status


if __name__ == "__main__":
    sys.exit(main())
