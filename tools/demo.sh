#!/usr/bin/env bash
# The README's first command: install what is missing, build, and run `lvo demo`: simulate (once,
# cached in out/demo) an urban walk recorded as a real Ouster pcap with exact ground truth, run
# configs/default.yaml on it, evaluate it and print the headline errors and speed.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/build.sh
exec build/bin/lvo demo "$@"
