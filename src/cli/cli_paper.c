/*
 * cli_paper.c - `roughgas paper`: Gayen & Alam (2008) end to end. Runs the
 * paper's grid as a sweep (e in {1, 0.99, 0.9, 0.7, 0.5}, beta from -0.999
 * to 1 in steps of 0.25, N = 8000, with N/2 and 2N at beta = 0), collects
 * the summaries, draws every figure with the gnuplot scripts in plots/ and
 * writes the report (cli_report.c).
 *
 * Invariant: OUT/paper.cfg is written before anything runs and fixes the
 * settings of OUT; running the command again with the same settings carries
 * on (the sweep skips complete points and resumes interrupted ones), with
 * other settings it is refused. Figures and the report are drawn again
 * every time, each file under a temporary name renamed into place.
 */
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */

#include "cli_paper.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "cli_sweep.h"
#include "output.h"
#include "run.h"

/* The paper's grid (Figs. 1b, 2, 4): beta = -0.999 where the paper uses it
 * (the perfectly smooth limit with e = 1 has nothing to dissipate). */
static const char *const PAPER_E[] = {"1", "0.99", "0.9", "0.7", "0.5"};
static const char *const PAPER_BETA[] = {"-0.999", "-0.75", "-0.5",
                                         "-0.25",  "0",     "0.25",
                                         "0.5",    "0.75",  "1"};
#define NE (sizeof PAPER_E / sizeof *PAPER_E)
#define NBETA (sizeof PAPER_BETA / sizeof *PAPER_BETA)

static const char *const FIGURES[] = {"fig1a", "fig1b", "fig2", "fig3a",
                                      "fig3b", "fig4",  "fig5"};
#define NFIG (sizeof FIGURES / sizeof *FIGURES)

/* Run lengths in collisions per particle. quick: the whole grid within 20
 * minutes on 2 cores; full: the paper's (snapshots "after 60000 collisions
 * per particle"). */
typedef struct {
    const char *name;
    double warmup, collisions, warmup_cap;
} paper_mode;
static const paper_mode MODES[] = {{"quick", 200, 800, 2000},
                                   {"full", 10000, 50000, 30000}};

static void paper_help(FILE *f)
{
    fprintf(f,
            "usage: roughgas paper [--quick | --full] [--out DIR] [--jobs J]\n"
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

double paper_point_warmup(const paper_cfg *c, double e, double beta)
{
    double eps = ((1 - e * e) + c->kappa / (1 + c->kappa) * (1 - beta * beta)) / 3;
    if (!(eps > 1e-12)) return c->warmup;
    return ceil(fmin(c->warmup_cap, fmax(c->warmup, 5 / eps)));
}

void paper_point_name(long N, const char *e, const char *beta, char *buf,
                      size_t len)
{
    snprintf(buf, len, "N%ld_e%s_beta%s", N, e, beta);
}

/* ---------------------------------------------------------------------- */
/* paper.cfg                                                              */

static int cfg_write(const char *out, const paper_cfg *c, char *err,
                     size_t len)
{
    rgd_file a;
    if (rgd_open(&a, out, "paper.cfg", err, len) != 0) return -1;
    fprintf(a.f,
            "# roughgas paper settings (compared when the command is run "
            "again)\n");
    fprintf(a.f, "mode %s\nN %ld\nNlo %ld\nNhi %ld\nwarmup %.17g\n",
            c->mode, c->N, c->Nlo, c->Nhi, c->warmup);
    fprintf(a.f, "warmup_cap %.17g\ncollisions %.17g\nseed %llu\nkappa %.17g\ne",
            c->warmup_cap, c->collisions, c->seed, c->kappa);
    for (int i = 0; i < c->ne; i++) fprintf(a.f, " %s", c->e[i]);
    fprintf(a.f, "\nbeta");
    for (int i = 0; i < c->nbeta; i++) fprintf(a.f, " %s", c->beta[i]);
    fprintf(a.f, "\n# not compared: the CPU time expected at the last start\n"
                 "expected_cpu %.6g\n",
            c->expected_cpu);
    return rgd_commit(&a, err, len);
}

static int cfg_words(char *rest, char (*dst)[16], int max, int *n)
{
    *n = 0;
    for (char *tok = strtok(rest, " \t"); tok; tok = strtok(NULL, " \t")) {
        if (*n == max || strlen(tok) >= 16) return -1;
        snprintf(dst[(*n)++], 16, "%s", tok);
    }
    return *n > 0 ? 0 : -1;
}

int paper_cfg_read(const char *out, paper_cfg *c, char *err, size_t len)
{
    char path[4200], line[1024];
    snprintf(path, sizeof path, "%s/paper.cfg", out);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, len, "%.300s: %s (not a roughgas paper directory?)",
                 path, strerror(errno));
        return -1;
    }
    memset(c, 0, sizeof *c);
    c->expected_cpu = NAN;
    int seen = 0, bad = 0, ln = 0, badline = 0;
    while (!bad && fgets(line, sizeof line, f)) {
        ln++;
        line[strcspn(line, "\r\n")] = '\0';
        if (line[0] == '#' || line[0] == '\0') continue;
        char *sp = strchr(line, ' ');
        if (!sp) {
            bad = 1;
            badline = ln;
            break;
        }
        *sp = '\0';
        char *v = sp + 1;
        double x = NAN;
        int num = cli_parse_double(v, &x) == 0;
        if (strcmp(line, "mode") == 0 && strlen(v) < sizeof c->mode) {
            snprintf(c->mode, sizeof c->mode, "%s", v);
            seen |= 1;
        } else if (strcmp(line, "N") == 0 && num && x >= 2 && x <= 1e7) {
            c->N = (long)x;
            seen |= 2;
        } else if (strcmp(line, "Nlo") == 0 && num && x >= 2 && x <= 1e7) {
            c->Nlo = (long)x;
            seen |= 4;
        } else if (strcmp(line, "Nhi") == 0 && num && x >= 2 && x <= 1e7) {
            c->Nhi = (long)x;
            seen |= 8;
        } else if (strcmp(line, "warmup") == 0 && num && x >= 0) {
            c->warmup = x;
            seen |= 16;
        } else if (strcmp(line, "expected_cpu") == 0) {
            c->expected_cpu = num ? x : (double)NAN;
        } else if (strcmp(line, "warmup_cap") == 0 && num && x >= 0) {
            c->warmup_cap = x;
            seen |= 1024;
        } else if (strcmp(line, "collisions") == 0 && num && x > 0) {
            c->collisions = x;
            seen |= 32;
        } else if (strcmp(line, "seed") == 0 && num && x >= 0) {
            c->seed = strtoull(v, NULL, 10);
            seen |= 64;
        } else if (strcmp(line, "kappa") == 0 && num && x > 0) {
            c->kappa = x;
            seen |= 128;
        } else if (strcmp(line, "e") == 0 &&
                   cfg_words(v, c->e, PAPER_MAX_E, &c->ne) == 0) {
            seen |= 256;
        } else if (strcmp(line, "beta") == 0 &&
                   cfg_words(v, c->beta, PAPER_MAX_BETA, &c->nbeta) == 0) {
            seen |= 512;
        } else {
            bad = 1;
            badline = ln;
        }
    }
    fclose(f);
    if (bad || seen != 2047) {
        if (bad)
            snprintf(err, len, "%.300s:%d: a malformed or unknown setting",
                     path, badline);
        else
            snprintf(err, len, "%.300s: a setting is missing", path);
        return -1;
    }
    return 0;
}

/* The settings that must agree for a paper directory to be carried on. */
static int cfg_same(const paper_cfg *a, const paper_cfg *b)
{
    if (a->N != b->N || a->Nlo != b->Nlo || a->Nhi != b->Nhi ||
        a->warmup != b->warmup || a->warmup_cap != b->warmup_cap ||
        a->collisions != b->collisions ||
        a->seed != b->seed || a->kappa != b->kappa || a->ne != b->ne ||
        a->nbeta != b->nbeta)
        return 0;
    for (int i = 0; i < a->ne; i++)
        if (strcmp(a->e[i], b->e[i]) != 0) return 0;
    for (int i = 0; i < a->nbeta; i++)
        if (strcmp(a->beta[i], b->beta[i]) != 0) return 0;
    return 1;
}

/* ---------------------------------------------------------------------- */
/* the plan                                                               */

/* Point idx of the grid, 0 <= idx < paper_npoints: the 2N runs at beta 0
 * first (the longest, so that the jobs finish together), then the N grid,
 * then N/2 at beta 0; the sweep table lists them in this order. */
static int paper_npoints(const paper_cfg *c) { return c->ne * (c->nbeta + 2); }

static void paper_point(const paper_cfg *c, int idx, long *N, const char **e,
                        const char **beta)
{
    int grid = c->ne * c->nbeta;
    if (idx < c->ne) {
        *N = c->Nhi, *e = c->e[idx], *beta = "0";
    } else if (idx < c->ne + grid) {
        int j = idx - c->ne;
        *N = c->N, *e = c->e[j / c->nbeta], *beta = c->beta[j % c->nbeta];
    } else {
        *N = c->Nlo, *e = c->e[idx - c->ne - grid], *beta = "0";
    }
}

/* The points as a sweep table. */
static int write_points(const char *out, const paper_cfg *c, char *err,
                        size_t len)
{
    rgd_file a;
    if (rgd_open(&a, out, "points.tsv", err, len) != 0) return -1;
    fprintf(a.f, "# the grid of roughgas paper (a roughgas sweep table)\n"
                 "N\te\tbeta\twarmup\n");
    for (int p = 0; p < paper_npoints(c); p++) {
        long N;
        const char *e, *b;
        paper_point(c, p, &N, &e, &b);
        fprintf(a.f, "%ld\t%s\t%s\t%.17g\n", N, e, b,
                paper_point_warmup(c, atof(e), atof(b)));
    }
    return rgd_commit(&a, err, len);
}

/* Collisions of the whole grid (binary collisions: cpp N / 2). */
static double grid_collisions(const paper_cfg *c)
{
    double sum = 0;
    for (int p = 0; p < paper_npoints(c); p++) {
        long N;
        const char *e, *b;
        paper_point(c, p, &N, &e, &b);
        sum += (double)N * (paper_point_warmup(c, atof(e), atof(b)) + c->collisions);
    }
    return sum / 2.0;
}

/* Collisions per CPU second of this machine on the paper's system with the
 * cell-wise analysis on: a short measured run at N, e 0.9, beta 0. */
static double calibrate(long N, double kappa)
{
    rg_run_config rc;
    rgrun_config_default(&rc);
    rc.p.N = (int)N;
    rc.p.kappa = kappa;
    rc.warmup = 2;
    rc.collisions = 10;
    rg_run *r = NULL;
    char err[256];
    double t0 = cli_cpu_seconds();
    if (rgrun_create(&rc, &r, err, sizeof err) != RG_OK) return NAN;
    rg_status st;
    do st = rgrun_advance(r, 1u << 20);
    while (st == RG_OK);
    double cpu = cli_cpu_seconds() - t0;
    double coll = rgrun_cpp(r) * (double)N / 2.0;
    rgrun_destroy(r);
    return st == RG_END && cpu > 0 ? coll / cpu : (double)NAN;
}

static long ncores(void)
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
        return CPU_COUNT(&set);
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? n : 1;
}

/* ---------------------------------------------------------------------- */
/* figures                                                                */

/* The gnuplot scripts: --plots, $ROUGHGAS_PLOTS, or plots/ beside the
 * directory of the program (build/roughgas -> plots/), else where make
 * install puts them (PREFIX/bin/roughgas -> PREFIX/share/roughgas/plots,
 * wherever PREFIX and DESTDIR put the tree). */
static int find_plots(const char *given, char *buf, size_t len)
{
    char probe[4300];
    if (given || getenv("ROUGHGAS_PLOTS")) {
        snprintf(buf, len, "%s", given ? given : getenv("ROUGHGAS_PLOTS"));
    } else {
        char exe[4096];
        ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (n <= 0) return -1;
        exe[n] = '\0';
        char *slash = strrchr(exe, '/');
        if (slash) *slash = '\0';
        snprintf(buf, len, "%s/../plots", exe);
        snprintf(probe, sizeof probe, "%s/fig1a.gp", buf);
        if (access(probe, R_OK) != 0)
            snprintf(buf, len, "%s/../share/roughgas/plots", exe);
    }
    snprintf(probe, sizeof probe, "%s/fig1a.gp", buf);
    return access(probe, R_OK) == 0 ? 0 : -1;
}

/* 1 when an executable gnuplot is on PATH. */
static int have_gnuplot(void)
{
    const char *path = getenv("PATH");
    if (!path) return 0;
    char dir[4096], probe[4200];
    while (*path) {
        size_t n = strcspn(path, ":");
        if (n > 0 && n < sizeof dir) {
            memcpy(dir, path, n);
            dir[n] = '\0';
            snprintf(probe, sizeof probe, "%s/gnuplot", dir);
            if (access(probe, X_OK) == 0) return 1;
        }
        path += n;
        if (*path == ':') path++;
    }
    return 0;
}

/* Run gnuplot on one script for one format; its stderr is appended to log.
 * 0 when it exited 0 and said nothing. */
static int gnuplot_one(const char *script, const char *vars, const char *log)
{
    int fd = open(log, O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd < 0) return -1;
    off_t before = lseek(fd, 0, SEEK_END);
    pid_t pid = fork();
    if (pid < 0) {
        close(fd);
        return -1;
    }
    if (pid == 0) {
        int nul = open("/dev/null", O_RDWR);
        if (nul >= 0) {
            dup2(nul, STDIN_FILENO);
            dup2(nul, STDOUT_FILENO);
        }
        dup2(fd, STDERR_FILENO);
        execlp("gnuplot", "gnuplot", "-e", vars, script, (char *)NULL);
        dprintf(fd, "cannot run gnuplot: %s\n", strerror(errno));
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    off_t after = lseek(fd, 0, SEEK_END);
    close(fd);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 && after == before
               ? 0
               : -1;
}

static int draw_figures(const char *out, const paper_cfg *c,
                        const char *plots, int quiet)
{
    char figdir[4200], log[4300], elist[400] = "", blist[600] = "";
    snprintf(figdir, sizeof figdir, "%s/figures", out);
    if (mkdir(figdir, 0777) != 0 && errno != EEXIST) {
        cli_error("cannot create %s: %s", figdir, strerror(errno));
        return -1;
    }
    snprintf(log, sizeof log, "%s/gnuplot.log", figdir);
    unlink(log);
    for (int i = 0; i < c->ne; i++)
        snprintf(elist + strlen(elist), sizeof elist - strlen(elist), "%s%s",
                 i ? " " : "", c->e[i]);
    for (int i = 0; i < c->nbeta; i++)
        snprintf(blist + strlen(blist), sizeof blist - strlen(blist), "%s%s",
                 i ? " " : "", c->beta[i]);
    static const char *const FMT[] = {"png", "svg"};
    int failed = 0;
    for (size_t f = 0; f < NFIG; f++) {
        for (int k = 0; k < 2; k++) {
            char script[4300], vars[16384], tmp[4400], fin[4400];
            snprintf(script, sizeof script, "%s/%s.gp", plots, FIGURES[f]);
            snprintf(tmp, sizeof tmp, "%s/.%s.tmp", figdir, FIGURES[f]);
            snprintf(vars, sizeof vars,
                     "plots='%s'; runs='%s/runs'; table='%s/table.tsv'; "
                     "outbase='%s'; fmt='%s'; N=%ld; Nlo=%ld; Nhi=%ld; "
                     "kappa=%.17g; elist='%s'; blist='%s'",
                     plots, out, out, tmp, FMT[k], c->N, c->Nlo, c->Nhi,
                     c->kappa, elist, blist);
            char made[4500];
            snprintf(made, sizeof made, "%s.%s", tmp, FMT[k]);
            snprintf(fin, sizeof fin, "%s/%s.%s", figdir, FIGURES[f], FMT[k]);
            if (gnuplot_one(script, vars, log) != 0 ||
                rename(made, fin) != 0) {
                unlink(made);
                failed++;
                cli_error("gnuplot failed on %s (%s): see %s", script, FMT[k],
                          log);
            }
        }
    }
    if (!failed && !quiet)
        fprintf(stderr, "roughgas paper: %zu figures in %s (PNG and SVG)\n",
                NFIG, figdir);
    if (!failed) unlink(log);
    return failed ? -1 : 0;
}

/* ---------------------------------------------------------------------- */
/* the command                                                            */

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

int cli_paper(int argc, char **argv)
{
    const paper_mode *mode = &MODES[0];
    const char *out = NULL, *plots_given = NULL, *shard = NULL;
    long shard_k = 1, shard_m = 1;
    double N = 8000, warmup = NAN, collisions = NAN, seed = 1, jobs = 0;
    int dry = 0, quiet = 0, modes_given = 0;
    for (int a = 0; a < argc; a++) {
        const char *s = argv[a];
        int rc = 0;
        if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
            paper_help(stdout);
            return 0;
        } else if (strcmp(s, "--quick") == 0) {
            mode = &MODES[0];
            modes_given++;
        } else if (strcmp(s, "--full") == 0) {
            mode = &MODES[1];
            modes_given++;
        } else if (strcmp(s, "--dry-run") == 0) {
            dry = 1;
        } else if (strcmp(s, "--quiet") == 0) {
            quiet = 1;
        } else if (strcmp(s, "--out") == 0 || strcmp(s, "--plots") == 0) {
            if (a + 1 >= argc || !argv[a + 1][0]) {
                cli_error("paper: option '%s' needs a directory", s);
                return 2;
            }
            if (s[2] == 'o') out = argv[++a];
            else plots_given = argv[++a];
        } else if (strcmp(s, "--N") == 0) {
            rc = take_double(argc, argv, &a, "N", 64, 1e6, &N);
        } else if (strcmp(s, "--warmup") == 0) {
            rc = take_double(argc, argv, &a, "warmup", 0, 1e7, &warmup);
        } else if (strcmp(s, "--collisions") == 0) {
            rc = take_double(argc, argv, &a, "collisions", 1, 1e7,
                             &collisions);
        } else if (strcmp(s, "--seed") == 0) {
            rc = take_double(argc, argv, &a, "seed", 0, 9e15, &seed);
        } else if (strcmp(s, "--jobs") == 0) {
            rc = take_double(argc, argv, &a, "jobs", 1, 4096, &jobs);
        } else if (strcmp(s, "--shard") == 0) {
            char tail;
            if (a + 1 >= argc ||
                sscanf(argv[a + 1], "%ld/%ld%c", &shard_k, &shard_m, &tail) != 2 ||
                shard_k < 1 || shard_m < shard_k || shard_m > 1000000) {
                cli_error("paper: --shard %.100s: need K/M with integers 1 <= K "
                          "<= M (part K of M, e.g. --shard 1/4)",
                          a + 1 < argc ? argv[a + 1] : "");
                return 2;
            }
            shard = argv[++a];
        } else {
            cli_error("paper: unknown option or argument '%.100s' (see "
                      "roughgas paper --help)",
                      s);
            return 2;
        }
        if (rc != 0) return 2;
    }
    if (modes_given > 1) {
        cli_error("paper: give one of --quick and --full");
        return 2;
    }
    if (N != floor(N) || seed != floor(seed) || jobs != floor(jobs) ||
        (isfinite(warmup) && warmup != floor(warmup)) ||
        (isfinite(collisions) && collisions != floor(collisions))) {
        cli_error("paper: --N, --seed, --jobs, --warmup and --collisions take "
                  "whole numbers");
        return 2;
    }
    paper_cfg c;
    memset(&c, 0, sizeof c);
    c.N = (long)N;
    c.Nlo = c.N / 2;
    c.Nhi = 2 * c.N;
    c.warmup = isfinite(warmup) ? warmup : mode->warmup;
    c.warmup_cap = fmax(mode->warmup_cap, c.warmup);
    c.collisions = isfinite(collisions) ? collisions : mode->collisions;
    c.seed = (unsigned long long)seed;
    c.kappa = 0.4;
    int custom = c.N != 8000 || c.warmup != mode->warmup ||
                 c.collisions != mode->collisions;
    snprintf(c.mode, sizeof c.mode, "%s", custom ? "custom" : mode->name);
    c.ne = (int)NE;
    c.nbeta = (int)NBETA;
    for (size_t i = 0; i < NE; i++) snprintf(c.e[i], 16, "%s", PAPER_E[i]);
    for (size_t i = 0; i < NBETA; i++)
        snprintf(c.beta[i], 16, "%s", PAPER_BETA[i]);

    char defout[64];
    snprintf(defout, sizeof defout, "roughgas-paper-%s", mode->name);
    if (!out) out = defout;
    if (bad_path(out)) {
        cli_error("paper: --out %.200s: quotes, backslashes and line breaks "
                  "are not allowed in the directory name (it goes to gnuplot)",
                  out);
        return 2;
    }
    char plots[4200];
    if (find_plots(plots_given, plots, sizeof plots) != 0 || bad_path(plots)) {
        cli_error("paper: no gnuplot scripts (fig1a.gp) in %s: give --plots "
                  "DIR (the plots/ directory of the roughgas sources)",
                  plots_given ? plots_given : "plots/ beside the program");
        return 2;
    }

    char err[512];
    if (!have_gnuplot()) {
        cli_error("paper: gnuplot is not on PATH; it draws the figures: "
                  "install it with apt-get install gnuplot-nox (make deps)");
        return 2;
    }
    char cfgpath[4200];
    snprintf(cfgpath, sizeof cfgpath, "%s/paper.cfg", out);
    if (access(cfgpath, F_OK) == 0) {
        paper_cfg old;
        if (paper_cfg_read(out, &old, err, sizeof err) != 0) {
            cli_error("paper: %s", err);
            return 2;
        }
        if (!cfg_same(&old, &c)) {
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
    long cores = ncores();
    long njobs = jobs > 0 ? (long)jobs : cores;
    int npoint = paper_npoints(&c);
    double rate = calibrate(c.N, c.kappa);
    double coll = grid_collisions(&c);
    double cpu_est = coll / rate;
    c.expected_cpu = cpu_est;
    double par = (double)(njobs < npoint ? njobs : npoint);
    if (par > (double)cores) par = (double)cores;
    char t_cpu[32], t_wall[32], shard_note[96] = "";
    if (shard)
        snprintf(shard_note, sizeof shard_note,
                 " (this command: shard %ld of %ld, every %ld-th run)", shard_k,
                 shard_m, shard_m);
    cli_format_hms(cpu_est, t_cpu, sizeof t_cpu);
    cli_format_hms(cpu_est / par, t_wall, sizeof t_wall);
    fprintf(stderr,
            "roughgas paper --%s: %d runs (e %d values x beta %d values at N "
            "%ld, N %ld and %ld at beta 0)%s, %g + %g collisions per particle "
            "each (warm-up up to %g where dissipation is weak; a sample every "
            "collision per particle: %g samples a run), %.3g collisions in "
            "all.\n"
            "This machine does %.0f collisions per CPU second on the paper's "
            "system with the cell-wise analysis: expect about %s of CPU, %s "
            "with %ld jobs on %ld cores. Output: %s\n",
            c.mode, npoint, c.ne, c.nbeta, c.N, c.Nlo, c.Nhi,
            shard_note, c.warmup,
            c.collisions, c.warmup_cap, c.collisions, coll, rate, t_cpu, t_wall, njobs,
            cores, out);
    if (dry) return 0;
    if (mkdir(out, 0777) != 0 && errno != EEXIST) {
        cli_error("paper: cannot create %s: %s", out, strerror(errno));
        return 2;
    }

    if (cfg_write(out, &c, err, sizeof err) != 0 ||
        write_points(out, &c, err, sizeof err) != 0) {
        cli_error("paper: %s", err);
        return 1;
    }

    /* the runs */
    char table_in[4200], runs[4200], table_out[4200], sC[32], sS[32], sJ[32];
    snprintf(table_in, sizeof table_in, "%s/points.tsv", out);
    snprintf(runs, sizeof runs, "%s/runs", out);
    snprintf(table_out, sizeof table_out, "%s/table.tsv", out);
    snprintf(sC, sizeof sC, "%.17g", c.collisions);
    snprintf(sS, sizeof sS, "%llu", c.seed);
    snprintf(sJ, sizeof sJ, "%ld", njobs);
    char *sw[] = {"--table", table_in, "--name-by",    "N,e,beta",
                  "--collisions", sC,  "--seed",       sS,
                  "--out",   runs,     "--jobs",       sJ,
                  "--kappa", "0.4",    "--shard",      (char *)(shard ? shard : "1/1"),
                  "--quiet", NULL};
    int swc = quiet ? 17 : 16;
    double t0 = cli_wall_seconds();
    int rc = cli_sweep(swc, sw);
    if (rc != 0) {
        if (rc == 1)
            cli_error("paper: a run failed (see its run.err under %s); the "
                      "same command carries on with the rest",
                      runs);
        return rc;
    }
    /* a shard draws only once every point of the grid is complete */
    int missing = 0;
    for (int p = 0; p < npoint; p++) {
        long Np;
        const char *e, *b;
        char name[128], path[4400];
        paper_point(&c, p, &Np, &e, &b);
        paper_point_name(Np, e, b, name, sizeof name);
        snprintf(path, sizeof path, "%s/%s/summary.json", runs, name);
        missing += access(path, F_OK) != 0;
    }
    if (missing) {
        fprintf(stderr,
                "roughgas paper: shard %ld/%ld complete; %d of the %d runs are "
                "still to come from the other shards: once they are done, "
                "any shard's command (or the same without --shard) draws the "
                "figures and the report\n",
                shard_k, shard_m, missing, npoint);
        return 0;
    }
    /* shards that complete the grid at the same moment: one collects and
     * draws */
    char lpath[4300];
    long holder;
    snprintf(lpath, sizeof lpath, "%s/.draw.lock", out);
    int lfd = cli_lock_file(lpath, &holder);
    if (lfd < 0 && holder > 0) {
        fprintf(stderr, "roughgas paper: another roughgas paper (pid %ld) is "
                        "drawing the figures and the report of %s\n",
                holder, out);
        return 0;
    }
    if (lfd < 0) {
        cli_error("paper: cannot lock %s: %s", lpath, strerror(errno));
        return 1;
    }
    char *cl[] = {runs, "--out", table_out, NULL};
    if (cli_collect(3, cl) != 0) {
        close(lfd);
        return 1;
    }
    if (!quiet) {
        char w[32];
        cli_format_hms(cli_wall_seconds() - t0, w, sizeof w);
        fprintf(stderr, "roughgas paper: runs complete (%s of wall time in "
                        "this session); table %s\n",
                w, table_out);
    }

    int figs = draw_figures(out, &c, plots, quiet);
    int rep_rc = paper_report(out, &c, err, sizeof err);
    close(lfd);
    if (rep_rc != 0) {
        cli_error("paper: %s", err);
        return 1;
    }
    if (!quiet)
        fprintf(stderr, "roughgas paper: report %s/report.md (and .html)\n",
                out);
    return figs == 0 ? 0 : 1;
}
