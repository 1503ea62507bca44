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

#include "durable.h"
#include "run.h"
#include "xyzwrite.h"
#include "version.h"
#include "sim.h"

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
/* The same for a run's true gas (rgrun_state): final.xyz, whose velocities
 * and time are those of the unrescaled gas also in free cooling. */
int rgout_run_xyz(const char *dir, const char *name, const rg_run *run,
                  char *err, size_t len);

/* analysis.json of roughgas analyse: what was analysed, then the cell-wise
 * keys of summary.json (Lambda_cell ... flatness_Omega). */
typedef struct {
    const char *source;    /* the run directory or the files analysed */
    int N;
    double L, shear, kappa;
    int cells;             /* cells per side of the analysis grid */
    size_t configurations; /* configurations analysed */
    double t_first, t_last; /* their first and last time */
} rgout_analysis_info;
int rgout_analysis(const char *dir, const rgout_analysis_info *in,
                   const rgco_summary *cs, char *err, size_t len);

/* JSON number: %.17g, or null when not finite. */
void rgout_json_number(FILE *f, double x);

#endif
