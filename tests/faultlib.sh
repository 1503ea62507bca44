# faultlib.sh - what tests/t_faults.sh and tests/t_crash.sh (and their long
# variants) share: the result files that must agree bit for bit, their
# timing fields aside, and the check that a directory holds no partial file
# under a final name.
# shellcheck shell=sh

# names that are not results: logs, locks, the checkpoint (checked by
# resuming from it) and temporary files, .NAME.tmp or .NAME.tmp.EXT for
# the figures (checked by name where it matters)
not_result() {
    case $(basename "$1") in
    .checkpoint | .lock | *.lock | run.out | run.err | gnuplot.log | *.tmp | .*.tmp.*) return 0 ;;
    esac
    return 1
}

# norm FILE: FILE without what changes from one identical run to the next
# (wall and CPU seconds, the report's date and its line of CPU time)
norm() {
    case $(basename "$1") in
    *.json) grep -Ev '"(wall|cpu)_seconds"' "$1" ;;
    *.tsv)
        awk -F '\t' 'NR == 1 { for (i = 1; i <= NF; i++) drop[i] = ($i ~ /(wall|cpu)_seconds/) }
            { s = ""; for (i = 1; i <= NF; i++) if (!drop[i]) s = s $i "\t"; print s }' "$1"
        ;;
    report.md | report.html) sed -e 's/ on [0-9-]* [0-9:]* UTC//' -e '/of CPU time/d' "$1" ;;
    *.cfg) grep -v '^expected_cpu' "$1" ;;
    *) cat "$1" ;;
    esac
}
# same_file A B: 0 when A and B agree (normalised)
same_file() {
    [ -f "$1" ] && [ -f "$2" ] || return 1
    cmp -s "$1" "$2" && return 0
    norm "$1" >"$T/na" 2>/dev/null
    norm "$2" >"$T/nb" 2>/dev/null
    cmp -s "$T/na" "$T/nb"
}
# results DIR: the result files under DIR, relative, one a line
results() {
    (cd "$1" 2>/dev/null && find . -type f | sed 's|^\./||' | sort) |
        while IFS= read -r f; do not_result "$f" || printf '%s\n' "$f"; done
}
# same_tree REF DIR: empty when DIR holds every result of REF, equal
same_tree() {
    st_bad=0
    for f in $(results "$1"); do
        if ! same_file "$1/$f" "$2/$f"; then
            [ $st_bad -lt 3 ] && printf '%s %s; ' "$f" "$([ -f "$2/$f" ] && echo differs || echo missing)"
            st_bad=$((st_bad + 1))
        fi
    done
    [ $st_bad -gt 3 ] && printf '(%d files in all); ' $st_bad
}
# whole_or_absent DIR BEFORE REF: empty when every result file in DIR is
# the version in BEFORE (the earlier one) or in REF (the finished one),
# and every result of BEFORE is still there
whole_or_absent() {
    for f in $(results "$1"); do
        same_file "$1/$f" "$2/$f" || same_file "$1/$f" "$3/$f" ||
            printf '%s is neither the earlier nor the finished version; ' "$f"
    done
    for f in $(results "$2"); do
        [ -f "$1/$f" ] || printf '%s (earlier) is gone; ' "$f"
    done
}
