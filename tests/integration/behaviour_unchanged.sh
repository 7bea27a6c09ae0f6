#!/usr/bin/env bash
# Runs every configs/quick_*.yaml with seed 1 on two builds and compares
# trajectory.csv byte for byte and metrics.json with its timing fields and
# the revision left out: what "no change of behaviour" means for a change that
# only moves code (docs/architecture.md records the last comparison).
#   tests/integration/behaviour_unchanged.sh BEFORE/bin/surfscout AFTER/bin/surfscout WORK
# Exit 0 when every pair matches, 1 naming the first that does not.
set -euo pipefail
before=$1 after=$2 work=$3
src=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$work"
strip() {
  python3 - "$1" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
for key in ("wall_time_s", "sim_to_wall_ratio", "cpu_time_s", "git_revision", "version"):
    m.pop(key, None)
# Latencies are wall-clock measurements, like cpu_time_s.
m["planner_statistics"] = {k: v for k, v in m.get("planner_statistics", {}).items()
                           if "latency" not in k}
print(json.dumps(m, indent=1, sort_keys=True))
PY
}
status=0
for config in "$src"/configs/quick_*.yaml; do
  name=$(basename "$config" .yaml)
  for side in before after; do
    bin=$before; [ "$side" = after ] && bin=$after
    dir=$work/$side/$name
    if [ ! -f "$dir/metrics.json" ]; then
      "$bin" run "$config" --seed 1 --out "$dir" --no-progress > "$work/$side.$name.log" 2>&1 \
        || [ $? -eq 1 ] || { echo "$side $name: run failed"; tail -5 "$work/$side.$name.log"; exit 1; }
    fi
  done
  if ! cmp -s "$work/before/$name/trajectory.csv" "$work/after/$name/trajectory.csv"; then
    echo "DIFFER $name: trajectory.csv"; status=1; continue
  fi
  if ! diff <(strip "$work/before/$name/metrics.json") <(strip "$work/after/$name/metrics.json") \
      > "$work/$name.metrics.diff"; then
    echo "DIFFER $name: metrics.json (see $work/$name.metrics.diff)"; status=1; continue
  fi
  echo "same   $name: trajectory.csv ($(wc -l < "$work/after/$name/trajectory.csv") lines), metrics.json"
done
exit $status
