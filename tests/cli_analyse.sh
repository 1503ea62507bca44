#!/bin/sh
# cli_analyse.sh - snapshots (roughgas run --snapshot-every) and roughgas
# analyse: the analysis of every measured sample equals the run's own
# cell-wise results; --modes prints the box's longest-wavelength modes;
# snapshots survive kill and resume; bad input is refused.
#   usage: sh tests/cli_analyse.sh build/roughgas   (from the repo root)
# Each check prints "ok   name", "FAIL name: details" or "skip name: why";
# the last line is "N passed, N failed", the exit status non-zero on any
# failure. Everything happens in a temporary directory removed at the end.
# $P, $Q are split into words on purpose:
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
make_tmp analyse
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

PY=
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3


# refuse NAME PATTERN OUTDIR -- ARGS: exit status 2, one line on stderr
# matching the ERE PATTERN, OUTDIR (unless "-") not created
refuse() {
    r_name=$1 r_pat=$2 r_dir=$3
    shift 4
    rg "$@"
    r_why=
    [ "$rc" -eq 2 ] || r_why="exit status $rc, want 2; "
    [ "$(nlines "$T/err")" -eq 1 ] || r_why="${r_why}$(nlines "$T/err") lines on stderr, want 1; "
    head -n 1 "$T/err" | grep -Eq -- "$r_pat" || r_why="${r_why}message lacks /$r_pat/; "
    [ "$r_dir" != - ] && [ -e "$r_dir" ] && r_why="${r_why}$r_dir was created; "
    [ -n "$r_why" ] && r_why="${r_why}stderr: $(errtext)"
    report "$r_name" "$r_why"
}

# the cell-wise keys of summary.json, as analysis.json must have them
KEYS='Lambda_cell Lambda_cell_err T_cell T_cell_err theta_cell theta_cell_err
theta_over_T_cell theta_over_T_cell_err alpha_C alpha_C_err gamma_C
gamma_C_err alpha_Omega alpha_Omega_err gamma_Omega gamma_Omega_err
flatness_C flatness_Omega'
# key_line FILE KEY: the value of KEY as written (%.17g), without a comma
key_line() { grep "^  \"$2\": " "$1" | sed 's/,$//'; }
# same_keys A B: empty when every cell-wise key reads the same in A and B
same_keys() {
    for k in $KEYS; do
        a=$(key_line "$1" "$k")
        b=$(key_line "$2" "$k")
        if [ -z "$a" ]; then
            printf '%s missing in %s; ' "$k" "$1"
        elif [ "$a" != "$b" ]; then
            printf '%s: %s vs %s; ' "$k" "${a#*: }" "${b#*: }"
        fi
    done
}

P="--N 500 --phi 0.05 --e 0.8 --beta 0.2 --kappa 0.5 --seed 7 --quiet"

# ------------------------------------------------------------------
# every measured sample saved, analysed: the run's own results

rg run $P --warmup 10 --collisions 60 --snapshot-every 1 --out "$T/a"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
report "a run with --snapshot-every 1 completes" "$why"

nsnap=$(ls "$T/a/snapshots" 2>/dev/null | grep -c '^snap-[0-9]*\.xyz$')
nsamp=$(key_line "$T/a/summary.json" samples | sed 's/.*: //')
why=
[ "$nsnap" = "$nsamp" ] || why="$nsnap snapshots, summary.json has $nsamp measured samples"
[ -f "$T/a/snapshots/snap-000000.xyz" ] || why="${why}; no snap-000000.xyz"
report "one snapshot per measured sample, numbered from snap-000000.xyz" "$why"

# the snapshots are written as final.xyz is: the same comment line keys
l2() { sed -n 2p "$1" | sed 's/"[^"]*"/Q/g; s/=[^ ]*/=/g'; }
why=
[ "$(l2 "$T/a/snapshots/snap-000003.xyz")" = "$(l2 "$T/a/final.xyz")" ] ||
    why="comment lines differ: $(l2 "$T/a/snapshots/snap-000003.xyz") vs $(l2 "$T/a/final.xyz")"
[ "$(awk 'END { print NR }' "$T/a/snapshots/snap-000003.xyz")" -eq 502 ] ||
    why="${why}; not N + 2 lines"
ls -a "$T/a/snapshots" | grep -q '\.tmp' && why="${why}; temporary files left"
report "snapshots are extended XYZ like final.xyz, no temporary files left" "$why"

rg analyse "$T/a"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
[ -f "$T/a/analysis/analysis.json" ] || why="${why}no analysis/analysis.json; "
report "roughgas analyse DIR writes DIR/analysis" "$why"

report "analysis.json has the run's cell-wise results, bit for bit" \
    "$(same_keys "$T/a/analysis/analysis.json" "$T/a/summary.json")"

why=
nconf=$(key_line "$T/a/analysis/analysis.json" configurations | sed 's/.*: //')
[ "$nconf" = "$nsamp" ] || why="configurations $nconf, want $nsamp"
for f in cell_series.tsv hist_cos2psi.tsv hist_cospsi.tsv hist_phi.tsv \
    hist_T.tsv hist_theta.tsv vdf_C.tsv vdf_Omega.tsv tailfit.tsv corr.tsv; do
    cmp -s "$T/a/$f" "$T/a/analysis/$f" || why="$why; $f differs"
done
report "the analysis's data files equal the run's (and it counts the configurations)" "$why"

if [ -n "$PY" ]; then
    why=$("$PY" - "$T/a/analysis/analysis.json" "$T/a/summary.json" 2>&1 <<'EOF'
import json, sys
a = json.load(open(sys.argv[1]))
s = json.load(open(sys.argv[2]))
keys = """Lambda_cell Lambda_cell_err T_cell T_cell_err theta_cell
theta_cell_err theta_over_T_cell theta_over_T_cell_err alpha_C alpha_C_err
gamma_C gamma_C_err alpha_Omega alpha_Omega_err gamma_Omega gamma_Omega_err
flatness_C flatness_Omega""".split()
bad = [k for k in keys if k not in a or a[k] != s[k]]
if bad: print("differ:", bad)
if a.get("configurations") != s["samples"]: print("configurations differ")
EOF
) || why="the check's script failed: $why"
    report "analysis.json parses as JSON and agrees" "$why"
else
    skip "analysis.json parses as JSON and agrees" "no python3"
fi

# free cooling without warm-up: the initial state is the first snapshot
rg run $P --shear 0 --warmup 0 --collisions 20 --snapshot-every 4 --out "$T/f"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
nsamp=$(key_line "$T/f/summary.json" samples | sed 's/.*: //')
want=$(((nsamp + 3) / 4))
nsnap=$(ls "$T/f/snapshots" 2>/dev/null | grep -c '^snap-[0-9]*\.xyz$')
[ "$nsnap" -eq "$want" ] || why="${why}$nsnap snapshots of $nsamp samples, want $want; "
t0=$(sed -n 2p "$T/f/snapshots/snap-000000.xyz" | sed 's/.* Time=\([^ ]*\) .*/\1/')
[ "$t0" = 0 ] || why="${why}first snapshot at Time=$t0, want the initial state (0); "
report "--snapshot-every 4 saves samples 0, 4, 8, ... (free cooling, no warm-up)" "$why"

rg analyse "$T/f" --out "$T/f-an" --cells 3
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
n=$(key_line "$T/f-an/analysis.json" configurations | sed 's/.*: //')
g=$(key_line "$T/f-an/analysis.json" cell_grid | sed 's/.*: //')
[ "$n" = "$want" ] && [ "$g" = 3 ] || why="${why}configurations $n (want $want), cell_grid $g (want 3)"
report "analyse --out ADIR --cells n of every 4th sample" "$why"

# --modes: one row of the box's longest-wavelength modes per snapshot on
# stdout after the header and the theory line; nothing written
rg analyse "$T/f" --modes
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
head -n 1 "$T/out" | grep -q '^# k t T theta theta_over_T E_perp E_long S E_xy' || why="${why}header: $(errtext "$T/out"); "
sed -n 2p "$T/out" | grep -Eq '^# theory: e .* k/kc [0-9.e+-]+ s_perp ' || why="${why}no theory line; "
rows=$(grep -vc '^#' "$T/out")
[ "$rows" = "$want" ] || why="${why}$rows rows, want $want; "
awk '!/^#/ && NF == 19 && $6 > 0 && $8 > 0 && $19 >= 0 { n++ } !/^#/ && $1 == 0 && $5 != 1 { bad = 1 }
     END { exit !(n == NR - 2 && !bad) }' "$T/out" || why="${why}rows malformed: $(errtext "$T/out"); "
[ -e "$T/f/analysis" ] && why="${why}DIR/analysis written; "
report "analyse --modes prints the modes of every snapshot and writes nothing" "$why"

# a new run into the directory leaves no snapshots of the old one
rg run $P --warmup 1 --collisions 5 --force --out "$T/f"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
ls "$T/f/snapshots" 2>/dev/null | grep -q 'snap-' && why="${why}old snapshots left"
report "run --force removes an earlier run's snapshots" "$why"

# given files, and DIR/final.xyz when there are no snapshots
rg analyse "$T/f" --out "$T/fin"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
n=$(key_line "$T/fin/analysis.json" configurations | sed 's/.*: //')
[ "$n" = 1 ] || why="${why}configurations $n, want 1 (final.xyz)"
report "without snapshots DIR/final.xyz is analysed" "$why"

rg analyse "$T/a" --out "$T/two" "$T/a/snapshots/snap-000001.xyz" "$T/a/snapshots/snap-000002.xyz"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
n=$(key_line "$T/two/analysis.json" configurations | sed 's/.*: //')
[ "$n" = 2 ] || why="${why}configurations $n, want 2"
report "the XYZ files given are analysed" "$why"

rg analyse "$T/a" --out "$T/two" --force "$T/a/snapshots/snap-000001.xyz"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
n=$(key_line "$T/two/analysis.json" configurations | sed 's/.*: //')
[ "$n" = 1 ] || why="${why}configurations $n, want 1"
ls -a "$T" | grep -q '^\.two\.' && why="${why}; staging directory left"
report "--force replaces an existing output directory" "$why"

# ------------------------------------------------------------------
# kill and resume: the snapshots end as those of an uninterrupted run

Q="--N 1000 --phi 0.05 --e 0.8 --beta 0.2 --kappa 0.5 --seed 11 --warmup 10 --collisions 400 --snapshot-every 2 --quiet"
rg run $Q --out "$T/ref"
"$BIN" run $Q --checkpoint-every 0.002 --out "$T/kill" >/dev/null 2>&1 &
pid=$!
k=0
while [ ! -f "$T/kill/.checkpoint" ] && [ $k -lt 500 ]; do
    sleep 0.02
    k=$((k + 1))
done
sleep 0.4
kill -KILL "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
krc=$?
before=$(ls "$T/kill/snapshots" 2>/dev/null | grep -c '^snap-')
after_ref=$(ls "$T/ref/snapshots" | grep -c '^snap-')
# the kill happened: status 128 + 9, a checkpoint to resume from, the run
# unfinished (no final.xyz, fewer snapshots than the whole run's)
why=
[ "$krc" -eq 137 ] || why="status $krc after SIGKILL, want 137 (did the run end first?); "
[ -f "$T/kill/.checkpoint" ] || why="${why}no checkpoint; "
[ ! -e "$T/kill/final.xyz" ] || why="${why}final.xyz written before the kill; "
[ "$before" -lt "$after_ref" ] || why="${why}all $before snapshots written before the kill; "
report "SIGKILL stopped the run midway ($before of $after_ref snapshots)" "$why"
rg run --resume "$T/kill" --quiet
why=
[ "$rc" -eq 0 ] || why="resume: exit status $rc; stderr: $(errtext); "
diff -r "$T/ref/snapshots" "$T/kill/snapshots" >/dev/null 2>&1 ||
    why="${why}snapshots differ from the uninterrupted run's"
cmp -s "$T/ref/final.xyz" "$T/kill/final.xyz" || why="${why}; final.xyz differs"
report "SIGKILL and --resume: snapshots identical to an uninterrupted run ($before of $after_ref before the kill)" "$why"

refuse "--resume with another --snapshot-every is refused" 'snapshot-every' - \
    -- run --resume "$T/kill" --snapshot-every 3 --quiet

# a checkpoint of the format before --snapshot-every is refused, not misread
if [ -n "$PY" ]; then
    mkdir "$T/old"
    "$PY" - "$T/ref/.checkpoint" "$T/old/.checkpoint" <<'EOF'
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
# the run blob starts at 80: magic, 17 configuration fields, snapshot_every
struct.pack_into("<Q", b, 80, 0x314e555253475231)
del b[80 + 8 + 17 * 8:80 + 8 + 18 * 8]
struct.pack_into("<Q", b, 16, struct.unpack_from("<Q", b, 16)[0] - 8)
struct.pack_into("<Q", b, 72, struct.unpack_from("<Q", b, 72)[0] - 8)
h = 0xcbf29ce484222325
for c in bytes(b[:24]) + bytes(b[32:]):
    h = ((h ^ c) * 0x100000001b3) & 0xffffffffffffffff
struct.pack_into("<Q", b, 24, h)
open(sys.argv[2], "wb").write(bytes(b))
EOF
    refuse "a checkpoint of the older format is refused by name" 'older roughgas' - \
        -- run --resume "$T/old" --quiet
else
    skip "a checkpoint of the older format is refused by name" "no python3"
fi

# ------------------------------------------------------------------
# bad input: one line naming the file, exit status 2, nothing written

refuse "a missing run directory" "$T/none" "$T/none" -- analyse "$T/none"
mkdir "$T/empty"
refuse "no configurations" "no configurations" "$T/empty/analysis" -- analyse "$T/empty"
refuse "an existing output directory without --force" "exists.*--force" - \
    -- analyse "$T/a"
S=$T/a/snapshots
head -c 3000 "$S/snap-000004.xyz" >"$T/trunc.xyz"
refuse "a truncated file" "trunc.xyz: truncated" "$T/o1" \
    -- analyse "$T/a" --out "$T/o1" "$S/snap-000001.xyz" "$T/trunc.xyz"
sed '7s/^S [^ ]*/S 1.2.3/' "$S/snap-000004.xyz" >"$T/badnum.xyz"
refuse "a malformed number" "badnum.xyz: line 7" "$T/o2" \
    -- analyse "$T/a" --out "$T/o2" "$T/badnum.xyz"
sed '2s/velo:R:3:omega/omega/; 3,$s/^\(S [^ ]* [^ ]* [^ ]*\) [^ ]* [^ ]* [^ ]*/\1/' \
    "$S/snap-000004.xyz" >"$T/novelo.xyz"
refuse "a file without velocities" "novelo.xyz: no velo" "$T/o3" \
    -- analyse "$T/a" --out "$T/o3" "$T/novelo.xyz"
refuse "files that disagree (N)" "snap-000000.xyz does not match" "$T/o4" \
    -- analyse "$T/a" --out "$T/o4" "$S/snap-000002.xyz" "$T/ref/snapshots/snap-000000.xyz"
sed '2s/ shear=1 / shear=2 /' "$S/snap-000004.xyz" >"$T/shear2.xyz"
refuse "files that disagree (shear)" "shear2.xyz does not match" "$T/o5" \
    -- analyse "$T/a" --out "$T/o5" "$S/snap-000002.xyz" "$T/shear2.xyz"
refuse "a missing file" "nofile.xyz" "$T/o6" \
    -- analyse "$T/a" --out "$T/o6" "$S/snap-000002.xyz" "$T/nofile.xyz"
refuse "--cells out of range" "cells" - -- analyse "$T/a" --out "$T/o7" --cells 0
refuse "--snapshot-every out of range" "snapshot-every" "$T/o8" \
    -- run $P --snapshot-every -1 --out "$T/o8"

# ------------------------------------------------------------------
# help

rg run --help
why=
grep -q -- '--snapshot-every' "$T/out" || why="no --snapshot-every in run --help"
report "run --help shows --snapshot-every" "$why"
rg analyse --help
why=
[ "$rc" -eq 0 ] && grep -q 'usage: roughgas analyse' "$T/out" || why="exit $rc: $(head -c 200 "$T/out")"
rg --help
grep -q 'analyse' "$T/out" || why="${why}; roughgas --help does not list analyse"
report "analyse --help, and roughgas --help lists it" "$why"

finish
