#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# `mpirun -n R mpcal-mpi run` against one process (cluster/cluster.h), on the shipped
# study files of every kind, small: 1, 2, 3 and 16 ranks (oversubscribed on any
# machine) give the bytes of one process in every file but manifest.json (the command)
# and run.json (ranks, threads, times); a rank killed with SIGKILL fails the job and
# --resume (on another number of ranks) finishes to the same bytes; SIGTERM to the
# ranks checkpoints and exits 130; a setup error on the ranks ends the job with its
# message and status 2 on every rank; shards of different studies do not merge. Faults
# by the test hooks (cluster/cluster.h): a block that fails on one rank ends the job
# with the rank, the block and the cause, and --resume from the checkpoint of the
# blocks before it finishes to the same bytes; a rank that exits before it joins ends
# the job, leaves the folder as it was, and --resume finishes. Each fault job runs
# under a hang guard (timeout) and reports how long it took to end.
#   mpi_jobs_test.sh MPCAL MPIEXEC SOURCE_DIR
set -euo pipefail
mpcal=$1 mpiexec=$2 source_dir=$3
cd "$source_dir"
work=$(mktemp -d "${TMPDIR:-/tmp}/mpcal_mpi_jobs.XXXXXX")
trap 'rm -rf "$work"' EXIT
# Root in CI, one machine, no network: allow root, oversubscribe, shared memory only,
# copied through the shared segment (a container may forbid the cross-process reads
# of vader's single-copy mechanism).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun=("$mpiexec" --oversubscribe --mca btl self,vader
  --mca btl_vader_single_copy_mechanism none)

fail() { echo "mpi_jobs_test: FAIL: $*" >&2; exit 1; }
source "$(dirname "${BASH_SOURCE[0]}")/same_outputs.sh"

studies=(
  "table1.yaml --trials 3000 --write-trials"          # monte_carlo
  "convergence.yaml --trials 200"                      # sample_size_sweep
  "position_sets.yaml --trials 300"                    # position_sets
  "rig_pose_error.yaml --trials 200"                   # parameter_sweep
)
for spec in "${studies[@]}"; do
  read -r -a args <<<"$spec"
  args[0]=experiments/configs/${args[0]}
  one=$work/one
  rm -rf "$one"
  "$mpcal" run "${args[@]}" --threads 2 --out "$one" --no-progress >/dev/null 2>&1
  for ranks in 1 2 3 16; do
    out=$work/ranks_$ranks
    rm -rf "$out"
    "${mpirun[@]}" -n "$ranks" "$mpcal" run "${args[@]}" --threads 1 --out "$out" \
      --no-progress >/dev/null 2>&1 || fail "$ranks ranks: ${args[*]} failed"
    same_outputs "$one" "$out"
  done
  echo "mpi_jobs_test: ${args[0]}: 1, 2, 3 and 16 ranks give the bytes of one process"
done

# A raw Table 1 run of a few seconds, for signals to land in.
raw=(experiments/configs/table1.yaml --set noise_generation=raw --trials 6000)
"$mpcal" run "${raw[@]}" --threads 2 --out "$work/raw_one" >/dev/null 2>&1
# start_raw_job DIR: the raw run on 2 ranks into DIR in the background (its mpirun's
# pid in $job), once its first checkpoint is written.
start_raw_job() {
  "${mpirun[@]}" -n 2 "$mpcal" run "${raw[@]}" --threads 1 --out "$1" \
    --checkpoint-interval 0.1 --no-progress >"$1.log" 2>&1 &
  job=$!
  for _ in $(seq 600); do [[ -f $1/checkpoint.json ]] && break; sleep 0.05; done
  [[ -f $1/checkpoint.json ]] || fail "no checkpoint appeared in $1"
}

# A rank killed with SIGKILL: the job fails; --resume on 3 ranks finishes the run.
killed=$work/raw_killed
start_raw_job "$killed"
rank1=""
for pid in $(pgrep -P "$job" || true); do
  if tr '\0' '\n' <"/proc/$pid/environ" 2>/dev/null | grep -qx OMPI_COMM_WORLD_RANK=1; then
    rank1=$pid
  fi
done
[[ -n $rank1 ]] || fail "rank 1 of the job not found"
kill -KILL "$rank1"
status=0
wait "$job" || status=$?
((status != 0)) || fail "the job with a killed rank exited 0"
"${mpirun[@]}" -n 3 "$mpcal" run "${raw[@]}" --threads 1 --out "$killed" --resume \
  --no-progress >/dev/null 2>&1 || fail "--resume after the kill failed"
same_outputs "$work/raw_one" "$killed"
echo "mpi_jobs_test: a rank killed with SIGKILL fails the job (status $status);" \
  "--resume on 3 ranks finishes to the same bytes"

# SIGTERM to the ranks (what a scheduler's cancel sends): a checkpoint, status 130 from
# every rank; --resume in one process finishes to the same bytes.
stopped=$work/raw_stopped
start_raw_job "$stopped"
pkill -TERM -P "$job"
status=0
wait "$job" || status=$?
((status == 130)) || fail "SIGTERM to the ranks gave status $status, not 130"
grep -q -- "--resume" "$stopped.log" || fail "no 'Continue with' line"
"$mpcal" run "${raw[@]}" --threads 2 --out "$stopped" --resume >/dev/null 2>&1 ||
  fail "--resume after SIGTERM failed"
same_outputs "$work/raw_one" "$stopped"
echo "mpi_jobs_test: SIGTERM to the ranks checkpoints, exits 130 and resumes to the" \
  "same bytes"

# run_fault_job SECONDS LOG MPIRUN_ARGS...: a job that must fail, under a hang guard of
# SECONDS; its status in $status (fail() on 0 or on the guard), its time from start to
# end in $took.
run_fault_job() {
  local guard=$1 log=$2
  shift 2
  local start=$EPOCHREALTIME
  status=0
  timeout "$guard" "${mpirun[@]}" "$@" >"$log" 2>&1 || status=$?
  took=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }')
  ((status != 124)) || fail "the job did not end within $guard s: $(cat "$log")"
  ((status != 0)) || fail "the job with a fault exited 0"
}
# expect_in LOG TEXT...: every TEXT is in LOG.
expect_in() {
  local log=$1 text
  shift
  for text in "$@"; do grep -qF -- "$text" "$log" || fail "no '$text' in: $(cat "$log")"; done
}

# A block that fails on rank 1 of 2, with no checkpoint due for a day: one message
# naming the rank, the block and the cause, and the command that continues from the
# checkpoint of the blocks merged before it; --resume on 3 ranks finishes to the same
# bytes.
failed=$work/raw_failed
MPCAL_TEST_FAIL_BLOCK=1:20 run_fault_job 60 "$failed.log" -n 2 "$mpcal" run "${raw[@]}" \
  --threads 1 --out "$failed" --checkpoint-interval 86400 --no-progress
expect_in "$failed.log" "mpcal: error: rank 1: block " \
  "failed: a fault injected for a test (MPCAL_TEST_FAIL_BLOCK)" "Continue with:" "--resume"
[[ -f $failed/checkpoint.json ]] || fail "no checkpoint of the blocks before the failed one"
"${mpirun[@]}" -n 3 "$mpcal" run "${raw[@]}" --threads 1 --out "$failed" --resume \
  --no-progress >/dev/null 2>&1 || fail "--resume after the failed block failed"
same_outputs "$work/raw_one" "$failed"
echo "mpi_jobs_test: a block failing on rank 1 of 2 ends the job (status $status, $took s" \
  "from start to end) naming the rank and the block; --resume finishes to the same bytes"

# The same on rank 2 of 3, two threads each, at its first block (an aggregate study
# of a fraction of a second, trials.csv written): --resume finishes.
aggregate=(experiments/configs/table1.yaml --trials 30000 --write-trials)
"$mpcal" run "${aggregate[@]}" --threads 2 --out "$work/aggregate_one" >/dev/null 2>&1
early=$work/early_failed
MPCAL_TEST_FAIL_BLOCK=2:0 run_fault_job 60 "$early.log" -n 3 "$mpcal" run \
  "${aggregate[@]}" --threads 2 --out "$early" --no-progress
expect_in "$early.log" "mpcal: error: rank 2: block " "(MPCAL_TEST_FAIL_BLOCK)"
"$mpcal" run "${aggregate[@]}" --threads 2 --out "$early" --resume --no-progress \
  >/dev/null 2>&1 || fail "--resume after the early failure failed"
same_outputs "$work/aggregate_one" "$early"
echo "mpi_jobs_test: a block failing on rank 2 of 3 (2 threads) from the start ends the" \
  "job in $took s; --resume in one process finishes to the same bytes"

# A rank that exits before it joins (rank 2 of 3): the launcher ends the job (Open
# MPI's mpirun stops the other ranks; rank 0 says which rank never joined), and the
# output folder is not created.
absent=$work/absent
MPCAL_TEST_EXIT_BEFORE_JOIN=2 run_fault_job 60 "$absent.log" -n 3 "$mpcal" run \
  "${raw[@]}" --threads 1 --out "$absent" --no-progress
expect_in "$absent.log" "rank 2 (of 3) had not joined the job" "no trial ran"
[[ ! -e $absent ]] || fail "a job whose rank never joined created $absent"
echo "mpi_jobs_test: rank 2 of 3 exiting before it joins ends the job in $took s"

# The same at a --resume (rank 1 of 2): the checkpoint is untouched, and --resume
# finishes to the same bytes.
resumed=$work/raw_resumed
start_raw_job "$resumed"
pkill -TERM -P "$job"
wait "$job" || true
cp "$resumed/checkpoint.json" "$work/checkpoint_before.json"
MPCAL_TEST_EXIT_BEFORE_JOIN=1 run_fault_job 60 "$resumed.log" -n 2 "$mpcal" run \
  "${raw[@]}" --threads 1 --out "$resumed" --resume --no-progress
expect_in "$resumed.log" "rank 1 (of 2) had not joined the job"
cmp -s "$resumed/checkpoint.json" "$work/checkpoint_before.json" ||
  fail "the job whose rank never joined changed the checkpoint"
"${mpirun[@]}" -n 2 "$mpcal" run "${raw[@]}" --threads 1 --out "$resumed" --resume \
  --no-progress >/dev/null 2>&1 || fail "--resume after the absent rank failed"
same_outputs "$work/raw_one" "$resumed"
echo "mpi_jobs_test: rank 1 of 2 exiting before it joins a --resume ends the job in" \
  "$took s and leaves the checkpoint; --resume finishes to the same bytes"

# A bad study file: every rank fails its setup; one message, status 2 everywhere.
status=0
"${mpirun[@]}" -n 3 "$mpcal" run experiments/configs/table1.yaml --set trials=-1 \
  --out "$work/bad" >"$work/bad.log" 2>&1 || status=$?
((status == 2)) || fail "a bad study file gave status $status, not 2"
grep -q "trials" "$work/bad.log" || fail "the message does not name the key"
echo "mpi_jobs_test: a bad study file ends the job with status 2 and names the key"

# Another command as several ranks refuses rather than run twice into one folder.
status=0
"${mpirun[@]}" -n 2 "$mpcal" crlb experiments/configs/table1.yaml --out "$work/crlb" \
  >"$work/crlb.log" 2>&1 || status=$?
((status == 2)) || fail "mpcal crlb on 2 ranks gave status $status, not 2"
grep -q "runs as one process" "$work/crlb.log" || fail "crlb: $(cat "$work/crlb.log")"
echo "mpi_jobs_test: mpcal crlb on 2 ranks refuses"

# Shards of two different studies do not merge.
"$mpcal" run experiments/configs/table1.yaml --trials 500 --shard 1/2 --out "$work/s1" \
  >/dev/null
"$mpcal" run experiments/configs/table1.yaml --trials 501 --shard 2/2 --out "$work/s2" \
  >/dev/null
status=0
"$mpcal" merge "$work/s1" "$work/s2" --out "$work/merged" >"$work/merge.log" 2>&1 ||
  status=$?
((status == 2)) || fail "mismatched shards merged (status $status)"
grep -q "is not of the same study" "$work/merge.log" || fail "merge: $(cat "$work/merge.log")"
echo "mpi_jobs_test: shards of different studies are refused"
