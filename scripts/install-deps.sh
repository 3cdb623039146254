#!/usr/bin/env bash
# Installs the Debian 12 packages MFVerify builds with. Idempotent; uses sudo when not root.
#   scripts/install-deps.sh [PACKAGE...]   also the packages named (scripts/sanitize.sh: clang)
set -euo pipefail
packages=(
  build-essential cmake
  libeigen3-dev libboost-dev libboost-test-dev libgsl-dev libcgal-dev libfmt-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libmpfr-dev libgmp-dev libbenchmark-dev gnuplot-nox libsqlite3-dev
  libpugixml-dev zlib1g-dev libhdf5-dev pkg-config python3-meshio python3-h5py libopenmpi-dev openmpi-bin
  python3 python3-yaml python3-dev python3-numpy python3-pytest pybind11-dev
  "$@"
)
missing=()
for p in "${packages[@]}"; do
  # (Captured, not piped into grep -q: with pipefail a writer killed by SIGPIPE fails the test.)
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ $status == *"install ok installed"* ]] || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
