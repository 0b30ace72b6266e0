#!/usr/bin/env bash
# Configures and builds lidarvo into build/ (Release, 2 parallel jobs): build/bin/lvo and
# build/lib/lvo/plugins/. Extra arguments go to the CMake configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" > build-configure.log || { cat build-configure.log; exit 1; }
cmake --build build -j2
