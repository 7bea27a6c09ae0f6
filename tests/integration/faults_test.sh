#!/usr/bin/env bash
# kill -9 of `surfscout run` at seeded random moments, over its whole length
# (start, flight, writing): afterwards the results folder holds the earlier
# complete result or the new one, each whole, and `surfscout report` accepts
# it. Usage: faults_test.sh BIN SRC [KILLS] [SEED]
set -uo pipefail
bin=$1
src=$2
kills=${3:-20}
seed=${4:-7}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
run=("$bin" run "$src/configs/quick_pattern.yaml" --no-progress --set run.max_time_s=60
     --set run.save_octomap=false)

# The first result, and how long a run takes here (the window the kills span).
start=$(date +%s%N)
"${run[@]}" --seed 1 --out "$work/r" > "$work/first.log" 2>&1 || { cat "$work/first.log"; fail "first run"; }
length_ms=$(( ($(date +%s%N) - start) / 1000000 + 200 ))
echo "a run takes about $length_ms ms; $kills kills spread over it"

RANDOM=$seed
survived=0
for k in $(seq "$kills"); do
  before=$(cat "$work/r/metrics.json")
  delay_ms=$(( RANDOM % length_ms ))
  "${run[@]}" --seed $((k + 1)) --out "$work/r" > "$work/kill_$k.log" 2>&1 &
  pid=$!
  sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
  kill -9 $pid 2> /dev/null
  wait $pid 2> /dev/null
  /usr/bin/python3 - "$work/r" "$before" <<'PY' || fail "kill $k after $delay_ms ms: the folder is not one whole result"
import json, sys
root, before = sys.argv[1], json.loads(sys.argv[2])
m = json.load(open(f"{root}/metrics.json"))
resolved = open(f"{root}/config.resolved.yaml").read()
# Every file of the folder is the same run's: the seed in metrics.json is the
# one its resolved config and trajectory were made with.
if f"# seed: {m['seed']}\n" not in resolved: sys.exit(f"metrics.json of seed {m['seed']} beside another run's config")
if m["seed"] != before["seed"] and m["completion_time_s"] <= 0: sys.exit("a new result that is not complete")
PY
  [ "$(cat "$work/r/metrics.json")" != "$before" ] && survived=$((survived + 1))
  "$bin" report "$work/r" > "$work/report.log" 2>&1 || { cat "$work/report.log"; fail "kill $k: report refuses the folder"; }
done
# A run to its end clears what the killed ones left (staging folders).
"${run[@]}" --seed 99 --out "$work/r" > "$work/last.log" 2>&1 || { cat "$work/last.log"; fail "last run"; }
[ -z "$(ls -A "$work" "$work/r" | grep staging)" ] || { ls -A "$work" "$work/r"; fail "staging folders left"; }
echo "PASS: $kills kills; $survived ended after the new result was in place"
