#!/usr/bin/env bash
# README command 1: install what is missing, build (Release), then check and run the paper's
# scenario. Outputs: runs/paper_square/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target bfsim
./build/bfsim check scenarios/paper_square.yaml
./build/bfsim run scenarios/paper_square.yaml --out runs/paper_square --plots --force
./build/bfsim render runs/paper_square
