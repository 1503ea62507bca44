#!/bin/sh
# long_crash.sh - tests/t_crash.sh with 100 kills (make check-long): 40 in
# the run, 30 in the sweep, 30 in the paper's grid.
#   usage: sh tests/long_crash.sh build/roughgas   (from the repo root)
CRASH_KILLS="40 30 30" exec sh "$(dirname "$0")/t_crash.sh" "$@"
