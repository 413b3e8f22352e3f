#!/usr/bin/env bash
# The main job, end to end on a fresh Debian 12 machine:
#
#   bash tools/run-main.sh [OUTDIR]        (default: out)
#
# installs the Debian packages (tools/deps.sh) and builds asmesh
# (tools/build.sh, into ${ASMESH_BUILD_DIR:-build}), then
#
#  1. runs a drop in shear flow at Ca = 0.3, lambda = 1 from a sphere to its
#     steady state (asmesh simulate, boundary integrals, Sec. 4 of the paper)
#     into OUTDIR/shear, and prints its steady deformation D beside Taylor's
#     small-deformation value, with D(t) and the final shape as pictures;
#  2. generates the irregular particle of the paper's Fig. 1 (our stand-in,
#     examples/shapes.h) and renders it into OUTDIR/particle.
#
# ASMESH_ALPHA (default 0.2) sets the mesh resolution of the drop, and
# ASMESH_STEADY (3e-4) the steady-state tolerance on the rates of D and of
# the drop's equivalent ellipsoid (over a window of 2 time units; docs/cli.md). ASMESH_THREADS (default 1) caps the OpenMP threads: at
# about 600 nodes a second thread gains little, and on a loaded machine
# spinning OpenMP threads made the run 5x slower (docs/validation.md).
# ASMESH_SKIP_BUILD=1 reuses an existing build; ASMESH_SKIP_PARTICLE=1 skips
# part 2; ASMESH_LEVEL (5) is the particle's subdivision level.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
outdir="${1:-out}"
alpha="${ASMESH_ALPHA:-0.2}"
steady="${ASMESH_STEADY:-3e-4}"
threads="${ASMESH_THREADS:-1}"
level="${ASMESH_LEVEL:-5}"
build="${ASMESH_BUILD_DIR:-$here/build}"
# Debian's python3 has matplotlib (python3-matplotlib); a pyenv or venv
# python3 earlier on PATH may not.
python=/usr/bin/python3

if [ "${ASMESH_SKIP_BUILD:-0}" != 1 ]; then
  echo "== building asmesh (tools/build.sh)"
  bash "$here/tools/build.sh"
fi
cli="$build/tools/asmesh/asmesh"

# ---------------------------------------------------------------- part 1 ---
shear="$outdir/shear"
echo "== drop in shear flow, Ca = 0.3, lambda = 1, alpha = $alpha, to steady state"
echo "   $cli simulate --flow shear --ca 0.3 --lambda 1 --alpha $alpha --steady $steady --dt-factor 0.5 --output $shear"
mkdir -p "$outdir"
status=0
"$cli" simulate --flow shear --ca 0.3 --lambda 1 --alpha "$alpha" --steady "$steady" \
  --dt-factor 0.5 --threads "$threads" --every 20 --output "$shear" || status=$?
if [ "$status" -ne 0 ] && [ "$status" -ne 3 ]; then
  echo "run-main.sh: asmesh simulate failed (exit status $status)" >&2
  exit "$status"
fi

"$python" - "$shear/summary.json" <<'PY'
import json, math, sys
j = json.load(open(sys.argv[1]))
ca, lam = j["ca"], j["lambda"]
taylor = ca * (19 * lam + 16) / (16 * lam + 16)
angle = 45 - ca * (2 * lam + 3) * (19 * lam + 16) / (80 * (lam + 1)) * 180 / math.pi
print()
print("  steady state      %s at t = %.2f after %d steps, N = %d nodes (alpha %.3g), %.0f s"
      % ("reached" if j.get("steady") else "NOT reached", j["time"], j["steps"],
         j["vertices"], j["alpha"], j["seconds"]))
print("  deformation D     %.4f   (equivalent ellipsoid; %.4f from the surface extent)"
      % (j["deformation"], j["deformation_extent"]))
print("  Taylor (1932)     %.4f   D = Ca (19 lambda + 16) / (16 lambda + 16); the O(Ca^2)"
      % taylor)
print("                             correction of D vanishes in shear, so this is also the")
print("                             second-order value (docs/validation.md)")
print("  D / Taylor        %.3f" % (j["deformation"] / taylor))
print("  angle             %.1f deg to the flow (first-order theory, Chaffey & Brenner 1967: %.1f)"
      % (j["angle_deg"], angle))
print("  axes L, B, W      %.3f, %.3f, %.3f" % (j["length"], j["breadth"], j["width"]))
print("  volume change     %.1e (smooth surface)" % j["volume_change"])
PY

# ---------------------------------------------------------------- part 2 ---
if [ "${ASMESH_SKIP_PARTICLE:-0}" != 1 ]; then
  particle="$outdir/particle"
  echo "== generating the particle (level $level) into $particle"
  mkdir -p "$particle"
  "$build/examples/example_particle" --level "$level" "$particle"
  if "$python" -c 'import matplotlib, numpy' 2>/dev/null; then
    "$python" "$here/tools/plot_mesh.py" "$particle/particle.off" -o "$particle/particle.png" \
      --closeup --elev 35 --azim -25 \
      --title "Irregular particle with high-curvature asperities (level $level)"
    "$python" "$here/tools/plot_mesh.py" "$particle/particle.off" \
      -o "$particle/particle_valence.png" --color-by valence --closeup --elev 35 --azim -25 \
      --title "Coordination numbers of the initial mesh (level $level)"
  else
    echo "run-main.sh: $python with matplotlib is missing: no particle pictures" >&2
  fi
fi

cat <<MSG
== done. Results in $outdir/:
  shear/deformation.png  D(t), the angle and the volume change; Taylor's D dashed
  shear/shape.png        the steady drop seen along the vorticity axis, with its tip
  shear/timeseries.csv   one row per step (columns: docs/cli.md)
  shear/summary.json     the final state;  shear/drop.pvd: open in ParaView
MSG
if [ "${ASMESH_SKIP_PARTICLE:-0}" != 1 ]; then
  cat <<MSG
  particle/particle.png, particle_valence.png   the Fig. 1 particle (level $level)
  particle/particle.vtp, .drc, _q16.drc, .off   the same mesh as files
MSG
fi
exit "$status"
