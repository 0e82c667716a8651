#!/usr/bin/env bash
# Installs what is missing, builds granula (Release) and runs the default case.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/granula run cases/spray_drying_quick.toml -o runs/spray_drying_quick
echo "granule: runs/spray_drying_quick/cross_section.png and granule.json; open particles.pvd"
echo "and fluid.pvd there in ParaView. The paper's base case (12 to 18 minutes on 2 idle cores, docs/BENCHMARKS.md):"
echo "  ./build/granula run cases/spray_drying.toml"
