#!/usr/bin/env bash
# Test driver for the asmesh command-line tool and the examples.
#
#   cli_test.sh CASE BINARY [CLI]
#
# CASE is one of the functions case_* below (CTest runs each as cli.CASE or
# example.CASE); BINARY is the asmesh tool, or the example program for the
# example_* cases (CLI then names the asmesh tool). Each case runs in a fresh
# directory under $ASMESH_TEST_TMP (or $TMPDIR) and exits non-zero with a
# message saying what was expected.
set -euo pipefail

source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
case_name=${1:?usage: cli_test.sh CASE BINARY [CLI]}
bin=${2:?usage: cli_test.sh CASE BINARY [CLI]}
cli=${3:-}
tmp_root=${ASMESH_TEST_TMP:-${TMPDIR:-/tmp}}
mkdir -p "$tmp_root"
work=$(mktemp -d "$tmp_root/$case_name.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"

# ------------------------------------------------------------------ helpers --

fail() {
  echo "FAIL ($case_name): $*" >&2
  exit 1
}

# run CMD...: runs it, keeping stdout in out.txt, stderr in err.txt, $status.
run() {
  set +e
  "$@" >out.txt 2>err.txt
  status=$?
  set -e
}

expect_ok() {
  run "$@"
  [ "$status" -eq 0 ] || fail "'$*' exited with $status; stderr: $(cat err.txt)"
}

# expect_error CODE REGEX CMD...: CMD must fail with exit status CODE (not a
# signal), print nothing on stdout and exactly one line on stderr matching
# REGEX (extended, case-insensitive).
expect_error() {
  local code=$1 pattern=$2
  shift 2
  run "$@"
  [ "$status" -ne 0 ] || fail "'$*' succeeded; expected exit status $code"
  [ "$status" -lt 128 ] || fail "'$*' died of a signal (status $status)"
  [ "$status" -eq "$code" ] || fail "'$*' exited with $status, expected $code; stderr: $(cat err.txt)"
  local lines
  lines=$(awk 'END { print NR }' err.txt)
  [ "$lines" -eq 1 ] && [ "$(tail -c 1 err.txt | od -An -c | tr -d ' ')" = '\n' ] ||
    fail "'$*' printed $lines lines on stderr, expected one: $(cat err.txt)"
  grep -qiE "$pattern" err.txt || fail "'$*': stderr does not match /$pattern/: $(cat err.txt)"
  [ ! -s out.txt ] || fail "'$*' printed on stdout: $(cat out.txt)"
}

# info_json FILE OUT.json: `asmesh info --json FILE` into OUT.json.
info_json() {
  expect_ok "$bin" info "$1" --json
  mv out.txt "$2"
}

# check_json FILE EXPR: the Python expression EXPR (j = the parsed file) holds.
check_json() {
  python3 - "$1" "$2" <<'PY' || fail "check on $1 failed: $2"
import json, math, sys
j = json.load(open(sys.argv[1]))
ok = eval("(" + sys.argv[2] + ")", {"math": math, "j": j})
if not ok:
    print(json.dumps({k: v for k, v in j.items() if k != "per_surface"}, indent=1), file=sys.stderr)
    sys.exit(1)
PY
}

# same_mesh A.json B.json: equal except for the file name and size.
same_mesh() {
  python3 - "$1" "$2" <<'PY' || fail "$1 and $2 describe different meshes"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for j in (a, b):
    j.pop("file"); j.pop("file_bytes")
if a != b:
    for k in a:
        if a[k] != b.get(k):
            print("%s: %r != %r" % (k, a[k], b.get(k)), file=sys.stderr)
    sys.exit(1)
PY
}

# Hand-written meshes (OBJ, 1-based indices).
write_tetra_obj() { # outward-oriented tetrahedron
  cat >"$1" <<'EOF'
v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
f 1 3 2
f 1 2 4
f 1 4 3
f 2 3 4
EOF
}

# ------------------------------------------------------------------- cases --

case_version() {
  expect_ok "$bin" --version
  grep -qE '^asmesh [0-9]+\.[0-9]+\.[0-9]+' out.txt || fail "--version printed: $(cat out.txt)"
}

case_help() {
  expect_ok "$bin" --help
  for sub in info sphere shape convert simulate; do
    grep -qE "^ +$sub( |$)" out.txt || fail "--help does not list '$sub': $(cat out.txt)"
  done
  expect_ok "$bin" info --help
  grep -q -- "--json" out.txt || fail "info --help does not mention --json"
  grep -qi "closed" out.txt || fail "info --help does not explain 'closed'"
}

case_info_sphere() {
  expect_ok "$bin" sphere s3.ply --subdivisions 3
  grep -q "642 vertices" out.txt || fail "sphere did not report 642 vertices: $(cat out.txt)"
  info_json s3.ply s3.json
  check_json s3.json 'all(k in j for k in ["vertices", "triangles", "surfaces", "closed",
    "manifold", "area", "volume", "min_angle_deg", "max_angle_deg", "edge_length_min",
    "edge_length_max", "edge_length_mean", "valence", "fields", "metadata"])'
  check_json s3.json 'j["vertices"] == 642 and j["triangles"] == 1280 and j["edges"] == 1920'
  check_json s3.json 'j["surfaces"] == 1 and j["closed"] is True and j["manifold"] is True'
  check_json s3.json 'j["valence"] == {"5": 12, "6": 630}'
  check_json s3.json 'j["euler_characteristic"] == 2 and j["genus"] == 0'
  # inscribed polyhedron: a little below the sphere's 4 pi and 4 pi / 3
  check_json s3.json '0.99 * 4 * math.pi < j["area"] < 4 * math.pi'
  check_json s3.json '0.98 * 4 * math.pi / 3 < j["volume"] < 4 * math.pi / 3'
  check_json s3.json '50 < j["min_angle_deg"] < 60 < j["max_angle_deg"] < 75'
  check_json s3.json '0 < j["edge_length_min"] < j["edge_length_mean"] < j["edge_length_max"] < 0.2'
  check_json s3.json 'j["fields"] == {} and j["metadata"] == {} and j["file_bytes"] > 0'
  check_json s3.json 'len(j["per_surface"]) == 1 and j["per_surface"][0]["vertices"] == 642'
  check_json s3.json 'all(abs(c) < 1e-12 for c in j["centroid"])'
}

case_info_levels() {
  for k in 0 1 2 4; do
    expect_ok "$bin" sphere "s$k.off" --subdivisions "$k"
    info_json "s$k.off" "s$k.json"
    check_json "s$k.json" "j['vertices'] == 10 * 4**$k + 2 and j['triangles'] == 20 * 4**$k"
    check_json "s$k.json" "j['valence'].get('5') == 12 and
      sum(j['valence'].values()) == j['vertices'] and set(j['valence']) <= {'5', '6'}"
  done
}

case_info_transform() {
  expect_ok "$bin" sphere t.obj -k 2 --radius 2 --center 1,-2,3.5
  expect_ok "$bin" sphere u.obj -k 2
  info_json t.obj t.json
  info_json u.obj u.json
  python3 - <<'PY' || fail "radius/centre not applied"
import json, math
t, u = json.load(open("t.json")), json.load(open("u.json"))
assert abs(t["area"] / u["area"] - 4) < 1e-9 and abs(t["volume"] / u["volume"] - 8) < 1e-9
assert all(abs(a - b) < 1e-9 for a, b in zip(t["centroid"], [1, -2, 3.5]))
assert abs(t["bounding_box"]["max"][2] - 5.5) < 1e-9 and abs(t["bounding_box"]["min"][2] - 1.5) < 1e-9
PY
}

case_info_text() {
  expect_ok "$bin" sphere s.ply -k 3
  expect_ok "$bin" info s.ply
  for pattern in '^vertices +642$' '^triangles +1280$' '^valence +5: 12 6: 630$' \
    '^surfaces +1, closed and manifold' '^fields +none$' '^area +12\.'; do
    grep -qE "$pattern" out.txt || fail "info output lacks /$pattern/: $(cat out.txt)"
  done
}

case_info_topology() {
  # a torus (genus 1), as a 24 x 12 grid of quads split into triangles
  awk -v n=24 -v m=12 'BEGIN { pi = atan2(0, -1)
    for (i = 0; i < n; i++) for (j = 0; j < m; j++) {
      u = 2 * pi * i / n; v = 2 * pi * j / m
      printf "v %.17g %.17g %.17g\n", (2 + cos(v)) * cos(u), (2 + cos(v)) * sin(u), sin(v) }
    for (i = 0; i < n; i++) for (j = 0; j < m; j++) {
      a = i * m + j + 1; b = ((i + 1) % n) * m + j + 1
      c = ((i + 1) % n) * m + (j + 1) % m + 1; d = i * m + (j + 1) % m + 1
      printf "f %d %d %d\nf %d %d %d\n", a, b, c, a, c, d } }' >torus.obj
  info_json torus.obj torus.json
  check_json torus.json 'j["vertices"] == 288 and j["surfaces"] == 1 and j["euler_characteristic"] == 0 and j["genus"] == 1'
  check_json torus.json 'j["valence"] == {"6": 288}'
  # two separate tetrahedra: two surfaces
  write_tetra_obj two.obj
  printf 'v 3 0 0\nv 4 0 0\nv 3 1 0\nv 3 0 1\nf 5 7 6\nf 5 6 8\nf 5 8 7\nf 6 7 8\n' >>two.obj
  info_json two.obj two.json
  check_json two.json 'j["surfaces"] == 2 and j["euler_characteristic"] == 4 and j["genus"] == 0'
  check_json two.json '[s["vertices"] for s in j["per_surface"]] == [4, 4] and j["valence"] == {"3": 8}'
  check_json two.json 'abs(sum(s["volume"] for s in j["per_surface"]) - j["volume"]) < 1e-15 and abs(j["volume"] - 1 / 3) < 1e-12'
  check_json two.json 'abs(j["per_surface"][1]["centroid"][0] - 3.25) < 1e-12'
  expect_ok "$bin" info two.obj
  grep -qE '^surface 1 +4 vertices' out.txt || fail "info does not list the surfaces: $(cat out.txt)"
}

case_shape_particle() {
  expect_ok "$bin" shape p.ply --kind particle --subdivisions 3
  info_json p.ply p.json
  check_json p.json 'j["vertices"] == 642 and j["surfaces"] == 1 and j["closed"]'
  # the asperities only add volume; the tallest reaches r = 1.5
  check_json p.json 'j["volume"] > 4 * math.pi / 3 and 1.3 < j["bounding_box"]["max"][0] < 1.5'
  expect_ok "$bin" shape p2.ply --kind particle -k 2 --radius 2 --center 1,1,1
  info_json p2.ply p2.json
  check_json p2.json 'j["vertices"] == 162 and j["bounding_box"]["max"][0] > 3.5'
}

case_shape_bumpy() {
  expect_ok "$bin" shape b.drc --kind bumpy -k 3
  info_json b.drc b.json
  check_json b.json 'j["vertices"] == 642 and 0.7 < -j["bounding_box"]["min"][2] < 1.3'
  expect_ok "$bin" shape c.drc --kind bumpy -k 3 --amplitude 0.1 --m 2 --n 3
  info_json c.drc c.json
  check_json c.json 'j["vertices"] == 642'
  python3 -c 'import json, sys
b, c = (json.load(open(p)) for p in ("b.json", "c.json"))
sys.exit(b["area"] == c["area"])' || fail "--amplitude/--m/--n had no effect"
  # |A| >= 1 makes the radius negative somewhere: the library refuses it
  expect_error 2 'radi' "$bin" shape d.drc --kind bumpy -k 2 --amplitude 1.5
}

case_shape_ellipsoid() {
  expect_ok "$bin" shape e.ply --kind ellipsoid --axes 2,1,0.5 -k 4
  info_json e.ply e.json
  check_json e.json 'abs(j["volume"] - 4 * math.pi / 3) < 0.01 * 4 * math.pi / 3'
  check_json e.json '1.97 < j["bounding_box"]["max"][0] <= 2 and 0.49 < j["bounding_box"]["max"][2] <= 0.5'
}

case_shape_usage() {
  expect_error 2 'kind' "$bin" shape x.ply --kind cube
  expect_error 2 'kind' "$bin" shape x.ply
  expect_error 2 'axes' "$bin" shape x.ply --kind particle --axes 1,1,1
  expect_error 2 'amplitude' "$bin" shape x.ply --kind ellipsoid --amplitude 0.2
  expect_error 2 'radius' "$bin" shape x.ply --kind ellipsoid --radius 2
  expect_error 2 'axes' "$bin" shape x.ply --kind ellipsoid --axes 1,0,1
  expect_error 2 'center' "$bin" shape x.ply --kind particle --center 1,2
  [ ! -e x.ply ] || fail "a refused command wrote its output"
}

case_convert_roundtrip() {
  expect_ok "$bin" shape a.ply --kind particle -k 2
  expect_ok "$bin" convert a.ply b.off
  expect_ok "$bin" convert b.off c.obj
  expect_ok "$bin" convert c.obj d.drc
  expect_ok "$bin" convert d.drc e.ply
  expect_ok "$bin" convert e.ply f.vtp
  grep -q "162 vertices" out.txt || fail "convert did not report the vertex count: $(cat out.txt)"
  head -c 200 f.vtp | grep -q "VTKFile" || fail "f.vtp is not a VTK XML file"
  for f in a.ply b.off c.obj d.drc e.ply; do info_json "$f" "$f.json"; done
  check_json a.ply.json 'j["vertices"] == 162'
  # every format on the way keeps the coordinates exactly
  for f in b.off c.obj d.drc e.ply; do same_mesh a.ply.json "$f.json"; done
  cmp -s a.ply e.ply || fail "a.ply and e.ply differ after ply -> off -> obj -> drc -> ply"
}

case_convert_draco_exact() {
  expect_ok "$bin" shape a.obj --kind bumpy -k 3
  expect_ok "$bin" convert a.obj a.drc --quantization 0
  expect_ok "$bin" convert a.drc b.drc
  cmp -s a.drc b.drc || fail "exact Draco is not reproduced bit for bit"
  expect_ok "$bin" convert a.drc b.obj
  cmp -s a.obj b.obj || fail "obj -> exact drc -> obj changed the file"
}

case_convert_quantized() {
  expect_ok "$bin" shape a.ply --kind particle -k 4
  expect_ok "$bin" convert a.ply exact.drc
  expect_ok "$bin" convert a.ply q16.drc --quantization 16
  info_json a.ply a.json
  info_json q16.drc q.json
  python3 - <<'PY' || fail "16-bit Draco is not close to the original or not smaller"
import json, os
a, q = json.load(open("a.json")), json.load(open("q.json"))
assert q["vertices"] == a["vertices"] and q["triangles"] == a["triangles"]
assert abs(q["area"] / a["area"] - 1) < 1e-4 and abs(q["volume"] / a["volume"] - 1) < 1e-4
assert a["area"] != q["area"]
assert os.path.getsize("q16.drc") < os.path.getsize("exact.drc") / 2
PY
}

case_convert_ascii() {
  expect_ok "$bin" sphere a.ply -k 2
  expect_ok "$bin" convert a.ply b.ply --ascii
  head -n 3 b.ply | grep -q "format ascii" || fail "--ascii did not write ASCII PLY"
  head -n 3 a.ply | grep -q "format binary_little_endian" || fail "PLY is not binary by default"
  info_json a.ply a.json
  info_json b.ply b.json
  same_mesh a.json b.json
}

case_convert_fields() {
  # a PLY with a scalar field c and a 3-component field u (u_0, u_1, u_2)
  cat >t.ply <<'EOF'
ply
format ascii 1.0
element vertex 4
property double x
property double y
property double z
property double c
property double u_0
property double u_1
property double u_2
element face 4
property list uchar int vertex_indices
end_header
0 0 0 0.5 1 0 0
1 0 0 1.5 0 1 0
0 1 0 2.5 0 0 1
0 0 1 3.5 1 1 1
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
EOF
  info_json t.ply t.json
  check_json t.json 'j["fields"] == {"c": 1, "u": 3} and j["vertices"] == 4'
  expect_ok "$bin" convert t.ply t.drc
  expect_ok "$bin" convert t.drc t2.ply
  info_json t2.ply t2.json
  same_mesh t.json t2.json
  expect_ok "$bin" convert t.ply t.off
  info_json t.off toff.json
  check_json toff.json 'j["fields"] == {}'
  expect_ok "$bin" info t.ply
  grep -qE '^fields +c \(1\) u \(3\)$' out.txt || fail "info does not list the fields: $(cat out.txt)"
}

case_error_missing_file() {
  expect_error 1 'nope\.ply' "$bin" info nope.ply
  expect_error 1 'nope\.ply' "$bin" info nope.ply --json
  expect_error 1 'nope\.off' "$bin" convert nope.off x.ply
  [ ! -e x.ply ] || fail "convert wrote output for a missing input"
}

case_error_truncated() {
  expect_ok "$bin" sphere s.ply -k 3
  expect_ok "$bin" convert s.ply s.off
  expect_ok "$bin" convert s.ply s.drc
  expect_ok "$bin" convert s.ply s.obj
  for f in s.ply s.off s.drc; do
    head -c "$(($(stat -c %s "$f") / 2))" "$f" >"cut_$f"
    expect_error 1 "cut_$f" "$bin" info "cut_$f"
  done
  # an OBJ cut short is well-formed but open
  head -n 1000 s.obj >cut_s.obj
  expect_error 1 'edge|boundary|closed|vertex' "$bin" info cut_s.obj
  : >empty.ply
  expect_error 1 'empty\.ply' "$bin" info empty.ply
}

case_error_bad_extension() {
  expect_ok "$bin" sphere s.ply -k 1
  expect_error 1 'xyz|extension|format' "$bin" convert s.ply s.xyz
  cp s.ply s.txt
  expect_error 1 'txt|extension|format' "$bin" info s.txt
  cp s.ply noext
  expect_error 1 'noext|extension|format' "$bin" info noext
  expect_ok "$bin" convert s.ply s.vtp
  expect_error 1 'vtp' "$bin" info s.vtp
  [ ! -e s.xyz ] || fail "a file with an unknown extension was written"
}

case_error_bad_subdivisions() {
  expect_error 2 'subdivisions' "$bin" sphere x.ply --subdivisions -1
  expect_error 2 'subdivisions' "$bin" sphere x.ply --subdivisions 99
  expect_error 2 'subdivisions' "$bin" sphere x.ply --subdivisions abc
  expect_error 2 'subdivisions' "$bin" sphere x.ply --subdivisions 2.5
  expect_error 2 'subdivisions' "$bin" sphere x.ply
  expect_error 2 'subdivisions' "$bin" shape x.ply --kind particle --subdivisions -3
  expect_error 2 'radius' "$bin" sphere x.ply --subdivisions 1 --radius -1
  [ ! -e x.ply ] || fail "a refused command wrote its output"
}

case_error_nonmanifold() {
  # a fin: a third triangle on edge 1-2 of a tetrahedron
  write_tetra_obj fin.obj
  printf 'v 1 1 -1\nf 1 2 5\n' >>fin.obj
  expect_error 1 'fin\.obj.*(edge|triangle|vertex)' "$bin" info fin.obj
  # two tetrahedra touching at one vertex: that vertex's star is two fans
  write_tetra_obj bowtie.obj
  printf 'v -1 0 0\nv 0 -1 0\nv 0 0 -1\nf 1 5 6\nf 1 7 5\nf 1 6 7\nf 5 7 6\n' >>bowtie.obj
  expect_error 1 'bowtie\.obj.*vertex' "$bin" info bowtie.obj
  # an open surface: one face missing
  expect_ok "$bin" sphere open.obj -k 1
  sed -i '$d' open.obj
  expect_error 1 'open\.obj.*edge' "$bin" info open.obj
  # inward normals
  write_tetra_obj inside.obj
  sed -i -E 's/^f ([0-9]+) ([0-9]+) ([0-9]+)$/f \1 \3 \2/' inside.obj
  expect_error 1 'inside\.obj.*(volume|orient)' "$bin" info inside.obj
  # convert refuses them too, and writes nothing
  expect_error 1 'fin\.obj' "$bin" convert fin.obj fin.ply
  [ ! -e fin.ply ] || fail "convert wrote a non-manifold mesh"
}

case_error_usage() {
  expect_error 2 'subcommand' "$bin"
  expect_error 2 'frobnicate' "$bin" frobnicate
  expect_error 2 'FILE' "$bin" info
  expect_error 2 'bogus' "$bin" info x.ply --bogus
  expect_error 2 'OUT' "$bin" convert in.ply
  expect_error 2 'extra|expected|unexpected' "$bin" info a.ply b.ply
}

case_error_unwritable() {
  expect_error 1 'no/such/dir' "$bin" sphere no/such/dir/x.ply -k 1
  expect_ok "$bin" sphere s.ply -k 1
  expect_error 1 'no/such/dir' "$bin" convert s.ply no/such/dir/x.drc
}

case_error_output_options() {
  expect_ok "$bin" sphere s.ply -k 1
  expect_error 2 'quantization|bits|draco' "$bin" convert s.ply q.drc --quantization 3
  expect_error 2 'quantization|bits|draco' "$bin" convert s.ply q.drc --quantization 31
  expect_error 2 'quantization' "$bin" convert s.ply q.ply --quantization 16
  expect_error 2 'ascii' "$bin" convert s.ply q.drc --ascii
  expect_error 2 'ascii' "$bin" sphere q.obj -k 1 --ascii
  [ ! -e q.drc ] && [ ! -e q.ply ] && [ ! -e q.obj ] || fail "a refused command wrote its output"
}

# tools/plot_mesh.py on what the tool writes (skipped, status 77, without
# Debian's python3-matplotlib).
case_plot_mesh() {
  local py=/usr/bin/python3 plot=$source_dir/tools/plot_mesh.py
  "$py" -c 'import matplotlib, numpy' 2>/dev/null || { echo "no matplotlib: skipped"; exit 77; }
  expect_ok "$bin" shape p.off --kind particle -k 2
  expect_ok "$bin" convert p.off p.obj
  expect_ok "$bin" convert p.off p.ply
  expect_ok "$bin" convert p.off pa.ply --ascii
  expect_ok "$py" "$plot" p.off -o p_off.png
  expect_ok "$py" "$plot" p.obj -o p_obj.png --color-by valence --closeup
  expect_ok "$py" "$plot" p.ply -o p_ply.png --color-by surface --no-edges
  expect_ok "$py" "$plot" pa.ply -o p_pa.png --color-by z --closeup-at 1,0,0 --dpi 50
  for f in p_off p_obj p_ply p_pa; do
    [ "$(head -c 4 "$f.png" | od -An -c | tr -d ' ')" = '211PNG' ] || fail "$f.png is not a PNG"
  done
  expect_error 1 'p\.drc' "$py" "$plot" p.drc
  expect_error 1 'nosuchfield' "$py" "$plot" p.ply --color-by nosuchfield
}

# ----------------------------------------------------------------- simulate --
# Short runs of `asmesh simulate` on coarse meshes (alpha 0.4: about 100
# nodes), a few steps each, --threads 1 (CI shares two cores).

sim() { "$bin" simulate --alpha 0.4 --level 2 --threads 1 --no-plots "$@"; }

# csv_check FILE EXPR: the Python expression EXPR holds, with h the header
# (list of names) and rows the data rows as dicts of floats.
csv_check() {
  python3 - "$1" "$2" <<'PY' || fail "check on $1 failed: $2"
import csv, math, sys
with open(sys.argv[1], newline="") as f:
    r = list(csv.reader(f))
h = r[0]
rows = [dict(zip(h, map(float, x))) for x in r[1:]]
ok = eval("(" + sys.argv[2] + ")", {"math": math, "h": h, "rows": rows})
if not ok:
    print(",".join(h), file=sys.stderr)
    for x in r[1:4] + r[-2:]:
        print(",".join(x), file=sys.stderr)
    sys.exit(1)
PY
}

case_simulate_files() {
  expect_ok sim --flow shear --ca 0.2 --max-steps 3 --every 1 --output run
  for f in drop.pvd timeseries.csv summary.json final.ply final.drc; do
    [ -s "run/$f" ] || fail "run/$f was not written"
  done
  for k in 0 1 2 3; do
    [ -s "run/drop_00000$k.vtp" ] && [ -s "run/drop_00000$k.drc" ] || fail "frame $k missing"
    grep -q "drop_00000$k.vtp" run/drop.pvd || fail "drop.pvd does not list frame $k"
  done
  [ ! -e run/drop_000004.vtp ] || fail "more frames than steps + 1"
  [ ! -e run/deformation.png ] || fail "--no-plots drew a picture"
  csv_check run/timeseries.csv 'all(c in h for c in ["time", "dt", "vertices", "deformation",
    "length", "breadth", "angle_deg", "volume_change", "iterations"])'
  csv_check run/timeseries.csv 'len(rows) == 4 and [x["step"] for x in rows] == [0, 1, 2, 3]'
  csv_check run/timeseries.csv 'rows[0]["time"] == 0 and all(b["time"] > a["time"] for a, b in zip(rows, rows[1:]))'
  csv_check run/timeseries.csv 'all(abs(b["time"] - a["time"] - b["dt"]) < 1e-12 for a, b in zip(rows, rows[1:]))'
  # lambda = 1: explicit velocities, no solver iterations
  csv_check run/timeseries.csv 'all(x["iterations"] == 0 for x in rows) and all(x["vertices"] > 50 for x in rows)'
  # The sphere starts to stretch along the extensional axis, 45 degrees to
  # the flow, at dD/dt = 5 Ca / (2 (2 lambda + 3)) (small-deformation theory:
  # D_inf omega_2 with Taylor's D_inf and Lamb's omega_2), here 0.1; the
  # coarse mesh itself has D of about 1e-3.
  csv_check run/timeseries.csv 'rows[0]["deformation"] < 1.5e-3'
  csv_check run/timeseries.csv 'abs(rows[-1]["deformation"] - 0.1 * rows[-1]["time"]) < 1.5e-3'
  csv_check run/timeseries.csv 'abs(rows[-1]["angle_deg"] - 45) < 3'
  csv_check run/timeseries.csv 'all(x["length"] >= x["breadth"] > 0 for x in rows) and abs(rows[-1]["volume_change"]) < 1e-3'
  # the frames are the meshes the csv describes; Draco keeps the metadata
  info_json run/final.drc final.json
  python3 - <<'PY' || fail "final.drc does not match the last csv row"
import csv, json
rows = list(csv.DictReader(open("run/timeseries.csv")))
j = json.load(open("final.json"))
assert j["vertices"] == int(rows[-1]["vertices"]), (j["vertices"], rows[-1]["vertices"])
assert abs(float(j["metadata"]["time"]) - float(rows[-1]["time"])) < 1e-9 * float(rows[-1]["time"])
assert j["metadata"]["step"] == "3"
PY
  info_json run/drop_000000.drc first.json
  check_json first.json 'j["surfaces"] == 1 and j["metadata"]["step"] == "0"'
}

case_simulate_json() {
  expect_ok sim --flow shear --ca 0.2 --lambda 3 --max-steps 2 --every 0 --output run --json
  mv out.txt run.json
  check_json run.json 'all(k in j for k in ["time", "steps", "vertices", "deformation", "length",
    "breadth", "angle_deg", "volume_change", "converged", "seconds", "stop", "small_deformation_d"])'
  check_json run.json 'j["steps"] == 2 and j["converged"] is True and j["stop"] == "max_steps"'
  check_json run.json 'j["time"] > 0 and j["seconds"] > 0 and 0 < j["deformation"] < 0.05'
  # initial rate 5 Ca / (2 (2 lambda + 3)) = 1/18 (see simulate_files)
  check_json run.json 'abs(j["deformation"] - j["time"] / 18) < 1.5e-3'
  # Taylor (1932): D = Ca (19 lambda + 16) / (16 lambda + 16)
  check_json run.json 'abs(j["small_deformation_d"] - 0.2 * 73 / 64) < 1e-12'
  python3 -c 'import json, sys
sys.exit(json.load(open("run.json")) != json.load(open("run/summary.json")))' ||
    fail "summary.json differs from the --json output"
  # lambda != 1: the solver iterates
  csv_check run/timeseries.csv 'all(x["iterations"] > 0 for x in rows[1:]) and all(x["residual"] < 1e-6 for x in rows)'
  [ -s run/drop_000000.vtp ] && [ -s run/drop_000001.vtp ] && [ ! -e run/drop_000002.vtp ] ||
    fail "--every 0 should write the first and the last frame only"
  # without --json: a readable summary
  expect_ok sim --flow planar --ca 0.1 --max-steps 1 --output run2
  grep -qE '^deformation +D = 0\.0' out.txt || fail "summary: $(cat out.txt)"
  grep -q 'small-deformation theory D = 0.21875' out.txt || fail "summary lacks the theory: $(cat out.txt)"
}

case_simulate_t_end() {
  # the last step is shortened to land on t_end exactly
  expect_ok sim --flow strain --ca 0.3 --t-end 0.05 --output run --json
  mv out.txt run.json
  check_json run.json 'j["time"] == 0.05 and j["stop"] == "t_end" and j["converged"] is True'
  csv_check run/timeseries.csv 'rows[-1]["time"] == 0.05 and rows[-1]["dt"] <= rows[-2]["dt"] * 1.5'
  # axisymmetric strain: the long axis is z
  csv_check run/timeseries.csv 'rows[-1]["angle_deg"] < 5 and rows[-1]["deformation"] > 1e-3'
  # --dt: fixed steps
  expect_ok sim --flow none --t-end 0.1 --dt 0.025 --output fixed --json
  mv out.txt fixed.json
  check_json fixed.json 'j["steps"] == 4 and abs(j["time"] - 0.1) < 1e-15'
  check_json fixed.json 'j["small_deformation_d"] == 0'
  csv_check fixed/timeseries.csv 'abs(rows[-1]["deformation"] - rows[0]["deformation"]) < 1e-3'
}

case_simulate_steady() {
  # not steady within 3 steps: exit status 3, the outputs and the JSON all the same
  run sim --ca 0.1 --steady 1e-6 --max-steps 3 --output run --json
  [ "$status" -eq 3 ] || fail "exit status $status, expected 3: $(cat err.txt)"
  [ "$(awk 'END { print NR }' err.txt)" -eq 1 ] || fail "stderr: $(cat err.txt)"
  grep -qi 'steady' err.txt || fail "stderr does not say what was not reached: $(cat err.txt)"
  check_json out.txt 'j["steady"] is False and j["converged"] is False and j["stop"] == "max_steps"'
  check_json out.txt 'j["steps"] == 3 and j["rate"] is None'
  [ -s run/final.drc ] && [ -s run/timeseries.csv ] || fail "outputs missing after exit 3"
  # --t-max likewise
  run sim --ca 0.1 --steady 1e-6 --t-max 0.02 --output run2 --json
  [ "$status" -eq 3 ] || fail "--t-max: exit status $status, expected 3: $(cat err.txt)"
  check_json out.txt 'j["stop"] == "t_max" and abs(j["time"] - 0.02) < 1e-15'
  # a sphere at rest is steady as soon as the window (0.2) is full; its D
  # (that of the coarse mesh, about 1e-3) stays
  expect_ok sim --flow none --steady 1e-2 --steady-window 0.2 --dt 0.01 --output rest --json
  check_json out.txt 'j["steady"] is True and j["stop"] == "steady" and 0.2 <= j["time"] < 0.4'
  check_json out.txt 'abs(j["rate"]) < 1e-2 and j["deformation"] < 3e-3'
  csv_check rest/timeseries.csv 'abs(rows[-1]["deformation"] - rows[0]["deformation"]) < 1e-3'
  # --t-end not reached within --max-steps
  run sim --t-end 100 --max-steps 1 --output run3
  [ "$status" -eq 3 ] && grep -q 't_end' err.txt || fail "--t-end + --max-steps: $status $(cat err.txt)"
}

case_simulate_drops() {
  # two drops in one file: the second one 3 radii away along z
  expect_ok "$bin" sphere a.obj -k 2
  expect_ok "$bin" sphere b.obj -k 2 --center 0,0,3
  awk 'NR == FNR { print; if ($1 == "v") n++; next }
       $1 == "v" { print } $1 == "f" { print "f", $2 + n, $3 + n, $4 + n }' a.obj b.obj >two.obj
  info_json two.obj two.json
  check_json two.json 'j["surfaces"] == 2'
  expect_ok "$bin" simulate --input two.obj --alpha 0.4 --threads 1 --no-plots --ca 0.1 \
    --max-steps 2 --output run --json
  check_json out.txt 'j["steps"] == 2 and 0 < j["deformation"] < 0.05'
  info_json run/final.drc final.json
  check_json final.json 'j["surfaces"] == 2 and abs(j["per_surface"][1]["centroid"][2] - 3) < 0.05'
  # --level applies to the sphere only
  expect_error 2 'level' "$bin" simulate --input two.obj --level 2 --max-steps 1 --output x
  [ ! -e x ] || fail "a refused command created its output directory"
}

case_simulate_plots() {
  local py=/usr/bin/python3
  "$py" -c 'import matplotlib, numpy' 2>/dev/null || { echo "no matplotlib: skipped"; exit 77; }
  expect_ok "$bin" simulate --alpha 0.4 --level 2 --threads 1 --ca 0.2 --max-steps 2 --output run
  for f in deformation shape; do
    [ "$(head -c 4 "run/$f.png" | od -An -c | tr -d ' ')" = '211PNG' ] || fail "run/$f.png is not a PNG"
  done
  [ ! -s err.txt ] || fail "stderr: $(cat err.txt)"
  # no python with matplotlib: a warning, no pictures, success
  ASMESH_PYTHON=/no/such/python3 expect_ok "$bin" simulate --alpha 0.4 --level 2 --threads 1 \
    --max-steps 1 --output nopy
  grep -q 'warning.*matplotlib' err.txt || fail "no warning about the missing python: $(cat err.txt)"
  [ ! -e nopy/deformation.png ] && [ -s nopy/timeseries.csv ] || fail "nopy: wrong outputs"
  # the plot script on its own
  expect_ok "$py" "$source_dir/tools/plot_timeseries.py" run/timeseries.csv -o ts.png --theory 0.2
  [ "$(head -c 4 ts.png | od -An -c | tr -d ' ')" = '211PNG' ] || fail "ts.png is not a PNG"
  printf 'a,b\n1,2\n' >bad.csv
  expect_error 1 'bad\.csv.*deformation' "$py" "$source_dir/tools/plot_timeseries.py" bad.csv
}

# Physics in a few seconds: a drop at Ca = 0.05, lambda = 1 in shear from a
# sphere, at alpha 0.3 and 0.2 (about 170 and 380 nodes), to t = 16: seven
# relaxation times tau = (2 lambda + 3)(19 lambda + 16) / (40 (lambda + 1)),
# so D is within 1e-3 (relative) of its steady value. Taylor (1932):
# D = Ca (19 lambda + 16) / (16 lambda + 16) = 0.0546875 (no O(Ca^2) term,
# docs/validation.md); Chaffey & Brenner (1967): the long axis at
# 45 deg - Ca (2 lambda + 3)(19 lambda + 16) / (80 (lambda + 1)) rad = 41.87 deg.
# The discrete D is O(1/N) low (1.4% and 0.6% here); extrapolated in 1/N it
# must agree to 1% (it does to 0.2%; docs/validation.md).
case_simulate_taylor() {
  for a in 0.3 0.2; do
    expect_ok "$bin" simulate --level 2 --threads 1 --no-plots --ca 0.05 --lambda 1 --alpha "$a" \
      --t-end 16 --dt-factor 0.5 --every 0 --output "run$a" --json
    mv out.txt "a$a.json"
    check_json "a$a.json" 'j["time"] == 16 and abs(j["small_deformation_d"] - 0.0546875) < 1e-15'
    check_json "a$a.json" 'abs(j["deformation"] / j["small_deformation_d"] - 1) < 0.03'
    check_json "a$a.json" 'abs(j["angle_deg"] - j["small_deformation_angle_deg"]) < 1.5'
    check_json "a$a.json" 'abs(j["volume_change"]) < 1e-3'
  done
  python3 - <<'PY' || fail "the extrapolated D does not match Taylor's"
import json
a, b = (json.load(open(p)) for p in ("a0.3.json", "a0.2.json"))
n1, n2 = a["vertices"], b["vertices"]
d = (n2 * b["deformation"] - n1 * a["deformation"]) / (n2 - n1)
print("N %d, %d: D %.6f, %.6f; extrapolated %.6f, Taylor %.6f" % (n1, n2, a["deformation"], b["deformation"], d, a["small_deformation_d"]))
assert n2 > 1.5 * n1
assert abs(d / a["small_deformation_d"] - 1) < 0.01
PY
}

case_simulate_usage() {
  expect_error 2 'flow' "$bin" simulate --flow vortex --max-steps 1
  expect_error 2 'ca' "$bin" simulate --ca -1 --max-steps 1
  expect_error 2 'ca' "$bin" simulate --ca abc --max-steps 1
  expect_error 2 'lambda' "$bin" simulate --lambda 0 --max-steps 1
  expect_error 2 'exclude' "$bin" simulate --t-end 1 --steady 1e-3
  expect_error 2 't-end.*steady.*max-steps' "$bin" simulate
  expect_error 2 't-end' "$bin" simulate --t-end -1
  expect_error 2 'steady' "$bin" simulate --steady 0
  expect_error 2 'steady-window' "$bin" simulate --t-end 1 --steady-window 1
  expect_error 2 'alpha' "$bin" simulate --alpha 7 --max-steps 1
  expect_error 2 'dt-factor|time_step_factor' "$bin" simulate --dt-factor 0 --max-steps 1
  expect_error 2 'every' "$bin" simulate --every -1 --max-steps 1
  expect_error 2 'subdivisions' "$bin" simulate --level 99 --max-steps 1
  expect_error 2 'draco|bits' "$bin" simulate --draco-bits 3 --max-steps 1
  expect_error 2 'bogus' "$bin" simulate --bogus --max-steps 1
  [ ! -e out ] || fail "a refused command created its output directory"
  expect_ok "$bin" simulate --help
  for opt in --input --flow --ca --lambda --alpha --t-end --steady --output --every --json; do
    grep -q -- "$opt" out.txt || fail "simulate --help does not mention $opt"
  done
}

case_simulate_errors() {
  expect_error 1 'nope\.ply' "$bin" simulate --input nope.ply --max-steps 1 --output run
  : >file
  expect_error 1 'file/sub' "$bin" simulate --level 1 --max-steps 1 --output file/sub --no-plots
}

# ----------------------------------------------------------------- examples --

case_example_hello() {
  expect_ok "$bin"
  grep -q "642 vertices" out.txt || fail "hello printed: $(cat out.txt)"
  [ -s hello.vtp ] || fail "hello.vtp was not written"
  expect_ok "$bin" other.vtp
  [ -s other.vtp ] || fail "hello did not write the path given"
  run "$bin" no/such/dir/x.vtp
  [ "$status" -eq 1 ] && grep -q "no/such/dir" err.txt || fail "hello did not report a bad path"
}

case_example_particle() {
  local example=$bin
  expect_error 2 'level' "$example" --level x
  expect_ok "$example" --level 3 out
  for f in particle.vtp particle.drc particle_q16.drc particle.off; do
    [ -s "out/$f" ] || fail "out/$f was not written"
    grep -q "$f" out.txt || fail "the summary does not list $f: $(cat out.txt)"
  done
  grep -q "642 vertices" out.txt || fail "summary: $(cat out.txt)"
  [ "$(stat -c %s out/particle_q16.drc)" -lt "$(stat -c %s out/particle.drc)" ] ||
    fail "the 16-bit Draco file is not smaller than the exact one"
  if [ -n "$cli" ]; then
    bin=$cli
    info_json out/particle.drc exact.json
    check_json exact.json 'j["vertices"] == 642 and j["fields"] == {"radius": 1}'
    check_json exact.json 'j["metadata"].get("subdivisions") == "3" and "particle" in j["metadata"]["shape"]'
    info_json out/particle_q16.drc q16.json
    check_json q16.json 'j["vertices"] == 642'
    info_json out/particle.off off.json
    python3 -c 'import json, sys
a, b = (json.load(open(p)) for p in ("exact.json", "off.json"))
sys.exit(a["area"] != b["area"] or a["volume"] != b["volume"])' ||
      fail "particle.off and particle.drc hold different meshes"
  fi
}

# ---------------------------------------------------- remesh, info --alpha --

# The keys `remesh --json` promises (docs/cli.md).
remesh_keys='["vertices", "triangles", "seconds", "passes", "nodes_in", "nodes_added",
  "nodes_removed", "flips", "energy", "energy_before", "edge_ratio_mean", "edge_ratio_std",
  "edge_ratio_min", "edge_ratio_max", "min_angle_deg", "max_angle_deg", "valence",
  "target_nodes", "converged", "alpha", "max_tension", "max_speed", "kept_nodes"]'

# Sphere level 3 at alpha 0.3: the paper's 162 nodes (Sec. 3) within 5 %; the
# report adds up; `info --alpha` on the written file measures the same mesh
# the same way (bit-identical coordinates and triangles; the measures agree
# to round-off only, 1e-12 relative, because the mesh read back starts each
# vertex's one ring at another neighbour, which reorders the fits' sums).
case_remesh_sphere() {
  expect_ok "$bin" sphere s3.ply --subdivisions 3
  expect_ok "$bin" remesh s3.ply r.ply --alpha 0.3 --json
  mv out.txt r.json
  check_json r.json "all(k in j for k in $remesh_keys)"
  check_json r.json 'j["converged"] is True and abs(j["vertices"] - 162) <= 0.05 * 162'
  check_json r.json 'j["kept_nodes"] == 0'
  check_json r.json 'j["nodes_in"] == 642 and j["nodes_in"] + j["nodes_added"] - j["nodes_removed"] == j["vertices"]'
  check_json r.json 'j["triangles"] == 2 * j["vertices"] - 4 and j["passes"] >= 1 and j["seconds"] >= 0'
  check_json r.json 'sum(j["valence"].values()) == j["vertices"] and min(int(k) for k in j["valence"]) >= 5'
  check_json r.json 'abs(j["edge_ratio_mean"] - 1) < 0.1 and j["edge_ratio_std"] < 0.15'
  check_json r.json 'j["edge_ratio_min"] < j["edge_ratio_mean"] < j["edge_ratio_max"]'
  check_json r.json 'j["min_angle_deg"] > 20 and j["energy"] < j["energy_before"]'
  check_json r.json 'abs(j["target_nodes"] - j["vertices"]) < 0.05 * j["target_nodes"]'
  [ -s r.ply ] || fail "r.ply was not written"
  expect_ok "$bin" info r.ply --alpha 0.3 --json
  mv out.txt i.json
  python3 - r.json i.json <<'PY' || fail "info --alpha and remesh disagree on r.ply"
import json, sys
r, i = (json.load(open(p)) for p in sys.argv[1:3])
keys = ["vertices", "triangles", "alpha", "edge_ratio_mean", "edge_ratio_std", "edge_ratio_min",
        "edge_ratio_max", "energy", "target_nodes", "min_angle_deg", "max_angle_deg", "valence"]
def same(x, y):
    if isinstance(x, float) or isinstance(y, float):
        return abs(x - y) <= 1e-12 * max(abs(x), abs(y))
    return x == y
bad = [k for k in keys if not same(r[k], i[k])]
for k in bad:
    print("%s: remesh %r, info %r" % (k, r[k], i[k]), file=sys.stderr)
sys.exit(1 if bad else 0)
PY
  # The paper's reconnection criterion alone (ASM_PARAM_VALENCE_BAND = 0).
  expect_ok "$bin" remesh s3.ply r0.ply --alpha 0.3 --valence-band 0 --json
  check_json out.txt 'j["converged"] is True and abs(j["vertices"] - 162) <= 0.05 * 162'
  # Text output.
  expect_ok "$bin" remesh s3.ply r2.obj --alpha 0.3
  grep -q "converged" out.txt || fail "remesh text does not say converged: $(cat out.txt)"
  grep -q "^wrote r2.obj" out.txt || fail "remesh text does not report the file: $(cat out.txt)"
  grep -q "valence" out.txt || fail "remesh text has no valence: $(cat out.txt)"
}

# --max-passes 1 cannot equilibrate 162 -> ~380 nodes: exit status 3, the
# mesh written and the JSON printed with "converged": false, one line on
# stderr.
case_remesh_not_converged() {
  expect_ok "$bin" sphere s2.off --subdivisions 2
  run "$bin" remesh s2.off r.drc --alpha 0.2 --max-passes 1 --json
  [ "$status" -eq 3 ] || fail "exit status $status, expected 3; stderr: $(cat err.txt)"
  [ "$(awk 'END { print NR }' err.txt)" -eq 1 ] || fail "stderr: $(cat err.txt)"
  grep -qi "did not converge" err.txt || fail "stderr: $(cat err.txt)"
  mv out.txt r.json
  check_json r.json 'j["converged"] is False and j["vertices"] > 162'
  info_json r.drc i.json
  check_json i.json "j['vertices'] == $(python3 -c 'import json; print(json.load(open("r.json"))["vertices"])')"
}

# A CAD-like input: the cube [-1, 1]^3 with 8 x 8 squares per face, each
# split into two right triangles (written here by awk). With --features it
# is restructured and keeps its edges and corners (volume 8 and area 24 to
# round-off); without, it is refused with exit status 1, a message naming
# the option, and no file written (docs/remesher.md, "Sharp features").
write_grid_cube() {  # N OUT.obj
  awk -v n="$1" 'function vid(x, y, z,   k) {
      k = x "," y "," z
      if (!(k in id)) { id[k] = ++nv; printf "v %.17g %.17g %.17g\n", -1 + 2 * x / n, -1 + 2 * y / n, -1 + 2 * z / n }
      return id[k]
    }
    function at(axis, side, i, j,   p) {
      p[axis] = side; p[(axis + 1) % 3] = i; p[(axis + 2) % 3] = j
      return vid(p[0], p[1], p[2])
    }
    BEGIN {
      for (axis = 0; axis < 3; ++axis) for (s = 0; s < 2; ++s) for (i = 0; i < n; ++i) for (j = 0; j < n; ++j) {
        a = at(axis, s * n, i, j); b = at(axis, s * n, i + 1, j)
        c = at(axis, s * n, i + 1, j + 1); d = at(axis, s * n, i, j + 1)
        if (s) f = f sprintf("f %d %d %d\nf %d %d %d\n", a, b, c, a, c, d)
        else f = f sprintf("f %d %d %d\nf %d %d %d\n", a, c, b, a, d, c)
      }
      printf "%s", f
    }' > "$2"
}

case_remesh_features() {
  write_grid_cube 8 cube.obj
  info_json cube.obj c.json
  check_json c.json 'j["vertices"] == 386 and abs(j["volume"] - 8) < 1e-12'
  expect_ok "$bin" remesh cube.obj r.obj --alpha 0.3 --features --json
  mv out.txt r.json
  check_json r.json 'j["converged"] is True and j["vertices"] != 386 and j["kept_nodes"] == 92'
  info_json r.obj i.json
  check_json i.json 'abs(j["volume"] - 8) < 1e-12 and abs(j["area"] - 24) < 1e-12'
  expect_error 1 'ASM_PARAM_FEATURES' "$bin" remesh cube.obj r2.obj --alpha 0.3 --max-passes 10
  [ ! -e r2.obj ] || fail "a refused remesh wrote r2.obj"
  expect_ok "$bin" remesh --help
  grep -q -- "--features" out.txt || fail "remesh --help: $(cat out.txt)"
}

case_remesh_usage() {
  expect_ok "$bin" sphere s2.ply --subdivisions 2
  expect_error 2 'alpha' "$bin" remesh s2.ply r.ply
  expect_error 2 'alpha.*bounds' "$bin" remesh s2.ply r.ply --alpha 0
  expect_error 2 'alpha' "$bin" remesh s2.ply r.ply --alpha nan
  expect_error 2 'epsilon' "$bin" remesh s2.ply r.ply --alpha 0.2 --epsilon -1
  expect_error 2 'max_passes' "$bin" remesh s2.ply r.ply --alpha 0.2 --max-passes 0
  expect_error 2 'max_length' "$bin" remesh s2.ply r.ply --alpha 0.2 --max-length -1
  expect_error 2 'gap_coefficient' "$bin" remesh s2.ply r.ply --alpha 0.2 --gap-coefficient -1
  expect_error 2 'valence_band' "$bin" remesh s2.ply r.ply --alpha 0.2 --valence-band -0.1
  expect_error 2 'valence_band' "$bin" remesh s2.ply r.ply --alpha 0.2 --valence-band 2
  expect_error 2 'ascii' "$bin" remesh s2.ply r.off --alpha 0.2 --ascii
  expect_error 1 'nope\.ply' "$bin" remesh nope.ply r.ply --alpha 0.2
  [ ! -e r.ply ] && [ ! -e r.off ] || fail "a refused remesh wrote a file"
  expect_ok "$bin" remesh --help
  grep -q -- "--gap-coefficient" out.txt || fail "remesh --help: $(cat out.txt)"
  expect_ok "$bin" --help
  grep -qE "^ +remesh( |$)" out.txt || fail "--help does not list 'remesh': $(cat out.txt)"
}

# info --alpha: the quality keys, measured against alpha's optimal lengths
# (l0 = alpha L, L = 1 on the unit sphere: level-3 edges ~0.15 are l/l0 ~ 0.75
# at alpha 0.2); without --alpha none of them.
case_info_alpha() {
  expect_ok "$bin" sphere s3.ply --subdivisions 3
  expect_ok "$bin" info s3.ply --alpha 0.2 --json
  mv out.txt a.json
  check_json a.json 'all(k in j for k in ["alpha", "edge_ratio_mean", "edge_ratio_std",
    "edge_ratio_min", "edge_ratio_max", "energy", "target_nodes"])'
  check_json a.json 'j["alpha"] == 0.2 and 0.7 < j["edge_ratio_mean"] < 0.8'
  check_json a.json 'abs(j["edge_ratio_mean"] - j["edge_length_mean"] / 0.2) < 0.01'
  check_json a.json 'j["edge_ratio_std"] < 0.05 and 340 < j["target_nodes"] < 380'
  info_json s3.ply plain.json
  check_json plain.json 'not any(k in j for k in ["alpha", "edge_ratio_mean", "energy"])'
  expect_ok "$bin" info s3.ply --alpha 0.2
  grep -q "^alpha" out.txt || fail "info --alpha text: $(cat out.txt)"
  expect_error 2 'alpha.*bounds' "$bin" info s3.ply --alpha 0
}

# tools/diag/asmesh_bem_reference (BINARY; CLI the asmesh tool): on an exact
# 2 : 0.75 : 0.667 ellipsoid at rest the library's n.u agrees with the
# independent quadrature at alpha 0.1 within 5e-3, 5 % of the velocity
# scale (1.2e-3 here, against only 642 reference nodes; 1.7e-4 against
# 40962 in docs/validation.md section 5); the input file is left as it was.
case_diag_bem_reference() {
  expect_ok "$cli" shape --kind ellipsoid --axes 2,0.75,0.667 -k 3 e.off
  cp e.off e0.off
  expect_ok "$bin" e.off 0 8 3
  cmp -s e.off e0.off || fail "the input file changed"
  awk '/library at alpha 0.1/ { sub(",", "", $11); ok = ($11 + 0 > 0 && $11 + 0 < 5e-3) }
       END { exit !ok }' out.txt ||
    fail "library against reference at alpha 0.1 not within 5e-3: $(cat out.txt)"
  grep -q "fit distance rms .*e-1[0-9]" out.txt || fail "the ellipsoid is not fitted exactly: $(cat out.txt)"
}

case_diag_bem_reference_usage() {
  expect_ok "$cli" sphere s1.off --subdivisions 1
  expect_ok "$cli" sphere s3.off --subdivisions 3
  cp s3.off s3_0.off
  expect_error 2 'usage' "$bin" s3.off
  expect_error 2 'CA must be a finite number' "$bin" s3.off -1
  expect_error 2 'CA must be a finite number' "$bin" s3.off nan
  expect_error 2 'CA must be a finite number' "$bin" s3.off 0.3x
  expect_error 2 'DEGREE must be an integer' "$bin" s3.off 0.3 8.5
  expect_error 2 'DEGREE must be an integer' "$bin" s3.off 0.3 41
  expect_error 2 'LEVEL must be an integer' "$bin" s3.off 0.3 8 1
  expect_error 2 'LEVEL must be an integer' "$bin" s3.off 0.3 8 9
  expect_error 1 'missing\.off' "$bin" missing.off 0.3
  expect_error 1 'at least \(DEGREE \+ 1\)\^2 = 81 nodes' "$bin" s1.off 0.3 8
  # two drops in one file (the reference takes one)
  expect_ok "$cli" sphere a.off --subdivisions 3
  expect_ok "$cli" sphere b.off --subdivisions 3 --center 3,0,0
  awk 'FNR == 2 { split($0, c, " ") } FNR == 2 && NR == 2 { na = c[1]; fa = c[2] }
       FNR == 2 && NR > 2 { print "OFF"; print na + c[1], fa + c[2], 0 }' a.off b.off >two.off
  awk 'FNR > 2 && NF == 3 { print }' a.off b.off >>two.off
  awk 'FNR > 2 && NF == 4 { if (NR == FNR) print; else print 3, $2 + 642, $3 + 642, $4 + 642 }' \
    a.off b.off >>two.off
  expect_error 1 '2 surfaces' "$bin" two.off 0.3 8
  cmp -s s3.off s3_0.off || fail "an input file changed"
}

declare -F "case_$case_name" >/dev/null || fail "unknown case '$case_name'"
"case_$case_name"
