#!/usr/bin/env bash
# Installs the Debian 12 packages dockbench builds, tests and plots with.
# Idempotent: does nothing when everything is present. Run as root.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libceres-dev libeigen3-dev libopencv-dev libopencv-contrib-dev libjpeg62-turbo-dev libpng-dev
  libavformat-dev libavcodec-dev libswscale-dev libavutil-dev
  libgeographiclib-dev libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libtbb-dev libbenchmark-dev libgtest-dev libgmock-dev gnuplot-nox
  clang libclang-rt-14-dev lld clang-format
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  python3-dask python3-distributed
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
