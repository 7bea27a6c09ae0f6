#!/usr/bin/env bash
# End-to-end checks of `surfscout sweep`. Usage: sweep_test.sh CASE BIN SRC
set -uo pipefail
case_name=$1
bin=$2
src=$3
work=$(mktemp -d)
sweep_pid=
cleanup() {
  [ -n "$sweep_pid" ] && kill -9 "$sweep_pid" 2> /dev/null
  rm -rf "$work"
}
trap cleanup EXIT
trap "exit 1" TERM INT
fail() { echo "FAIL: $*"; exit 1; }

# 2 planners x 2 seeds on the quick scene, each run cut to a few simulated
# seconds: the test is about the sweep, not the exploration.
write_tiny_sweep() {
  cat > "$work/tiny.yaml" <<EOF
name: tiny
config: $src/configs/{scene}_{planner}.yaml
scenes: [quick]
planners:
  - {name: rh_nbv, label: RH-NBV}
  - pattern
seeds: [1, 2]
set:
  run.max_time_s: 15
  run.save_octomap: false
paper:
  source: made-up figures
  values:
    quick:
      pattern: {coverage_pct: 12.5}
EOF
}

finished_runs() { find "$work/out/runs" -name metrics.json -not -path '*.partial*' | wc -l; }

case "$case_name" in
  resume)
    # Killed with -9 mid-sweep, resumed, rerun: no half-written run survives,
    # finished runs are kept, the rerun runs nothing.
    write_tiny_sweep
    "$bin" sweep "$work/tiny.yaml" --out "$work/out" --jobs 2 --no-progress \
      > "$work/first.log" 2>&1 &
    sweep_pid=$!
    for _ in $(seq 600); do
      partial=$(find "$work/out/runs" -name '.seed_*.partial' 2> /dev/null | head -n 1)
      [ "$(finished_runs 2> /dev/null)" -ge 1 ] && [ -n "$partial" ] && break
      sleep 0.2
    done
    [ -n "$partial" ] || { cat "$work/first.log"; fail "no run was in progress after a finished one"; }
    kill -9 "$sweep_pid"
    wait "$sweep_pid" 2> /dev/null
    sweep_pid=
    sleep 0.5
    left=$(pgrep -f -- "--out $work/out/runs" || true)
    [ -z "$left" ] || fail "runs outlived the killed sweep: $left"
    for dir in "$work"/out/runs/quick/*/seed_*; do
      [ -d "$dir" ] || continue
      [ -s "$dir/metrics.json" ] && [ -s "$dir/log.txt" ] || fail "half-written run folder $dir"
    done
    before=$(finished_runs)
    [ "$before" -ge 1 ] && [ "$before" -lt 4 ] || fail "expected 1 to 3 finished runs at the kill, got $before"
    kept=$(find "$work/out/runs" -name metrics.json | head -n 1)
    stamp=$(stat -c %y "$kept")

    "$bin" sweep "$work/tiny.yaml" --out "$work/out" --jobs 2 --no-progress \
      > "$work/second.out" 2> "$work/second.err" || { cat "$work/second.err"; fail "resume exited non-zero"; }
    cat "$work/second.err"
    grep -q "4 runs, $before already finished, $((4 - before)) to run" "$work/second.err" \
      || fail "resume did not skip the $before finished runs"
    [ "$(finished_runs)" -eq 4 ] || fail "not every run finished after the resume"
    [ -z "$(find "$work/out/runs" -name '.*.partial')" ] || fail "a partial folder survived the resume"
    [ "$stamp" = "$(stat -c %y "$kept")" ] || fail "a finished run was redone: $kept"

    "$bin" sweep "$work/tiny.yaml" --out "$work/out" --jobs 2 > "$work/third.out" 2> "$work/third.err" \
      || { cat "$work/third.err"; fail "rerun exited non-zero"; }
    grep -q "4 runs, 4 already finished, 0 to run" "$work/third.err" || { cat "$work/third.err"; fail "rerun ran something"; }

    cat "$work/third.out"
    summary=$(cat "$work/out/summary.md")
    [[ "$summary" == *"4 of 4 runs finished"* ]] || fail "summary: runs"
    [[ "$summary" == *"| | quick RH-NBV | quick pattern |"* ]] || fail "summary: columns"
    [[ "$summary" == *"| runs finished | 2/2 | 2/2 |"* ]] || fail "summary: counts"
    [[ "$summary" == *"| stopped by | time_limit 2 | time_limit 2 |"* ]] || fail "summary: stop reasons"
    [[ "$summary" =~ \|\ coverage\ \(%\)\ \|\ [0-9.]+\ ±\ [0-9.]+\ \|\ [0-9.]+\ ±\ [0-9.]+\ \(12.5\)\ \| ]] \
      || fail "summary: coverage row with the paper's value"
    python3 - "$work/out" <<'PY' || exit 1
import csv, json, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(f"{out}/results.csv")))
if len(rows) != 4: sys.exit(f"FAIL: {len(rows)} rows in results.csv")
for row in rows:
    m = json.load(open(f"{out}/{row['sweep.dir']}/metrics.json"))
    if row["status"] != "finished": sys.exit(f"FAIL: {row['sweep.dir']} {row['status']}")
    if float(row["completion_time_s"]) != m["completion_time_s"]: sys.exit("FAIL: completion time")
    if int(row["seed"]) != int(row["sweep.seed"]): sys.exit("FAIL: the run got another seed")
    if "cpu_time_s.planning" not in row: sys.exit("FAIL: cpu times not flattened")
    run = json.load(open(f"{out}/{row['sweep.dir']}/run.json"))
    if "--set" not in run["command"]: sys.exit("FAIL: run.json lacks the command")
cells = list(csv.DictReader(open(f"{out}/summary.csv")))
if [c["planner"] for c in cells] != ["rh_nbv", "pattern"]: sys.exit("FAIL: summary.csv cells")
if cells[1]["paper_coverage_pct"] != "12.5": sys.exit("FAIL: paper column")
print("results.csv and summary.csv agree with the runs")
PY
    # An array task for a finished run does nothing; --aggregate recomputes.
    out=$("$bin" sweep --out "$work/out" --run-index 3) || fail "--run-index exited non-zero"
    [[ "$out" == *"already finished"* ]] || fail "--run-index reran a finished run: $out"
    rm "$work/out/summary.md"
    "$bin" sweep --aggregate "$work/out" > /dev/null || fail "--aggregate exited non-zero"
    [ -s "$work/out/summary.md" ] || fail "--aggregate wrote no summary"

    # Changing the overrides must not mix old runs into the new sweep.
    sed -i 's/run.max_time_s: 15/run.max_time_s: 16/' "$work/tiny.yaml"
    "$bin" sweep "$work/tiny.yaml" --out "$work/out" > "$work/changed.log" 2>&1
    rc=$?
    [ $rc -eq 2 ] || { cat "$work/changed.log"; fail "changed sweep: expected exit 2, got $rc"; }
    grep -q "4 finished run(s) were made with another seed, config or set" "$work/changed.log" \
      || fail "changed sweep: message"
    ;;
  bad_input)
    cat > "$work/bad.yaml" <<EOF
name: bad
config: $src/configs/{scene}_{planner}.yaml
scenes: [quick, nowhere]
planners: [rh_nbv]
seeds: [1, 1]
EOF
    "$bin" sweep "$work/bad.yaml" --out "$work/out" > "$work/out.log" 2>&1
    rc=$?
    cat "$work/out.log"
    [ $rc -eq 2 ] || fail "expected exit 2, got $rc"
    grep -q "bad.yaml:5:12: seeds\[1\] = 1: listed twice" "$work/out.log" || fail "duplicate seed"
    grep -q "bad.yaml:2:9: config = .*: no config file .*/nowhere_rh_nbv.yaml (scene nowhere, planner rh_nbv)" \
      "$work/out.log" || fail "missing config"
    [ ! -e "$work/out" ] || fail "a bad sweep must not create its output folder"

    cat > "$work/badset.yaml" <<EOF
name: badset
config: $src/configs/quick_{planner}.yaml
scenes: [quick]
planners: [rh_nbv, pattern]
seeds: [1]
set:
  run:
    max_time_s: -5
EOF
    "$bin" sweep "$work/badset.yaml" --out "$work/out" > "$work/out.log" 2>&1
    rc=$?
    cat "$work/out.log"
    [ $rc -eq 2 ] || fail "bad set: expected exit 2, got $rc"
    grep -q "badset.yaml:8:17: set.run.max_time_s = -5: out of range" "$work/out.log" || fail "bad set message"
    [ "$(grep -c "set.run.max_time_s" "$work/out.log")" -eq 1 ] || fail "one mistake, one message"

    # Two variants of one name would share their run folders.
    printf '%s\n' "name: twice" "config: $src/configs/quick_{planner}.yaml" "scenes: [quick]" \
      "planners: [rh_nbv]" "seeds: [1]" "overrides:" "  fast: {run.max_time_s: 30}" \
      "  fast: {run.max_time_s: 60}" > "$work/twice.yaml"
    "$bin" sweep "$work/twice.yaml" --out "$work/out" --dry-run > "$work/out.log" 2>&1
    rc=$?
    [ $rc -eq 2 ] || { cat "$work/out.log"; fail "duplicate variant: expected exit 2, got $rc"; }
    grep -q "twice.yaml:8:3: overrides.fast: key given twice (first on line 7)" "$work/out.log" \
      || { cat "$work/out.log"; fail "duplicate variant message"; }

    # A missing mesh is found when the sweep validates its configs: exit 2,
    # nothing run and no folder made.
    cat > "$work/nomesh.yaml" <<EOF
name: nomesh
config: $src/configs/quick_rh_nbv.yaml
scenes: [quick]
planners: [rh_nbv]
seeds: [1]
set:
  scene: {mesh: /nonexistent/mesh.dae, box_min_m: [0, 0, 0], box_max_m: [1, 1, 1], start: [0.5, 0.5, 0.5, 0]}
EOF
    "$bin" sweep "$work/nomesh.yaml" --out "$work/nomesh" > "$work/out.log" 2>&1
    rc=$?
    cat "$work/out.log"
    [ $rc -eq 2 ] || fail "missing mesh: expected exit 2, got $rc"
    grep -q "/nonexistent/mesh.dae" "$work/out.log" || fail "missing mesh: message"
    [ ! -e "$work/nomesh" ] || fail "missing mesh: the sweep made its folder"

    # A run that fails (a start inside the quick block: only the run's
    # free-space ground truth finds out) is kept as .failed with its console
    # output, and the sweep exits 1.
    cat > "$work/failing.yaml" <<EOF
name: failing
config: $src/configs/quick_rh_nbv.yaml
scenes: [quick]
planners: [rh_nbv]
seeds: [1]
set:
  scene: {start: [2, 0, 1, 0]}
EOF
    "$bin" sweep "$work/failing.yaml" --out "$work/failing" > "$work/out.log" 2>&1
    rc=$?
    cat "$work/out.log"
    [ $rc -eq 1 ] || fail "failing run: expected exit 1, got $rc"
    failed=$work/failing/runs/quick/rh_nbv/seed_1.failed
    grep -q "FAILED (exit code 2); see $failed/console.txt" "$work/out.log" || fail "failing run: message"
    grep -q "inside the structure" "$failed/console.txt" || fail "failing run: console output"
    [ ! -e "$work/failing/runs/quick/rh_nbv/seed_1" ] || fail "a failed run must not look finished"
    grep -q "0 of 1 runs finished" "$work/failing/summary.md" || fail "failing run: summary"
    grep -q ",failed$" "$work/failing/results.csv" || fail "failing run: results.csv status"
    "$bin" sweep "$work/failing.yaml" --out "$work/failing" > "$work/out.log" 2>&1
    grep -q "1 runs, 0 already finished, 1 to run" "$work/out.log" || fail "a failed run must be retried"

    "$bin" sweep --aggregate "$work/nothing" > "$work/out.log" 2>&1
    [ $? -eq 2 ] || fail "--aggregate of a folder without a plan must exit 2"
    grep -q "sweep.json: missing or not JSON" "$work/out.log" || fail "--aggregate message"
    "$bin" sweep > "$work/out.log" 2>&1
    [ $? -eq 2 ] || fail "no sweep file must exit 2"

    # A plan edited by hand may not send a run outside OUT or two runs into one folder.
    "$bin" sweep "$src/configs/sweeps/quick.yaml" --out "$work/plan" --emit slurm > /dev/null 2>&1 \
      || fail "--emit slurm"
    for dir in ../../escape /tmp/escape "" . runs/quick/sbe/seed_2; do
      python3 - "$work/plan/sweep.json" "$dir" <<'PY'
import json, sys
plan = json.load(open(sys.argv[1]))
plan["runs"][0]["dir"] = sys.argv[2]
json.dump(plan, open(sys.argv[1], "w"))
PY
      "$bin" sweep --out "$work/plan" --run-index 0 > "$work/out.log" 2>&1
      rc=$?
      [ $rc -eq 2 ] || { cat "$work/out.log"; fail "plan dir '$dir': expected exit 2, got $rc"; }
      grep -q -e "must be a relative path inside the sweep folder" -e "already the folder of an earlier run" \
        "$work/out.log" || { cat "$work/out.log"; fail "plan dir '$dir': message"; }
    done
    for escaped in "$(dirname "$work")"/escape "$(dirname "$work")"/.escape.partial /tmp/escape; do
      [ ! -e "$escaped" ] || fail "a run escaped the sweep folder: $escaped"
    done
    ;;
  quick)
    # configs/sweeps/quick.yaml as shipped, the acceptance check of CI.
    start=$(date +%s)
    "$bin" sweep "$src/configs/sweeps/quick.yaml" --out "$work/quick" --jobs 2 > "$work/out" 2> "$work/err" \
      || { cat "$work/err"; fail "the quick sweep exited non-zero"; }
    cat "$work/out"
    echo "quick sweep: $(($(date +%s) - start)) s"
    summary=$(cat "$work/quick/summary.md")
    [[ "$summary" == *"12 of 12 runs finished"* ]] || fail "not every run finished"
    [[ "$summary" == *"| collisions (total) | 0 | 0 | 0 | 0 |"* ]] || fail "collisions"
    stopped="| stopped by | planner_done 3 | planner_done 3 | planner_done 3 | planner_done 3 |"
    [[ "$summary" == *"$stopped"* ]] || fail "every run must reach its planner's done rule"
    # ... and the report of the sweep (its browser check is report.browser).
    "$bin" report "$work/quick" > "$work/report.log" 2>&1 || { cat "$work/report.log"; fail "report"; }
    [ -s "$work/quick/report.html" ] || fail "no report.html"
    # A finished run's metrics.json broken by hand: the summary leaves the run
    # out and says which file.
    printf '{"x":' > "$work/quick/runs/quick/sbe/seed_1/metrics.json"
    "$bin" sweep --aggregate "$work/quick" > "$work/agg.out" 2> "$work/agg.err" \
      || { cat "$work/agg.err"; fail "--aggregate with a broken metrics.json exited non-zero"; }
    grep -q "runs/quick/sbe/seed_1/metrics.json: missing or not a complete result" "$work/agg.err" \
      || { cat "$work/agg.err"; fail "--aggregate must name the broken metrics.json"; }
    grep -q "11 of 12 runs finished" "$work/quick/summary.md" || fail "broken run counted as finished"
    # The report of the sweep counts the runs its summary counts.
    "$bin" report "$work/quick" > "$work/report.log" 2>&1 || { cat "$work/report.log"; fail "report"; }
    grep -q "<td>sbe</td><td>2</td>" "$work/quick/report.html" || fail "the report counts the broken run"
    ;;
  shipped)
    # The sweeps in configs/sweeps validate and expand as documented. Without
    # ../shared (a fresh clone), a sweep over its scenes must fail only on the
    # missing meshes, every other check having passed.
    for f in "$src"/configs/sweeps/*.yaml; do
      if "$bin" sweep "$f" --out "$work/$(basename "$f" .yaml)" --dry-run > "$work/list" 2>&1; then
        head -n 1 "$work/list"
      elif [ ! -d "$src/../shared/scenes" ] &&
           ! grep -v -e "^[0-9]* config errors\?:$" \
                     -e "scene.mesh = '.*/shared/scenes/.*': file does not exist\( with .*\)\?$" "$work/list" | grep -q .; then
        echo "$f: validated except its scenes: ../shared/scenes is absent"
        continue
      else
        cat "$work/list"
        fail "$f does not validate"
      fi
    done
    if [ -d "$src/../shared/scenes" ]; then
      grep -q "sweep table2: 60 runs" <("$bin" sweep "$src/configs/sweeps/table2.yaml" --out "$work/t2" --dry-run) \
        || fail "table2 must have 2 scenes x 3 planners x 10 seeds"
    fi
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
