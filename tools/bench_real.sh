#!/usr/bin/env bash
# Markdown table of every shipped config on the real 3-scan OS-1-128 sample: per-step error
# against the reference poses and milliseconds per scan (after decode). Usage: tools/bench_real.sh
# (needs build/ and the Ouster samples in $LVO_DATA_DIR or ../shared/data).
set -euo pipefail
cd "$(dirname "$0")/.."
lvo=build/bin/lvo
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| config | step 1 error (m / deg) | step 2 error (m / deg) | ms per scan |"
echo "|---|---|---|---|"
for cfg in configs/default.yaml configs/{orb,brisk,klt}_{intensity,ambient,range}.yaml; do
  name=$(basename "$cfg" .yaml)
  if ! out=$("$lvo" demo -c "$cfg" -o "$work/$name" --log-level error 2>&1); then
    if grep -q "has none" <<< "$out"; then why="n/a: the recording lacks this channel"; else why="failed"; fi
    echo "| $name | $why | | |"
    continue
  fi
  s1=$(awk '$1 == "1" {printf "%.3f / %.3f", $4, $5}' <<< "$out")
  s2=$(awk '$1 == "2" {printf "%.3f / %.3f", $4, $5}' <<< "$out")
  ms=$(sed -n 's/^speed: \([0-9.]*\) ms.*/\1/p' <<< "$out")
  echo "| $name | $s1 | $s2 | $ms |"
done
