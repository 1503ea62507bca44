/*
 * ptstate.h - the state of a sweep's point on disk (prefix rgpt_).
 *
 * Invariant: a point is complete exactly when DIR/<name>/summary.json is a
 * flat JSON object holding a number "N" (roughgas run writes it last,
 * atomically). An interrupted point with a checkpoint is resumed from it,
 * one without is run again; a complete point is never touched.
 */
#ifndef RG_PTSTATE_H
#define RG_PTSTATE_H

#include <stddef.h>

#include "json.h"

typedef enum {
    RGPT_NEW,      /* no directory yet */
    RGPT_RERUN,    /* a directory without a result or checkpoint: --force */
    RGPT_RESUME,   /* a directory with a checkpoint: run --resume */
    RGPT_DONE,     /* complete: summary.json with "N" */
    RGPT_CONFLICT  /* complete, but with other parameters than the point's */
} rgpt_state;

/* "new", "rerun", "resume", "complete", "conflict". */
const char *rgpt_word(rgpt_state s);

/* Read pdir/summary.json: 1 and *js when it is a flat object with a number
 * "N" (the caller frees js), else 0. */
int rgpt_read_summary(const char *pdir, jv_object *js);

/* The state of the point in directory pdir, RGPT_DONE with *js (to be
 * compared and freed by the caller) when complete. */
rgpt_state rgpt_classify(const char *pdir, jv_object *js);

/* The pid of another process that holds the run lock of pdir (roughgas
 * run's pdir/.lock), -1 when it is held by an unknown process, else 0. */
long rgpt_busy_pid(const char *pdir);

/* The last non-empty line of a file (at most its last 4 KiB), or "". */
void rgpt_last_line(const char *path, char *out, size_t len);

#endif
