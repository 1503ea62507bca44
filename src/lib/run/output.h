/*
 * output.h - files of a run directory (prefix rgout_).
 *
 * Every file is written under a temporary name in the same directory,
 * flushed to disk and renamed into place, so that a crash or a full disk
 * never leaves a half-written file where a good one stood (durable.h).
 * Functions return RG_OK, or a status with a one-line message in err.
 */
#ifndef RG_OUTPUT_H
#define RG_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

#include "durable.h"
#include "h5md.h"
#include "run.h"
#include "xyzwrite.h"
#include "version.h"
#include "sim.h"

typedef struct {
    double wall_seconds; /* of the whole run */
    double cpu_seconds;  /* process CPU time of the whole run */
} rg_timing;

/* The Maxwellian closure's theta/T for the state p runs in (NaN where
 * none applies): under uniform shear, and under white noise on the
 * translations, the spins' balance with the translations,
 * kappa (1 + beta) / (1 + 2 kappa - beta); in free cooling Huthmann and
 * Zippelius's cooling value (rga_hcs_theta_over_T), which depends on e.
 * None with friction (finite mu), viscoelastic spheres, walls, spins
 * kicked by the noise, or an elastic smooth gas. */
double rgout_theta_over_T_theory(const rg_params *p);

rg_status rgout_summary(const char *dir, const rg_run *run, const rg_result *res,
                  const rg_timing *tm, char *err, size_t len);
/* The same JSON text onto f (the caller checks f for errors). */
void rgout_summary_write(FILE *f, const rg_run *run, const rg_result *res,
                         const rg_timing *tm);
rg_status rgout_timeseries(const char *dir, const rg_run *run, char *err,
                     size_t len);
/* profile.tsv, and for a walled gas profile_y.tsv (yprofile.h). */
rg_status rgout_profile(const char *dir, const rg_run *run, char *err, size_t len);

/* Extended XYZ (OVITO, ASE): positions, velocities, spins, radius. */
rg_status rgout_xyz(const char *dir, const char *name, const rg_sim *sim,
              char *err, size_t len);
/* The same for a run's true gas (rgrun_state): final.xyz, whose velocities
 * and time are those of the unrescaled gas also in free cooling. */
rg_status rgout_run_xyz(const char *dir, const char *name, const rg_run *run,
                  char *err, size_t len);

/* analysis.json of roughgas analyse: what was analysed, then the cell-wise
 * keys of summary.json (Lambda_cell ... flatness_Omega). */
typedef struct {
    const char *source;    /* the run directory or the files analysed */
    int N;
    double box[3];         /* box sides LX, LY, LZ */
    double shear, kappa;
    int cells;             /* cells per side of the analysis grid */
    size_t configurations; /* configurations analysed */
    double t_first, t_last; /* their first and last time */
    /* a mixture (nspecies 0: one species, no "species" object) */
    int nspecies;
    const char (*species_name)[32]; /* [nspecies] */
    const int *species_N;           /* [nspecies] particles of each */
    const double *diameter, *mass, *species_kappa; /* [nspecies] */
} rgout_analysis_info;
rg_status rgout_analysis(const char *dir, const rgout_analysis_info *in,
                   const rgco_summary *cs, char *err, size_t len);

/* Snapshots (rgrun_snapshot): rgout_snapshot_dir makes dir/snapshots for a
 * run that takes them (its path in path, "" when there is none) and, with
 * fresh (a new run in an existing directory), first removes the
 * snap-*.xyz an earlier run left there, also when this one takes none.
 * rgout_snapshots writes the snapshots that fell due in the last
 * rgrun_create or rgrun_advance into that directory, each durably. */
rg_status rgout_snapshot_dir(const char *dir, const rg_run *run, int fresh,
                             char *path, size_t plen, char *err, size_t len);
rg_status rgout_snapshots(const char *snapdir, const rg_run *run, char *err,
                          size_t len);

/* The trajectory (trajectory_every = K > 0; h5md.h). rgout_trajectory_open
 * opens path for the run: fresh, a new file (refused if one exists;
 * author is the name its h5md/author records); else
 * the run's file trimmed to the frames the run has handed back before
 * (ceil(rgrun_measured / K): those a checkpoint's run wrote before it was
 * saved). rgout_trajectory appends the frames that fell due in the last
 * rgrun_create or rgrun_advance. The run directory records the file's
 * path in RGOUT_TRAJECTORY_REF (relative to the directory when the file
 * lies inside it, else absolute) so that a resumed run finds it:
 * rgout_trajectory_ref_write and _read (RG_ERR_MISSING: no record). */
#define RGOUT_TRAJECTORY_REF ".trajectory"
#define RGOUT_TRAJECTORY_DEFAULT "trajectory.h5"
rg_status rgout_trajectory_open(const char *path, const rg_run *run, int fresh,
                                const char *author, rgh5 **h, char *err,
                                size_t len);
rg_status rgout_trajectory(rgh5 *h, const rg_run *run, char *err, size_t len);
rg_status rgout_trajectory_ref_write(const char *dir, const char *path,
                                     char *err, size_t len);
rg_status rgout_trajectory_ref_read(const char *dir, char *path, size_t plen,
                                    char *err, size_t len);

/* JSON number: %.17g, or null when not finite. */
void rgout_json_number(FILE *f, double x);

/* ,\n  "box": {"x": LX, "y": LY, "z": LZ} (an object: the summaries'
 * readers take objects of numbers, not arrays) */
void rgout_json_box(FILE *f, const double box[3]);

#endif
