#!/bin/sh
# cli_flow.sh - the flow watch of free cooling (run.h, --flow-stop): a
# cooling gas in a box past the shear mode's critical size (N 2000, phi 0.1,
# e 0.7: L = 22 d, some 20 mean free paths) grows a box-scale flow; the run
# warns once, then stops with one line (exit status 1) and writes what it
# measured up to there. A homogeneous cooling gas (N 2000, phi 0.01, e 0.9,
# 700 collisions per particle) is not stopped and keeps its share near the
# homogeneous value; resumed with --flow-stop 0, the stopped run goes on to
# its end with the same samples; under --tc the run carries on past the
# share with a second warning; a sheared
# run is not watched; out-of-range values are refused, also on --resume.
#   usage: sh tests/cli_flow.sh build/roughgas   (from the repo root)
# About 3 s.
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
make_tmp flow
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

UNSTABLE="--N 2000 --phi 0.1 --e 0.7 --beta 0 --shear 0 --seed 21 --warmup 0 --quiet"

# ------------------------------------------------------------------
# past the critical size: a warning, then the stop, results kept

rg run $UNSTABLE --collisions 300 --out "$T/stop"
why=
[ "$rc" -eq 1 ] || why="exit status $rc (want 1); "
[ "$(nlines "$T/err")" -eq 2 ] || why="${why}$(nlines "$T/err") lines on stderr (want 2); "
head -n 1 "$T/err" | grep -Eq '^roughgas: warning: at [0-9.]+ collisions per particle the flow of [24]x[24]x[24] cells carries .* times its value in a homogeneous gas' ||
    why="${why}no warning first: $(errtext); "
tail -n 1 "$T/err" | grep -Eq 'the run stopped: the gas left the homogeneous cooling state at [0-9.]+ collisions per particle: the flow of [24]x[24]x[24] cells carries 0\.5[0-9]* of the kinetic energy .*use fewer N at this phi, a larger e or a shorter run .*--flow-stop 0 turns this stop off; the results up to here are written; the last good checkpoint, at 0 collisions per particle, is kept in .*roughgas run --resume .* continues from it$' ||
    why="${why}no stop line last: $(errtext); "
J="$T/stop/summary.json"
chk=$(python3 -c 'import json,sys
d = json.load(open(sys.argv[1])); bad = []
if d["flow_stopped"] is not True: bad.append("flow_stopped %r" % d["flow_stopped"])
top = max(d["flow_share_max"], d["flow_share_4_max"])
if not 0.5 < top < 0.6: bad.append("largest share %g" % top)
if d["flow_share_4_homogeneous"] != 63 / 1999: bad.append("homogeneous %r" % d["flow_share_4_homogeneous"])
if d["parameters"]["flow-stop"] != 0.5: bad.append("flow-stop %r" % d["parameters"]["flow-stop"])
if not 20 < d["samples"] < 150: bad.append("samples %d" % d["samples"])
print(" ".join(bad))' "$J" 2>&1)
[ -z "$chk" ] || why="${why}summary.json: $chk; "
for f in timeseries.tsv final.xyz profile.tsv; do
    [ -s "$T/stop/$f" ] || why="${why}$f missing; "
done
report "past the critical size: one warning, then one stop line (exit 1), the results up to it written" "$why"

# resumed from the start's checkpoint with --flow-stop 0: the run goes on to
# its end, warned once, with the same samples up to the stop (the watch
# decides only when to stop)
cp "$T/stop/timeseries.tsv" "$T/stopped.tsv"
rg run --resume "$T/stop" --flow-stop 0 --quiet
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
[ "$(grep -c 'roughgas: warning: at .* the flow of' "$T/err")" -eq 1 ] ||
    why="${why}want one flow warning: $(errtext); "
[ "$(key "$T/stop/summary.json" flow_stopped)" = False ] || why="${why}flow_stopped; "
[ "$(key "$T/stop/summary.json" collisions)" = 300000 ] || why="${why}collisions $(key "$T/stop/summary.json" collisions); "
n=$(awk 'END { print NR }' "$T/stopped.tsv")
head -n "$n" "$T/stop/timeseries.tsv" | cmp -s - "$T/stopped.tsv" ||
    why="${why}the samples before the stop differ; "
report "--resume --flow-stop 0 runs on past the share to the end, with the same samples" "$why"

# under the TC model the run carries on past --flow-stop into the
# clustering regime: the warning, one line that it carries on, exit 0
rg run $UNSTABLE --collisions 150 --tc 1e-4 --out "$T/tc"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
[ "$(nlines "$T/err")" -eq 2 ] || why="${why}$(nlines "$T/err") lines on stderr (want 2); "
head -n 1 "$T/err" | grep -Eq '^roughgas: warning: at [0-9.]+ collisions per particle the flow of [24]x[24]x[24] cells carries .* times its value in a homogeneous gas' ||
    why="${why}no warning first: $(errtext); "
tail -n 1 "$T/err" | grep -Eq '^roughgas: warning: at [0-9.]+ collisions per particle the flow of [24]x[24]x[24] cells carries 0\.5[0-9]* of the kinetic energy .*--flow-stop 0\.5\): the gas has left the homogeneous cooling state; the run carries on under the TC model \(--tc 0\.0001\) into the clustering regime' ||
    why="${why}no carry-on line last: $(errtext); "
[ "$(key "$T/tc/summary.json" flow_stopped)" = False ] || why="${why}flow_stopped; "
[ "$(key "$T/tc/summary.json" collisions)" = 150000 ] || why="${why}collisions $(key "$T/tc/summary.json" collisions); "
report "--tc: past --flow-stop the run warns that it carries on under the TC model and runs to its end" "$why"

# ------------------------------------------------------------------
# a homogeneous cooling gas: not stopped, no warning, share near (K-1)/(N-1)

rg run --N 2000 --phi 0.01 --e 0.9 --beta 0 --shear 0 --seed 21 --warmup 300 \
    --collisions 400 --quiet --out "$T/hcs"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
[ -s "$T/err" ] && why="${why}stderr: $(errtext); "
chk=$(python3 -c 'import json,sys
d = json.load(open(sys.argv[1])); bad = []
for k in ("", "_4"):
    s, m, h = (d["flow_share" + k], d["flow_share" + k + "_max"],
               d["flow_share" + k + "_homogeneous"])
    if not (0 < s < 5 * h and s <= m < 10 * h): bad.append("%s: %g %g %g" % (k, s, m, h))
if d["flow_stopped"] is not False: bad.append("flow_stopped")
print(" ".join(bad))' "$T/hcs/summary.json" 2>&1)
[ -z "$chk" ] || why="${why}summary.json: $chk; "
report "a homogeneous cooling gas (N 2000) runs to its end, its flow share near the homogeneous value" "$why"

# under shear nothing is watched: null shares
rg run --N 500 --phi 0.05 --warmup 0 --collisions 5 --quiet --out "$T/sheared"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
[ "$(key "$T/sheared/summary.json" flow_share)" = None ] || why="${why}flow_share '$(key "$T/sheared/summary.json" flow_share)'; "
report "a sheared run has no flow share (null)" "$why"

# ------------------------------------------------------------------
# the range, on a new run and on a resume; a valid value on a resume

for v in 1 -0.1 nan; do
    rg run $UNSTABLE --collisions 5 --flow-stop $v --out "$T/bad"
    why=
    [ "$rc" -eq 2 ] || why="exit status $rc (want 2); "
    grep -Eq 'flow-stop' "$T/err" || why="${why}stderr: $(errtext); "
    [ "$(nlines "$T/err")" -eq 1 ] || why="${why}$(nlines "$T/err") lines; "
    report "--flow-stop $v is refused with one line" "$why"
done
rg run --resume "$T/hcs" --flow-stop 1
why=
[ "$rc" -eq 2 ] || why="exit status $rc (want 2); "
grep -Eq 'flow-stop = 1 is out of range' "$T/err" || why="${why}stderr: $(errtext); "
report "--resume with --flow-stop 1 is refused with its range" "$why"
rg run --resume "$T/hcs" --flow-stop 0.3 --quiet
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
report "--resume takes a new --flow-stop" "$why"

finish
