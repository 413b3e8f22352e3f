#!/usr/bin/env bash
# The validation runs of docs/validation.md: drops from spheres with
# `asmesh simulate`, each into OUTDIR/NAME, one at a time, at low priority.
#
#   bash tools/run-validation.sh [-o OUTDIR] CASE...     (default out/validation)
#   bash tools/run-validation.sh --list
#
# CASE is a name (--list) or a group: small (the small-Ca checks: taylor,
# highlambda, trend, strain; about 1.5 CPU minutes), highlambdafine,
# trendfine, strainfine, resolution, timestep, critical, criticallong (to
# t = 500 or 300, no steady stop: 10-60 CPU minutes each), criticalchecks
# (time step and axisymmetric strain near the critical Ca: 2-8 CPU minutes
# each), criticalrefine (steady alpha 0.2 drops at Ca 0.43 / 0.45 for
# tools/diag/asmesh_bem_reference, and their continuations at alpha 0.15 /
# 0.1; cases starting from @CASE/final.drc need that case run first into the
# same OUTDIR; the alpha 0.1 ones take 0.5-1 CPU hour each), fig3, fig3fine, all
# (hours of CPU). Each run appends one line to OUTDIR/results.csv (N, steps,
# t, D against small-deformation theory, angle, volume change, tip
# curvature, wall and CPU seconds) and prints it.
# Uses ${ASMESH_BUILD_DIR:-build}/tools/asmesh/asmesh; build it first
# (tools/build.sh). ASMESH_THREADS (default 1) caps OpenMP threads per run.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${ASMESH_BUILD_DIR:-$here/build}"
cli="$build/tools/asmesh/asmesh"
threads="${ASMESH_THREADS:-1}"
outdir=out/validation

# name | simulate arguments (all from a unit sphere of level 3)
cases() {
  cat <<'EOF'
taylor_l0.1    --flow shear --ca 0.05 --lambda 0.1 --alpha 0.3 --steady 2e-5 --steady-window 4
taylor_l1      --flow shear --ca 0.05 --lambda 1 --alpha 0.3 --steady 2e-5 --steady-window 4
taylor_l10     --flow shear --ca 0.05 --lambda 10 --alpha 0.3 --steady 1e-5 --steady-window 10
taylor_l10_ca0.02 --flow shear --ca 0.02 --lambda 10 --alpha 0.3 --steady 2e-6 --steady-window 10
taylor_l10_ca0.01 --flow shear --ca 0.01 --lambda 10 --alpha 0.3 --steady 1e-6 --steady-window 10
taylor_l10_ca0.02_a0.2 --flow shear --ca 0.02 --lambda 10 --alpha 0.2 --steady 2e-6 --steady-window 10
taylor_l10_ca0.01_a0.2 --flow shear --ca 0.01 --lambda 10 --alpha 0.2 --steady 1e-6 --steady-window 10
taylor_l1_a0.2 --flow shear --ca 0.05 --lambda 1 --alpha 0.2 --steady 2e-5 --steady-window 4
taylor_l1_a0.4 --flow shear --ca 0.05 --lambda 1 --alpha 0.4 --steady 2e-5 --steady-window 4
trend_ca0.1    --flow shear --ca 0.1 --lambda 1 --alpha 0.3 --steady 5e-5 --steady-window 4
trend_ca0.2    --flow shear --ca 0.2 --lambda 1 --alpha 0.3 --steady 1e-4 --steady-window 4
trend_ca0.3    --flow shear --ca 0.3 --lambda 1 --alpha 0.3 --steady 1e-4 --steady-window 4
trend_ca0.1_a0.2 --flow shear --ca 0.1 --lambda 1 --alpha 0.2 --steady 5e-5 --steady-window 4
trend_ca0.2_a0.2 --flow shear --ca 0.2 --lambda 1 --alpha 0.2 --steady 1e-4 --steady-window 4
taylor_l1_a0.15 --flow shear --ca 0.05 --lambda 1 --alpha 0.15 --steady 2e-5 --steady-window 4
trend_ca0.1_a0.15 --flow shear --ca 0.1 --lambda 1 --alpha 0.15 --steady 5e-5 --steady-window 4
trend_ca0.2_a0.15 --flow shear --ca 0.2 --lambda 1 --alpha 0.15 --steady 1e-4 --steady-window 4
strain_ca0.02  --flow strain --ca 0.02 --lambda 1 --alpha 0.3 --steady 1e-5 --steady-window 4
strain_ca0.05  --flow strain --ca 0.05 --lambda 1 --alpha 0.3 --steady 2e-5 --steady-window 4
strain_ca0.05_a0.2 --flow strain --ca 0.05 --lambda 1 --alpha 0.2 --steady 2e-5 --steady-window 4
shear0.3_a0.25 --flow shear --ca 0.3 --lambda 1 --alpha 0.25 --steady 1e-4 --steady-window 4
shear0.3_a0.2  --flow shear --ca 0.3 --lambda 1 --alpha 0.2 --steady 1e-4 --steady-window 4
shear0.3_a0.15 --flow shear --ca 0.3 --lambda 1 --alpha 0.15 --steady 1e-4 --steady-window 4
shear0.3_a0.2_dt0.1 --flow shear --ca 0.3 --lambda 1 --alpha 0.2 --steady 1e-4 --steady-window 4 --dt-factor 0.1
shear0.3_a0.2_dt1 --flow shear --ca 0.3 --lambda 1 --alpha 0.2 --steady 1e-4 --steady-window 4 --dt-factor 1
strain_ca0.01_a0.2 --flow strain --ca 0.01 --lambda 1 --alpha 0.2 --steady 4e-6 --steady-window 4
strain_ca0.02_a0.2 --flow strain --ca 0.02 --lambda 1 --alpha 0.2 --steady 1e-5 --steady-window 4
fig3a          --flow shear --ca 1.43 --lambda 3 --alpha 0.3 --steady 2e-4 --steady-window 4 --t-max 200
fig3b          --flow shear --ca 0.8 --lambda 0.01 --alpha 0.3 --steady 2e-4 --steady-window 4 --t-max 200
fig3b_dt0.1    --flow shear --ca 0.8 --lambda 0.01 --alpha 0.3 --steady 2e-4 --steady-window 4 --t-max 8 --dt-factor 0.1
fig3a_a0.2     --flow shear --ca 1.43 --lambda 3 --alpha 0.2 --steady 2e-4 --steady-window 4 --t-max 200
fig3b_a0.2     --flow shear --ca 0.8 --lambda 0.01 --alpha 0.2 --steady 2e-4 --steady-window 4 --t-max 200
fig3b_a0.15    --flow shear --ca 0.8 --lambda 0.01 --alpha 0.15 --steady 2e-4 --steady-window 4 --t-max 200
critical_0.40  --flow shear --ca 0.40 --lambda 1 --alpha 0.2 --steady 1e-4 --steady-window 4 --t-max 300
critical_0.43  --flow shear --ca 0.43 --lambda 1 --alpha 0.2 --steady 1e-4 --steady-window 4 --t-max 150
critical_long_0.42 --flow shear --ca 0.42 --lambda 1 --alpha 0.2 --t-end 500
critical_long_0.43 --flow shear --ca 0.43 --lambda 1 --alpha 0.2 --t-end 500
critical_long_0.45 --flow shear --ca 0.45 --lambda 1 --alpha 0.2 --t-end 500
critical_long_0.43_a0.15 --flow shear --ca 0.43 --lambda 1 --alpha 0.15 --t-end 300
critical_long_0.47 --flow shear --ca 0.47 --lambda 1 --alpha 0.2 --t-end 300
critical_long_0.48 --flow shear --ca 0.48 --lambda 1 --alpha 0.2 --t-end 300
critical_long_0.50 --flow shear --ca 0.50 --lambda 1 --alpha 0.2 --t-end 300
critical_long_0.43_a0.1 --flow shear --ca 0.43 --lambda 1 --alpha 0.1 --t-end 300
critical_long_0.46 --flow shear --ca 0.46 --lambda 1 --alpha 0.2 --t-end 300
critical_dt1_0.43 --flow shear --ca 0.43 --lambda 1 --alpha 0.2 --t-end 60 --dt-factor 1
critical_dt0.25_0.43 --flow shear --ca 0.43 --lambda 1 --alpha 0.2 --t-end 60 --dt-factor 0.25
critical_strain_0.12 --flow strain --ca 0.12 --lambda 1 --alpha 0.2 --t-end 80
critical_strain_0.13 --flow strain --ca 0.13 --lambda 1 --alpha 0.2 --t-end 40
reference_0.43 --flow shear --ca 0.43 --lambda 1 --alpha 0.2 --t-end 60
reference_0.45 --flow shear --ca 0.45 --lambda 1 --alpha 0.2 --t-end 100
refine_0.45_a0.15 --input @reference_0.45/final.drc --flow shear --ca 0.45 --lambda 1 --alpha 0.15 --t-end 120
refine_0.45_a0.1 --input @reference_0.45/final.drc --flow shear --ca 0.45 --lambda 1 --alpha 0.1 --t-end 60
refine_0.44_a0.15 --input @reference_0.45/final.drc --flow shear --ca 0.44 --lambda 1 --alpha 0.15 --t-end 100
refine_0.43_a0.1 --input @critical_dt0.25_0.43/final.drc --flow shear --ca 0.43 --lambda 1 --alpha 0.1 --t-end 12.55
refine_0.44_a0.1 --input @refine_0.43_a0.1/final.drc --no-initial-restructure --flow shear --ca 0.44 --lambda 1 --alpha 0.1 --t-end 120
EOF
}

group() {
  case "$1" in
    taylor) echo taylor_l0.1 taylor_l1 taylor_l10 taylor_l1_a0.2 taylor_l1_a0.4 ;;
    highlambda) echo taylor_l10_ca0.02 taylor_l10_ca0.01 ;;
    highlambdafine) echo taylor_l10_ca0.02_a0.2 taylor_l10_ca0.01_a0.2 ;;
    trend) echo trend_ca0.1 trend_ca0.2 trend_ca0.3 ;;
    trendfine) echo trend_ca0.1_a0.2 trend_ca0.2_a0.2 taylor_l1_a0.15 trend_ca0.1_a0.15 \
      trend_ca0.2_a0.15 ;;
    strain) echo strain_ca0.02 strain_ca0.05 strain_ca0.05_a0.2 ;;
    strainfine) echo strain_ca0.01_a0.2 strain_ca0.02_a0.2 ;;
    timestep) echo shear0.3_a0.2_dt0.1 shear0.3_a0.2_dt1 ;;
    resolution) echo shear0.3_a0.25 shear0.3_a0.2 shear0.3_a0.15 ;;
    small) echo "$(group taylor) $(group highlambda) $(group trend) $(group strain)" ;;
    fig3) echo fig3a fig3b ;;
    fig3fine) echo fig3a_a0.2 fig3b_a0.2 fig3b_a0.15 ;;
    critical) echo critical_0.40 critical_0.43 ;;
    criticallong) echo critical_long_0.42 critical_long_0.43 critical_long_0.45 \
      critical_long_0.43_a0.15 critical_long_0.43_a0.1 critical_long_0.47 critical_long_0.48 \
      critical_long_0.50 critical_long_0.46 ;;
    criticalchecks) echo critical_dt1_0.43 critical_dt0.25_0.43 critical_strain_0.12 \
      critical_strain_0.13 ;;
    criticalrefine) echo reference_0.43 reference_0.45 refine_0.45_a0.15 refine_0.44_a0.15 refine_0.45_a0.1 \
      critical_dt0.25_0.43 refine_0.43_a0.1 refine_0.44_a0.1 ;;
    all) echo "$(group small) $(group highlambdafine) $(group trendfine) $(group strainfine)" \
      "$(group resolution) $(group timestep) $(group critical) $(group fig3)" ;;
    *) echo "$1" ;;
  esac
}

names=()
while [ $# -gt 0 ]; do
  case "$1" in
    -o) outdir=$2; shift 2 ;;
    --list) cases; exit 0 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) for n in $(group "$1"); do names+=("$n"); done; shift ;;
  esac
done
[ ${#names[@]} -gt 0 ] || { echo "run-validation.sh: name a case or group (--list)" >&2; exit 2; }
[ -x "$cli" ] || { echo "run-validation.sh: $cli not found; run tools/build.sh" >&2; exit 2; }
mkdir -p "$outdir"
results="$outdir/results.csv"
[ -s "$results" ] || echo "name,flow,ca,lambda,alpha,vertices,steps,time,stop,deformation,small_deformation_d,ratio,angle_deg,small_deformation_angle_deg,volume_change,max_curvature,length,breadth,wall_s,cpu_s" >"$results"

for name in "${names[@]}"; do
  args=$(cases | awk -v n="$name" '$1 == n { $1 = ""; print }')
  [ -n "$args" ] || { echo "run-validation.sh: unknown case '$name' (--list)" >&2; exit 2; }
  # @CASE/ names a file of an earlier case's output (run that case first)
  args=${args//@/$outdir/}
  dir="$outdir/$name"
  rm -rf "$dir"
  echo "== $name: asmesh simulate$args --output $dir"
  start=$(date +%s.%N)
  set +e
  timer=()
  [ -x /usr/bin/time ] && timer=(/usr/bin/time -f "%U %S" -o "$outdir/$name.time")
  rm -f "$outdir/$name.time"
  # shellcheck disable=SC2086
  dtf=(--dt-factor 0.5)
  case "$args" in *--dt-factor*) dtf=() ;; esac
  "${timer[@]}" nice "$cli" simulate $args "${dtf[@]}" --threads "$threads" --every 50 \
    --output "$dir" --json >"$outdir/$name.json" 2>"$outdir/$name.log"
  rc=$?
  set -e
  end=$(date +%s.%N)
  python3 - "$name" "$outdir" "$rc" "$start" "$end" >>"$results" <<'PY'
import json, sys
name, outdir, rc, start, end = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
try:
    j = json.load(open("%s/%s/summary.json" % (outdir, name)))
except (OSError, ValueError):
    print("%s,,,,,,,,failed (exit %d),,,,,,,,,,%.1f," % (name, rc, end - start))
    sys.exit(0)
try:
    u, s = (float(x) for x in open("%s/%s.time" % (outdir, name)).read().split()[-2:])
    cpu = "%.1f" % (u + s)
except (OSError, ValueError):
    cpu = ""
d0 = j["small_deformation_d"]
print(",".join(str(x) for x in [
    name, j["flow"], j["ca"], j["lambda"], j["alpha"], j["vertices"], j["steps"],
    "%.4f" % j["time"], j["stop"], "%.6f" % j["deformation"], "%.6f" % d0,
    "%.4f" % (j["deformation"] / d0) if d0 else "", "%.3f" % j["angle_deg"],
    "%.3f" % j["small_deformation_angle_deg"] if "small_deformation_angle_deg" in j else "",
    "%.3e" % j["volume_change"], "%.4g" % j["max_curvature"], "%.5f" % j["length"],
    "%.5f" % j["breadth"], "%.1f" % (end - start), cpu]))
PY
  tail -n 1 "$results"
done
