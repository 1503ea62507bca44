/*
 * cli_paper.h - `roughgas paper` (the runs, figures and report of Gayen &
 * Alam 2008) and `roughgas report` (the report again from a finished paper
 * directory). See cli_paper.c, cli_report.c and docs/paper.md.
 *
 * A paper directory OUT holds: paper.cfg (the settings, written first and
 * compared when the command is run again), points.tsv (the grid as a sweep
 * table), runs/ (one run directory per point, named N<N>_e<e>_beta<beta>),
 * table.tsv (`roughgas collect` of runs/), figures/ (fig1a ... fig5 as PNG
 * and SVG, gnuplot.log) and report.md with report.html.
 */
#ifndef RG_CLI_PAPER_H
#define RG_CLI_PAPER_H

#include <stddef.h>

#define PAPER_MAX_E 16
#define PAPER_MAX_BETA 32

/* The settings of a paper directory (OUT/paper.cfg). */
typedef struct {
    char mode[16];        /* "quick", "full" or "custom" */
    long N, Nlo, Nhi;     /* main size; the sizes checked at beta = 0 */
    double warmup;        /* collisions per particle discarded (at least) */
    double warmup_cap;    /* the longest warm-up of a weakly dissipative
                             point (paper_point_warmup) */
    double collisions;    /* collisions per particle measured */
    unsigned long long seed;
    double kappa;         /* moment of inertia factor (2/5) */
    double expected_cpu;  /* CPU seconds the grid was expected to take when
                             the command last started (NaN: unknown) */
    int ne, nbeta;
    char e[PAPER_MAX_E][16];       /* values as written in point names */
    char beta[PAPER_MAX_BETA][16];
} paper_cfg;

/* The warm-up of point (e, beta): max(warmup, 5 / eps) capped at
 * warmup_cap, where eps = ((1 - e^2) + kappa/(1+kappa) (1 - beta^2)) / 3 is
 * the fraction of the energy a Maxwellian gas dissipates per collision per
 * particle (docs/physics.md's energy change with <g_n^2> = <g_t^2> = 4T over
 * 3T/2 per particle); a weakly dissipative point relaxes to its steady state
 * in a few 1/eps collisions per particle. Without dissipation (eps = 0) the
 * gas heats for ever and the plain warm-up is used. */
double paper_point_warmup(const paper_cfg *c, double e, double beta);

/* Read OUT/paper.cfg: 0, or -1 with a message. */
int paper_cfg_read(const char *out, paper_cfg *c, char *err, size_t len);

/* The directory name of a point under OUT/runs. */
void paper_point_name(long N, const char *e, const char *beta, char *buf,
                      size_t len);

/* Write OUT/report.md and OUT/report.html from OUT/table.tsv and the run
 * directories (atomically). 0, or -1 with a message. */
int paper_report(const char *out, const paper_cfg *c, char *err, size_t len);

int cli_paper(int argc, char **argv);
int cli_report(int argc, char **argv);

#endif
