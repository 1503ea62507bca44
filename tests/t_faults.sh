#!/bin/sh
# t_faults.sh - injected I/O faults. build/faultshim.so (tests/faultshim.c,
# LD_PRELOAD) counts the calls that make files (open for writing, write,
# fsync, rename) and fails the k-th of one kind with ENOSPC, EIO or EROFS.
# For each command below (a short run, run --resume, a sweep of two points,
# analyse, report on a small paper directory, a run with snapshots):
#   - an uninterrupted reference, whose log of calls must show every result
#     file written under a temporary name, fsynced after its last write,
#     renamed into place and its directory fsynced right after the rename,
#     and no result file written under its final name;
#   - then, for each k chosen, the command with the k-th call failing:
#     a non-zero exit, exactly one error line on stderr naming the error
#     (besides warnings and the line saying how to resume), every result
#     file either the earlier version or the finished one (never partial,
#     never lost), no temporary file left; then the command a user would
#     run next (run --resume when a checkpoint exists, else the same
#     command with --force; sweep, analyse, report again) exits 0 with the
#     bits of the uninterrupted run, timing fields aside.
# Which k: the call sites are the first call of each kind on each file it
# touches (checkpoint, summary.json, a data file, a snapshot, sweep.tsv,
# the lock, the directory fsync after a rename, ...) and the last call of
# each kind. FAULTS=sites (tests/long_faults.sh) tries every call site,
# FAULTS=all every k; by default (make test) the middle call site of each
# kind. FAULT_ONLY="run sweep ..." limits the commands
# (by their first word).
#   usage: sh tests/t_faults.sh build/roughgas   (from the repo root)
# The last line is "N passed, N failed, N skipped".
# shellcheck disable=SC2086 # $P and the commands are split on purpose
set -u

. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/faultlib.sh"
SHIM=$(dirname "$BIN")/faultshim.so
[ -f "$SHIM" ] || setup_fail "$SHIM is missing (make build/faultshim.so)"
make_tmp faults
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM
FAULTS=${FAULTS:-few}
ONLY=${FAULT_ONLY:-}
W=$T/w # every command works here, so that paths inside files agree
total=0

# under_shim ARGS...: the program under the shim; RG_FAULT_* as set
under_shim() {
    LD_PRELOAD=$SHIM RG_FAULT_COUNTER=$T/counter "$BIN" "$@" >"$T/out" 2>"$T/err"
    rc=$?
    rm -f "$T/counter"
}

# order_check LOG: the durable-write order in a log of the shim; prints
# what is wrong, nothing when all is well
order_check() {
    awk '
    function base(p) { sub(/.*\//, "", p); return p }
    function dir(p) { sub(/\/[^\/]*$/, "", p); return p }
    function tmp(p) { return base(p) ~ /^\..*\.tmp$/ }
    function logfile(p) { return base(p) ~ /(^run\.(out|err)$|\.lock$|^gnuplot\.log$)/ }
    function bad(s) { if (nbad++ < 5) printf "line %d: %s; ", NR, s }
    {
        pid = $1; kind = $2; p = $3
        if (pid in want) {
            if (kind != "fsync-dir" || p != want[pid])
                bad("rename into " want[pid] " not followed by fsync of the directory (" kind " " p ")")
            delete want[pid]
        }
        if (kind == "open" || kind == "write") {
            if (!tmp(p) && !logfile(p)) bad(kind " of " p " under its final name")
            state[p] = "dirty"
        } else if (kind == "fsync" || kind == "fsync-dir") {
            state[p] = "synced"
        } else if (kind == "rename") {
            if (state[$3] != "synced") bad("rename of " $3 " without fsync after its last write")
            delete state[$3]
            want[pid] = dir($4)
            renames++
        }
    }
    END {
        for (pid in want) bad("the last rename into " want[pid] " not followed by fsync of the directory")
        if (renames == 0) bad("no rename at all")
        if (nbad > 5) printf "(%d in all); ", nbad
    }' "$1"
}

# the k to try for each kind, from the reference's log: "kind k" lines
choose_k() {
    awk -v all="$FAULTS" '
    function site(p, b) {
        b = p; sub(/.*\//, "", b); sub(/^\./, "", b); sub(/\.[^.]*\.[0-9]+\.tmp$/, "", b)
        if (b ~ /^snap-/) return "snapshot"
        if (b ~ /\.lock$/) return "lock"
        if (b ~ /^(checkpoint|summary\.json|final\.xyz|timeseries\.tsv|profile\.tsv|sweep\.tsv|report\.(md|html)|run\.(out|err)|analysis\.json)$/) return b
        return "data file"
    }
    {
        kind = $2; if (kind == "fsync-dir") kind = "fsync"
        n[kind]++
        s = $2 " " ($2 == "fsync-dir" ? last[$1] : site($3))
        if ($2 == "rename") last[$1] = site($4)
        if (all == "all" || !(s in seen)) { seen[s] = 1; print kind, n[kind] }
        lastk[kind] = n[kind]
    }
    END { if (all != "all") for (k in lastk) print k, lastk[k] }' "$1" | sort -u | sort -k1,1 -k2n
}

# fault_cmd NAME PREP AGAIN ARGS...: the command ARGS (in $W) with faults;
# PREP makes the earlier state in $W, AGAIN is what to run after a fault
# (a function, given the ARGS)
fault_cmd() {
    f_name=$1 f_prep=$2 f_again=$3
    shift 3
    if [ -n "$ONLY" ]; then
        case " $ONLY " in *" $1 "*) ;; *) return ;; esac
    fi
    f_t0=$(date +%s)
    rm -rf "$W" "$T/before" "$T/ref"
    $f_prep
    [ -d "$W" ] && cp -a "$W" "$T/before"
    mkdir -p "$T/before"
    # the reference, twice: the second shows the compared files are
    # deterministic (else the checks below could not tell anything)
    rm -f "$T/log"
    RG_FAULT_LOG=$T/log under_shim "$@"
    if [ "$rc" -ne 0 ]; then
        fail "$f_name: reference" "exit status $rc: $(errtext)"
        return
    fi
    mv "$W" "$T/ref"
    rm -rf "$W"
    [ -d "$T/before/." ] && [ -n "$(ls -A "$T/before")" ] && cp -a "$T/before" "$W"
    "$BIN" "$@" >/dev/null 2>&1
    report "$f_name: the uninterrupted command is deterministic (the files compared)" \
        "$(same_tree "$T/ref" "$W")"
    report "$f_name: durable order (temporary name, write, fsync, rename, fsync of the directory)" \
        "$(order_check "$T/log")"
    choose_k "$T/log" >"$T/ks.all"
    # make test: one call site of each kind, the middle one of its list
    if [ "$FAULTS" = few ]; then
        awk '{ n[$1]++; l[$1, n[$1]] = $0 }
            END { for (k in n) print l[k, int((n[k] + 1) / 2)] }' "$T/ks.all" | sort >"$T/ks"
    else
        cp "$T/ks.all" "$T/ks"
    fi
    counts=$(awk '{ k = $2; if (k == "fsync-dir") k = "fsync"; n[k]++ } END { for (k in n) printf "%s %d, ", k, n[k] }' "$T/log")
    tried=0
    failures=0
    e=0
    while read -r kind k; do
        # EROFS only where the program must not accept it: a directory
        # that refuses fsync is accepted on purpose (durable.h)
        case $kind:$e in
        fsync:2) e=0 ;;
        esac
        errno=$(echo "ENOSPC EIO EROFS" | cut -d ' ' -f $((e + 1)))
        msg=$(echo "No space left on device|Input/output error|Read-only file system" | cut -d '|' -f $((e + 1)))
        e=$(((e + 1) % 3))
        rm -rf "$W"
        [ -n "$(ls -A "$T/before")" ] && cp -a "$T/before" "$W"
        RG_FAULT_CALL=$kind RG_FAULT_K=$k RG_FAULT_ERRNO=$errno under_shim "$@"
        tried=$((tried + 1))
        why=
        [ "$rc" -ne 0 ] || why="exit status 0; "
        cp "$T/err" "$T/ferr"
        # the error lines: not warnings, not a sweep's closing line
        grep -v -e '^roughgas: warning:' -e '^roughgas sweep: finished' "$T/ferr" >"$T/errs"
        errs=$(nlines "$T/errs")
        [ "$errs" -eq 1 ] || why="$why$errs error lines; "
        grep -Eq "^roughgas( sweep)?: .*$msg" "$T/errs" ||
            why="${why}no error line says '$msg'; "
        why="$why$(whole_or_absent "$W" "$T/before" "$T/ref")"
        left=$(find "$W" -name '*.tmp' 2>/dev/null | head -n 1)
        [ -n "$left" ] && why="${why}temporary file left: $left; "
        $f_again "$@"
        [ "$rc" -eq 0 ] || why="${why}then: exit status $rc: $(errtext); "
        why="$why$(same_tree "$T/ref" "$W")"
        if [ -n "$why" ]; then
            failures=$((failures + 1))
            [ $failures -le 3 ] && fail "$f_name: $kind call $k fails ($errno)" "${why}stderr was: $(errtext "$T/ferr")"
        fi
    done <"$T/ks"
    total=$((total + tried))
    f_secs=$(($(date +%s) - f_t0))
    report "$f_name: $tried faults ($counts calls in all; $f_secs s): each a clean error, no partial file, the rerun gives the same bits" \
        "$([ $failures -eq 0 ] || echo "$failures of $tried failed (first three above)")"
}

P="--N 300 --phi 0.1 --e 0.8 --beta 0.2 --seed 3 --warmup 2 --collisions 10 --quiet"

none() { :; }
# after a failed run: resume from its checkpoint, else start it again
run_again() {
    if [ -f "$W/.checkpoint" ]; then
        "$BIN" run --resume "$W" --quiet >"$T/out" 2>"$T/err"
    else
        "$BIN" "$@" --force >"$T/out" 2>"$T/err"
    fi
    rc=$?
}
same_again() {
    "$BIN" "$@" >"$T/out" 2>"$T/err"
    rc=$?
}
# analyse again; when the failure came after the analysis was in place
# (the directory's fsync), it asks for --force as for any existing one
analyse_again() {
    same_again "$@"
    [ "$rc" -eq 2 ] && grep -q -- '--force' "$T/err" && same_again "$@" --force
}

fault_cmd "run" none run_again run $P --out "$W"

# a run stopped part-way: its second periodic checkpoint failed to be put
# in place (the shim, rename 3), so the first remains to resume from
resume_prep() {
    RG_FAULT_CALL=rename RG_FAULT_K=3 under_shim run $P --collisions 30 \
        --checkpoint-every 0.001 --out "$W"
    [ -f "$W/.checkpoint" ] && [ ! -f "$W/summary.json" ] ||
        fail "run --resume: a run stopped part-way" "status $rc: $(errtext)"
}
resume_again() {
    "$BIN" run --resume "$W" --quiet >"$T/out" 2>"$T/err"
    rc=$?
}
# the periodic checkpoints depend on the clock: none while resuming
fault_cmd "run --resume" resume_prep resume_again run --resume "$W" --checkpoint-every 0 --quiet

fault_cmd "run --snapshot-every" none run_again run $P --snapshot-every 2 --out "$W"

fault_cmd "sweep (2 points)" none same_again \
    sweep --N 200 --warmup 2 --collisions 6 --e 0.9,0.7 --jobs 1 --quiet --out "$W"

analyse_prep() {
    "$BIN" run $P --snapshot-every 3 --out "$W" >/dev/null 2>&1
}
fault_cmd "analyse" analyse_prep analyse_again analyse "$W"

# a small paper directory (55 runs, N 64): made once, only its report is
# written under faults
paper_prep() {
    if [ ! -d "$T/paper" ]; then
        "$BIN" paper --N 64 --warmup 10 --collisions 40 --jobs 2 --quiet \
            --out "$W" >/dev/null 2>&1 || fail "report: the paper directory" "paper failed"
        cp -a "$W" "$T/paper"
    else
        cp -a "$T/paper" "$W"
    fi
    # the report the faults hit must be a new one: an older report stands
    # as the earlier version
    sed -i 's/^/ /' "$W/report.md" "$W/report.html"
}
# the report under faults takes most of this script's time (each report
# is drawn again from the paper directory): make test (FAULTS=few, every
# command) leaves it to tests/long_faults.sh, which tries its every call
# site
if [ "$FAULTS" != few ] || [ -n "$ONLY" ]; then
    fault_cmd "report" paper_prep same_again report "$W"
fi

echo "faults injected in all: $total"
finish
