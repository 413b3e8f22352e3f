#!/usr/bin/env bash
# The main example, end to end on a fresh Debian 12 machine:
#
#   bash tools/run-main.sh [OUTDIR]        (default: out/particle)
#
# installs the Debian packages (tools/deps.sh) and builds asmesh
# (tools/build.sh, into ${ASMESH_BUILD_DIR:-build}), generates the irregular
# particle of the paper's Fig. 1 (our stand-in, examples/shapes.h) at
# subdivision level ${ASMESH_LEVEL:-5}, writes it as .vtp, exact and 16-bit
# Draco and .off, and renders pictures of it with tools/plot_mesh.py.
# ASMESH_SKIP_BUILD=1 reuses an existing build.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
outdir="${1:-out/particle}"
level="${ASMESH_LEVEL:-5}"
build="${ASMESH_BUILD_DIR:-$here/build}"
# Debian's python3 has matplotlib (python3-matplotlib); a pyenv or venv
# python3 earlier on PATH may not.
python=/usr/bin/python3

if [ "${ASMESH_SKIP_BUILD:-0}" != 1 ]; then
  echo "== building asmesh (tools/build.sh)"
  bash "$here/tools/build.sh"
fi

echo "== generating the particle (level $level) into $outdir"
mkdir -p "$outdir"
"$build/examples/example_particle" --level "$level" "$outdir"

echo "== rendering pictures"
"$python" "$here/tools/plot_mesh.py" "$outdir/particle.off" -o "$outdir/particle.png" \
  --closeup --elev 35 --azim -25 \
  --title "Irregular particle with high-curvature asperities (level $level)"
"$python" "$here/tools/plot_mesh.py" "$outdir/particle.off" -o "$outdir/particle_valence.png" \
  --color-by valence --closeup --elev 35 --azim -25 \
  --title "Coordination numbers of the initial mesh (level $level)"

cat <<MSG
== done. Results in $outdir/:
  particle.png           the particle, with a close-up of its sharpest asperity
  particle_valence.png   the same, coloured by coordination number
  particle.vtp           open in ParaView (docs/paraview.md); colour by "radius"
  particle.drc           Draco, exact;  particle_q16.drc: 16-bit quantized
  particle.off           plain OFF
Inspect a file:  $build/tools/asmesh/asmesh info $outdir/particle.drc
MSG
