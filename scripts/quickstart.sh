#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine and runs otvec's main job on a bundled sample:
# installs the dependencies, builds (Release), and vectorizes samples/la02_church.png into
# la02_church.svg (and a PNG preview) in the current folder.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bash "$here/scripts/setup.sh"
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$here/build" -j2
"$here/build/otvec" "$here/samples/la02_church.png" -o la02_church.svg -o la02_church.preview.png --background '#ffffff'
echo "wrote $(pwd)/la02_church.svg and la02_church.preview.png"
