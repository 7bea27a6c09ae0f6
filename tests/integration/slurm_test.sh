#!/usr/bin/env bash
# `surfscout sweep --emit slurm` against a real single-node Slurm that this
# test starts (munged, slurmctld, slurmd, all state in a temporary folder) and
# stops by their pid files. Needs root and Debian's slurm-wlm and munge
# (scripts/deps); exits 77 (skipped) without them. Usage: slurm_test.sh BIN SRC
set -uo pipefail
bin=$1
src=$2
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }

[ "$(id -u)" -eq 0 ] || skip "needs root to run slurmd (SlurmUser=root)"
for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" > /dev/null || skip "$tool not installed: scripts/deps installs slurm-wlm and munge"
done

work=$(mktemp -d)
stop_daemons() {
  for daemon in slurmd slurmctld munged; do
    pidfile="$work/$daemon.pid"
    [ -s "$pidfile" ] || continue
    pid=$(cat "$pidfile")
    kill "$pid" 2> /dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
  done
  rm -rf "$work"
}
trap stop_daemons EXIT
trap "exit 1" TERM INT
mkdir -p "$work/state" "$work/spool" "$work/log"

mungekey --create --keyfile="$work/munge.key" || fail "mungekey"
# --force: munged refuses a socket in a world-writable folder such as /tmp otherwise.
munged --force --key-file="$work/munge.key" --socket="$work/munge.socket" \
  --pid-file="$work/munged.pid" --log-file="$work/log/munged.log" --seed-file="$work/munged.seed" \
  || fail "munged did not start"

host=$(hostname -s)
memory_mb=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
cat > "$work/slurm.conf" <<EOF
ClusterName=surfscout-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
CredType=cred/munge
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$memory_mb State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$work/slurm.conf
slurmctld -D > "$work/log/slurmctld.out" 2>&1 &
slurmd -D > "$work/log/slurmd.out" 2>&1 &
for _ in $(seq 100); do
  state=$(sinfo -h -o %t 2> /dev/null)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { tail "$work"/log/*; fail "the Slurm node did not come up (state '$state')"; }

cat > "$work/tiny.yaml" <<EOF
name: tiny
config: $src/configs/{scene}_{planner}.yaml
scenes: [quick]
planners: [rh_nbv, pattern]
seeds: [1, 2]
set:
  run.max_time_s: 15
  run.save_octomap: false
EOF
# A folder name a shell or sbatch would misread if the scripts did not quote
# it: a command substitution, both quotes, a sbatch filename pattern and a
# newline. Nothing may run, and every file must land in that folder.
out="$work/out \$(touch PWNED) \"q'%j
x"
"$bin" sweep "$work/tiny.yaml" --out "$out" --emit slurm || fail "--emit slurm exited non-zero"
grep -q "^#SBATCH --array=0-3$" "$out/sweep.sbatch" || fail "expected a 4-task array"
[ ! -e "$out/runs" ] || fail "--emit slurm must not run anything"
for script in "$out/sweep.sbatch" "$out/aggregate.sbatch" "$out/submit.sh"; do
  bash -n "$script" || fail "$script: not a valid shell script"
  # Only comments, directives and the shell's own lines: no line of the folder's name.
  if grep -v -e '^#' -e '^exec ' -e '^set -eu$' -e '^array=' -e '^summary=' -e '^printf ' \
    "$script" | grep -q .; then
    fail "$script: a line that is not the script's own"
  fi
done
start=$(date +%s)
(cd "$work" && "$out/submit.sh") || fail "submit.sh failed"
[ ! -e "$work/PWNED" ] || fail "submit.sh ran a command from the folder's name"
for _ in $(seq 600); do
  [ -z "$(squeue -h 2> /dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h)" ] || { squeue; fail "jobs still queued after 300 s"; }
echo "Slurm ran the sweep in $(($(date +%s) - start)) s"
for log in "$out"/slurm/*.out; do echo "== $log"; cat "$log"; done
[ "$(find "$out/slurm" -name '*.out' -printf x | wc -c)" -eq 5 ] || fail "expected 5 Slurm logs in $out/slurm"

[ "$(find "$out/runs" -name metrics.json -printf x | wc -c)" -eq 4 ] || fail "expected 4 finished runs"
[ -z "$(find "$out/runs" -name '.*.partial' -o -name '*.failed')" ] || fail "unfinished runs left"
summary=$(cat "$out/summary.md" 2> /dev/null) || fail "the aggregation job wrote no summary"
[[ "$summary" == *"4 of 4 runs finished"* ]] || fail "summary: $summary"
[ "$(wc -l < "$out/results.csv")" -eq 5 ] || fail "results.csv must have 4 rows"
echo "PASS: slurm"
