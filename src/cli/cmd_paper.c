/*
 * cmd_paper.c - `roughgas paper`: Gayen & Alam (2008) end to end. Runs the
 * paper's grid as a sweep (e in {1, 0.99, 0.9, 0.7, 0.5}, beta from -0.999
 * to 1 in steps of 0.25, N = 8000, with N/2 and 2N at beta = 0), collects
 * the summaries, draws every figure with the gnuplot scripts in plots/ and
 * writes the report (cli_render.c). The study is library code (paper.h:
 * the grid, presets, warm-up, paper.cfg; claims.h); the grid runs through
 * the sweep API (sweep.h) and is collected with collect.h.
 *
 * Invariant: OUT/paper.cfg is written before anything runs and fixes the
 * settings of OUT; running the command again with the same settings carries
 * on (the sweep skips complete points and resumes interrupted ones), with
 * other settings it is refused. Figures and the report are drawn again
 * every time, each file under a temporary name renamed into place.
 */
#include "cli_paper.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cli_sweep.h"
#include "cli_figures.h"
#include "cli_render.h"
#include "durable.h"
#include "paper.h"
#include "sbuf.h"

static void paper_help(FILE *f)
{
    fprintf(f,
            "usage: roughgas paper [--study friction|hcs] [--quick | --full | "
            "--tails] "
            "[--out DIR] [--jobs J]\n"
            "                      [--N N] [--warmup W] [--collisions C] "
            "[--seed S]\n"
            "                      [--shard K/M] [--plots DIR] [--dry-run] "
            "[--quiet]\n"
            "\n"
            "Runs the grid of Gayen & Alam, PRL 100 (2008): e in {1, 0.99, "
            "0.9, 0.7, 0.5},\n"
            "beta in {-0.999, -0.75, ..., 0.75, 1}, phi 0.01, kappa 0.4, "
            "shear 1, N (8000),\n"
            "with N/2 and 2N at beta = 0: 55 runs. Then draws Figs. 1a-5 "
            "(PNG and SVG) with\n"
            "the gnuplot scripts in plots/ and writes report.md and "
            "report.html, which set\n"
            "each claim of the paper beside the measured value.\n"
            "\n"
            "  --study friction   instead: the friction study (Walton's e, mu, "
            "beta0): the\n"
            "                 paper's observables against mu in {0, 0.05, 0.1, "
            "0.2, 0.5, inf}\n"
            "                 at e in {0.9, 0.7, 0.5}, beta0 in {0.4, 1}: 36 "
            "runs at N 8000,\n"
            "                 figures fric1-fric4 and a report of the measured "
            "trends (quick:\n"
            "                 about 10 minutes on 2 cores; docs/friction.md)\n"
            "  --study hcs    instead: free cooling of rough spheres (e in "
            "{0.9, 0.7, 0.5} x\n"
            "                 13 beta from -0.999 to 1, from theta/T = 1) "
            "and the same grid\n"
            "                 under white-noise driving, plus a 2N cooling "
            "run: 79 runs;\n"
            "                 theta/T, <cos^2 Psi>, P(cos Psi), the cumulants "
            "a20, a02, a11,\n"
            "                 the settling time; figures hcs_* and a report of "
            "claims 1-6\n"
            "                 (--quick: N 1000, a test of the pipeline; "
            "default: N 8000,\n"
            "                 300 collisions per particle; --full: 400; "
            "docs/hcs.md)\n"
            "  --tails        instead: the long runs of the paper's fits of "
            "alpha(e): e in\n"
            "                 {0.99, 0.9, 0.7, 0.5}, beta in {-0.999, 1}, N "
            "8000, 1000+ (warm-up\n"
            "                 rule) + 60000 collisions per particle: 8 runs, "
            "about 3 CPU hours\n"
            "                 here; figures fig4 and fig4local "
            "(roughgas-paper-tails)\n"
            "  --quick        200 + 800 collisions per particle a point "
            "(default; about\n"
            "                 10 minutes on 2 cores)\n"
            "  --full         10000 + 50000, the paper's run lengths (about "
            "9 hours on 2\n"
            "                 cores; the expected time is printed first)\n"
            "  --out DIR      the paper directory (roughgas-paper-quick, "
            "roughgas-paper-full)\n"
            "  --jobs J       runs at a time (the number of cores)\n"
            "  --N N          main size, 64..1000000 (8000)\n"
            "  --warmup W, --collisions C   override the mode's run lengths\n"
            "  --seed S       seed of every run (1)\n"
            "  --shard K/M    run part K of M of the grid (a Slurm array task); "
            "the figures\n"
            "                 and the report are drawn once every run is "
            "complete\n"
            "  --plots DIR    the gnuplot scripts (next to the program: "
            "plots/)\n"
            "  --dry-run      print the plan and the expected time, run "
            "nothing\n"
            "  --quiet        no progress\n"
            "\n"
            "Run the same command again to carry on after a stop: finished "
            "runs are kept,\n"
            "interrupted ones resume from their checkpoints. `roughgas "
            "report DIR` writes\n"
            "the report again. See docs/paper.md.\n");
}

/* ---------------------------------------------------------------------- */
/* the command                                                            */

/* One `roughgas paper`: its options, then what is derived from them. */
typedef struct {
    const rgp_mode *mode;    /* --quick or --full */
    const char *out;         /* --out, else defout */
    const char *plots_given; /* --plots, or NULL */
    const char *shard;       /* --shard K/M as given, or NULL */
    const char *study;       /* "friction" with --study, else NULL */
    long shard_k, shard_m;   /* part K of M (1 of 1 without --shard) */
    double N, warmup, collisions, seed, jobs; /* NaN: the mode's own */
    int dry, quiet, modes_given, tails;
    rgp_cfg c;               /* the settings, written to OUT/paper.cfg */
    char defout[64];         /* the mode's default directory */
    char plots[4200];        /* the gnuplot scripts' directory */
    char runs[4200];         /* OUT/runs */
    char ppath[4200];        /* OUT/points.tsv */
    long njobs;              /* runs at a time */
    int npoint;              /* runs of the grid */
    char err[512];
} paper_job;

static int bad_path(const char *s)
{
    return strpbrk(s, "'\\\"\n\r") != NULL || strlen(s) > 3000;
}

static int take_double(int argc, char **argv, int *a, const char *name,
                       double lo, double hi, double *x)
{
    if (*a + 1 >= argc) {
        cli_error("paper: option '--%s' needs a value", name);
        return -1;
    }
    const char *v = argv[++*a];
    if (cli_parse_double(v, x) != 0 || !(*x >= lo && *x <= hi)) {
        cli_error("paper: --%s %.100s: need a number in %g..%g", name, v, lo,
                  hi);
        return -1;
    }
    return 0;
}

/* Option argv[*a] (and its value, *a moved past it) into j: -1 to go on,
 * else the exit status (0 after --help). */
static int paper_option(int argc, char **argv, int *a, paper_job *j)
{
    const char *s = argv[*a];
    int rc = 0;
    if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
        paper_help(stdout);
        return 0;
    } else if (strcmp(s, "--quick") == 0) {
        j->mode = &RGP_MODES[0];
        j->modes_given++;
    } else if (strcmp(s, "--full") == 0) {
        j->mode = &RGP_MODES[1];
        j->modes_given++;
    } else if (strcmp(s, "--tails") == 0) {
        j->tails = 1;
        j->modes_given++;
    } else if (strcmp(s, "--dry-run") == 0) {
        j->dry = 1;
    } else if (strcmp(s, "--quiet") == 0) {
        j->quiet = 1;
    } else if (strcmp(s, "--out") == 0 || strcmp(s, "--plots") == 0) {
        if (*a + 1 >= argc || !argv[*a + 1][0]) {
            cli_error("paper: option '%s' needs a directory", s);
            return 2;
        }
        if (s[2] == 'o') j->out = argv[++*a];
        else j->plots_given = argv[++*a];
    } else if (strcmp(s, "--study") == 0) {
        if (*a + 1 >= argc || (strcmp(argv[*a + 1], "friction") != 0 &&
                               strcmp(argv[*a + 1], "hcs") != 0)) {
            cli_error("paper: --study %.100s: the studies are 'friction' and "
                      "'hcs' (without --study: the 2008 paper)",
                      *a + 1 < argc ? argv[*a + 1] : "");
            return 2;
        }
        j->study = argv[++*a];
    } else if (strcmp(s, "--N") == 0) {
        rc = take_double(argc, argv, a, "N", 64, 1e6, &j->N);
    } else if (strcmp(s, "--warmup") == 0) {
        rc = take_double(argc, argv, a, "warmup", 0, 1e7, &j->warmup);
    } else if (strcmp(s, "--collisions") == 0) {
        rc = take_double(argc, argv, a, "collisions", 1, 1e7, &j->collisions);
    } else if (strcmp(s, "--seed") == 0) {
        rc = take_double(argc, argv, a, "seed", 0, 9e15, &j->seed);
    } else if (strcmp(s, "--jobs") == 0) {
        rc = take_double(argc, argv, a, "jobs", 1, 4096, &j->jobs);
    } else if (strcmp(s, "--shard") == 0) {
        char tail;
        if (*a + 1 >= argc ||
            sscanf(argv[*a + 1], "%ld/%ld%c", &j->shard_k, &j->shard_m,
                   &tail) != 2 ||
            j->shard_k < 1 || j->shard_m < j->shard_k || j->shard_m > 1000000) {
            cli_error("paper: --shard %.100s: need K/M with integers 1 <= K "
                      "<= M (part K of M, e.g. --shard 1/4)",
                      *a + 1 < argc ? argv[*a + 1] : "");
            return 2;
        }
        j->shard = argv[++*a];
    } else {
        cli_error("paper: unknown option or argument '%.100s' (see "
                  "roughgas paper --help)",
                  s);
        return 2;
    }
    return rc != 0 ? 2 : -1;
}

/* The options into j and its settings j->c: -1 to go on, else the exit
 * status. */
static int paper_parse(int argc, char **argv, paper_job *j)
{
    j->mode = &RGP_MODES[0];
    j->shard_k = j->shard_m = 1;
    j->N = NAN;
    j->warmup = j->collisions = NAN;
    j->seed = 1;
    for (int a = 0; a < argc; a++) {
        int rc = paper_option(argc, argv, &a, j);
        if (rc >= 0) return rc;
    }
    if (j->modes_given > 1) {
        cli_error("paper: give one of --quick, --full and --tails");
        return 2;
    }
    if (j->tails && j->study) {
        cli_error("paper: --tails is a preset of the 2008 paper, not of "
                  "--study %s", j->study);
        return 2;
    }
    int hcs = j->study && strcmp(j->study, "hcs") == 0;
    /* the cooling-state study: quick, standard (no preset given), full */
    const rgp_mode *hm = &RGP_HCS_MODES[j->modes_given == 0       ? 1
                                        : j->mode == &RGP_MODES[0] ? 0
                                                                   : 2];
    if (isnan(j->N)) j->N = hcs ? (double)RGP_HCS_NMODE[hm - RGP_HCS_MODES]
                                : 8000;
    if (j->N != floor(j->N) || j->seed != floor(j->seed) ||
        j->jobs != floor(j->jobs) ||
        (isfinite(j->warmup) && j->warmup != floor(j->warmup)) ||
        (isfinite(j->collisions) && j->collisions != floor(j->collisions))) {
        cli_error("paper: --N, --seed, --jobs, --warmup and --collisions take "
                  "whole numbers");
        return 2;
    }
    long N = (long)j->N;
    unsigned long long seed = (unsigned long long)j->seed;
    if (hcs)
        rgp_cfg_init_hcs(&j->c, hm, N, j->warmup, j->collisions, seed);
    else if (j->study)
        rgp_cfg_init_friction(&j->c, &RGP_STUDY_MODES[j->mode - RGP_MODES], N,
                              j->warmup, j->collisions, seed);
    else if (j->tails)
        rgp_cfg_init_tails(&j->c, N, j->warmup, j->collisions, seed);
    else
        rgp_cfg_init(&j->c, j->mode, N, j->warmup, j->collisions, seed);
    return -1;
}

static const char *paper_kind(const rgp_cfg *c)
{
    return rgp_is_friction(c) ? "the friction study"
           : rgp_is_hcs(c)    ? "the cooling-state study"
           : rgp_is_tails(c)  ? "the tails preset"
                              : "the 2008 paper";
}

/* The directories: OUT (the default of the mode without --out) a paper
 * directory of the same settings or none yet, the gnuplot scripts found,
 * gnuplot on PATH. 0, or the exit status after printing. */
static int paper_check_dirs(paper_job *j)
{
    if (j->tails)
        snprintf(j->defout, sizeof j->defout, "roughgas-paper-tails");
    else if (j->study)
        snprintf(j->defout, sizeof j->defout, "roughgas-%s-%s", j->study,
                 rgp_is_hcs(&j->c) ? j->c.mode : j->mode->name);
    else
        snprintf(j->defout, sizeof j->defout, "roughgas-paper-%s",
                 j->mode->name);
    if (!j->out) j->out = j->defout;
    const char *out = j->out;
    if (bad_path(out)) {
        cli_error("paper: --out %.200s: quotes, backslashes and line breaks "
                  "are not allowed in the directory name (it goes to gnuplot)",
                  out);
        return 2;
    }
    if (cli_fig_find_plots(j->plots_given, j->plots, sizeof j->plots) != 0 ||
        bad_path(j->plots)) {
        cli_error("paper: no gnuplot scripts (fig1a.gp) in %s: give --plots "
                  "DIR (the plots/ directory of the roughgas sources)",
                  j->plots_given ? j->plots_given : "plots/ beside the program");
        return 2;
    }
    if (!cli_fig_have_gnuplot()) {
        cli_error("paper: gnuplot is not on PATH; it draws the figures: "
                  "install it with apt-get install gnuplot-nox (make deps)");
        return 2;
    }
    char cfgpath[4200];
    snprintf(cfgpath, sizeof cfgpath, "%s/paper.cfg", out);
    if (access(cfgpath, F_OK) == 0) {
        rgp_cfg old;
        if (rgp_cfg_read(out, &old, j->err, sizeof j->err) != RG_OK) {
            cli_error("paper: %s", j->err);
            return 2;
        }
        if (!rgp_cfg_same(&old, &j->c) && strcmp(old.study, j->c.study) != 0) {
            cli_error("paper: %s holds %s, not %s: give the same options, "
                      "or another --out",
                      out, paper_kind(&old), paper_kind(&j->c));
            return 2;
        }
        if (!rgp_cfg_same(&old, &j->c)) {
            cli_error("paper: %s holds a paper run with other settings (N "
                      "%ld, %g + %g collisions per particle, seed %llu): "
                      "give the same options, or another --out",
                      out, old.N, old.warmup, old.collisions, old.seed);
            return 2;
        }
    } else {
        char probe[4200];
        snprintf(probe, sizeof probe, "%s/runs", out);
        if (access(probe, F_OK) == 0) {
            cli_error("paper: %s has runs/ but no paper.cfg: not a paper "
                      "directory; give another --out",
                      out);
            return 2;
        }
    }
    return 0;
}

/* The plan on stderr: the runs, their lengths, and the CPU and wall time
 * expected from this machine's calibrated rate (kept in c.expected_cpu). */
static void paper_plan(paper_job *j)
{
    rgp_cfg *c = &j->c;
    long cores = cli_sweep_default_jobs();
    j->njobs = j->jobs > 0 ? (long)j->jobs : cores;
    j->npoint = rgp_npoints(c);
    double rate = rgp_calibrate_cfg(c, cli_cpu_seconds);
    double coll = rgp_grid_collisions(c);
    double cpu_est = coll / rate;
    c->expected_cpu = cpu_est;
    double par = (double)(j->njobs < j->npoint ? j->njobs : j->npoint);
    if (par > (double)cores) par = (double)cores;
    char t_cpu[32], t_wall[32], shard_note[96] = "";
    if (j->shard)
        snprintf(shard_note, sizeof shard_note,
                 " (this command: shard %ld of %ld, every %ld-th run)",
                 j->shard_k, j->shard_m, j->shard_m);
    cli_format_hms(cpu_est, t_cpu, sizeof t_cpu);
    cli_format_hms(cpu_est / par, t_wall, sizeof t_wall);
    if (rgp_is_hcs(c))
        fprintf(stderr,
                "roughgas paper --study hcs (%s): %d runs (free cooling at e "
                "%d values x beta %d values at N %ld from theta/T = 1, one at "
                "N %ld, e 0.7, beta 0; the same grid under white-noise "
                "driving)%s, %g collisions per particle each (driven: after "
                "a warm-up of %g to %g; a sample every %g collisions per "
                "particle), %.3g collisions in all.\n"
                "This machine does %.0f collisions per CPU second on a "
                "cooling run of the study with its analysis: expect about %s "
                "of CPU, %s with %ld jobs on %ld cores. Output: %s\n",
                c->mode, j->npoint, c->ne, c->nbeta, c->N, c->Nhi, shard_note,
                c->collisions, c->warmup, c->warmup_cap, RGP_HCS_SAMPLE, coll,
                rate, t_cpu, t_wall, j->njobs, cores, j->out);
    else if (j->study)
        fprintf(stderr,
                "roughgas paper --study friction --%s: %d runs (e %d values "
                "x beta0 %d values x mu %d values at N %ld)%s, %g + %g "
                "collisions per particle each (a sample every collision per "
                "particle: %g samples a run), %.3g collisions in all.\n"
                "This machine does %.0f collisions per CPU second on the "
                "paper's system with the cell-wise analysis: expect about %s "
                "of CPU, %s with %ld jobs on %ld cores. Output: %s\n",
                c->mode, j->npoint, c->ne, c->nbeta, c->nmu, c->N, shard_note,
                c->warmup, c->collisions, c->collisions, coll, rate, t_cpu,
                t_wall, j->njobs, cores, j->out);
    else if (j->tails)
        fprintf(stderr,
                "roughgas paper --tails (%s): %d runs (e %d values x beta %d "
                "values at N %ld)%s, %g + %g collisions per particle each "
                "(warm-up up to %g by the warm-up rule; a sample every "
                "collision per particle), %.3g collisions in all.\n"
                "This machine does %.0f collisions per CPU second on the "
                "paper's system with the cell-wise analysis: expect about %s "
                "of CPU, %s with %ld jobs on %ld cores. Output: %s\n",
                c->mode, j->npoint, c->ne, c->nbeta, c->N, shard_note,
                c->warmup, c->collisions, c->warmup_cap, coll, rate, t_cpu,
                t_wall, j->njobs, cores, j->out);
    else
        fprintf(stderr,
                "roughgas paper --%s: %d runs (e %d values x beta %d values at N "
                "%ld, N %ld and %ld at beta 0)%s, %g + %g collisions per particle "
                "each (warm-up up to %g where dissipation is weak; a sample every "
                "collision per particle: %g samples a run), %.3g collisions in "
                "all.\n"
                "This machine does %.0f collisions per CPU second on the paper's "
                "system with the cell-wise analysis: expect about %s of CPU, %s "
                "with %ld jobs on %ld cores. Output: %s\n",
                c->mode, j->npoint, c->ne, c->nbeta, c->N, c->Nlo, c->Nhi,
                shard_note, c->warmup, c->collisions, c->warmup_cap,
                c->collisions, coll, rate, t_cpu, t_wall, j->njobs, cores,
                j->out);
}

/* OUT created, with paper.cfg and points.tsv (the grid's rows, also
 * returned in *pts for the sweep). 0, or the exit status after printing. */
static int paper_start(paper_job *j, sbuf *pts)
{
    if (mkdir(j->out, 0777) != 0 && errno != EEXIST) {
        cli_error("paper: cannot create %s: %s", j->out, strerror(errno));
        return 2;
    }
    rgp_points_text(&j->c, pts);
    snprintf(j->ppath, sizeof j->ppath, "%s/points.tsv", j->out);
    rg_status wst = rgp_cfg_write(j->out, &j->c, j->err, sizeof j->err);
    if (wst == RG_OK)
        wst = pts->oom ? RG_ERR_NOMEM
                       : rgd_write(j->ppath, pts->s, pts->n, j->err,
                                   sizeof j->err);
    if (wst == RG_ERR_NOMEM && pts->oom)
        snprintf(j->err, sizeof j->err, "out of memory");
    if (wst != RG_OK) {
        sb_free(pts);
        cli_error("paper: %s", j->err);
        return 1;
    }
    return 0;
}

/* The runs: the grid as a sweep of points.tsv's rows (pts, taken over)
 * with the paper's run lengths, seed and kappa, named by N, e and beta.
 * *t0 the wall clock at the start; the sweep's exit status. */
static int paper_sweep(paper_job *j, sbuf *pts, double *t0)
{
    char sC[32], sS[32], sK[32];
    snprintf(j->runs, sizeof j->runs, "%s/runs", j->out);
    snprintf(sC, sizeof sC, "%.17g", j->c.collisions);
    snprintf(sS, sizeof sS, "%llu", j->c.seed);
    snprintf(sK, sizeof sK, "%g", j->c.kappa);
    size_t nopt;
    const rggrid_opt *opts = cli_sweep_options(&nopt);
    rggrid g;
    rggrid_init(&g, opts, nopt);
    g.text[rggrid_opt_index(&g, "collisions")] = sC;
    g.text[rggrid_opt_index(&g, "seed")] = sS;
    g.text[rggrid_opt_index(&g, "kappa")] = sK;
    rg_status gst = rggrid_name_by(&g,
                                   rgp_is_hcs(&j->c)  ? "N,e,beta,drive-white"
                                   : j->study         ? "N,e,beta,mu"
                                                      : "N,e,beta",
                                   j->err, sizeof j->err);
    if (gst == RG_OK) {
        gst = rggrid_table(&g, j->ppath, pts->s, pts->n, j->err,
                           sizeof j->err);
        pts->s = NULL; /* owned by the grid */
    }
    sb_free(pts);
    if (gst != RG_OK) {
        cli_error("paper: %s", j->err);
        rggrid_free(&g);
        return 1;
    }
    *t0 = cli_wall_seconds();
    int rc = cli_sweep_run(&g, j->runs, (int)j->njobs, j->shard_k, j->shard_m,
                           10, j->quiet, 0);
    rggrid_free(&g);
    if (rc == 1)
        cli_error("paper: a run failed (see its run.err under %s); the "
                  "same command carries on with the rest",
                  j->runs);
    return rc;
}

/* Once every run of the grid is complete: the table, the figures and the
 * report, drawn by one command at a time (OUT/.draw.lock). A shard that
 * leaves runs to the others draws nothing. The exit status. */
static int paper_draw(paper_job *j, double t0)
{
    int missing = 0;
    for (int p = 0; p < j->npoint; p++) {
        char name[128], path[4400];
        rgp_point_dir(&j->c, p, name, sizeof name);
        snprintf(path, sizeof path, "%s/%s/summary.json", j->runs, name);
        missing += access(path, F_OK) != 0;
    }
    if (missing) {
        fprintf(stderr,
                "roughgas paper: shard %ld/%ld complete; %d of the %d runs are "
                "still to come from the other shards: once they are done, "
                "any shard's command (or the same without --shard) draws the "
                "figures and the report\n",
                j->shard_k, j->shard_m, missing, j->npoint);
        return 0;
    }
    /* shards that complete the grid at the same moment: one collects and
     * draws */
    char lpath[4300], table_out[4200];
    long holder;
    snprintf(lpath, sizeof lpath, "%s/.draw.lock", j->out);
    snprintf(table_out, sizeof table_out, "%s/table.tsv", j->out);
    int lfd = cli_lock_file(lpath, &holder);
    if (lfd < 0 && holder > 0) {
        fprintf(stderr, "roughgas paper: another roughgas paper (pid %ld) is "
                        "drawing the figures and the report of %s\n",
                holder, j->out);
        return 0;
    }
    if (lfd < 0) {
        cli_error("paper: cannot lock %s: %s", lpath, strerror(errno));
        return 1;
    }
    if (cli_collect_to(j->runs, table_out) != 0) {
        close(lfd);
        return 1;
    }
    if (!j->quiet) {
        char w[32];
        cli_format_hms(cli_wall_seconds() - t0, w, sizeof w);
        fprintf(stderr, "roughgas paper: runs complete (%s of wall time in "
                        "this session); table %s\n",
                w, table_out);
    }
    int figs = cli_fig_draw(j->out, &j->c, j->plots, j->quiet);
    rg_status rep_rc = cli_render_report(j->out, &j->c, j->err, sizeof j->err);
    close(lfd);
    if (rep_rc != 0) {
        cli_error("paper: %s", j->err);
        return 1;
    }
    if (!j->quiet)
        fprintf(stderr, "roughgas paper: report %s/report.md (and .html)\n",
                j->out);
    return figs == 0 ? 0 : 1;
}

/* The command after its options: check, plan, run, draw. */
static int paper_run(paper_job *j)
{
    int rc = paper_check_dirs(j);
    if (rc != 0) return rc;
    paper_plan(j);
    if (j->dry) return 0;
    sbuf pts = {NULL, 0, 0, 0};
    if ((rc = paper_start(j, &pts)) != 0) return rc;
    double t0 = 0;
    if ((rc = paper_sweep(j, &pts, &t0)) != 0) return rc;
    return paper_draw(j, t0);
}

int cli_paper(int argc, char **argv)
{
    paper_job j;
    memset(&j, 0, sizeof j);
    int rc = paper_parse(argc, argv, &j);
    return rc < 0 ? paper_run(&j) : rc;
}
