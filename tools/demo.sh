#!/usr/bin/env bash
# The README's first command: install what is missing, build, and run the default pipeline on
# the real 3-scan OS-1-128 recording from the Ouster SDK samples (../shared/data or $LVO_DATA_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
exec build/bin/lvo demo "$@"
