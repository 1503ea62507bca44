#!/bin/sh
# cli_basic.sh - black-box checks of the roughgas command line.
#   usage: sh tests/cli_basic.sh build/roughgas   (from the repo root)
# Each check prints "ok   name" or "FAIL name: details"; the last line is
# "N passed, N failed" and the exit status is non-zero if anything failed.
# All output goes into a temporary directory that is removed at the end.
# $TINY, $P1 and $cmd are split into words on purpose:
# shellcheck disable=SC2086,SC2012
set -u

. "$(dirname "$0")/lib.sh"

make_tmp cli
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

PY=
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3
# py_json FILE: the Python on stdin, run with d = FILE's one JSON object
# (or one line saying it is not); prints what the script prints
py_json() {
    { printf '%s\n' 'import json, sys' 'try:' \
        '    d = json.loads(open(sys.argv[1]).read())' \
        'except Exception as ex:' \
        '    print("stdout is not one JSON object: %s" % ex)' '    sys.exit()'
      cat; } | "$PY" - "$1" 2>&1
}


# a tiny run: a few thousand collisions, well under a second
TINY="--N 200 --warmup 2 --collisions 5 --quiet"

# ERE matching NAME as a whole word, "--NAME" included (so "e" does not
# match inside "beta" or "sample-every")
word() {
    printf '(^|[^A-Za-z0-9_])%s([^A-Za-z0-9_-]|$)' "$1"
}
# words that state a range or a bound
RANGE='<|>|\.\.|between|at least|at most|must be| to '

# refuse NAME STATUS OUTDIR PATTERN... -- ARGS...
#   runs roughgas ARGS and wants: exit status STATUS ("2", or "nz" for any
#   non-zero), exactly one line on stderr matching every ERE PATTERN, and
#   OUTDIR (unless "-") not created.
refuse() {
    r_name=$1
    r_want=$2
    r_dir=$3
    shift 3
    r_pats=
    while [ $# -gt 0 ] && [ "$1" != "--" ]; do
        r_pats="$r_pats$1
"
        shift
    done
    [ $# -gt 0 ] && shift
    rg "$@"
    r_why=
    if [ "$r_want" = nz ]; then
        [ "$rc" -ne 0 ] || r_why="exit status 0, want non-zero; "
    else
        [ "$rc" -eq "$r_want" ] || r_why="exit status $rc, want $r_want; "
    fi
    r_n=$(nlines "$T/err")
    [ "$r_n" -eq 1 ] || r_why="${r_why}$r_n lines on stderr, want 1; "
    r_line=$(head -n 1 "$T/err")
    set -f
    r_ifs=$IFS
    IFS='
'
    for r_p in $r_pats; do
        printf '%s\n' "$r_line" | grep -Eq -- "$r_p" ||
            r_why="${r_why}message lacks /$r_p/; "
    done
    IFS=$r_ifs
    set +f
    if [ "$r_dir" != - ] && [ -e "$r_dir" ]; then
        r_why="${r_why}$r_dir was created; "
    fi
    if [ -n "$r_why" ]; then
        fail "$r_name" "${r_why}stderr: $(errtext)"
    else
        ok "$r_name"
    fi
}

# jcheck FILE KEY[=VALUE]...: FILE is valid JSON, holds every KEY, and each
# KEY=VALUE is equal (numbers compared as numbers, true/false as booleans).
# Prints the problems; status 0 if none, 1 if some.
cat >"$T/jcheck.py" <<'EOF'
import json, sys
try:
    with open(sys.argv[1]) as f:
        d = json.load(f)
except Exception as ex:
    print("not valid JSON: %s" % ex)
    sys.exit(1)
if not isinstance(d, dict):
    print("not a JSON object")
    sys.exit(1)
bad = []
for a in sys.argv[2:]:
    k, _, v = a.partition("=")
    if k not in d:
        bad.append("no key %s" % k)
        continue
    if not _:
        continue
    x = d[k]
    if v in ("true", "false"):
        good = x is (v == "true")
    elif isinstance(x, bool) or not isinstance(x, (int, float)):
        good = str(x) == v
    elif isinstance(x, int) and v.lstrip("-").isdigit():
        good = x == int(v)
    else:
        good = float(x) == float(v)
    if not good:
        bad.append("%s is %r, want %s" % (k, x, v))
if bad:
    print("; ".join(bad))
    sys.exit(1)
EOF
# jcheck_report NAME FILE KEY...: a check from jcheck; skipped without python
jcheck_report() {
    j_name=$1
    shift
    if [ -z "$PY" ]; then
        skip "$j_name" "no /usr/bin/python3"
        return
    fi
    if [ ! -f "$1" ]; then
        fail "$j_name" "$1 does not exist"
        return
    fi
    j_msg=$("$PY" "$T/jcheck.py" "$@" 2>&1 | tr '\n' ' ')
    report "$j_name" "$j_msg"
}

# ------------------------------------------------------------------
# out-of-range values: status 2, one line naming the option and its range,
# nothing created

refuse "out of range --e 1.5" 2 "$T/r_e" "$(word e)" "$RANGE" \
    '(^|[^0-9.])1([^.0-9]|$)' -- run $TINY --out "$T/r_e" --e 1.5
refuse "out of range --beta -2" 2 "$T/r_beta" "$(word beta)" "$RANGE" \
    '(^|[^0-9.])1([^.0-9]|$)' -- run $TINY --out "$T/r_beta" --beta -2
refuse "out of range --kappa 0.9" 2 "$T/r_kappa" "$(word kappa)" "$RANGE" \
    '2/3|0\.66' -- run $TINY --out "$T/r_kappa" --kappa 0.9
refuse "out of range --phi 0.9" 2 "$T/r_phi" "$(word phi)" "$RANGE" \
    '0\.74' -- run $TINY --out "$T/r_phi" --phi 0.9
refuse "out of range --N 1" 2 "$T/r_N" "$(word N)" "$RANGE" \
    '(^|[^0-9.])2([^.0-9]|$)' -- run $TINY --out "$T/r_N" --N 1
refuse "out of range --shear -1" 2 "$T/r_shear" "$(word shear)" "$RANGE" \
    '(^|[^0-9.])0([^.0-9]|$)' -- run $TINY --out "$T/r_shear" --shear -1
refuse "out of range --collisions 0" 2 "$T/r_coll" "$(word collisions)" \
    "$RANGE" -- run $TINY --out "$T/r_coll" --collisions 0
refuse "out of range --warmup -5" 2 "$T/r_warm" "$(word warmup)" "$RANGE" \
    '(^|[^0-9.])0([^.0-9]|$)' -- run $TINY --out "$T/r_warm" --warmup -5
refuse "out of range --sample-every 0" 2 "$T/r_se" "$(word sample-every)" \
    "$RANGE" -- run $TINY --out "$T/r_se" --sample-every 0

# ------------------------------------------------------------------
# malformed values, a missing value, unknown option and command

refuse "malformed --phi abc" nz "$T/m_phi" "$(word phi)" 'abc' \
    -- run $TINY --out "$T/m_phi" --phi abc
refuse "malformed --N 12x" nz "$T/m_N" "$(word N)" '12x' \
    -- run $TINY --out "$T/m_N" --N 12x
refuse "malformed --seed -3" nz "$T/m_seed" "$(word seed)" '-3' \
    -- run $TINY --out "$T/m_seed" --seed -3
refuse "malformed --e ''" nz "$T/m_e" "$(word e)" \
    -- run $TINY --out "$T/m_e" --e ''
refuse "missing value: run ... --e" nz "$T/m_miss" "$(word e)" \
    'value|missing|needs|requires|expects' \
    -- run $TINY --out "$T/m_miss" --e
refuse "unknown option --bogus 1" nz "$T/m_bogus" 'bogus' \
    -- run $TINY --out "$T/m_bogus" --bogus 1
refuse "unknown option --bogus=1" nz "$T/m_bogus2" 'bogus' \
    -- run $TINY --out "$T/m_bogus2" --bogus=1
refuse "unknown command frobnicate" nz - 'frobnicate' -- frobnicate

# ------------------------------------------------------------------
# impossible geometry, refused before any run

s0=$(date +%s)
refuse "impossible density --N 64 --phi 0.6" nz "$T/g_dense" "$(word phi)" \
    -- run --N 64 --phi 0.6 --out "$T/g_dense"
s1=$(date +%s)
report "impossible density refused fast" \
    "$([ $((s1 - s0)) -le 3 ] || echo "took $((s1 - s0)) s")"
refuse "tiny box --N 2 --phi 0.5" nz "$T/g_box" '[Bb]ox' \
    -- run --N 2 --phi 0.5 --out "$T/g_box"

# ------------------------------------------------------------------
# a first run with non-default parameters, its files

D1=$T/d1
P1="--N 200 --phi 0.02 --e 0.8 --beta 0.3 --kappa 0.5 --shear 0.5 --seed 7"
rg run $P1 --warmup 2 --collisions 5 --quiet --out "$D1"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
for f in summary.json timeseries.tsv profile.tsv final.xyz; do
    [ -s "$D1/$f" ] || why="${why}no $f; "
done
report "first run writes summary.json timeseries.tsv profile.tsv final.xyz" \
    "$why"

jcheck_report "summary.json is valid JSON with all keys" "$D1/summary.json" \
    N phi e beta kappa shear seed collisions events cpu_seconds steady \
    T T_err theta theta_err theta_over_T theta_over_T_err Lambda Lambda_err \
    T_xx T_yy T_zz T_xy P_xx P_yy P_zz P_xy collision_rate
jcheck_report "summary.json parameters equal the command line" \
    "$D1/summary.json" N=200 phi=0.02 e=0.8 beta=0.3 kappa=0.5 shear=0.5 \
    seed=7 warmup=2 collisions_per_particle=5
if [ -n "$PY" ] && [ -f "$D1/summary.json" ]; then
    why=$("$PY" - "$D1/summary.json" <<'EOF' 2>&1
import json, sys
d = json.load(open(sys.argv[1]))
bad = []
for k in ("collisions", "events", "cpu_seconds", "collision_rate", "T"):
    x = d.get(k)
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not x > 0:
        bad.append("%s = %r, want a number > 0" % (k, x))
if not isinstance(d.get("steady"), bool):
    bad.append("steady = %r, want true or false" % d.get("steady"))
print("; ".join(bad))
EOF
)
    report "summary.json counts are positive numbers, steady a boolean" "$why"
fi

# timeseries.tsv: '#' comment lines, then a line of column names (no '#':
# pandas.read_csv(sep="\t", comment="#") names the columns from it), then
# rows of as many fields
why=
f=$D1/timeseries.tsv
if [ -f "$f" ]; then
    first=$(head -n 1 "$f")
    case $first in
    "#"*) ;;
    *) why="first line does not start with '#': $first; " ;;
    esac
    hdr=$(awk '!/^#/ { print; exit }' "$f")
    printf '%s\n' "$hdr" | grep -Eq "$(word T)" ||
        why="${why}the names line does not name column T: $hdr; "
    printf '%s\n' "$hdr" | grep -Eq "^t	cpp	measuring	T	theta	" ||
        why="${why}the names line is not t cpp measuring T theta ...: $hdr; "
    why=$why$(awk -F '\t' '/^#/ { next } !n { n = NF; next }
        { data++; if (NF != n) { printf "line %d has %d columns, names %d; ", NR, NF, n; exit } }
        END { if (!data) printf "no data lines; " }' "$f")
else
    why="no file"
fi
report "timeseries.tsv: '#' comments, a line naming the columns, rows" "$why"

# profile.tsv: '#' comment, the names y and v_x, then the rows
why=
f=$D1/profile.tsv
if [ -f "$f" ]; then
    case $(head -n 1 "$f") in
    "#"*) ;;
    *) why="first line does not start with '#'; " ;;
    esac
    [ "$(grep -v '^#' "$f" | head -n 1)" = "$(printf 'y\tv_x')" ] ||
        why="${why}no names line 'y	v_x'; "
    n=$(grep -v '^#' "$f" | tail -n +2 | wc -l)
    [ "$n" -eq 10 ] || why="${why}$n data rows, want 10 (default --profile-bins); "
else
    why="no file"
fi
report "profile.tsv has a comment, its names line and one row per slab" "$why"

# final.xyz: N, a comment line with Lattice= and Properties=, N atom lines
why=
f=$D1/final.xyz
if [ -f "$f" ]; then
    n=$(nlines "$f")
    [ "$n" -eq 202 ] || why="$n lines, want N + 2 = 202; "
    l1=$(head -n 1 "$f" | tr -d ' \t\r')
    [ "$l1" = 200 ] || why="${why}first line '$l1', want 200; "
    l2=$(sed -n 2p "$f")
    case $l2 in *Lattice=*) ;; *) why="${why}line 2 has no Lattice=; " ;; esac
    case $l2 in *Properties=*) ;; *) why="${why}line 2 has no Properties=; " ;; esac
    # every atom line has as many columns as Properties= declares
    why=$why$(awk 'NR == 2 {
            if (!match($0, /Properties=[^ ]*/)) exit
            np = split(substr($0, RSTART + 11, RLENGTH - 11), p, ":")
            for (k = 3; k <= np; k += 3) cols += p[k]
        }
        NR > 2 && cols && NF != cols { printf "line %d has %d columns, Properties= declares %d; ", NR, NF, cols; exit }' "$f")
else
    why="no file"
fi
report "final.xyz has N + 2 lines, N, Lattice= and Properties=" "$why"

# ------------------------------------------------------------------
# an existing output directory

mkdir "$T/save"
cp "$D1"/* "$T/save/" 2>/dev/null
# cmp_saved: empty if the files of D1 equal the saved copies
cmp_saved() {
    for p in "$T"/save/*; do
        f=${p##*/}
        cmp -s "$p" "$D1/$f" || printf '%s changed; ' "$f"
    done
    n=$(ls "$D1" 2>/dev/null | wc -l | tr -d ' ')
    n0=$(ls "$T/save" | wc -l | tr -d ' ')
    [ "$n" -eq "$n0" ] || printf '%s files in the directory, want %s; ' "$n" "$n0"
}

rg run $TINY --seed 9 --out "$D1"
why=
[ "$rc" -ne 0 ] || why="exit status 0, want non-zero; "
n=$(nlines "$T/err")
[ "$n" -eq 1 ] || why="${why}$n lines on stderr, want 1; "
head -n 1 "$T/err" | grep -Fq -- "$D1" || why="${why}message does not name $D1; "
why=$why$(cmp_saved)
[ -z "$why" ] || why="${why}stderr: $(errtext)"
report "second run into the same --out without --force is refused" "$why"
report "refused second run leaves the first run's files byte-identical" \
    "$(cmp_saved)"

refuse "bad input with --force into an existing directory is refused" 2 - \
    "$(word e)" -- run $TINY --force --out "$D1" --e 1.5
report "refused bad input leaves the first run's files byte-identical" \
    "$(cmp_saved)"

rg run $TINY --seed 9 --force --out "$D1"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
[ -s "$D1/summary.json" ] || why="${why}no summary.json; "
cmp -s "$T/save/final.xyz" "$D1/final.xyz" && why="${why}final.xyz not rewritten; "
report "--force replaces the files of an existing directory" "$why"
jcheck_report "--force run's summary.json has its parameters" \
    "$D1/summary.json" N=200 seed=9 e=0.9

# runs without --out: fresh roughgas-runs/run-NNN in the current directory
mkdir "$T/cwd"
(cd "$T/cwd" && "$BIN" run $TINY >"$T/out" 2>"$T/err")
rc1=$?
(cd "$T/cwd" && "$BIN" run $TINY >"$T/out" 2>"$T/err")
rc2=$?
why=
[ "$rc1" -eq 0 ] && [ "$rc2" -eq 0 ] ||
    why="exit status $rc1 and $rc2; stderr: $(errtext); "
dirs=$(cd "$T/cwd" && ls -d roughgas-runs/* 2>/dev/null | tr '\n' ' ')
n=0
for d in $dirs; do
    n=$((n + 1))
    case $d in
    roughgas-runs/run-[0-9][0-9][0-9]*) ;;
    *) why="${why}$d is not named run-NNN; " ;;
    esac
    [ -s "$T/cwd/$d/summary.json" ] || why="${why}no $d/summary.json; "
done
[ "$n" -eq 2 ] || why="${why}$n directories under roughgas-runs ($dirs), want 2; "
report "runs without --out create two different roughgas-runs/run-NNN" "$why"

# ------------------------------------------------------------------
# INI config files

cat >"$T/cfg.ini" <<'EOF'
; a tiny run
N = 200
phi = 0.02
e = 0.7
seed = 3
warmup = 2
collisions = 5
quiet = 1
EOF
rg run "$T/cfg.ini" --out "$T/c1"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
report "run cfg.ini succeeds" "$why"
jcheck_report "cfg.ini values are applied" "$T/c1/summary.json" \
    N=200 phi=0.02 e=0.7 seed=3 warmup=2 collisions_per_particle=5

rg run "$T/cfg.ini" --e 0.8 --out "$T/c2"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
report "run cfg.ini --e 0.8 succeeds" "$why"
jcheck_report "a flag after cfg.ini overrides it" "$T/c2/summary.json" \
    N=200 phi=0.02 e=0.8 seed=3

rg run --e 0.8 "$T/cfg.ini" --out "$T/c3"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
report "run --e 0.8 cfg.ini succeeds" "$why"
jcheck_report "a flag before cfg.ini overrides it" "$T/c3/summary.json" \
    N=200 e=0.8 seed=3

{
    echo "[run]"
    cat "$T/cfg.ini"
} >"$T/sect.ini"
rg run "$T/sect.ini" --out "$T/c4"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
report "run sect.ini with a [run] section succeeds" "$why"
jcheck_report "[run] section values are applied" "$T/c4/summary.json" \
    N=200 e=0.7 seed=3

{
    cat "$T/cfg.ini"
    echo "bogus_key = 3"
} >"$T/bad.ini"
refuse "unknown key in cfg.ini is refused naming the key" nz "$T/c5" \
    'bogus_key' -- run "$T/bad.ini" --out "$T/c5"
refuse "missing config file is refused naming it" nz "$T/c6" \
    'no-such\.ini' -- run "$T/no-such.ini" --out "$T/c6"

# ------------------------------------------------------------------
# reproducibility

rg run $TINY --seed 5 --out "$T/s1"
rc1=$rc
rg run $TINY --seed 5 --out "$T/s2"
rc2=$rc
rg run $TINY --seed 6 --out "$T/s3"
rc3=$rc
why=
[ "$rc1" -eq 0 ] && [ "$rc2" -eq 0 ] && [ "$rc3" -eq 0 ] ||
    why="exit status $rc1 $rc2 $rc3; "
cmp -s "$T/s1/final.xyz" "$T/s2/final.xyz" ||
    why="${why}final.xyz differs between two runs with seed 5"
report "same seed gives a bit-identical final.xyz" "$why"
why=
[ -s "$T/s1/final.xyz" ] && [ -s "$T/s3/final.xyz" ] || why="missing final.xyz"
cmp -s "$T/s1/final.xyz" "$T/s3/final.xyz" &&
    why="final.xyz equal for seeds 5 and 6"
report "a different seed gives a different final.xyz" "$why"

# ------------------------------------------------------------------
# no dissipation under shear: no steady state, and it says so

rg run --N 200 --warmup 2 --collisions 5 --e 1 --beta 1 --shear 1 \
    --out "$T/heat"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
if [ -f "$T/heat/summary.json" ]; then
    grep -Eq '"steady": *false' "$T/heat/summary.json" ||
        why="${why}summary.json does not say \"steady\": false; "
else
    why="${why}no summary.json; "
fi
cat "$T/out" "$T/err" | grep -Eiq 'not steady|no steady|not reach|never steady' ||
    why="${why}stdout/stderr do not say it is not steady; "
report "sheared e = 1, beta = 1 reports steady false" "$why"

# ------------------------------------------------------------------
# help and version

for cmd in "--help" "run --help" "bench --help"; do
    rg $cmd
    why=
    [ "$rc" -eq 0 ] || why="exit status $rc; "
    [ -s "$T/out" ] || why="${why}nothing on stdout; "
    report "roughgas $cmd exits 0" "$why"
done
rg run --help
why=$(awk '/^ *--[A-Za-z]/ && $1 != "--help" { n++; if ($0 !~ /default/) printf "%s has no default; ", $1 }
    END { if (n < 10) printf "only %d options listed; ", n }' "$T/out")
report "every option in run --help shows a default" "$why"
rg --version
why=
[ "$rc" -eq 0 ] || why="exit status $rc; "
grep -Eq '[0-9]+\.[0-9]+' "$T/out" || why="${why}no version number: $(head -c 100 "$T/out")"
report "roughgas --version prints a version" "$why"

# ------------------------------------------------------------------
# bench

rg bench --case a --scale 0.02 --json
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
if [ -n "$PY" ]; then
    why=$why$(py_json "$T/out" <<'EOF'
a = d.get("a") if isinstance(d, dict) else None
if not isinstance(a, dict):
    print("no object under key a")
    sys.exit()
bad = []
for k in ("collisions_per_cpu_second", "events_per_cpu_second",
          "ns_per_collision", "peak_rss_bytes"):
    x = a.get(k)
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not x > 0:
        bad.append("a.%s = %r, want a number > 0" % (k, x))
print("; ".join(bad))
EOF
)
else
    for k in collisions_per_cpu_second events_per_cpu_second ns_per_collision \
        peak_rss_bytes; do
        grep -Eq "\"$k\": *[0-9.]*[1-9]" "$T/out" || why="${why}no positive $k; "
    done
fi
report "bench --case a --scale 0.02 --json prints the case's rates" "$why"
# the kernel follows the density: one by one for the dilute case a, SSE2
# pairs (where the build has SSE2) for the dense case c
grep -q '"pair_kernel": "one-by-one"' "$T/out" &&
    why= || why="case a: no \"pair_kernel\": \"one-by-one\": $(cat "$T/out"); "
rg bench --case c --scale 0.02 --json
case $(uname -m) in
x86_64) want=sse2-pairs ;;
*) want=one-by-one ;;
esac
grep -q "\"pair_kernel\": \"$want\"" "$T/out" ||
    why="${why}case c: no \"pair_kernel\": \"$want\": $(cat "$T/out")"
report "bench names the pair-test kernel of each case" "$why"
# case g, a dense gas between walls under gravity, runs on neighbour
# lists, and on cells with --nlist off
rg bench --case g --scale 0.02 --json
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
grep -q '"neighbour_lists": true' "$T/out" || why="${why}not on lists: $(cat "$T/out"); "
rg bench --case g --scale 0.02 --json --nlist off
grep -q '"neighbour_lists": false' "$T/out" || why="${why}--nlist off: $(cat "$T/out")"
report "bench --case g runs the walled column on lists, on cells with --nlist off" "$why"
refuse "bench --case z is refused" nz - "$(word z)" -- bench --case z

# bench --scaling with --case b: b's rows alone, one per size, in order
rg bench --case b --scaling --sizes 1000,2000 --warmup 0 --scale 0.02 --json
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
if [ -n "$PY" ]; then
    why=$why$(py_json "$T/out" <<'EOF'
rows = d.get("scaling") if isinstance(d, dict) else None
if not isinstance(rows, list) or [(r.get("case"), r.get("N")) for r in rows] \
        != [("b", 1000), ("b", 2000)]:
    print("scaling rows are not b at N 1000 and 2000: %r" % rows)
    sys.exit()
print("; ".join("N %d: ns_per_collision %r" % (r["N"], r.get("ns_per_collision"))
                for r in rows if not r.get("ns_per_collision", 0) > 0))
EOF
)
else
    [ "$(grep -o '"case": "b", "N": [12]000' "$T/out" | wc -l)" -eq 2 ] ||
        why="${why}not two scaling rows of case b: $(cat "$T/out")"
fi
report "bench --case b --scaling times case b's rows alone" "$why"

# bench --memory: three working sets, each with a time per dependent load
# and per independent one; a walk along a random cycle through 256 MiB
# waits on memory, through 2 MiB on the caches, so it is slower
rg bench --memory --json
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
if [ -n "$PY" ]; then
    why=$why$(py_json "$T/out" <<'EOF'
rows = d.get("memory") if isinstance(d, dict) else None
if not isinstance(rows, list) or [r.get("mib") for r in rows] != [2, 32, 256]:
    print("no rows for 2, 32 and 256 MiB under memory: %r" % rows)
    sys.exit()
bad = ["%d MiB: dependent %r, independent %r" % (r["mib"], r.get("dependent_ns"),
       r.get("independent_ns")) for r in rows
       if not (r.get("dependent_ns", 0) > 0 and r.get("independent_ns", -1) >= 0)]
if not bad and not rows[2]["dependent_ns"] > rows[0]["dependent_ns"]:
    bad.append("a dependent load as quick at 256 MiB (%g ns) as at 2 MiB (%g ns)"
               % (rows[2]["dependent_ns"], rows[0]["dependent_ns"]))
print("; ".join(bad))
EOF
)
else
    [ "$(grep -o '"dependent_ns": *[0-9.]*[1-9]' "$T/out" | wc -l)" -eq 3 ] ||
        why="${why}not three positive dependent_ns: $(cat "$T/out")"
fi
report "bench --memory --json times dependent and independent loads" "$why"

# free cooling with rescales: final.xyz holds the true gas (its T is the
# last sample's, its Time the summary's true time), not the rescaled one
rg run --N 500 --phi 0.05 --e 0.7 --shear 0 --warmup 0 --collisions 150 --quiet --out "$T/fcool"
why=$(awk -v sum="$T/fcool/summary.json" -v ts="$T/fcool/timeseries.tsv" '
    FNR == 1 && FILENAME != ARGV[1] { f++ }
    f == 0 && FNR == 2 { for (k = 1; k <= NF; k++) if ($k ~ /^Time=/) { sub(/^Time=/, "", $k); t = $k } }
    f == 0 && FNR > 2 { s += $5 * $5 + $6 * $6 + $7 * $7; n++ }
    END {
        while ((getline l < sum) > 0) {
            if (l ~ /"rescales"/) { gsub(/[^0-9]/, "", l); resc = l }
            if (l ~ /"time"/) { sub(/.*: /, "", l); sub(/,/, "", l); tt = l }
        }
        while ((getline l < ts) > 0) if (l !~ /^#/) last = l
        split(last, c, "\t"); Tlast = c[4]; Tx = s / (3 * n)
        if (resc + 0 < 1) print "no rescale happened"
        else if ((Tx - Tlast) / Tlast > 1e-3 || (Tlast - Tx) / Tlast > 1e-3) print "T of final.xyz " Tx ", last sample " Tlast
        else if ((t - tt) / tt > 1e-12 || (tt - t) / tt > 1e-12) print "Time " t ", summary time " tt
    }' "$T/fcool/final.xyz")
report "free cooling: final.xyz is the true, unrescaled gas" "$([ "$rc" -eq 0 ] || echo "exit $rc; ")$why"

finish
