#!/usr/bin/env bash
# One full exploration run checked against the acceptance rule: the stop rule
# reached, no audited collision, and optionally a surface coverage and an
# average confidence. Slow (minutes to an hour): labelled `slow`, not in CI.
# Usage: acceptance_run.sh BIN CONFIG OUT_DIR [MIN_COVERAGE [MIN_CONFIDENCE]]
# OUT_DIR keeps the results (compare_planners.sh reads them). Exit 77 (skip)
# when the config names a mesh from ../shared/scenes that is absent.
set -uo pipefail
bin=$1
config=$2
out=$3
min_coverage=${4:-0}
min_confidence=${5:-0}
mesh=$(grep -E '^\s*mesh:' "$config" | head -1 | sed -E 's/.*mesh:\s*//')
if [[ "$mesh" != builtin:* ]]; then
  path="$(dirname "$config")/$mesh"
  [ -f "$path" ] || { echo "SKIP: scene mesh $path is absent"; exit 77; }
fi
rm -rf "$out"
mkdir -p "$(dirname "$out")"
"$bin" run "$config" --out "$out" --no-progress > "$out.log" 2>&1 \
  || { tail -20 "$out.log"; echo "FAIL: run exited non-zero"; exit 1; }
python3 - "$out/metrics.json" "$min_coverage" "$min_confidence" <<'PY'
import json, sys
m, min_coverage, min_confidence = json.load(open(sys.argv[1])), float(sys.argv[2]), float(sys.argv[3])
stats = m.get("planner_statistics", {})
latency = ""
if "replan_latency_median_s" in stats:
    latency = (f", replanning {stats['replan_latency_median_s']:.2f} s median / "
               f"{stats['replan_latency_p95_s']:.2f} s p95 over {stats['replan_latency_count']:.0f}")
print(f"{m['scene']['name']} {m['planner']}: terminated by {m['terminated_by']} after "
      f"{m['completion_time_s']:.0f} s simulated, {m['path_length_m']:.0f} m, "
      f"{100*m['explored_free_fraction']:.1f} % explored, {m['collisions']} collisions, "
      f"coverage {100*m['surface_coverage']:.2f} % (observable {100*m['observable_coverage']:.2f} %), "
      f"confidence {m['avg_confidence']:.3f}, wall {m['wall_time_s']:.0f} s "
      f"(ratio {m['sim_to_wall_ratio']:.1f}){latency}")
failures = []
if m["collisions"] != 0: failures.append(f"{m['collisions']} collisions")
if m["terminated_by"] != "explored_fraction": failures.append(f"terminated by {m['terminated_by']}")
if m["surface_coverage"] < min_coverage: failures.append(f"coverage below {min_coverage}")
if m["avg_confidence"] < min_confidence: failures.append(f"confidence below {min_confidence}")
if failures: print("FAIL: " + "; ".join(failures))
sys.exit(1 if failures else 0)
PY
