#!/usr/bin/env bash
# The accuracy tables of issue 8 (docs/ACCURACY.md): one command regenerates all of them.
#   bench/accuracy_table.sh [BUILD_DIR]  > tables.md     (BUILD_DIR defaults to build/)
# The markdown goes to stdout and to $ACC_OUT; progress to stderr. Inputs are simulated once with
# `lvo sim` (exact ground truth) and cached in $ACC_WORK:
#   urban walk     --scene urban --trajectory walk --scans $ACC_WALK_SCANS (200)
#   urban loop     --scene urban --trajectory loop --scans $ACC_LOOP_SCANS (1240): the loop is one
#                  lap in the duration, 1240 scans = the 160.6 m block at 1.3 m/s (walking pace)
#   corridor loop  --scene corridor --trajectory loop --scans $ACC_CORRIDOR_SCANS (910): 117.8 m
#                  of corridors at 1.3 m/s
#   hallway walk   --scene hallway --trajectory walk --scans $ACC_HALLWAY_SCANS (400): 40 s from
#                  standing straight down the hallway (flat in geometry, textured), ~50 m
# Tables:
#   1 grid      `lvo compare` of every shipped config (configs/*.yaml that `lvo check` accepts) on the
#               walk, plus the seed's nine with runner.deskew switched on, and with deskew and
#               runner.fixed_lag_smoothing (temporary YAMLs)
#   2 ablation  the urban loop: end-point error and drift of klt_ambient with each capability added
#               alone and together (temporary YAMLs made from the shipped configs with sed), the
#               shipped klt_ambient_p2plane, combined (+ p2plane) and default
#   3 corridor  along-corridor (body x) error of geometry_only vs the feature pipelines on the ring
#   4 hallway   the same on the hallway, where geometry cannot observe the axis (issue 8 (c))
#   5 nosweep   the seed's nine on the same walk simulated with --no-sweep-motion (every column
#               fired from its scan's first pose: no motion distortion), for issue 8 (a)
# Environment: ACC_WORK (out/accuracy), ACC_OUT ($ACC_WORK/accuracy_tables.md), ACC_JOBS (2,
# `lvo compare -j`), ACC_SEED (1), ACC_WALK_SCANS, ACC_LOOP_SCANS, ACC_CORRIDOR_SCANS (a loop
# with fewer scans is the same lap walked faster), ACC_HALLWAY_SCANS (<= 540: the walk turns
# round 70 m in), ACC_SKIP=grid,ablation,corridor,hallway,nosweep (leave out),
# ACC_REUSE=1 (keep existing comparisons: only redo the tables).
# The simulations are cached by name only: delete $ACC_WORK/sim-* after `lvo sim` changes.
# Time on the 2-core machine (2026-12-13, under load from other work): 7.3 min with the
# simulations cached; simulating them costs ~12 CPU-minutes more (28 min wall at load 6-7).
# Quick check: ACC_WORK=/tmp/q ACC_WALK_SCANS=15 ACC_LOOP_SCANS=20 ACC_CORRIDOR_SCANS=20
# ACC_HALLWAY_SCANS=20 (35 s).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
lvo=$build/bin/lvo
work=${ACC_WORK:-out/accuracy}
out_md=${ACC_OUT:-$work/accuracy_tables.md}
jobs=${ACC_JOBS:-2}
seed=${ACC_SEED:-1}
walk_n=${ACC_WALK_SCANS:-200}
loop_n=${ACC_LOOP_SCANS:-1240}
corr_n=${ACC_CORRIDOR_SCANS:-910}
hall_n=${ACC_HALLWAY_SCANS:-400}
skip=${ACC_SKIP:-}
mkdir -p "$work"
start_s=$(date +%s) started=$(date -u '+%Y-%m-%d %H:%M UTC')
load_start=$(cut -d' ' -f1 /proc/loadavg)
commit=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- configs plugins framework tools || echo ' + uncommitted changes in configs/plugins/framework/tools')
log() { echo "[accuracy_table $(($(date +%s) - start_s)) s] $*" >&2; }

simulate() {  # scene trajectory scans [nosweep] -> prints the folder (cached; written to .tmp, then renamed)
  local dir=$work/sim-$1-$2-$3-s$seed${4:+-$4} flags=()
  [ "${4:-}" = nosweep ] && flags=(--no-sweep-motion)
  if [ ! -f "$dir/scan.pcap" ] || [ ! -f "$dir/gt.tum" ]; then
    log "simulating $1 $2, $3 scans ${flags[*]} -> $dir"
    rm -rf "$dir.tmp"
    "$lvo" sim --scene "$1" --trajectory "$2" --scans "$3" --seed "$seed" "${flags[@]}" -o "$dir.tmp" --log-level warn > /dev/null
    rm -rf "$dir" && mv "$dir.tmp" "$dir"
  fi
  echo "$dir"
}

# Shipped configs that validate; the others are listed as skipped.
shipped=() skipped=()
for cfg in configs/*.yaml; do
  if msg=$("$lvo" check "$cfg" 2>&1); then shipped+=("$cfg"); else skipped+=("$(basename "$cfg" .yaml): $(tail -1 <<< "$msg")"); fi
done

gen=$work/configs  # the temporary variants, rebuilt from the shipped configs on every run
rm -rf "$gen" && mkdir -p "$gen"
variant() {  # NAME SOURCE [deskew] [keyframes] [p2plane] [smoothing] [nosmoothing] [solveagain] [noanchoring]: SOURCE with those capabilities switched on (off)
  local name=$1 src=$2 f=$gen/$1.yaml
  shift 2
  cp "$src" "$f"
  grep -q '^runner:' "$f" || printf 'runner:\n' >> "$f"
  for cap in "$@"; do
    case $cap in
      deskew | keyframes)
        sed -i -E "/^  $cap:/d" "$f"
        sed -i "/^runner:/a\\  $cap: true" "$f" ;;
      p2plane) sed -i 's/plugin: umeyama/plugin: p2plane/' "$f" ;;
      smoothing)  # with the second solve (umeyama has no deskew response)
        sed -i -E "/^  (fixed_lag_smoothing|smoothing_solve_again):/d" "$f"
        sed -i "/^runner:/a\\  fixed_lag_smoothing: true" "$f" ;;
      nosmoothing) sed -i -E "s/^  fixed_lag_smoothing: true/  fixed_lag_smoothing: false/; /^  smoothing_solve_again:/d" "$f" ;;
      solveagain) sed -i -E "s/^  smoothing_solve_again: false/  smoothing_solve_again: true/" "$f" ;;
      noanchoring) sed -i -E "s/^  keyframe_anchoring: true/  keyframe_anchoring: false/" "$f" ;;
      *) echo "unknown capability $cap" >&2; exit 2 ;;
    esac
  done
  "$lvo" check "$f" > /dev/null
  echo "$f"
}

compare() {  # OUT_DIR SIM_DIR CONFIG...: lvo compare (ACC_REUSE=1: keep an existing OUT_DIR/comparison.csv)
  local out=$1 sim=$2
  shift 2
  if [ -n "${ACC_REUSE:-}" ] && [ -f "$out/comparison.csv" ]; then log "reusing $out"; return; fi
  log "lvo compare: $# configs on $sim -> $out"
  rm -rf "$out" && mkdir -p "$out/configs"
  local used=() c  # run copies, so that the tables describe exactly what ran
  for c in "$@"; do cp "$c" "$out/configs/" && used+=("$out/configs/$(basename "$c")"); done
  "$lvo" compare -c "${used[@]}" -i "$sim/scan.pcap" --gt "$sim/gt.tum" -o "$out" -j "$jobs" --log-level error > /dev/null || true
  [ -f "$out/comparison.csv" ] || { echo "lvo compare wrote no $out/comparison.csv" >&2; exit 1; }
}

sections=()  # "kind|compare dir|sim dir"
if [[ $skip != *grid* ]]; then
  walk=$(simulate urban walk "$walk_n")
  grid=("${shipped[@]}")
  for cfg in configs/{orb,brisk,klt}_{intensity,ambient,range}.yaml; do
    [ -f "$cfg" ] && grid+=("$(variant "$(basename "$cfg" .yaml)+deskew" "$cfg" deskew)")
  done
  for cfg in configs/{orb,brisk,klt}_{intensity,ambient,range}.yaml; do
    [ -f "$cfg" ] && grid+=("$(variant "$(basename "$cfg" .yaml)+deskew+smoothing" "$cfg" deskew smoothing)")
  done
  grid+=("$(variant default-anchoring configs/default.yaml noanchoring)" "$(variant default-smoothing configs/default.yaml nosmoothing)" "$(variant default+solve-again configs/default.yaml solveagain)")
  compare "$work/grid" "$walk" "${grid[@]}"
  sections+=("grid|$work/grid|$walk")
fi
if [[ $skip != *ablation* ]]; then
  loop=$(simulate urban loop "$loop_n")
  base=configs/klt_ambient.yaml p2=configs/klt_ambient_p2plane.yaml
  # baseline, each capability alone, then combinations (names: source + what the script switched on)
  abl=("$base" "$(variant klt_ambient+deskew "$base" deskew)" "$(variant klt_ambient+keyframes "$base" keyframes)"
       "$(variant klt_ambient+p2plane "$base" p2plane)")
  [ -f "$p2" ] && abl+=("$p2")
  abl+=("$(variant klt_ambient+deskew+keyframes "$base" deskew keyframes)"
        "$(variant klt_ambient+deskew+keyframes+p2plane "$base" deskew keyframes p2plane)")
  [ -f configs/combined.yaml ] && abl+=(configs/combined.yaml "$(variant combined+p2plane configs/combined.yaml p2plane)")
  abl+=(configs/default.yaml "$(variant default-anchoring configs/default.yaml noanchoring)"
        "$(variant default-smoothing configs/default.yaml nosmoothing)" "$(variant default+solve-again configs/default.yaml solveagain)")
  compare "$work/ablation" "$loop" "${abl[@]}"
  sections+=("ablation|$work/ablation|$loop")
fi
degenerate_section() {  # table scene trajectory scans: geometry alone vs the feature pipelines
  local input configs=() c
  input=$(simulate "$2" "$3" "$4")
  for c in geometry_only klt_ambient klt_ambient_p2plane combined default; do [ -f "configs/$c.yaml" ] && configs+=("configs/$c.yaml"); done
  configs+=("$(variant default-anchoring configs/default.yaml noanchoring)" "$(variant default-smoothing configs/default.yaml nosmoothing)" "$(variant default+solve-again configs/default.yaml solveagain)")
  compare "$work/$1" "$input" "${configs[@]}"
  sections+=("$1|$work/$1|$input")
}
if [[ $skip != *corridor* ]]; then degenerate_section corridor corridor loop "$corr_n"; fi
if [[ $skip != *hallway* ]]; then degenerate_section hallway hallway walk "$hall_n"; fi
if [[ $skip != *nosweep* ]]; then
  still=$(simulate urban walk "$walk_n" nosweep)
  seed_nine=()
  for cfg in configs/{orb,brisk,klt}_{intensity,ambient,range}.yaml; do [ -f "$cfg" ] && seed_nine+=("$cfg"); done
  compare "$work/grid-nosweep" "$still" "${seed_nine[@]}"
  sections+=("nosweep|$work/grid-nosweep|$still")
fi

machine="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores; $(. /etc/os-release && echo "$PRETTY_NAME")"
btype=$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
header="Measured $started from commit $commit (at the start); \
${btype:-unknown} build; $machine; load average $load_start at the start, $(cut -d' ' -f1 /proc/loadavg) at the end; \
\`lvo compare -j $jobs\` (ms/scan = pipeline time with $jobs runs sharing the cores); $(($(date +%s) - start_s)) s in all.${ACC_REUSE:+ ACC_REUSE: tables from comparisons run earlier, the header is of this call.}"

python3 - "$header" "$(printf '%s\n' "${skipped[@]+"${skipped[@]}"}")" "${sections[@]}" > "$out_md" <<'PY'
import csv, math, os, re, sys

header, skipped = sys.argv[1], [s for s in sys.argv[2].split("\n") if s]
sections = [s.split("|") for s in sys.argv[3:]]

# --- poses (TUM) and the per-step error of docs/METRICS.md section 5, in pure Python ---
def qmat(x, y, z, w):
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
def read_tum(path):
    out = {}
    for line in open(path):
        f = line.split()
        if len(f) == 8 and not line.startswith("#"):
            v = list(map(float, f))
            out[round(v[0], 4)] = (qmat(*v[4:8]), v[1:4])
    return out
def mt(A, B): return [[sum(A[k][i] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]  # A^T B
def mtv(A, v): return [sum(A[k][i] * v[k] for k in range(3)) for i in range(3)]  # A^T v
def rel(a, b):  # a^-1 b
    return mt(a[0], b[0]), mtv(a[0], [b[1][i] - a[1][i] for i in range(3)])
def angle_deg(R): return math.degrees(math.acos(max(-1.0, min(1.0, (R[0][0] + R[1][1] + R[2][2] - 1) / 2))))
def norm(v): return math.sqrt(sum(c * c for c in v))

def run_stats(run_dir, gt):
    est = read_tum(os.path.join(run_dir, "trajectory.tum"))
    stamps = sorted(s for s in est if s in gt)
    if len(stamps) < 2: return None
    Q, P = [gt[s] for s in stamps], [est[s] for s in stamps]
    # both start at the first scan's frame (lvo run and lvo sim conventions): end point = last pose
    end_t = norm([P[-1][1][i] - Q[-1][1][i] for i in range(3)])
    end_r = angle_deg(mt(P[-1][0], Q[-1][0]))
    path = sum(norm([Q[k + 1][1][i] - Q[k][1][i] for i in range(3)]) for k in range(len(Q) - 1))
    cum, max_abs = 0.0, 0.0
    for k in range(len(Q) - 1):
        dQ, dP = rel(Q[k], Q[k + 1]), rel(P[k], P[k + 1])
        ex = mtv(dQ[0], [dP[1][i] - dQ[1][i] for i in range(3)])[0]  # along the body x axis = walking direction
        cum += ex
        max_abs = max(max_abs, abs(cum))
    return dict(end_t=end_t, end_r=end_r, path=path, along=cum, along_max=max_abs, poses=len(Q))

def read_csv(d):
    rows = {r["config"]: r for r in csv.DictReader(open(os.path.join(d, "comparison.csv"))) if r["config"] != "best"}
    return rows
def num(r, k):
    try: return float(r[k])
    except (KeyError, ValueError, TypeError): return None
def fmt(v, d): return "n/a" if v is None or v != v else f"{v:.{d}f}"

def features(label):  # what the config switches on, read from the copy that ran
    text = open(os.path.join(cdir, "configs", label + ".yaml")).read()
    fr = re.findall(r"plugin:\s*(\w+)", text)
    solver = "p2plane" if "p2plane" in fr else "umeyama"
    runner = text[text.find("\nrunner:"):] if "\nrunner:" in text else ""
    on = [k.replace("fixed_lag_", "").replace("keyframe_", "") for k in ("deskew", "keyframes", "keyframe_anchoring", "fixed_lag_smoothing")
          if re.search(rf"^\s+{k}:\s*true", runner, re.M)]
    if "smoothing" in on and re.search(r"^\s+smoothing_solve_again:\s*false", runner, re.M):
        on[on.index("smoothing")] = "smoothing (response)"
    p = re.search(r"pose:\s*\n(?:\s+.*\n)*?\s+params:\s*(\{[^}]*\})", text)
    extra = f" {p.group(1)}" if p and solver == "p2plane" else ""
    return ", ".join([solver + extra] + on)

def failed(r): return r["status"] != "ok"
out = [header, ""]
if skipped: out += ["Skipped (`lvo check` refused them): " + "; ".join(skipped), ""]

for kind, cdir, sim in sections:
    rows = read_csv(cdir)
    gt = read_tum(os.path.join(sim, "gt.tum"))
    simname = os.path.basename(sim)
    if kind in ("grid", "nosweep"):
        out += [f"### Grid: every shipped config on the urban walk ({simname})" if kind == "grid" else
                f"### The seed's nine on the urban walk without motion distortion ({simname})", "",
                ("Per-step error E_i (docs/METRICS.md §5): population std of x [m] and of roll/pitch/yaw [deg], RMSE of |t| and of the angle; drift over 10..80 m; ATE after SE(3) alignment. Issue target (seed Table 4.1): x std <= 0.056 m, rotation std <= 0.024 deg. `+deskew` rows: the shipped YAML with `runner.deskew: true` added; `+deskew+smoothing` also `runner.fixed_lag_smoothing: true` (still feature-only: umeyama on the features, the poses one scan late)." if kind == "grid" else
                 "The same walk simulated with `lvo sim --no-sweep-motion`: every column fired from its scan's first pose, so the scans are not bent by the motion during the sweep (as a sensor that scans instantly would see it; unrealistic for a hand-held lidar). Columns as in the grid."), "",
                "| config | solver, runner | x std [m] | roll std [deg] | pitch std [deg] | yaw std [deg] | step RMSE t [m] | step RMSE r [deg] | drift [%] | drift [deg/m] | ATE [m] | fallbacks | ms/scan |",
                "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for label in sorted(rows, key=lambda l: ("+" in l, l)):
            r = rows[label]
            if failed(r):
                out.append(f"| {label} | {features(label)} | failed: {r['status'][:80]} |" + " |" * 10); continue
            out.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                label, features(label), fmt(num(r, "step_x_std_m"), 4), fmt(num(r, "step_roll_std_deg"), 3),
                fmt(num(r, "step_pitch_std_deg"), 3), fmt(num(r, "step_yaw_std_deg"), 3), fmt(num(r, "step_t_rmse_m"), 4),
                fmt(num(r, "step_r_rmse_deg"), 3), fmt(num(r, "drift_t_pct"), 2), fmt(num(r, "drift_r_deg_per_m"), 4),
                fmt(num(r, "ate_rmse_m"), 3), fmt(num(r, "fallbacks"), 0), fmt(num(r, "ms_per_scan"), 1)))
    elif kind == "ablation":
        order = list(rows)  # the order of the -c list
        out += [f"### Ablation: loop around the block ({simname})", "",
                "End point = last estimated pose against the last GT pose, both in the first scan's frame (no alignment; the loop ends where it began). Step yaw mean = the mean of E_i's yaw (a bias here accumulates over the lap). Variants other than the shipped configs are the shipped YAML with the switches in their name added by the script.", "",
                "| config | solver, runner | end-point error [m] | [% of path] | end-point error [deg] | drift [%] | drift [deg/m] | ATE [m] | step RMSE t [m] / r [deg] | step yaw mean [deg] | fallbacks | ms/scan |",
                "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for label in order:
            r = rows[label]
            s = None if failed(r) else run_stats(os.path.join(cdir, label), gt)
            if s is None:
                out.append(f"| {label} | {features(label)} | failed: {r['status'][:80]} |" + " |" * 9); continue
            out.append("| %s | %s | %.3f | %.2f | %.3f | %s | %s | %s | %s / %s | %s | %s | %s |" % (
                label, features(label), s["end_t"], 100 * s["end_t"] / s["path"], s["end_r"], fmt(num(r, "drift_t_pct"), 2),
                fmt(num(r, "drift_r_deg_per_m"), 4), fmt(num(r, "ate_rmse_m"), 3), fmt(num(r, "step_t_rmse_m"), 4),
                fmt(num(r, "step_r_rmse_deg"), 3), fmt(num(r, "step_yaw_mean_deg"), 4), fmt(num(r, "fallbacks"), 0),
                fmt(num(r, "ms_per_scan"), 1)))
        if rows: out += ["", f"GT path {s['path']:.1f} m, {s['poses']} poses." if s else ""]
    else:
        title = (f"### Degenerate geometry: the corridor loop ({simname})" if kind == "corridor" else
                 f"### Degenerate geometry: the hallway walk ({simname})")
        what = ("" if kind == "corridor" else
                " The hallway is a straight corridor of constant cross-section (flat walls, floor and ceiling; doors, posters, paint and lamps only in the texture; end walls beyond the maximum range): geometry cannot observe the motion along it.")
        out += [title, "",
                "Along-corridor error = sum over the steps of E_i's x component (the body x axis is the walking direction): how far the estimate slid along the corridor in total (negative: it moved less than the sensor); max |running sum| = the worst point of the run." + what, "",
                "| config | solver, runner | along-corridor error [m] | [% of path] | max abs running [m] | per-step x std [m] | end-point error [m] | ATE [m] | drift [%] | fallbacks | ms/scan |",
                "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for label in rows:
            r = rows[label]
            s = None if failed(r) else run_stats(os.path.join(cdir, label), gt)
            if s is None:
                out.append(f"| {label} | {features(label)} | failed: {r['status'][:80]} |" + " |" * 8); continue
            out.append("| %s | %s | %+.3f | %+.2f | %.3f | %s | %.3f | %s | %s | %s | %s |" % (
                label, features(label), s["along"], 100 * s["along"] / s["path"], s["along_max"], fmt(num(r, "step_x_std_m"), 4),
                s["end_t"], fmt(num(r, "ate_rmse_m"), 3), fmt(num(r, "drift_t_pct"), 2), fmt(num(r, "fallbacks"), 0),
                fmt(num(r, "ms_per_scan"), 1)))
        if rows and s: out += ["", f"GT path {s['path']:.1f} m, {s['poses']} poses."]
    out.append("")
print("\n".join(out))
PY
cat "$out_md"
log "done: $out_md"
