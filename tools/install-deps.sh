#!/usr/bin/env bash
# Installs, with apt-get, whatever bfsim needs that this Debian 12 machine lacks.
# Idempotent: packages already present are not touched; nothing is downloaded otherwise.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libbullet-dev            # Bullet 3.24, incl. the double-precision (bullet-float64) build
  libfcl-dev libccd-dev liboctomap-dev   # FCL 0.7 and what its CMake config requires
  libeigen3-dev libspectra-dev
  libsuitesparse-dev       # CHOLMOD: lambda_min of large teams (formation.cpp)
  libassimp-dev            # robot meshes (OBJ, STL)
  libyaml-cpp-dev libyaml-dev libcli11-dev nlohmann-json3-dev
  libzstd-dev              # zstd-compressed MCAP chunks (bfsim export)
  libprotobuf-dev          # bfsim export --encoding protobuf (descriptors built in code; no protoc)
  nodejs                   # test-only: tests/mcap reads exports back with @mcap/core, protobufjs (npm below)
  catch2                   # Catch2 v2.13
  libosmesa6-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri   # off-screen GL (llvmpipe)
  libstb-dev fonts-dejavu-core   # text in frames
  ffmpeg                   # MP4 encoding (the ffmpeg program) and ffprobe
  python3 python3-matplotlib python3-numpy   # plots (run with /usr/bin/python3)
  pybind11-dev python3-dev python3-pytest   # the Python package bfsim and its tests
  python3-venv python3-pip python3-setuptools python3-wheel   # `pip install .` (pyproject.toml), tested in a venv
  clang libclang-rt-14-dev   # fuzzing (libFuzzer) in CI
  slurm-wlm munge          # bfsim sweep --slurm: its end-to-end test starts a one-node cluster
  libjs-three              # bfsim view inlines its three.min.js (r111)
  chromium                 # the viewer's browser test (tests/web) and tools/viewer_fps.js
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Debian's nodejs comes without npm (a separate package); NodeSource's nodejs includes it.
if ! command -v npm >/dev/null 2>&1; then missing+=(npm); fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Test-only node modules, pinned by their committed package-lock.json (nothing else is fetched).
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -d "$ROOT/tests/mcap/node_modules/@mcap/core" ] || [ ! -d "$ROOT/tests/mcap/node_modules/protobufjs" ]; then
  (cd "$ROOT/tests/mcap" && npm ci --no-audit --no-fund --loglevel=error)
fi

# Test-time npm tools with no Debian package, pinned by the committed package-lock.json:
# playwright-core drives Debian's chromium; it must never download a browser of its own.
web="$ROOT/tests/web"
if [ ! -d "$web/node_modules/playwright-core" ]; then
  echo "install-deps: npm ci in $web"
  (cd "$web" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
fi
