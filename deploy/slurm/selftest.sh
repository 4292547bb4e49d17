#!/bin/sh
# Slurm self-test (Debian, as root): installs slurm-wlm and munge with apt if missing, starts a
# single-node cluster on this machine with its own slurm.conf (proctrack/linuxproc, no cgroups),
# submits scenes/sweeps/quick.ron as a 4-task job array plus the dependent merge job, waits,
# runs the same sweep locally, and compares the two (timings ignored). Exit status 0 only when
# they are equal. The daemons it starts are stopped by their pids on exit.
#
#   deploy/slurm/selftest.sh            # builds target/release/diffdrive if needed
#   DIFFDRIVE=path/to/diffdrive deploy/slurm/selftest.sh
set -eu
start=$(date +%s)
repo=$(cd "$(dirname "$0")/../.." && pwd)
here="$repo/deploy/slurm"
sweep="$repo/scenes/sweeps/quick.ron"
tasks=4

if [ "$(id -u)" -ne 0 ]; then echo "selftest: run as root" >&2; exit 2; fi
if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
    echo "selftest: installing slurm-wlm and munge"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi
if [ -z "${DIFFDRIVE:-}" ]; then
    (cd "$repo" && cargo build --release --quiet)
    DIFFDRIVE="${CARGO_TARGET_DIR:-$repo/target}/release/diffdrive"
fi
DIFFDRIVE=$(cd "$(dirname "$DIFFDRIVE")" && pwd)/$(basename "$DIFFDRIVE")

tmp=$(mktemp -d /tmp/diffdrive-slurm-selftest.XXXXXX)
munged_pid=""
cleanup() {
    status=$?
    pids=""
    for f in "$tmp/slurmd.pid" "$tmp/slurmctld.pid"; do
        if [ -s "$f" ]; then pids="$pids $(cat "$f")"; fi
    done
    pids="$pids $munged_pid"
    for p in $pids; do kill "$p" 2>/dev/null || true; done
    # Wait (up to 20 s) until the daemons we started have exited.
    for p in $pids; do
        n=0
        while kill -0 "$p" 2>/dev/null && [ $n -lt 100 ]; do sleep 0.2; n=$((n + 1)); done
        if kill -0 "$p" 2>/dev/null; then echo "selftest: pid $p still running" >&2; fi
    done
    if [ "$status" -ne 0 ]; then
        echo "selftest: FAILED (status $status); logs kept in $tmp" >&2
    else
        rm -rf "$tmp"
    fi
    exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# munge: start our own daemon unless one answers already.
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    if [ ! -s /etc/munge/munge.key ]; then
        if command -v mungekey >/dev/null 2>&1; then mungekey --create; else
            dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null; fi
        chown munge:munge /etc/munge/munge.key; chmod 400 /etc/munge/munge.key
    fi
    mkdir -p /run/munge; chown munge:munge /run/munge; chmod 755 /run/munge
    su -s /bin/sh munge -c /usr/sbin/munged
    sleep 1
    munged_pid=$(cat /run/munge/munged.pid)
fi
munge -n | unmunge | grep -q "STATUS: *Success" || { echo "selftest: munge does not work" >&2; exit 1; }

host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$tmp/state" "$tmp/spool"
conf="$tmp/slurm.conf"
cat > "$conf" <<CONF
ClusterName=selftest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=selftest Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$conf"
slurmctld -f "$conf"
slurmd -f "$conf"
i=0
until [ "$(sinfo -h -o %T 2>/dev/null | head -n1)" = "idle" ]; do
    i=$((i + 1))
    if [ $i -gt 60 ]; then echo "selftest: the node did not come up" >&2; sinfo >&2 || true; exit 1; fi
    sleep 1
done
echo "selftest: single-node cluster up on $host ($cpus CPUs)"

DIFFDRIVE="$DIFFDRIVE" "$here/submit.sh" "$sweep" "$tmp/slurm" "$tasks"
for k in $(seq 0 $((tasks - 1))); do
    test -s "$tmp/slurm/shard-$k/results.jsonl" || { echo "selftest: shard $k wrote nothing" >&2; exit 1; }
done
"$DIFFDRIVE" sweep "$sweep" --out "$tmp/local" --jobs "$cpus" --quiet
"$DIFFDRIVE" sweep compare "$tmp/local" "$tmp/slurm/merged"
echo "selftest: PASSED in $(( $(date +%s) - start )) s (array of $tasks shards + merge == local run)"
