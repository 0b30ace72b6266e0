#!/usr/bin/env bash
# The README's benchmark table (issue 7): `lvo bench` for every shipped config on every
# benchmark input, one thread (OpenCV pool at 1 thread), scans preloaded, Release build.
#   bench/bench_table.sh [BUILD_DIR]  > table.md        (BUILD_DIR defaults to build/)
# Inputs (Ouster SDK samples from $LVO_DATA_DIR/ouster-sdk or ../shared/data/ouster-sdk):
#   sim urban walk  `lvo sim --scene urban --trajectory walk --scans 200` (OS1-128, exact ground
#                   truth; generated once into $LVO_BENCH_SIM_DIR, else a temp folder), if the
#                   build has `lvo sim`
#   OS-1-128 real   the 3-scan sample, RNG15_RFL8_NIR8 (no intensity), 20 passes
#   OS-2-128 yaw    the one real OS-2-128 scan (has intensity) as a 50-scan sequence rotated
#                   8 columns per scan (exact yaw: the step error column is against it)
# Then a second table: --threads 1 vs --threads 2 on the sim walk (the pipelined runner).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
lvo=$build/bin/lvo
data=${LVO_DATA_DIR:-../shared/data}/ouster-sdk/pcaps
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
configs=(configs/{orb,klt,brisk}_{intensity,ambient,range}.yaml configs/combined.yaml configs/klt_ambient_p2plane.yaml
         configs/default.yaml)
# default.yaml without its fixed-lag smoothing (every pose final when its scan is solved) and
# with the smoothing's second solve instead of the solver's deskew response
causal=$work/default-smoothing.yaml again=$work/default+solve-again.yaml
sed -E 's/^  fixed_lag_smoothing: true/  fixed_lag_smoothing: false/; /^  smoothing_solve_again:/d' configs/default.yaml > "$causal"
sed -E 's/^  smoothing_solve_again: false/  smoothing_solve_again: true/' configs/default.yaml > "$again"
grep -q 'fixed_lag_smoothing: false' "$causal" && configs+=("$causal")
grep -q 'smoothing_solve_again: true' "$again" && configs+=("$again")

inputs=()  # "label|bench arguments"
if "$lvo" help 2>/dev/null | grep -q '^  sim '; then
  sim=${LVO_BENCH_SIM_DIR:-$work/sim}
  [ -f "$sim/scan.pcap" ] || "$lvo" sim --scene urban --trajectory walk --scans 200 -o "$sim" --log-level error > /dev/null
  inputs+=("sim urban walk, 200 scans|-i $sim/scan.pcap --gt $sim/gt.kitti")
fi
inputs+=("OS-1-128 real, 3 scans x 20|-i $data/OS-1-128_v2.3.0_1024x10_lb_n3.pcap -m $data/OS-1-128_v2.3.0_1024x10.json --repeat 20")
inputs+=("OS-2-128 real scan, 8 px/scan yaw x 50|-i $data/OS-2-128-U1_v2.3.0_1024x10.pcap --synthetic-yaw 8 --synthetic-scans 50")

row() {  # json label config
  python3 - "$@" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); s = j["stages"]; e = j.get("step_errors")
err = "%.3f / %.3f" % (e["rotation_deg_median"], e["translation_m_median"]) if e else ""
rest = s["lift"]["median_ms"] + s["reject"]["median_ms"] + s["solve"]["median_ms"]
print("| %s | %s | %.2f / %.2f | %.0f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.0f | %s |" % (
    sys.argv[3], sys.argv[2], j["total_ms_median"], j["total_ms_p95"], j["scans_per_s"], j["decode_ms_median"],
    s["project"]["median_ms"], s["detect"]["median_ms"], s["match"]["median_ms"], rest, j["cpu_ms_per_scan"],
    j["peak_rss_mb"], err))
PY
}

rows=()
machine=""
for entry in "${inputs[@]}"; do
  label=${entry%%|*}
  read -r -a args <<< "${entry#*|}"
  for cfg in "${configs[@]}"; do
    name=$(basename "$cfg" .yaml)
    out=$work/$name.json
    if ! log=$("$lvo" bench -c "$cfg" "${args[@]}" -o "$out" --log-level error 2>&1); then
      if grep -q "has none" <<< "$log"; then why="n/a: the recording lacks this channel"; else why="failed"; fi
      rows+=("| $name | $label | $why | | | | | | | | | |")
      continue
    fi
    [ -n "$machine" ] || machine=$(python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print('%s; load average %.2f at the start' % (j['machine'], j['loadavg_start']))" "$out")
    rows+=("$(row "$out" "$label" "$name")")
  done
done
echo "Machine: $machine; $(date -u +%Y-%m-%d). Release build, one thread (OpenCV pool 1), scans preloaded."
echo
echo "| config | input | total ms median / p95 | scans/s | decode ms | project | detect | match | lift+reject+solve | CPU ms/scan | peak RSS MB | step error deg / m (median) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"

# --threads 2 (decode, projection and detection of scan k+1 overlap the rest of scan k).
if [ -n "${sim:-}" ]; then
  echo
  echo "| config (sim urban walk) | scans/s, --threads 1 | scans/s, --threads 2 | ratio |"
  echo "|---|---|---|---|"
  for name in orb_intensity klt_intensity klt_ambient default; do
    s1=$("$lvo" bench -c "configs/$name.yaml" -i "$sim/scan.pcap" --threads 1 -o "$work/t1.json" --log-level error > /dev/null &&
         python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['scans_per_s'])" "$work/t1.json")
    s2=$("$lvo" bench -c "configs/$name.yaml" -i "$sim/scan.pcap" --threads 2 -o "$work/t2.json" --log-level error > /dev/null &&
         python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['scans_per_s'])" "$work/t2.json")
    python3 -c "import sys; a, b = float(sys.argv[2]), float(sys.argv[3]); print('| %s | %.0f | %.0f | %.2fx |' % (sys.argv[1], a, b, b / a))" "$name" "$s1" "$s2"
  done
fi
