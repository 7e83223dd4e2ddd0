#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# README's Slurm recipe on a real one-node Slurm cluster: this machine, its CPUs, the
# daemons (munged, slurmctld, slurmd) started from a configuration written into a
# temporary folder and stopped on any exit. It runs README's code blocks marked
# `<!-- slurm-test: NAME -->` exactly as they are: the shard array `shards.sbatch`
# and its merge job, and an MPI run inside an allocation; each result must be the
# bytes of one process in every file but manifest.json (the command) and run.json
# (how it ran). Skipped (77) without Slurm and munge, or when not root (the daemons
# run as root here).
#   slurm_test.sh MPCAL SOURCE_DIR
set -euo pipefail
mpcal=$1 source_dir=$2
for tool in munged slurmctld slurmd sbatch salloc sinfo mpirun; do
  command -v "$tool" >/dev/null || { echo "slurm_test: SKIP: no $tool"; exit 77; }
done
[[ $(id -u) == 0 ]] || { echo "slurm_test: SKIP: the daemons need root"; exit 77; }

work=$(mktemp -d "${TMPDIR:-/tmp}/mpcal_slurm.XXXXXX")
fail() { echo "slurm_test: FAIL: $*" >&2; tail -n 20 "$work"/log/*.log >&2 || true; exit 1; }
stop_daemons() {
  local pid_file
  scancel --full --user=root >/dev/null 2>&1 || true
  for pid_file in "$work"/run/slurmd.pid "$work"/run/slurmctld.pid "$work"/run/munged.pid; do
    [[ -s $pid_file ]] && kill "$(cat "$pid_file")" 2>/dev/null || true
  done
  sleep 1
  for pid_file in "$work"/run/*.pid; do
    [[ -s $pid_file ]] && kill -9 "$(cat "$pid_file")" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap stop_daemons EXIT
mkdir -p "$work"/{run,log,state,spool,study}
chmod 755 "$work"/run

# munge: a fresh key and socket of this cluster's own.
dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge.key"
munged --force --key-file="$work/munge.key" --socket="$work/run/munge.socket" \
  --pid-file="$work/run/munged.pid" --log-file="$work/log/munged.log" \
  --seed-file="$work/run/munged.seed" || fail "munged did not start"

# Two free TCP ports for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
host=$(hostname -s)
export SLURM_CONF=$work/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=mpcaltest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/run/munge.socket
CredType=cred/munge
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -i || fail "slurmctld did not start"
slurmd || fail "slurmd did not start"
for _ in $(seq 60); do
  [[ $(sinfo -h -o %T 2>/dev/null) == idle ]] && break
  sleep 0.5
done
[[ $(sinfo -h -o %T 2>/dev/null) == idle ]] || fail "the node did not become idle"

# README's blocks, by their marker.
readme_block() {
  awk -v name="$1" '
    $0 == "<!-- slurm-test: " name " -->" { found = 1; next }
    found && /^```/ { if (inside) exit; inside = 1; next }
    inside { print }' "$source_dir/README.md"
}
for block in shards.sbatch submit mpi; do
  [[ -n $(readme_block "$block") ]] || fail "README has no block '$block'"
done

source "$(dirname "${BASH_SOURCE[0]}")/same_outputs.sh"

# The study, run as README's blocks run it: from its folder, mpcal on the PATH, Open
# MPI allowed to run as root on one machine without a network (as README's MPI
# section says, here through the environment).
cd "$work/study"
cp "$source_dir/experiments/configs/table1.yaml" study.yaml
export PATH=$(dirname "$mpcal"):$PATH
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
"$mpcal" run study.yaml --out one --no-progress >/dev/null

readme_block shards.sbatch >shards.sbatch
start=$SECONDS
timeout 600 bash -euo pipefail -c "$(readme_block submit)" >submit.out 2>&1 ||
  fail "README's submit block failed: $(cat submit.out)"
same_outputs one merged
echo "slurm_test: the sbatch array's shards merged give the bytes of one process" \
  "($((SECONDS - start)) s)"

start=$SECONDS
timeout 600 bash -euo pipefail -c "$(readme_block mpi)" >mpi.out 2>&1 ||
  fail "README's mpi block failed: $(cat mpi.out)"
[[ $(/usr/bin/python3 -c 'import json; print(json.load(open("mpi/run.json"))["ranks"])') == 2 ]] ||
  fail "the run in the allocation was not one job of 2 ranks"
same_outputs one mpi
echo "slurm_test: mpirun in a salloc allocation gives the bytes of one process" \
  "($((SECONDS - start)) s)"
