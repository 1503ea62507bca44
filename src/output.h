/*
 * output.h - files of a run directory (prefix rgout_).
 *
 * Every file is written under a temporary name in the same directory,
 * flushed to disk and renamed into place, so that a crash or a full disk
 * never leaves a half-written file where a good one stood. Functions return
 * 0, or -1 with a one-line message in err.
 */
#ifndef RG_OUTPUT_H
#define RG_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

#include "run.h"
#include "sim.h"

#define RG_VERSION "0.1.0"

typedef struct {
    FILE *f;           /* open on tmp */
    char tmp[4096];    /* temporary path */
    char path[4096];   /* final path */
} rg_atomic;

int rgout_open(rg_atomic *a, const char *dir, const char *name, char *err,
               size_t len);
/* Flush, fsync and rename into place; on any failure remove the temporary
 * file and leave the old one untouched. */
int rgout_commit(rg_atomic *a, char *err, size_t len);
void rgout_abort(rg_atomic *a);

typedef struct {
    double wall_seconds; /* of the whole run */
    double cpu_seconds;  /* process CPU time of the whole run */
} rg_timing;

int rgout_summary(const char *dir, const rg_run *run, const rg_result *res,
                  const rg_timing *tm, char *err, size_t len);
int rgout_timeseries(const char *dir, const rg_run *run, char *err,
                     size_t len);
int rgout_profile(const char *dir, const rg_run *run, char *err, size_t len);
/* Extended XYZ (OVITO, ASE): positions, velocities, spins, radius. */
int rgout_xyz(const char *dir, const char *name, const rg_sim *sim,
              char *err, size_t len);

/* JSON number: %.17g, or null when not finite. */
void rgout_json_number(FILE *f, double x);

#endif
