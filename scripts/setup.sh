#!/usr/bin/env bash
# Installs every build and test dependency of otvec from Debian packages.
# Idempotent: prints nothing and installs nothing when all is already there.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libtbb-dev
  libopencv-dev libeigen3-dev libcairo2-dev libpng-dev libjpeg-dev
  libgtest-dev libcli11-dev nlohmann-json3-dev libbenchmark-dev
  libtinyxml2-dev librsvg2-dev poppler-utils potrace
  clang-14 libclang-rt-14-dev
  python3 python3-numpy python3-scipy
  python3-dev pybind11-dev python3-pytest python3-dask python3-distributed
  python3-ezdxf inkscape python3-cssselect python3-lxml python3-skimage
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "otvec setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
