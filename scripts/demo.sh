#!/usr/bin/env bash
# Installs what is missing, builds in Release and runs the main example.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
build="${WETDEM_BUILD_DIR:-build}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)" --target drum
out="$(pwd)/demo-output"
"$build/examples/drum" --out "$out" "$@"
echo
echo "demo output in $out: open drum.pvd in ParaView; torque.csv holds the drive torque and power."
