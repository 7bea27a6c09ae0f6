#!/usr/bin/env bash
# SBE's surface coverage must beat every baseline's on the same scene and seed.
# Usage: compare_planners.sh SBE_RESULTS BASELINE_RESULTS... (run folders
# written by acceptance_run.sh). Exit 77 (skip) when a run is missing, e.g.
# because its scene mesh is absent.
set -uo pipefail
for d in "$@"; do
  [ -f "$d/metrics.json" ] || { echo "SKIP: no results in $d"; exit 77; }
done
python3 - "$@" <<'PY'
import json, sys
runs = [json.load(open(f"{d}/metrics.json")) for d in sys.argv[1:]]
sbe, baselines = runs[0], runs[1:]
for m in runs:
    print(f"{m['planner']:12s} coverage {100*m['surface_coverage']:6.2f} %  "
          f"confidence {m['avg_confidence']:.3f}  time {m['completion_time_s']/60:6.1f} min  "
          f"path {m['path_length_m']:6.0f} m  seed {m['seed']}")
worse = [b["planner"] for b in baselines if b["surface_coverage"] >= sbe["surface_coverage"]]
if any(b["seed"] != sbe["seed"] for b in baselines): sys.exit("FAIL: the seeds differ")
if worse: sys.exit(f"FAIL: sbe's coverage is not above {', '.join(worse)}")
PY
