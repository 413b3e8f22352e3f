#!/usr/bin/env bash
# Unpacks a private Julia 1.5.3 runtime (Debian 11 "bullseye" packages) for
# the Julia binding's tests, without installing Julia into the system.
#
# Usage: tools/julia-runtime.sh [PREFIX]
#   PREFIX defaults to $ASMESH_JULIA_RUNTIME, else tools/julia-runtime/
#   (git-ignored). On success prints one line:
#     asmesh: julia runtime ready: PREFIX/bin/julia-asmesh
#
# Debian 12 ships no Julia. The script downloads the bullseye .debs with
# apt-get under a private state, cache and source list (the system's apt
# state is not touched), unpacks each with `dpkg -x` into PREFIX and writes
# the wrapper PREFIX/bin/julia-asmesh, which puts PREFIX's library folders
# first on LD_LIBRARY_PATH: Julia 1.5 must load bullseye's libunwind 1.3.2
# (with Debian 12's libunwind 1.6 every exception thrown in compiled Julia
# code segfaults); it also preloads libgcc_s, so that C++ exceptions inside
# libraries called from Julia (libasmesh) unwind with libgcc's unwinder, not
# libunwind's (which aborts the process). Julia's private library folder links a few libraries to
# the system's; the Debian 12 packages that provide them are installed with
# apt-get if missing (the only change made to the system; needs root or sudo).
#
# Idempotent: if PREFIX already holds a working runtime, nothing is
# downloaded or unpacked. Environment:
#   ASMESH_JULIA_RUNTIME  default PREFIX
#   ASMESH_JULIA_MIRROR   Debian mirror to use (default: the machine's own,
#                         from /etc/apt/sources.list{,.d/*.list,.d/*.sources};
#                         archive.debian.org is tried if that one fails)
#   ASMESH_JULIA_CACHE    where the .debs are kept (default PREFIX/.apt);
#                         point it outside a work tree to reuse downloads
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
prefix="${1:-${ASMESH_JULIA_RUNTIME:-$here/tools/julia-runtime}}"
mkdir -p "$prefix"
prefix="$(cd "$prefix" && pwd)"
wrapper="$prefix/bin/julia-asmesh"
stamp="$prefix/.asmesh-julia-runtime"

# Bullseye packages unpacked into the prefix.
debs=(julia libjulia1 julia-common libllvm9 libgit2-1.1 libmbedtls12
      libmbedcrypto3 libmbedx509-0 libdsfmt-19937-1 libopenlibm3 libutf8proc2
      libffi7 libunwind8 libhttp-parser2.9)
# Debian 12 packages with the system libraries that the prefix links to
# (Julia's private folder: libcurl-gnutls, libgmp, libmpfr, libpcre2-8,
# libssh2) or that its libraries need (libLLVM-9: libz3, libedit, libtinfo;
# Julia's OpenBLAS: libgfortran). apt-get brings their own dependencies.
sys_pkgs=(libcurl3-gnutls libgmp10 libmpfr6 libpcre2-8-0 libssh2-1 libz3-4
          libedit2 libtinfo6 zlib1g liblzma5 libgfortran5 libstdc++6 libgcc-s1)

log() { echo "julia-runtime: $*" >&2; }
die() { echo "julia-runtime: error: $*" >&2; exit 1; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

ensure_system_packages() {
  local missing=() p
  for p in "${sys_pkgs[@]}"; do
    [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" = "install ok installed" ] ||
      missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  log "installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  as_root apt-get update -qq
  as_root apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

runtime_works() {
  [ -f "$stamp" ] && [ -x "$wrapper" ] &&
    [ "$("$wrapper" --startup-file=no -e 'try; error("x"); catch; end; print(VERSION)' 2>/dev/null)" = "1.5.3" ]
}

# ------------------------------------------------------------- fast path ---
ensure_system_packages
if runtime_works; then
  echo "asmesh: julia runtime ready: $wrapper"
  exit 0
fi

[ "$(dpkg --print-architecture)" = amd64 ] ||
  die "only amd64 is supported (this is $(dpkg --print-architecture))"

# ------------------------------------------------------------ the mirror ---
# First URI of a "deb" entry for the system's own release (not -security or
# -updates), from one-line .list files and deb822 .sources files.
system_mirror() {
  local codename f
  codename="$(. /etc/os-release 2>/dev/null && echo "${VERSION_CODENAME:-}")"
  [ -n "$codename" ] || codename=bookworm
  {
    for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
      [ -f "$f" ] || continue
      # deb [opts] URI SUITE COMPONENTS...
      sed -e 's/#.*//' -e 's/\[[^]]*\]//' "$f" |
        awk -v c="$codename" '$1 == "deb" && $3 == c { print $2 }'
    done
    for f in /etc/apt/sources.list.d/*.sources; do
      [ -f "$f" ] || continue
      # Stanzas separated by blank lines; Types, URIs and Suites fields.
      sed -e '/^[[:space:]]*#/d' -e 's/#.*//' "$f" | awk -v c="$codename" '
        function flush() {
          if (types ~ /(^| )deb( |$)/ && (" " suites " ") ~ (" " c " ") && enabled != "no")
            { n = split(uris, u, " "); for (i = 1; i <= n; i++) print u[i] }
          types = ""; uris = ""; suites = ""; enabled = ""
        }
        /^[ \t]*$/ { flush(); next }
        /^[ \t]/ { next }   # continuation lines (e.g. an inline Signed-By key)
        { line = $0; key = line; sub(/:.*/, "", key); val = line; sub(/^[^:]*:[ \t]*/, "", val)
          key = tolower(key)
          if (key == "types") types = val; else if (key == "uris") uris = val;
          else if (key == "suites") suites = val; else if (key == "enabled") enabled = tolower(val) }
        END { flush() }'
    done
  } | grep -E '^(https?|ftp)://' | head -n1
}

mirrors=()
if [ -n "${ASMESH_JULIA_MIRROR:-}" ]; then
  mirrors+=("$ASMESH_JULIA_MIRROR")
else
  m="$(system_mirror || true)"
  [ -n "$m" ] && mirrors+=("$m")
  [ "$m" = "http://deb.debian.org/debian" ] || mirrors+=("http://deb.debian.org/debian")
fi
mirrors+=("http://archive.debian.org/debian")

keyring=/usr/share/keyrings/debian-archive-keyring.gpg
[ -f "$keyring" ] || die "$keyring is missing (package debian-archive-keyring)"

# ------------------------------------------------------------ download ---
apt_dir="${ASMESH_JULIA_CACHE:-$prefix/.apt}"
apt_opts=(-o "Dir::State=$apt_dir/state"
          -o "Dir::State::status=$apt_dir/state/status"
          -o "Dir::Cache=$apt_dir/cache"
          -o "Dir::Etc::SourceList=$apt_dir/etc/sources.list"
          -o "Dir::Etc::SourceParts=/dev/null"
          -o "Dir::Etc::Preferences=/dev/null"
          -o "Dir::Etc::PreferencesParts=$apt_dir/etc/preferences.d"
          -o "APT::Architecture=amd64"
          -o "APT::Sandbox::User=root"
          -o "Acquire::Languages=none"
          -o "Acquire::Check-Valid-Until=false")

# The newest downloaded file of package $1 (normally the only one), or "".
deb_file() { { ls -1 "$apt_dir/debs/${1}_"*.deb 2>/dev/null || true; } | sort -V | tail -n1; }

download_debs() {
  local p f m ok=""
  for p in "${debs[@]}"; do
    f="$(deb_file "$p")"
    if [ -z "$f" ] || ! dpkg-deb --info "$f" >/dev/null 2>&1; then ok=missing; break; fi
  done
  if [ -z "$ok" ]; then
    log "using the packages already downloaded to $apt_dir/debs"
    return 0
  fi
  mkdir -p "$apt_dir/state/lists/partial" "$apt_dir/cache/archives/partial" \
           "$apt_dir/etc/preferences.d" "$apt_dir/debs"
  : > "$apt_dir/state/status"   # empty dpkg status: the system's is not consulted
  ok=""
  for m in "${mirrors[@]}"; do
    echo "deb [signed-by=$keyring] $m bullseye main" > "$apt_dir/etc/sources.list"
    log "fetching the bullseye package lists from $m"
    if apt-get "${apt_opts[@]}" -qq update >"$apt_dir/update.log" 2>&1 &&
       apt-cache "${apt_opts[@]}" show julia 2>/dev/null | grep '^Version: 1\.5\.3' >/dev/null; then
      ok=1
      break
    fi
    log "no bullseye julia 1.5.3 at $m (see $apt_dir/update.log)"
  done
  [ -n "$ok" ] || die "could not read bullseye's package lists from any of: ${mirrors[*]}"
  log "downloading ${#debs[@]} packages"
  rm -f "$apt_dir"/debs/*.deb
  ( cd "$apt_dir/debs" && apt-get "${apt_opts[@]}" -qq download "${debs[@]}" ) \
    >"$apt_dir/download.log" 2>&1 ||
    { cat "$apt_dir/download.log" >&2; die "apt-get download failed"; }
  # The package lists (17 MB) are not needed any more.
  rm -rf "$apt_dir/state/lists" "$apt_dir/cache"
}

start=$(date +%s)
download_debs

# ------------------------------------------------------------- unpack ---
# Unpack into a fresh staging folder and swap it in, so that an interrupted
# run never leaves a half-filled prefix that looks complete.
stage="$prefix/.stage"
rm -rf "$stage"
mkdir -p "$stage"
for p in "${debs[@]}"; do
  f="$(deb_file "$p")"
  [ -n "$f" ] || die "package $p was not downloaded"
  dpkg -x "$f" "$stage"
done
rm -rf "$prefix/usr" "$prefix/lib" "$prefix/etc" "$prefix/bin"
for d in "$stage"/*; do mv "$d" "$prefix/"; done
rmdir "$stage"

# Absolute links that name one of the unpacked files are pointed into the
# prefix; relative links that dangle in the prefix (Julia's private folder
# lib/x86_64-linux-gnu/julia links ../libgmp.so.10 and others, which Debian 11
# installs beside it) are pointed at the same file of the system.
libdirs="$prefix/usr/lib/x86_64-linux-gnu:$prefix/lib/x86_64-linux-gnu:$prefix/usr/lib/x86_64-linux-gnu/julia"
dangling=()
while IFS= read -r l; do
  t="$(readlink "$l")"
  case "$t" in
    /*) sys_target="$t" ;;
    *)  sys_target="$(realpath -m "$(dirname "${l#"$prefix"}")/$t")" ;;
  esac
  if [ -e "$prefix$sys_target" ]; then
    ln -sfn "$prefix$sys_target" "$l"
  elif [ -e "$sys_target" ]; then
    ln -sfn "$sys_target" "$l"
  else
    dangling+=("${l#"$prefix"/} -> $sys_target")
  fi
done < <(find "$prefix/usr" -xtype l 2>/dev/null)
if [ ${#dangling[@]} -gt 0 ]; then
  log "links to files that neither the prefix nor the system has:"
  printf '  %s\n' "${dangling[@]}" >&2
  die "install the Debian 12 packages providing them"
fi

# ------------------------------------------------------------- wrapper ---
mkdir -p "$prefix/bin"
cat > "$wrapper" <<EOF
#!/bin/sh
# Julia 1.5.3 from Debian 11, unpacked by tools/julia-runtime.sh.
# - The prefix's library folders come first, so that bullseye's libunwind
#   1.3.2 (not Debian 12's 1.6, with which every exception thrown in compiled
#   Julia code segfaults) and the other bullseye libraries are loaded.
# - libgcc_s is preloaded: Debian's libunwind also exports the C++ unwinder
#   entry points (_Unwind_RaiseException, ...), and libjulia loads it before
#   libgcc_s, so without this a C++ exception thrown and caught inside a
#   library called with ccall (libasmesh maps its internal exceptions to
#   status codes that way) would abort the process.
prefix="\$(cd "\$(dirname "\$(readlink -f "\$0")")/.." && pwd)"
LD_LIBRARY_PATH="\$prefix/usr/lib/x86_64-linux-gnu:\$prefix/lib/x86_64-linux-gnu:\$prefix/usr/lib/x86_64-linux-gnu/julia\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
LD_PRELOAD="libgcc_s.so.1\${LD_PRELOAD:+ \$LD_PRELOAD}"
export LD_LIBRARY_PATH LD_PRELOAD
# No registry and no network: keep Pkg from trying to reach one.
JULIA_PKG_OFFLINE="\${JULIA_PKG_OFFLINE:-true}"
export JULIA_PKG_OFFLINE
exec "\$prefix/usr/bin/julia" "\$@"
EOF
chmod +x "$wrapper"

# ---------------------------------------------------------------- check ---
# ldd of the binary, libjulia and Julia's private libraries must resolve, and
# an exception thrown in compiled code must not crash (the libunwind bug).
unresolved="$(LD_LIBRARY_PATH="$libdirs" ldd "$prefix/usr/bin/julia" \
  "$prefix"/usr/lib/x86_64-linux-gnu/libjulia.so.1* \
  "$prefix"/usr/lib/x86_64-linux-gnu/julia/*.so* 2>/dev/null | grep 'not found' | sort -u || true)"
[ -z "$unresolved" ] || { echo "$unresolved" >&2; die "unresolved libraries in the runtime"; }
unwind="$(LD_LIBRARY_PATH="$libdirs" ldd "$prefix/usr/lib/x86_64-linux-gnu/libjulia.so.1" | awk '/libunwind/ { print $3 }')"
case "$unwind" in
  "$prefix"/*) ;;
  *) die "libjulia would load libunwind from '$unwind', not from the prefix" ;;
esac
# In the wrapper, C++'s _Unwind_RaiseException must come from libgcc_s.
out="$("$wrapper" --startup-file=no -e '
  f(x) = x > 0 ? error("boom") : x
  r = try; f(1); catch e; e.msg; end
  using LinearAlgebra, Libdl, Test
  p = ccall(:dlsym, Ptr{Cvoid}, (Ptr{Cvoid}, Cstring), C_NULL, "_Unwind_RaiseException")
  info = zeros(UInt, 4)
  ccall(:dladdr, Cint, (Ptr{Cvoid}, Ptr{UInt}), p, info)
  print(VERSION, " ", r, " ", basename(unsafe_string(Ptr{UInt8}(info[1]))))' 2>&1)" ||
  { echo "$out" >&2; die "julia does not run"; }
[ "$out" = "1.5.3 boom libgcc_s.so.1" ] || { echo "$out" >&2; die "unexpected output from julia"; }

date -u +%Y-%m-%dT%H:%M:%SZ > "$stamp"
log "done in $(( $(date +%s) - start )) s"
echo "asmesh: julia runtime ready: $wrapper"
