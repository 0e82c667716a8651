#!/usr/bin/env bash
# Installs what is missing, builds granula (Release) and runs the default case.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/granula run cases/cluster_collapse.toml -o runs/cluster_collapse
echo "open runs/cluster_collapse/particles.pvd in ParaView; history in runs/cluster_collapse/history.csv"
