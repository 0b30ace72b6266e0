#!/usr/bin/env bash
# The README's second command: install what is missing, build, run the whole test suite.
# Tests on the real Ouster samples find them via $LVO_DATA_DIR or ../shared/data (skipped if absent).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
ctest --test-dir build --output-on-failure -j2 "$@"
