#!/usr/bin/env bash
# The pipeline on a real SLURM cluster: a one-node cluster on this machine (Debian's
# slurm-wlm and munge), the small config (.test/config.yaml) through the executor plugin
# (--workflow-profile profiles/slurm), the same config locally, and the two results compared
# by granular_column.pipeline.compare. Beside the local run, a job that outlasts its first
# time limit (.test/retry/Snakefile) must be killed (TIMEOUT) and resubmitted by the profile's
# retries with a longer limit, then complete. Called from .ci/run; needs root and apt (Debian 12).
#
# It never skips: a cluster that does not come up, a hung or failed run, or a difference
# between the two runs fails it, and CI with it. It stops the daemons it started, by PID.
#
#   .ci/slurm_test.sh            # from the repository root, in the project's venv
#   SLURM_TEST_TIMEOUT=1200 ...  # seconds allowed to the SLURM run (default 900)
set -euo pipefail
cd "$(dirname "$0")/.."

RUN_TIMEOUT=${SLURM_TEST_TIMEOUT:-900}  # the SLURM run of the small config: 354 s on a busy 2-core VM
UP_TIMEOUT=30                           # the node was idle in under 1 s in the probe
# The retry test's job runs this long: past its first limit (1 min) even though slurmctld
# checks time limits only every 30 s, and short of the 2 min of its second attempt.
RETRY_JOB_S=105
OUT=scratch/slurm-test
STATE=$(mktemp -d /tmp/slurm-test.XXXXXX)
# Jobs' own srun (the executor runs each job as a job step) reads the default location only.
CONF=/etc/slurm/slurm.conf
CONF_BACKUP="" wrote_conf=""
MUNGE_PIDFILE=/run/munge/munged.pid
started_munged="" ctld_pid="" slurmd_pid="" retry_pid=""
t0=$SECONDS

say() { echo "== slurm test [$((SECONDS - t0)) s]: $*"; }
fail() {
    echo "slurm test FAILED: $*" >&2
    for log in "$STATE"/slurmctld.log "$STATE"/slurmd.log; do
        [ -f "$log" ] && { echo "--- last lines of $log" >&2; tail -n 20 "$log" >&2; }
    done
    exit 1
}

stop_daemons() {
    local status=$?
    set +e
    # the retry test, if still running: its timeout (which passes SIGTERM on to snakemake), then it
    [ -n "$retry_pid" ] && { pkill -TERM -P "$retry_pid" 2>/dev/null; kill "$retry_pid" 2>/dev/null; }
    if [ -n "$ctld_pid" ] && kill -0 "$ctld_pid" 2>/dev/null; then
        # jobs still queued or running on this cluster (after a timeout) are ours: cancel them
        squeue -h -o %i 2>/dev/null | xargs -r scancel 2>/dev/null
    fi
    for pid in $slurmd_pid $ctld_pid $started_munged; do
        kill "$pid" 2>/dev/null
    done
    for pid in $slurmd_pid $ctld_pid $started_munged; do
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
    done
    [ -n "$started_munged" ] && rm -f "$MUNGE_PIDFILE"
    if [ -n "$CONF_BACKUP" ]; then mv -f "$CONF_BACKUP" "$CONF"; elif [ -n "$wrote_conf" ]; then rm -f "$CONF"; fi
    echo "== slurm test: daemons stopped (pids: ${slurmd_pid:-} ${ctld_pid:-} ${started_munged:-}), state in $STATE"
    exit "$status"
}
trap stop_daemons EXIT

[ "$(id -u)" -eq 0 ] || fail "must run as root (apt-get, munged, slurmctld, slurmd); CI runs as root"
command -v apt-get >/dev/null || fail "apt-get not found: this test needs Debian (CI runs Debian 12)"
command -v snakemake >/dev/null || fail "snakemake not found: activate the project's venv first"

# --- install -----------------------------------------------------------------------------
say "apt-get install slurm-wlm munge"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq || fail "apt-get update failed"
apt-get install -y -qq slurm-wlm munge >"$STATE/apt.log" 2>&1 || fail "apt-get install slurm-wlm munge failed"
[ -s /etc/munge/munge.key ] || fail "no /etc/munge/munge.key (munge's postinst creates it)"
python -c "import snakemake_executor_plugin_slurm" 2>/dev/null ||
    pip install --quiet -c constraints.txt -e ".[cluster]" || fail "pip install -e .[cluster] failed"

# --- configure: one node, this machine -----------------------------------------------------
host=$(hostname -s)
cpus=$(nproc)
mem_mb=$(awk '/^MemTotal:/ {printf "%d", $2 / 1024 * 0.8}' /proc/meminfo)
mkdir -p "$STATE/ctld" "$STATE/slurmd" /etc/slurm
if [ -e "$CONF" ]; then
    CONF_BACKUP="$STATE/slurm.conf.before"
    cp -p "$CONF" "$CONF_BACKUP"
fi
cat >"$CONF" <<EOF
ClusterName=ci
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/slurmd
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
# The executor plugin polls squeue (profiles/slurm); a finished job must stay visible to
# squeue for at least 3x its first status delay, or the plugin falls back to sacct.
MinJobAge=300
# The retry test: a job past its time limit is ended at once (SIGTERM, SIGKILL 5 s later).
OverTimeLimit=0
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
wrote_conf=1
say "slurm.conf: node $host, $cpus CPUs, RealMemory=$mem_mb MB"

# --- start munged, slurmctld, slurmd -------------------------------------------------------
if [ -f "$MUNGE_PIDFILE" ] && kill -0 "$(cat "$MUNGE_PIDFILE")" 2>/dev/null; then
    fail "a munged is already running (pid $(cat "$MUNGE_PIDFILE")), not started by this test"
fi
pgrep -x slurmctld >/dev/null && fail "a slurmctld is already running, not started by this test"
pgrep -x slurmd >/dev/null && fail "a slurmd is already running, not started by this test"
mkdir -p /run/munge
chown munge:munge /run/munge
chmod 0755 /run/munge
runuser -u munge -- /usr/sbin/munged --pid-file="$MUNGE_PIDFILE" || fail "munged did not start"
started_munged=$(cat "$MUNGE_PIDFILE")
munge -n | unmunge >/dev/null || fail "munge does not work (munged pid $started_munged)"
/usr/sbin/slurmctld -D -f "$CONF" >"$STATE/slurmctld.out.log" 2>&1 &
ctld_pid=$!
/usr/sbin/slurmd -D -f "$CONF" >"$STATE/slurmd.out.log" 2>&1 &
slurmd_pid=$!

state=""
deadline=$((SECONDS + UP_TIMEOUT))
while [ "$SECONDS" -lt "$deadline" ]; do
    kill -0 "$ctld_pid" 2>/dev/null || fail "slurmctld exited"
    kill -0 "$slurmd_pid" 2>/dev/null || fail "slurmd exited"
    state=$(sinfo -h -o %T 2>/dev/null || true)
    [ "$state" = idle ] && break
    sleep 0.2
done
[ "$state" = idle ] || fail "the node is not idle after $UP_TIMEOUT s (sinfo says '${state:-nothing}')"
say "cluster up: $(sinfo -h -o '%P %D %c %m %T')"

# --- the small config, on the cluster and locally -------------------------------------------
rm -rf "$OUT"
mkdir -p "$OUT"
# The retry test runs beside the SLURM and local runs (its job sleeps; the timing study, which
# takes the node for itself, waits for it). It ends by saving what slurmctld knows of its jobs
# (finished ones stay MinJobAge = 300 s).
say "retry test on SLURM, in the background: a job of ${RETRY_JOB_S} s whose first limit is 1 min"
retry_test() {
    local rc=0
    timeout -s KILL "$RUN_TIMEOUT" snakemake --snakefile .test/retry/Snakefile --directory "$OUT/retry" \
        --workflow-profile "$PWD/profiles/slurm" --config job_seconds="$RETRY_JOB_S" >"$OUT/retry.log" 2>&1 ||
        rc=$?
    scontrol show job -o | grep "Comment=rule_outlast_first_limit" >"$OUT/retry_jobs.txt" || true
    return "$rc"
}
retry_start=$SECONDS
retry_test &
retry_pid=$!

say "snakemake paper on SLURM (limit $RUN_TIMEOUT s)"
start=$SECONDS
set +e
timeout -s KILL "$RUN_TIMEOUT" snakemake paper --configfile .test/config.yaml \
    --workflow-profile profiles/slurm --config results_dir="$OUT/cluster" >"$OUT/cluster.log" 2>&1
rc=$?
set -e
if [ "$rc" -eq 137 ]; then
    tail -n 30 "$OUT/cluster.log" >&2
    fail "snakemake on SLURM did not finish in $RUN_TIMEOUT s and was killed (SIGKILL: Snakemake" \
        "waits for its jobs on SIGTERM); full log $OUT/cluster.log, job logs .snakemake/slurm_logs"
elif [ "$rc" -ne 0 ]; then
    tail -n 40 "$OUT/cluster.log" >&2
    fail "snakemake on SLURM failed (exit $rc); full log $OUT/cluster.log, job logs .snakemake/slurm_logs"
fi
jobs_run=$(grep -c "has been submitted with SLURM jobid" "$OUT/cluster.log" || true)
[ "$jobs_run" -gt 0 ] || fail "the SLURM run submitted no job (see $OUT/cluster.log)"
say "SLURM run done in $((SECONDS - start)) s, $jobs_run jobs submitted"

# A timing study asks for a node of its own (profiles/slurm: slurm_extra --exclusive); the
# finished job stays in slurmctld for MinJobAge s, so scontrol shows what it got.
say "a timing study on SLURM (stability_run_length, exclusive)"
timeout -s KILL "$RUN_TIMEOUT" snakemake "$OUT/study/stability/run_length.csv" \
    --configfile .test/config.yaml --workflow-profile profiles/slurm \
    --config results_dir="$OUT/study" >"$OUT/cluster_study.log" 2>&1 ||
    { tail -n 40 "$OUT/cluster_study.log" >&2; fail "the timing study failed on SLURM (log $OUT/cluster_study.log)"; }
study_job=$(scontrol show job -o | grep "Comment=rule_stability_run_length" || true)
[ -n "$study_job" ] || fail "no stability_run_length job in slurmctld (scontrol show job)"
grep -q "OverSubscribe=NO" <<<"$study_job" ||
    fail "the timing study did not get an exclusive node: $(grep -o 'OverSubscribe=[A-Z]*' <<<"$study_job")"
# ... and the check tells the two apart: a job of the paper run shares its node
shared_job=$(scontrol show job -o | grep -v -e "Comment=rule_stability_run_length" -e "Comment=rule_outlast_first_limit" | tail -n 1 || true)
[ -n "$shared_job" ] || fail "no job of the paper run left in slurmctld to compare with"
grep -q "OverSubscribe=OK" <<<"$shared_job" ||
    fail "a job of the paper run is not shareable: $(grep -o 'OverSubscribe=[A-Z]*' <<<"$shared_job")"
say "timing study ran exclusive: $(grep -oE '(NumCPUs|MinMemoryNode|TimeLimit)=[^ ]*' <<<"$study_job" | tr '\n' ' ')"

say "snakemake paper locally"
start=$SECONDS
timeout -s KILL "$RUN_TIMEOUT" snakemake paper --configfile .test/config.yaml --cores "$cpus" \
    --config results_dir="$OUT/local" >"$OUT/local.log" 2>&1 ||
    { tail -n 40 "$OUT/local.log" >&2; fail "the local run failed or timed out (log $OUT/local.log)"; }
say "local run done in $((SECONDS - start)) s"

say "compare local and SLURM results"
python -m granular_column.pipeline.compare "$OUT/local" "$OUT/cluster" --diff-dir "$OUT/diff" ||
    fail "the SLURM run differs from the local run (diff images in $OUT/diff)"
say "wait for the retry test"
wait_start=$SECONDS
wait "$retry_pid" || { tail -n 40 "$OUT/retry.log" >&2; fail "the retry test failed or timed out (log $OUT/retry.log)"; }
retry_pid=""
retry_s=$((SECONDS - retry_start))
job_field() { grep -o "$1=[^ ]*" <<<"$2" | cut -d= -f2; }
attempts=$(wc -l <"$OUT/retry_jobs.txt")
[ "$attempts" -eq 2 ] || fail "the retry test ran $attempts SLURM jobs, not 2 (see $OUT/retry_jobs.txt, $OUT/retry.log)"
first=$(sed -n 1p "$OUT/retry_jobs.txt")  # scontrol lists jobs by id: in the order submitted
second=$(sed -n 2p "$OUT/retry_jobs.txt")
for job in "$first" "$second"; do
    echo "   job $(job_field JobId "$job"): $(job_field JobState "$job"), TimeLimit=$(job_field TimeLimit "$job")," \
        "RunTime=$(job_field RunTime "$job"), MinMemoryNode=$(job_field MinMemoryNode "$job")"
done
[ "$(job_field JobState "$first")" = TIMEOUT ] && [ "$(job_field TimeLimit "$first")" = 00:01:00 ] ||
    fail "the retry test's first job did not end TIMEOUT at its 1-min limit: $first"
[ "$(job_field JobState "$second")" = COMPLETED ] && [ "$(job_field TimeLimit "$second")" = 00:02:00 ] ||
    fail "the resubmitted job did not complete with a 2-min limit (2 x the first, at attempt 2): $second"
[ "$(job_field MinMemoryNode "$second")" = 200M ] ||
    fail "the resubmitted job did not ask for 2 x the first 100 MB: $second"
grep -q "SLURM status is: 'TIMEOUT'" "$OUT/retry.log" ||
    fail "Snakemake's log does not report the first job's TIMEOUT (log $OUT/retry.log)"
say "retry test done in $retry_s s, $((SECONDS - wait_start)) s after the comparison: TIMEOUT at 1 min, resubmitted, COMPLETED at 2 min"
say "passed"
