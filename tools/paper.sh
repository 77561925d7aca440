#!/usr/bin/env bash
# README command 1: install what is missing, build (Release), run the main job on the paper's
# scenario and show where its outputs are.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target bfsim
./build/bfsim check scenarios/paper_square.yaml
