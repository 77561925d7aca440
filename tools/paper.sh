#!/usr/bin/env bash
# README command 1: install what is missing, build (Release), then check and run the paper's
# scenario, its plots and its video. Outputs: runs/paper_square/ (tools/check-paper.sh lists them).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
BUILD=${BFSIM_BUILD_DIR:-build}
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DBFSIM_WERROR="${BFSIM_WERROR:-OFF}"
# bfsim hands `render` to bfsim-render (it alone links OpenGL): both programs are needed here.
cmake --build "$BUILD" -j"$(nproc)" --target bfsim bfsim-render
"./$BUILD/bfsim" check scenarios/paper_square.yaml
"./$BUILD/bfsim" run scenarios/paper_square.yaml --out runs/paper_square --plots --force
"./$BUILD/bfsim" render runs/paper_square
