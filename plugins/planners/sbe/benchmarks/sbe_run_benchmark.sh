#!/usr/bin/env bash
# Scenario benchmark of a whole exploration run: simulated/wall time ratio and
# replanning latency (median, p95, max), plus where the planner's CPU went.
# Usage: sbe_run_benchmark.sh [BIN [CONFIG [--set key=value ...]]]
# Defaults: build/bin/surfscout and configs/powerplant_sbe.yaml (needs
# ../shared/scenes). Takes tens of minutes on 2 cores; not part of any test.
set -euo pipefail
root="$(cd "$(dirname "$0")/../../../.." && pwd)"
bin=${1:-$root/build/bin/surfscout}
config=${2:-$root/configs/powerplant_sbe.yaml}
shift $(( $# > 2 ? 2 : $# ))
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
export OMP_WAIT_POLICY=PASSIVE
"$bin" run "$config" --out "$out/run" --no-progress "$@" > "$out/log" 2>&1 \
  || { tail -20 "$out/log"; echo "run failed" >&2; exit 1; }
python3 - "$out/run/metrics.json" "$config" <<'PY'
import json, sys
m, config = json.load(open(sys.argv[1])), sys.argv[2]
s = m["planner_statistics"]
print(f"config            {config}")
print(f"planner           {m['planner']}  seed {m['seed']}  git {m['git_revision']}")
print(f"terminated by     {m['terminated_by']} ({m['termination_message']})")
print(f"simulated / wall  {m['completion_time_s']:.0f} s / {m['wall_time_s']:.0f} s = "
      f"ratio {m['sim_to_wall_ratio']:.2f}")
for prefix in ("replan_latency", "goal_latency", "plan_latency"):
    if f"{prefix}_count" in s and s[f"{prefix}_count"] > 0:
        print(f"{prefix:17s} median {s[prefix + '_median_s']:.3f} s  p95 {s[prefix + '_p95_s']:.3f} s"
              f"  max {s[prefix + '_max_s']:.3f} s  over {s[prefix + '_count']:.0f}")
print(f"coverage          {100*m['surface_coverage']:.2f} %  confidence {m['avg_confidence']:.3f}")
cpu = m["cpu_time_s"]
print("cpu seconds by module:")
for k, v in sorted(cpu.items(), key=lambda kv: -kv[1]):
    print(f"  {k:32s} {v:9.1f}")
PY
