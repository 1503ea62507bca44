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
#define RGP_PHI 0.01  /* the runs' volume fraction and shear rate (the */
#define RGP_SHEAR 1.0 /* run defaults) */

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
    /* the study: "" the 2008 paper (paper.cfg then has no study line),
     * "friction" the friction study (beta is beta0, every (e, beta0) is
     * run at every mu, no N/2 and 2N points) */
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

/* The tails preset (roughgas paper --tails): the two series of
 * the paper's fits alpha = 2 - A (1-e^2)^B, e in {0.99, 0.9, 0.7, 0.5} at
 * beta in {-0.999, 1}, N 8000 only (8 runs), 1000 (by the warm-up rule up
 * to 30000) + 60000 collisions per particle: bins out to x = 5 sigma of
 * even a Gaussian tail hold 100 counts (paper.c). Study "tails" in
 * paper.cfg; figures fig4 and fig4local; the paper's report. */
extern const rgp_mode RGP_TAILS_MODE;
void rgp_cfg_init_tails(rgp_cfg *c, long N, double warmup, double collisions,
                        unsigned long long seed);
int rgp_is_tails(const rgp_cfg *c);

/* The cooling-state study (roughgas paper --study hcs, docs/hcs.md):
 * free cooling of rough spheres from a Maxwellian with theta/T = 1 at e
 * in {0.9, 0.7, 0.5}, beta in {-0.999, -0.99, -0.95, -0.9, -0.75, -0.5,
 * -0.25, 0, 0.25, 0.5, 0.75, 0.9, 1}, kappa 0.4, phi 0.01, no warm-up
 * (the settling is measured), a sample every RGP_HCS_SAMPLE collisions
 * per particle; one more cooling run at 2N (Nhi) at e 0.7, beta 0; and
 * the same grid driven by white noise on the translations (--drive-white
 * chi2 chosen for a steady T near 1, theta0 at the spins' balance), with
 * the preset's warm-up. Presets: quick (N 1000, a test of the pipeline),
 * standard (the default, N 8000) and full (N 8000, longer). Point order:
 * the 2N run, the cooling grid (e outermost), the driven grid. */
extern const rgp_mode RGP_HCS_MODES[3];
extern const long RGP_HCS_NMODE[3]; /* each preset's N */
#define RGP_HCS_SAMPLE 0.5
/* Every run of the study uses the TC model with this tc (time units of
 * the engine, whose cooling gas is rescaled to T near 1, so tc stays far
 * below the mean free time, about 7): nearly smooth spheres at e = 0.5
 * collapse within 63 collisions per particle at N 8000 without it. */
#define RGP_HCS_TC 1e-4
void rgp_cfg_init_hcs(rgp_cfg *c, const rgp_mode *m, long N, double warmup,
                      double collisions, unsigned long long seed);
int rgp_is_hcs(const rgp_cfg *c);

/* 1 when point idx of the study is driven by white noise. */
int rgp_point_driven(const rgp_cfg *c, int idx);

/* The white-noise strength of a driven point, as written in its name and
 * to the run (4 digits): chi2 = (4/3) nu(1) [(A - B) - (B - C) r] of the
 * closure (hcsstat.h), the energy the gas loses per unit time at T = 1
 * with theta/T = r at the spins' balance, so that T stays near 1; and
 * that theta0 = r (4 digits). */
void rgp_hcs_drive(const rgp_cfg *c, double e, double beta, char *chi2,
                   size_t len, double *theta0);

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

/* The rate at which the spin temperature relaxes to its steady value,
 * per collision per particle: (4/3) q (1 - q) with q = eta_t / kappa =
 * (1 + beta) / (2 (1 + kappa)). From docs/physics.md's rotational energy
 * change per collision, d theta = (4/3) q [eta_t T - (1 - q) theta] per
 * collision per particle at fixed T (Maxwellian C and Omega). It vanishes
 * at beta = -1 (the spins are never touched): at beta = -0.999 it is
 * 4.8e-4, some 2100 collisions per particle, far slower than T. */
double rgp_spin_relaxation(double kappa, double beta);

/* The warm-up of point (e, beta) also covers the spins: max(warmup, 5 /
 * eps, 5 / rgp_spin_relaxation), capped at warmup_cap. */

/* An estimate of the steady T of uniform shear flow (units m (shear d)^2)
 * at volume fraction phi: the moment equations of the BGK-type kinetic
 * model with a cooling term (Brey, Ruiz-Montero & Moreno 1997; Santos &
 * Garzo) give (shear / nu_eta)^2 = (3/2) z (1 + z)^2, z = zeta / nu_eta,
 * with the viscosity rate nu_eta = 0.8 nu (the first Chapman-Enskog
 * viscosity) and the cooling rate zeta = nu D / 3 of the energy lost per
 * binary collision, D T (docs/physics.md's <dE> with theta/T from the
 * closure); then T from nu = 4 chi n d^2 sqrt(pi T). It is within 10 %
 * of measured steady states (e 0.9, beta 0: 128 against 139; e 0.5, beta
 * -0.999: 100 against 100); NaN without dissipation. */
double rgp_steady_T(double phi, double kappa, double shear, double e,
                    double beta);

/* The start of a paper run at (e, beta): T0 = rgp_steady_T, theta0 = T0
 * times the closure's theta/T, each rounded to 4 digits (both 1 where
 * no steady state exists). */
void rgp_point_start(const rgp_cfg *c, double e, double beta, double *T0,
                     double *theta0);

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
/* The same for c's study: the cooling-state study on a short cooling run
 * of its own kind (e 0.7, beta 0, a sample every RGP_HCS_SAMPLE, the TC
 * model), every other study as rgp_calibrate. */
double rgp_calibrate_cfg(const rgp_cfg *c, double (*cpu_seconds)(void));

/* The figures (plots/<name>.gp draws figures/<name>.png and .svg). */
typedef struct {
    const char *name;    /* "fig1a" ... */
    const char *caption; /* as under the figure in the report */
} rgp_figure;
extern const rgp_figure RGP_FIGURES[8];
#define RGP_NFIG 8

/* The figures of c's study (*n of them): RGP_FIGURES for the paper. */
const rgp_figure *rgp_figures(const rgp_cfg *c, size_t *n);

#endif
