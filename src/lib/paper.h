/*
 * paper.h - the study of Gayen & Alam, PRL 100 (2008) as data (prefix
 * rgp_): its grid (e, beta, the three sizes), the names of its points, the
 * run lengths of the quick and full presets, the warm-up rule, the settings
 * of a paper directory (OUT/paper.cfg), its sweep table (OUT/points.tsv),
 * the figures, and the calibration that predicts the CPU time of a grid.
 *
 * A paper directory OUT holds: paper.cfg (the settings, written first and
 * compared when the command is run again), points.tsv (the grid as a sweep
 * table), runs/ (one run directory per point, named N<N>_e<e>_beta<beta>),
 * table.tsv (`roughgas collect` of runs/), figures/ (fig1a ... fig5 as PNG
 * and SVG) and report.md with report.html.
 *
 * Invariant: the points of a configuration are enumerated in one place
 * (rgp_point); the sweep table, the expected collisions and the check that
 * a grid is complete all go through it.
 */
#ifndef RG_PAPER_H
#define RG_PAPER_H

#include <stddef.h>

#include "sbuf.h"
#include "status.h"

#define RGP_MAX_E 16
#define RGP_MAX_BETA 32
#define RGP_MAX_MU 16

/* A preset of run lengths, in collisions per particle. */
typedef struct {
    const char *name;  /* "quick", "full" */
    double warmup;     /* discarded at least */
    double collisions; /* measured */
    double warmup_cap; /* the longest warm-up of a weakly dissipative point */
} rgp_mode;

/* The presets: quick (the whole grid within 20 minutes on 2 cores) first,
 * then full (the paper's "after 60000 collisions per particle"). */
extern const rgp_mode RGP_MODES[2];

/* The paper's main size and the values of the paper (kappa 2/5 as written
 * in point names and to the runs). */
#define RGP_N 8000
#define RGP_KAPPA 0.4

/* The settings of a paper directory (OUT/paper.cfg). */
typedef struct {
    char mode[16];        /* "quick", "full" or "custom" */
    long N, Nlo, Nhi;     /* main size; the sizes checked at beta = 0 */
    double warmup;        /* collisions per particle discarded (at least) */
    double warmup_cap;    /* the longest warm-up (rgp_point_warmup) */
    double collisions;    /* collisions per particle measured */
    unsigned long long seed;
    double kappa;         /* moment of inertia factor (2/5) */
    double expected_cpu;  /* CPU seconds the grid was expected to take when
                             the command last started (NaN: unknown) */
    int ne, nbeta;
    char e[RGP_MAX_E][16];       /* values as written in point names */
    char beta[RGP_MAX_BETA][16];
    /* the study: "" the 2008 paper (paper.cfg then has no study line, as
     * before studies existed), "friction" the friction study (beta is
     * beta0, every (e, beta0) is run at every mu, no N/2 and 2N points) */
    char study[16];
    int nmu;
    char mu[RGP_MAX_MU][16];     /* friction: values as in point names */
} rgp_cfg;

/* The friction study (Walton's e, mu, beta0; docs/friction.md): the
 * 2008 paper's observables against mu at e in {0.9, 0.7, 0.5}, beta0 in
 * {0.4, 1}, mu in {0, 0.05, 0.1, 0.2, 0.5, inf}; its presets (quick: the
 * whole grid in about 10 minutes on 2 cores) and its main size. */
extern const rgp_mode RGP_STUDY_MODES[2];
#define RGP_STUDY_N 8000

/* The settings of a friction study of preset m (as rgp_cfg_init; mode
 * "custom" when N or a run length differs from the study's preset). */
void rgp_cfg_init_friction(rgp_cfg *c, const rgp_mode *m, long N,
                           double warmup, double collisions,
                           unsigned long long seed);

/* 1 when c is the friction study. */
int rgp_is_friction(const rgp_cfg *c);

/* Point idx's mu as in its name (NULL: the 2008 paper, no mu) and its
 * directory name under OUT/runs (every study). */
const char *rgp_point_mu(const rgp_cfg *c, int idx);
void rgp_point_dir(const rgp_cfg *c, int idx, char *buf, size_t len);

/* The directory name of friction point (N, e, beta0, mu). */
void rgp_point_name_mu(long N, const char *e, const char *beta,
                       const char *mu, char *buf, size_t len);

/* The settings of a paper run of preset m with main size N, the run
 * lengths given (NaN: the preset's) and seed: the paper's grid (e in {1,
 * 0.99, 0.9, 0.7, 0.5}, beta from -0.999 to 1 in steps of 0.25, N/2 and 2N
 * at beta 0), mode "custom" when N or a run length differs from the
 * preset. */
void rgp_cfg_init(rgp_cfg *c, const rgp_mode *m, long N, double warmup,
                  double collisions, unsigned long long seed);

/* The warm-up of point (e, beta): max(warmup, 5 / eps) capped at
 * warmup_cap, where eps = ((1 - e^2) + kappa/(1+kappa) (1 - beta^2)) / 3 is
 * the fraction of the energy a Maxwellian gas dissipates per collision per
 * particle (docs/physics.md's energy change with <g_n^2> = <g_t^2> = 4T
 * over 3T/2 per particle); a weakly dissipative point relaxes to its steady
 * state in a few 1/eps collisions per particle. Without dissipation (eps =
 * 0) the gas heats for ever and the plain warm-up is used. */
double rgp_point_warmup(const rgp_cfg *c, double e, double beta);

/* The directory name of a point under OUT/runs. */
void rgp_point_name(long N, const char *e, const char *beta, char *buf,
                    size_t len);

/* Points of the grid, and point idx (0 <= idx < rgp_npoints): the 2N runs
 * at beta 0 first (the longest, so that the jobs finish together), then the
 * N grid, then N/2 at beta 0; the sweep table lists them in this order.
 * Friction: e outermost, then beta0, mu fastest (rgp_point_mu). */
int rgp_npoints(const rgp_cfg *c);
void rgp_point(const rgp_cfg *c, int idx, long *N, const char **e,
               const char **beta);

/* Collisions of the whole grid (binary collisions: cpp N / 2). */
double rgp_grid_collisions(const rgp_cfg *c);

/* OUT/paper.cfg: read (RG_ERR_MISSING when absent, RG_ERR_FORMAT when a
 * setting is malformed, unknown or missing) and written durably. */
rg_status rgp_cfg_read(const char *out, rgp_cfg *c, char *err, size_t len);
rg_status rgp_cfg_write(const char *out, const rgp_cfg *c, char *err,
                        size_t len);

/* 1 when a and b agree on every setting that fixes the runs (not the mode
 * name, not expected_cpu). */
int rgp_cfg_same(const rgp_cfg *a, const rgp_cfg *b);

/* The grid as a sweep table (the text of OUT/points.tsv: N, e, beta and
 * each point's warm-up). */
void rgp_points_text(const rgp_cfg *c, sbuf *b);

/* Collisions per CPU second of this machine on the paper's system with the
 * cell-wise analysis on: a short run at N, e 0.9, beta 0, timed with the
 * caller's CPU clock (seconds). NaN when it could not run. */
double rgp_calibrate(long N, double kappa, double (*cpu_seconds)(void));

/* The figures (plots/<name>.gp draws figures/<name>.png and .svg). */
typedef struct {
    const char *name;    /* "fig1a" ... */
    const char *caption; /* as under the figure in the report */
} rgp_figure;
extern const rgp_figure RGP_FIGURES[7];
#define RGP_NFIG 7

/* The figures of c's study (*n of them): RGP_FIGURES for the paper. */
const rgp_figure *rgp_figures(const rgp_cfg *c, size_t *n);

#endif
