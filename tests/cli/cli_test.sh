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
  for sub in info sphere shape convert; do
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

declare -F "case_$case_name" >/dev/null || fail "unknown case '$case_name'"
"case_$case_name"
