#!/bin/sh
# fuzz/run.sh [SECONDS] - fuzz every reader of roughgas with libFuzzer.
# FUZZ_MERGE=1 fuzz/run.sh [SECONDS]: then minimise each target's corpus
# into fuzz/corpus/<target>/ (libFuzzer's -merge=1 into an empty
# directory: the smallest set of inputs with the same coverage), which
# make test replays (tests/test_corpus.c).
#
# Builds five targets with clang (AddressSanitizer + UBSan, the library
# compiled with FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION so that checkpoint
# checksums do not stop mutated inputs at the door), seeds them (fresh
# checkpoint and final.xyz from tiny runs, fuzz/seeds/), and runs each for
# SECONDS (default 60):
#   checkpoint  rgck_decode + a few hundred events of an accepted run
#   xyz         rgx_parse + rgrun_create_state + a few hundred events
#   ini         cli_run_ini (config files) + rgrun_config_check
#   cli         cli_run_parse (roughgas run arguments, NUL separated)
#   json        jv_parse (summary.json as collect, sweep and check read it)
# The inputs of tests/regress/<target>-* are replayed first, under the same
# sanitizers. Work goes to build/fuzz/: corpus/<target>/, artifacts/,
# <target>.log. The last line reads "fuzz: N crashes" (status 1 if N > 0).
# A crash becomes a regression test: copy the input to
# tests/regress/<target>-<name> (test_checkpoint feeds it to its reader).
set -u
cd "$(dirname "$0")/.." || exit 1
secs=${1:-60}
CLANG=${CLANG:-clang}
if ! command -v "$CLANG" >/dev/null 2>&1; then
    echo "fuzz: $CLANG not found (Debian: apt-get install clang)" >&2
    exit 1
fi
O=$(pwd)/build/fuzz
mkdir -p "$O/obj" "$O/artifacts"
rm -f "$O"/artifacts/* # last time's findings: copied to tests/regress by now
SAN="-fsanitize=address,undefined -fno-sanitize-recover=all"
CFLAGS="-std=c11 -D_XOPEN_SOURCE=700 -g -O1 -fno-omit-frame-pointer \
-ffp-contract=off -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION -Isrc/lib/base -Isrc/lib/engine -Isrc/lib/analysis -Isrc/lib/io -Isrc/lib/run -Isrc/app -Isrc/cli $(pkg-config --cflags hdf5 2>/dev/null || echo -I/usr/include/hdf5/serial)"

# the library and the option parsers, instrumented for coverage
H5LIBS=$(pkg-config --libs hdf5 2>/dev/null || echo -lhdf5_serial)
objs=
for f in src/lib/*/*.c src/app/*.c src/cli/*.c; do
    case $f in
    src/cli/main.c | src/cli/cmd_bench.c | src/cli/cmd_check.c) continue ;;
    esac
    o=$O/obj/$(basename "$f" .c).o
    # shellcheck disable=SC2086
    $CLANG $CFLAGS $SAN -fsanitize=fuzzer-no-link -c "$f" -o "$o" || exit 1
    objs="$objs $o"
done
targets="checkpoint xyz ini cli json"
for t in $targets; do
    # shellcheck disable=SC2086
    $CLANG $CFLAGS $SAN -fsanitize=fuzzer "fuzz/fuzz_$t.c" $objs -linih $H5LIBS -lm \
        -o "$O/fuzz_$t" || exit 1
done

# seeds: the kept corpus, fuzz/seeds/, and a fresh checkpoint and
# configuration from the current engine
make -s build/roughgas >/dev/null || exit 1
rm -rf "$O/seed-run" "$O/seed-run2"
./build/roughgas run --N 30 --phi 0.1 --warmup 1 --collisions 2 --quiet \
    --out "$O/seed-run" >/dev/null 2>&1
./build/roughgas run --N 40 --phi 0.2 --shear 0 --e 0.7 --warmup 0 \
    --collisions 3 --quiet --out "$O/seed-run2" >/dev/null 2>&1
for t in $targets; do
    mkdir -p "$O/corpus/$t"
    [ -d "fuzz/seeds/$t" ] && cp fuzz/seeds/"$t"/* "$O/corpus/$t/" 2>/dev/null
    [ -d "fuzz/corpus/$t" ] && cp fuzz/corpus/"$t"/* "$O/corpus/$t/" 2>/dev/null
done
for d in seed-run seed-run2; do
    cp "$O/$d/.checkpoint" "$O/corpus/checkpoint/$d.rgck" 2>/dev/null
    cp "$O/$d/final.xyz" "$O/corpus/xyz/$d.xyz" 2>/dev/null
    cp "$O/$d/summary.json" "$O/corpus/json/$d.json" 2>/dev/null
done

crashes=0
mkdir -p "$O/scratch"
# the regression inputs first, under the sanitizers
for t in $targets; do
    set -- tests/regress/"$t"-*
    [ -f "$1" ] || continue
    if "$O/fuzz_$t" "$@" >"$O/$t-regress.log" 2>&1; then
        echo "fuzz: $t: $# regression inputs pass"
    else
        echo "fuzz: $t: a regression input fails: $O/$t-regress.log"
        crashes=$((crashes + 1))
    fi
done
# checkpoints of the seed runs are some 200 kB: the checkpoint target's
# inputs may be that long, so that its mutations start from whole images
maxlen() { if [ "$1" = checkpoint ]; then echo 262144; else echo 65536; fi; }
for t in $targets; do
    echo "fuzz: $t for $secs s"
    # the cli target reads config files named by its input: keep it away
    # from the work tree
    (cd "$O/scratch" &&
        ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=1 \
            "$O/fuzz_$t" "$O/corpus/$t" -max_total_time="$secs" \
            -timeout=20 -rss_limit_mb=2048 -max_len="$(maxlen "$t")" \
            -close_fd_mask=3 -artifact_prefix="$O/artifacts/$t-" \
            >"$O/$t.log" 2>&1)
    tail -n 3 "$O/$t.log" | sed "s/^/  /"
    n=$(find "$O/artifacts" -name "$t-*" | wc -l | tr -d ' ')
    [ "$n" -gt 0 ] && echo "  $n crashing inputs: $O/artifacts/$t-*"
    crashes=$((crashes + n))
done
if [ "${FUZZ_MERGE:-0}" = 1 ]; then
    for t in $targets; do
        rm -rf "$O/merged-$t"
        mkdir -p "$O/merged-$t"
        (cd "$O/scratch" &&
            "$O/fuzz_$t" -merge=1 -timeout=20 -rss_limit_mb=2048 \
                -max_len="$(maxlen "$t")" -close_fd_mask=3 "$O/merged-$t" \
                "$O/corpus/$t" >"$O/$t-merge.log" 2>&1) || {
            echo "fuzz: $t: the merge failed: $O/$t-merge.log"
            crashes=$((crashes + 1))
            continue
        }
        rm -rf "fuzz/corpus/$t"
        mkdir -p fuzz/corpus
        mv "$O/merged-$t" "fuzz/corpus/$t"
        echo "fuzz: $t: $(find "fuzz/corpus/$t" -type f | wc -l | tr -d ' ') inputs kept in fuzz/corpus/$t"
    done
fi
echo "fuzz: $crashes crashes"
[ "$crashes" -eq 0 ]
