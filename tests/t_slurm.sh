#!/bin/sh
# t_slurm.sh - the cluster workflow of docs/paper.md on a real Slurm: a
# one-node cluster on this machine (munged, slurmctld and slurmd started by
# hand, the configuration written here from `hostname -s` and `slurmd -C`,
# every state file in a fresh temporary directory; proctrack/linuxproc,
# task/none), the documented `sbatch --array` of `roughgas paper --shard`
# on a tiny grid (N 250, 5 + 20 collisions per particle) with `sbatch
# --wait` under a timeout. The figures and the report must be drawn exactly
# once (gnuplot is counted through a wrapper on PATH), by one task, and
# match a single-process run of the same grid: the same table.tsv, figure
# bytes, run summaries (but their timing keys) and report (but its date,
# directory and CPU times). Then docs/sweep.md's sweep.sbatch on a grid of
# 4 points in 2 shards: it must ask for no more CPUs than the node has; the
# time limit's signal (--signal=B:TERM, sent as Slurm sends it with
# scancel --batch --signal=TERM while points run) stops the running points
# with checkpoints, and submitting the same script again completes them
# (2 sessions in their checkpoints, 1 in the others'). The daemons are
# stopped by their pids.
# Installs slurm-wlm and munge with apt-get when they are missing; when
# Slurm cannot start (not root, no package, a daemon fails) it says why and
# counts as skipped.
#   usage: sh tests/t_slurm.sh build/roughgas   (from the repo root)
# The last line is "N passed, N failed". About 70 s (two tiny paper grids)
# and some 20 s for the sweep.
set -u

. "$(dirname "$0")/lib.sh"
ROOT=$(cd "$(dirname "$0")/.." && pwd)
TIMEOUT=${RG_SLURM_TIMEOUT:-900}

# skip_all WHY: Slurm cannot run here; nothing was tested
skip_all() {
    skip "slurm" "$1"
    finish
    exit 0
}

[ "$(id -u)" -eq 0 ] || skip_all "not root: a Slurm cluster needs root to start its daemons"
need=""
for c in munged munge unmunge mungekey slurmctld slurmd sbatch sinfo scontrol; do
    command -v $c >/dev/null 2>&1 || need="slurm-wlm munge"
done
if [ -n "$need" ]; then
    echo "t_slurm: installing $need (apt-get)"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $need >/dev/null 2>&1 ||
        { apt-get update -qq >/dev/null 2>&1 &&
          DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $need >/dev/null 2>&1; } ||
        skip_all "apt-get install -y $need failed"
fi
command -v gnuplot >/dev/null 2>&1 || skip_all "no gnuplot (tools/deps.sh installs gnuplot-nox)"

make_tmp slurm
chmod 755 "$T"
PIDS=""
stop_daemons() { # by pid, the newest first; SIGKILL after 10 s
    for p in $PIDS; do kill "$p" 2>/dev/null; done
    for p in $PIDS; do
        n=0
        while kill -0 "$p" 2>/dev/null && [ $n -lt 100 ]; do
            sleep 0.1
            n=$((n + 1))
        done
        kill -0 "$p" 2>/dev/null && kill -9 "$p" 2>/dev/null
    done
}
cleanup() {
    [ -n "${JOB:-}" ] && scancel "$JOB" 2>/dev/null
    stop_daemons
    rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 1' HUP INT TERM
# a daemon started in the foreground, in the background: its pid is $!
start() { # NAME COMMAND...
    name=$1
    shift
    "$@" >"$T/$name.out" 2>&1 &
    PIDS="$! $PIDS"
}
wait_for() { # SECONDS COMMAND...: until COMMAND succeeds
    secs=$1
    shift
    n=0
    until "$@" >/dev/null 2>&1; do
        n=$((n + 1))
        [ $n -gt $((secs * 5)) ] && return 1
        sleep 0.2
    done
}
# two free TCP ports (not listening in /proc/net/tcp*)
port_free() {
    ! grep -qi ":$(printf '%04X' "$1") " /proc/net/tcp /proc/net/tcp6 2>/dev/null
}
base=$((20000 + ($$ % 4000) * 2))
while ! port_free $base || ! port_free $((base + 1)); do base=$((base + 2)); done

# --- munge ----------------------------------------------------------------
mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/wrap"
chmod 711 "$T/munge"
mungekey --create --keyfile="$T/munge/munge.key" >/dev/null 2>&1 ||
    dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$T/munge/munge.key"
SOCK=$T/munge/socket
start munged munged -F -f --socket="$SOCK" --key-file="$T/munge/munge.key" \
    --log-file="$T/munge/munged.log" --pid-file="$T/munge/munged.pid" \
    --seed-file="$T/munge/munged.seed"
munge_ok() { munge -S "$SOCK" -n | unmunge -S "$SOCK"; }
wait_for 10 munge_ok ||
    skip_all "munged does not start: $(errtext "$T/munged.out")"

# --- slurm.conf from this machine --------------------------------------------
HOST=$(hostname -s)
NODE=$(slurmd -C 2>/dev/null | head -n 1 | sed 's/^NodeName=[^ ]* *//')
[ -n "$HOST" ] && [ -n "$NODE" ] || skip_all "slurmd -C says nothing about this machine"
export SLURM_CONF="$T/slurm.conf"
cat >"$SLURM_CONF" <<EOF
# written by tests/t_slurm.sh for one run
ClusterName=roughgas-test
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
AuthInfo=socket=$SOCK
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$HOST $NODE State=UNKNOWN
PartitionName=roughgas Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
start slurmctld slurmctld -D -f "$SLURM_CONF"
start slurmd slurmd -D -f "$SLURM_CONF"
node_idle() { [ "$(sinfo -h -n "$HOST" -o %t 2>/dev/null)" = idle ]; }
wait_for 30 node_idle ||
    skip_all "the one-node cluster does not come up: $(sinfo 2>&1 | tr '\n' '|') $(tail -n 3 "$T/slurmctld.log" "$T/slurmd.log" 2>/dev/null | tr '\n' '|' | head -c 600)"
ok "a one-node Slurm cluster on $HOST ($NODE)"

# --- the documented array, on a tiny grid ----------------------------------
# docs/paper.md: the script of "A Slurm job array ...", its indented block
awk '/Slurm job array/ { f = 1; next } f && /^    / { print substr($0, 5); g = 1; next }
     f && g { exit }' "$ROOT/docs/paper.md" >"$T/doc.sbatch"
TINY="--N 250 --warmup 5 --collisions 20"
sed -e "s|build/roughgas|$BIN|" -e "s|--full|$TINY|" -e "s|--quick|$TINY|" \
    -e "s|--out [^ ]*|--out $T/sharded|" "$T/doc.sbatch" >"$T/paper.sbatch"
why=""
grep -q '^#SBATCH --array=' "$T/paper.sbatch" || why="no #SBATCH --array line"
grep -q -- '--shard "$SLURM_ARRAY_TASK_ID/' "$T/paper.sbatch" || why="$why; no --shard \$SLURM_ARRAY_TASK_ID"
grep -q -- "$TINY" "$T/paper.sbatch" || why="$why; no --full or --quick to replace"
report "docs/paper.md has the sbatch --array script of paper --shard" "$why" \
    ": $(tr '\n' '|' <"$T/doc.sbatch")"
TASKS=$(sed -n 's/^#SBATCH --array=1-\([0-9]*\).*/\1/p' "$T/paper.sbatch")

# gnuplot through a wrapper that counts its calls (and who made them)
cat >"$T/wrap/gnuplot" <<EOF
#!/bin/sh
echo "task=\${SLURM_ARRAY_TASK_ID:-none} \$*" >>"\$RG_GNUPLOT_CALLS"
exec $(command -v gnuplot) "\$@"
EOF
chmod 755 "$T/wrap/gnuplot"
export PATH="$T/wrap:$PATH"

# the same grid in one process, for comparison (gnuplot counted too)
RG_GNUPLOT_CALLS=$T/single.calls "$BIN" paper $TINY --jobs 2 --quiet \
    --out "$T/single" >"$T/single.log" 2>&1
report "the single-process paper run exits 0" "$([ $? -eq 0 ] || errtext "$T/single.log")"

cd "$T" || exit 1
RG_GNUPLOT_CALLS=$T/sharded.calls timeout "$TIMEOUT" \
    sbatch --wait --parsable -o "$T/slurm-%A_%a.out" "$T/paper.sbatch" \
    >"$T/sbatch.out" 2>"$T/sbatch.err"
rc=$?
JOB=$(head -n 1 "$T/sbatch.out" | cut -d';' -f1)
report "sbatch --wait of the ${TASKS:-?}-task array exits 0 (within ${TIMEOUT}s)" \
    "$([ $rc -eq 0 ] || echo "exit $rc")" \
    ": $(errtext "$T/sbatch.err") $(cat "$T"/slurm-*.out 2>/dev/null | grep -i error | head -n 3 | tr '\n' '|')"
[ $rc -eq 124 ] && scancel "$JOB" 2>/dev/null
JOB=""
n=$(ls "$T"/slurm-*_*.out 2>/dev/null | wc -l)
report "every array task ran (${TASKS:-?} task logs)" "$([ "$n" -eq "${TASKS:-0}" ] || echo "$n logs")"

# --- exactly once ------------------------------------------------------------
S=$T/sharded
n=$(ls "$S"/runs/*/summary.json 2>/dev/null | wc -l)
report "55 complete runs" "$([ "$n" -eq 55 ] || echo "$n")"
bad=""
for ck in "$S"/runs/*/.checkpoint; do
    [ "$(od -An -t u8 -j 48 -N 8 "$ck" | tr -d ' ')" = 1 ] || bad="$bad $(basename "$(dirname "$ck")")"
done
report "each run ran once (one session in each checkpoint)" "$bad"
figs=$(cd "$S/figures" 2>/dev/null && ls)
want=$(cd "$T/single/figures" 2>/dev/null && ls)
report "the figures, once: $(echo "$want" | wc -w) files as in the single run, nothing else" \
    "$([ -n "$figs" ] && [ "$figs" = "$want" ] || echo "'$(echo $figs)' against '$(echo $want)'")"
calls=$(wc -l <"$T/sharded.calls" 2>/dev/null || echo 0)
calls1=$(wc -l <"$T/single.calls" 2>/dev/null || echo 0)
tasks=$(sed 's/ .*//' "$T/sharded.calls" 2>/dev/null | sort -u | tr '\n' ' ')
report "drawn exactly once: $calls gnuplot calls as in the single run, from one task ($tasks)" \
    "$([ "$calls" -eq "$calls1" ] && [ "$calls" -gt 0 ] &&
        [ "$(echo $tasks | wc -w)" -eq 1 ] || echo "$calls calls against $calls1, tasks $tasks")"
reports=$(cd "$S" && ls -a | grep -i report | tr '\n' ' ')
report "the report, once (report.md, report.html)" \
    "$([ "$reports" = "report.html report.md " ] || echo "$reports")"

# --- the same as one process --------------------------------------------------
# the table without its timing columns
untimed_tsv() {
    awk -F '\t' 'NR == 1 { for (i = 1; i <= NF; i++) drop[i] = ($i ~ /^(wall|cpu)_seconds$/) }
        { s = ""; for (i = 1; i <= NF; i++) if (!drop[i]) s = s $i "\t"; print s }' "$1"
}
untimed_tsv "$S/table.tsv" >"$T/a.tsv"
untimed_tsv "$T/single/table.tsv" >"$T/b.tsv"
report "table.tsv as the single run's (but wall and CPU seconds)" \
    "$([ -s "$T/a.tsv" ] && cmp "$T/a.tsv" "$T/b.tsv" 2>&1)"
diffs=""
for f in $want; do
    cmp -s "$S/figures/$f" "$T/single/figures/$f" || diffs="$diffs $f"
done
report "figures byte for byte as the single run's" "$diffs"
untimed() { grep -v -E '"(wall|cpu)_seconds"' "$1"; }
diffs=""
for d in "$T"/single/runs/*/; do
    p=$(basename "$d")
    untimed "$d/summary.json" >"$T/a.json"
    untimed "$S/runs/$p/summary.json" >"$T/b.json" 2>/dev/null
    cmp -s "$T/a.json" "$T/b.json" || diffs="$diffs $p"
done
report "run summaries as the single run's (but wall and CPU seconds)" "$diffs"
norm() { # the report without its date, directory and CPU times
    sed -e "s|$2|DIR|g" -e 's/on [0-9-]* [0-9:]* UTC/on DATE/' \
        -e 's/collisions in all, .*/collisions in all/' "$1"
}
norm "$S/report.md" "$S" >"$T/a.md"
norm "$T/single/report.md" "$T/single" >"$T/b.md"
report "report.md as the single run's (but its date, directory, CPU times)" \
    "$(diff "$T/a.md" "$T/b.md" | head -n 6 | tr '\n' '|')"

# --- docs/sweep.md's sweep.sbatch: its signal, then submitted again ---------
# the script of "A Slurm job array", as written but for the program's path,
# the grid (4 points of a few seconds), 2 shards and the sweep directory
awk '/^### A Slurm job array/ { f = 1; next } f && /^    / { print substr($0, 5); g = 1; next }
     f && g { exit }' "$ROOT/docs/sweep.md" >"$T/sweep.doc"
GRID="--N 250 --e 0.9,0.8 --seed 1,2 --warmup 100 --collisions 6000"
sed -e "s|\./build/roughgas|$BIN|" -e 's|--array=1-[0-9]*|--array=1-2|' \
    -e "s|^\( *\)--N 8000 .*|\1$GRID \\\\|" -e '/^ *--warmup 200 --collisions 2000 \\$/d' \
    -e "s|--out [^ ]*|--out $T/sw|" "$T/sweep.doc" >"$T/sweep.sbatch"
why=""
grep -q -- "$GRID" "$T/sweep.sbatch" || why="no grid line '--N 8000 ...' to replace"
grep -q -- '--collisions 2000' "$T/sweep.sbatch" && why="$why; the warm-up line is still there"
grep -q '^#SBATCH --signal=B:TERM@' "$T/sweep.sbatch" || why="$why; no #SBATCH --signal=B:TERM@..."
grep -q '^ *exec ' "$T/sweep.sbatch" || why="$why; the sweep is not exec'd (the signal would stop the shell)"
report "docs/sweep.md has sweep.sbatch (exec'd sweep, --signal=B:TERM, --shard)" "$why" \
    ": $(tr '\n' '|' <"$T/sweep.doc")"
# what it asks for fits this node (16 CPUs a task pends forever on 2)
cpus=$(echo "$NODE" | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p')
ask=$(sed -n 's/^#SBATCH --cpus-per-task=\([0-9]*\).*/\1/p' "$T/sweep.sbatch")
report "sweep.sbatch asks for no more CPUs than the node has (${ask:-the node's}, of ${cpus:-?})" \
    "$([ -z "$ask" ] || [ "$ask" -le "${cpus:-0}" ] || echo "--cpus-per-task=$ask")"
job_over() { [ -z "$(squeue -h -j "$JOB" 2>/dev/null)" ]; }
running_point() { # a point whose run has started (its lock) and not ended
    for d in "$T"/sw/*/; do
        [ -e "$d.lock" ] && [ ! -e "${d}summary.json" ] && return 0
    done
    return 1
}
JOB=$(cd "$T" && sbatch --parsable -o "$T/sw-%A_%a.out" "$T/sweep.sbatch" 2>"$T/sw.err" | cut -d';' -f1)
report "sbatch sweep.sbatch submits (job ${JOB:-none})" "$([ -n "$JOB" ] || errtext "$T/sw.err")"
# the time limit's signal as --signal=B:TERM sends it: to the batch shell,
# which is the sweep, while it runs its points
sig=""
if [ -n "$JOB" ] && wait_for 120 running_point; then
    scancel --batch --signal=TERM "$JOB" 2>"$T/scancel.err" || sig="scancel: $(errtext "$T/scancel.err")"
else
    sig="no point started within 120 s"
fi
wait_for "$TIMEOUT" job_over || sig="$sig; the job did not end"
JOB=""
stopped=""
for d in "$T"/sw/*/; do
    [ -e "${d}summary.json" ] || { [ -e "$d.checkpoint" ] && stopped="$stopped $(basename "$d")"; }
done
report "the signal stops the running points with checkpoints (${stopped:-none})" \
    "$sig$([ -n "$stopped" ] || echo "; no point left with a checkpoint and no result")" \
    ": $(cat "$T"/sw-*.out 2>/dev/null | tail -n 4 | tr '\n' '|')"
# submitted again, the same script carries on: the stopped points resume
rm -f "$T"/sw-*.out
(cd "$T" && timeout "$TIMEOUT" sbatch --wait --parsable -o "$T/sw-%A_%a.out" \
    "$T/sweep.sbatch" >"$T/sw2.out" 2>"$T/sw2.err")
rc=$?
report "sweep.sbatch submitted again completes (sbatch --wait exit 0)" \
    "$([ $rc -eq 0 ] || echo "exit $rc: $(errtext "$T/sw2.err") $(cat "$T"/sw-*.out 2>/dev/null | tail -n 3 | tr '\n' '|')")"
n=$(ls "$T"/sw/*/summary.json 2>/dev/null | wc -l)
bad=""
for d in "$T"/sw/*/; do
    p=$(basename "$d")
    s=$(od -An -t u8 -j 48 -N 8 "$d.checkpoint" 2>/dev/null | tr -d ' ')
    case " $stopped " in
    *" $p "*) [ "$s" = 2 ] || bad="$bad $p: $s sessions, want 2 (resumed);" ;;
    *) [ "$s" = 1 ] || bad="$bad $p: $s sessions, want 1 (not run again);" ;;
    esac
done
report "all 4 points complete, the stopped ones resumed, the others not run again" \
    "$([ "$n" -eq 4 ] || echo "$n results; ")$bad"
rows=$("$BIN" collect "$T/sw" 2>/dev/null | wc -l)
report "roughgas collect of the sweep: a header and 4 rows" "$([ "$rows" -eq 5 ] || echo "$rows lines")"

# --- the daemons, stopped by pid -------------------------------------------
stop_daemons
alive=""
for p in $PIDS; do kill -0 "$p" 2>/dev/null && alive="$alive $p"; done
report "munged, slurmctld and slurmd stopped by pid" "$alive"
PIDS=""
finish
