#!/usr/bin/env bash
# Every planner end to end on the quick scene: the same seed flies the same
# trajectory byte for byte, with two integration threads and with one; no
# audited collisions, an honest termination, and the planner's own figures in
# metrics.json.
# Usage: planner_run_test.sh PLANNER BIN SRC [MIN_COVERAGE]
set -uo pipefail
planner=$1
bin=$2
src=$3
min_coverage=${4:-0}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

config="$src/configs/quick_$planner.yaml"
[ -f "$config" ] || fail "no config $config"
# Run to the planner's own done rule (no explored-fraction stop), as the demo
# does, so the surface part has time to act; 900 s simulated bounds the run.
# Run b integrates on one thread instead of the default two: the same seed
# must fly the same trajectory with any number of threads.
for r in a b; do
  threads=2
  [ "$r" = b ] && threads=1
  "$bin" run "$config" --seed 2 --out "$work/$r" --no-progress --set surface.threads=$threads \
    --set run.stop_explored_fraction=1.0 --set run.max_time_s=900 > "$work/$r.log" 2>&1 \
    || { cat "$work/$r.log"; fail "run $r exited non-zero"; }
done
cmp "$work/a/trajectory.csv" "$work/b/trajectory.csv" \
  || fail "same seed, different trajectory with 2 and 1 integration threads"
python3 - "$work/a/metrics.json" "$planner" "$min_coverage" <<'PY' || exit 1
import json, sys
m, planner, min_coverage = json.load(open(sys.argv[1])), sys.argv[2], float(sys.argv[3])
if m["collisions"] != 0: sys.exit(f"FAIL: {m['collisions']} audited collisions")
if m["terminated_by"] not in ("explored_fraction", "planner_done"):
    sys.exit(f"FAIL: terminated by {m['terminated_by']}: {m['termination_message']}")
if m["planner"] != planner: sys.exit(f"FAIL: planner {m['planner']}")
stats = m["planner_statistics"]
if planner in ("sbe", "online_insp"):
    if stats.get("replan_latency_count", 0) < 1: sys.exit(f"FAIL: no replans recorded: {stats}")
    for key in ("replan_latency_median_s", "replan_latency_p95_s"):
        if key not in stats: sys.exit(f"FAIL: planner_statistics lacks {key}")
    modules = {"goal", "frontier_cover", "tsp", "shortening"}
    if planner == "sbe":
        modules |= {"sector_order", "surface_analysis", "clustering_sampling", "gtsp"}
        if stats.get("surface_part_active") != 1: sys.exit("FAIL: surface part inactive")
    missing = {f"planner.{k}" for k in modules} - set(m["cpu_time_s"])
    if missing: sys.exit(f"FAIL: cpu_time_s lacks {sorted(missing)}")
elif "plan_latency_count" not in stats:
    sys.exit(f"FAIL: planner_statistics lacks plan_latency_count: {stats}")
# What the planner draws for the report: SBE its sectors, the others nothing.
overlays = json.load(open(sys.argv[1].replace("metrics.json", "planner_overlays.json")))
sectors = overlays["boxes_W"].get("sectors", [])
if planner == "sbe" and stats.get("sectors") != len(sectors):
    sys.exit(f"FAIL: {len(sectors)} sectors drawn, {stats.get('sectors')} planned")
if planner != "sbe" and sectors: sys.exit(f"FAIL: {planner} drew {len(sectors)} sectors")
if m["surface_coverage"] < min_coverage:
    sys.exit(f"FAIL: surface coverage {m['surface_coverage']:.3f} < {min_coverage}")
print(f"{planner}: {m['completion_time_s']:.0f} s simulated, {m['path_length_m']:.1f} m, "
      f"coverage {100*m['surface_coverage']:.1f} %, confidence {m['avg_confidence']:.2f}, "
      f"wall {m['wall_time_s']:.1f} s, terminated by {m['terminated_by']}")
PY
echo "PASS: $planner"
