#!/usr/bin/env bash
# One full exploration run checked against the acceptance rule: the stop rule
# reached, no audited collision. Slow (minutes): labelled `slow`, not in CI.
# Usage: acceptance_run.sh BIN CONFIG [--set ...]. Exit 77 (skip) when the
# config names a mesh from ../shared/scenes that is absent.
set -uo pipefail
bin=$1
config=$2
shift 2
mesh=$(grep -E '^\s*mesh:' "$config" | head -1 | sed -E 's/.*mesh:\s*//')
if [[ "$mesh" != builtin:* ]]; then
  path="$(dirname "$config")/$mesh"
  [ -f "$path" ] || { echo "SKIP: scene mesh $path is absent"; exit 77; }
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" run "$config" --out "$work/r" --no-progress "$@" > "$work/log" 2>&1 \
  || { tail -20 "$work/log"; echo "FAIL: run exited non-zero"; exit 1; }
python3 - "$work/r/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
print(f"{m['scene']['name']} {m['planner']}: terminated by {m['terminated_by']} after "
      f"{m['completion_time_s']:.0f} s simulated, {m['path_length_m']:.0f} m, "
      f"{100*m['explored_free_fraction']:.1f} % explored, {m['collisions']} collisions, "
      f"wall {m['wall_time_s']:.0f} s (ratio {m['sim_to_wall_ratio']:.1f})")
ok = m["collisions"] == 0 and m["terminated_by"] == "explored_fraction"
sys.exit(0 if ok else 1)
PY
