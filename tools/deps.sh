#!/usr/bin/env bash
# Installs the Debian 12 packages asmesh needs, if any is missing.
# Usage: tools/deps.sh            (as root, or with sudo available)
set -euo pipefail
pkgs=(build-essential cmake pkg-config libeigen3-dev libomp-dev libdraco-dev
      libcmocka-dev libgtest-dev libnanoflann-dev libcli11-dev nlohmann-json3-dev
      python3-matplotlib python3-numpy gfortran clang libcgal-dev
      libclang-rt-14-dev   # libFuzzer and the sanitizer runtimes (tools/run-fuzz.sh)
      valgrind)            # memcheck of the C API tests (tools/run-valgrind-tests.sh)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Rust: a rustup toolchain in ~/.cargo counts; otherwise Debian's cargo.
if ! command -v cargo >/dev/null 2>&1 && [ ! -x "$HOME/.cargo/bin/cargo" ]; then
  missing+=(cargo)
fi
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "asmesh: installing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
