#!/bin/sh
# long_faults.sh - tests/t_faults.sh with a fault at every call site of
# each command (make check-long), not the few of make test.
#   usage: sh tests/long_faults.sh build/roughgas   (from the repo root)
FAULTS=sites exec sh "$(dirname "$0")/t_faults.sh" "$@"
