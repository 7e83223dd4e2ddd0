#!/usr/bin/env bash
# Makes every fixture of this folder with the mpcal binary MPCAL (built at revision
# 589d10b, release 0.1.0), run from the repository's root:
#
#   tests/experiments/data/release_0_1/make.sh MPCAL
#
# Shards, their merge and the block encodings come out the same bytes at every run
# but for the wall times in the shards' headers; the interrupted runs stop wherever
# the signal finds them, so each rerun makes other (equally valid) checkpoints.
set -euo pipefail
mpcal=$(realpath "$1")
here=tests/experiments/data/release_0_1
studies=$here/studies

# shard NAME BLOCK_SIZE SHARDS [RUN OPTIONS]: the study's shards 1..SHARDS into
# NAME/shard_I and their merge into NAME/merged (every file but the manifest).
shard() {
  local name=$1 block_size=$2 shards=$3
  shift 3
  rm -rf "${here:?}/$name"
  local dirs=()
  for ((i = 1; i <= shards; ++i)); do
    "$mpcal" run "$studies/$name.yaml" --shard "$i/$shards" --out "$here/$name/shard_$i" \
      --block-size "$block_size" --threads 2 --no-progress "$@" >/dev/null
    dirs+=("$here/$name/shard_$i")
  done
  "$mpcal" merge "${dirs[@]}" --out "$here/$name/merged" --no-progress >/dev/null
  rm "$here/$name/merged/manifest.json"
  /usr/bin/python3 "$here/extract_blocks.py" "$here/$name/shard_1/shard.mpcal" \
    "$here/$name/block" 0
}

# interrupt NAME BLOCK_SIZE: the study run on one thread, stopped by SIGINT once its
# first checkpoint is there; keeps checkpoint.json and the summary.csv of the trials
# done that the interrupted run wrote.
interrupt() {
  local name=$1 block_size=$2 out
  out=$(mktemp -d)
  "$mpcal" run "$studies/$name.yaml" --out "$out" --block-size "$block_size" \
    --threads 1 --checkpoint-interval 0.01 --no-progress >/dev/null &
  local pid=$!
  until [[ -e $out/checkpoint.json ]]; do sleep 0.01; done
  kill -INT "$pid"
  wait "$pid" || [[ $? -eq 130 ]]
  mkdir -p "$here/interrupted/$name"
  cp "$out/checkpoint.json" "$out/summary.csv" "$here/interrupted/$name/"
  rm -rf "$out"
}

shard two_sensors 8 2 --write-trials
shard one_sensor 10 1
shard sweep 10 1
shard integration 2 1
shard population 8 1
shard binned 1100 1
rm -rf "${here:?}/interrupted"
interrupt interrupted_two_sensors 20
interrupt interrupted_population 4
interrupt interrupted_integration 4
