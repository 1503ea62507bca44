/*
 * cmd_bench.c - `roughgas bench`: the speed of fixed cases.
 *
 * Each case runs in a child process of its own (so its peak memory is its
 * own), warms up untimed, then processes a fixed number of collisions while
 * the child's CPU time is measured. With --runs R every case runs R times and
 * the median of each figure is reported.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cellobs.h"
#include "cli.h"
#include "version.h"
#include "output.h"
#include "run.h"
#include "sim.h"

#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define HAVE_CALLGRIND 1
#endif
#endif
#ifndef HAVE_CALLGRIND
#define CALLGRIND_START_INSTRUMENTATION ((void)0)
#define CALLGRIND_STOP_INSTRUMENTATION ((void)0)
#endif

typedef struct {
    const char *key;   /* a to g */
    const char *title;
    rg_params p;
    double warmup_cpp; /* collisions per particle before timing */
    double measure_cpp; /* collisions per particle timed */
} bench_case;

typedef struct {
    double collisions_per_cpu_second;
    double events_per_cpu_second;
    double events_per_collision;
    double ns_per_collision;
    double peak_rss_bytes;
    double cpu_seconds;
    double bytes_per_particle; /* the engine's own heap */
    double simd;               /* the pair-test kernel (rgs_simd) */
    double nlist;              /* 1: neighbour lists (rgs_nlist) */
} bench_figures;

static const char *kernel_name(double simd)
{
    return simd >= 1.0 ? "sse2-pairs" : "one-by-one";
}

static const char *nlist_name(double nlist)
{
    return nlist >= 1.0 ? "neighbour lists" : "cells";
}

/* --nlist: rg_params.nlist for every case (2: leave each case's own) */
static int bench_nlist = 2;

static bench_case make_case(const char *key, const char *title, int N,
                            double phi, double e, double beta, double shear,
                            double warm, double measure)
{
    bench_case c;
    c.key = key;
    c.title = title;
    rgs_params_default(&c.p);
    c.p.N = N;
    c.p.phi = phi;
    c.p.e = e;
    c.p.beta = beta;
    c.p.shear = shear;
    /* start the sheared gas near its steady temperature (about 139 at
     * e 0.9, beta 0, phi 0.01) so that a short warm-up suffices */
    if (shear > 0.0 && phi < 0.05) c.p.T0 = 139.0;
    c.warmup_cpp = warm;
    c.measure_cpp = measure;
    return c;
}

/* Case e's species (rg_params.mix points here): a 1:2 binary mixture at
 * equal numbers, masses as d^3 (1 and 8), one contact law for every pair. */
static rg_mixture binary_mix;

static bench_case make_binary_case(void)
{
    bench_case c = make_case(
        "e", "binary 1:2 (m 1:8, equal numbers): N 8000, phi 0.3, e 0.9, "
             "beta 0, shear 1",
        8000, 0.3, 0.9, 0.0, 1.0, 50, 400);
    rgs_mixture_init(&binary_mix, 2, &c.p);
    binary_mix.sp[0].fraction = binary_mix.sp[1].fraction = 0.5;
    binary_mix.sp[1].diameter = 2.0;
    binary_mix.sp[1].mass = 8.0;
    c.p.mix = &binary_mix;
    return c;
}

/* Cases f and g: case b's and case c's gases of elastic smooth spheres
 * between flat elastic walls under gravity g, to set against b and c: f's
 * scale height T0 / g = 50 d is about two thirds of its column's height,
 * g's 20 d about its side; g, dense, runs on neighbour lists (`--nlist
 * off` times it on cells). */
static bench_case make_walled_case(const char *key, const char *title,
                                   double phi, double g, double warm,
                                   double measure)
{
    bench_case c = make_case(key, title, 8000, phi, 1.0, -1.0, 0.0, warm,
                             measure);
    c.p.walls = RG_WALLS_FLAT;
    c.p.gravity = g;
    return c;
}

/* Runs in the child: warm up, time, report. */
static int run_case(const bench_case *bc, bench_figures *fig, char *err,
                    size_t len)
{
    rg_sim *s = NULL;
    if (rgs_create(&bc->p, &s, err, len) != RG_OK) return -1;
    uint64_t warm = (uint64_t)(bc->warmup_cpp * bc->p.N / 2);
    uint64_t meas = (uint64_t)(bc->measure_cpp * bc->p.N / 2);
    uint64_t k = 0;
    while (rgs_collisions(s) < warm) {
        if (rgs_step(s, NULL) != RG_OK) break;
        if ((++k & 0xfffff) == 0) rgs_rebase(s);
    }
    rgs_rebase(s);
    uint64_t c0 = rgs_collisions(s), e0 = rgs_events(s);
    double t0 = cli_cpu_seconds();
    CALLGRIND_START_INSTRUMENTATION;
    while (rgs_collisions(s) - c0 < meas) {
        if (rgs_step(s, NULL) != RG_OK) break;
        if ((++k & 0xfffff) == 0) rgs_rebase(s);
    }
    CALLGRIND_STOP_INSTRUMENTATION;
    double cpu = cli_cpu_seconds() - t0;
    double nc = (double)(rgs_collisions(s) - c0),
           ne = (double)(rgs_events(s) - e0);
    char msg[256];
    if (rgs_check(s, msg, sizeof msg) != 0) {
        snprintf(err, len, "case %s: checker failed: %s", bc->key, msg);
        rgs_destroy(s);
        return -1;
    }
    fig->cpu_seconds = cpu;
    fig->collisions_per_cpu_second = nc / cpu;
    fig->events_per_cpu_second = ne / cpu;
    fig->events_per_collision = ne / nc;
    fig->ns_per_collision = 1e9 * cpu / nc;
    fig->bytes_per_particle = (double)rgs_bytes(s) / bc->p.N;
    fig->simd = rgs_simd(s);
    fig->nlist = rgs_nlist(s);
    rgs_destroy(s);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    fig->peak_rss_bytes = 1024.0 * (double)ru.ru_maxrss;
    return 0;
}

static int run_in_child(const bench_case *bc, bench_figures *fig)
{
    int fd[2];
    if (pipe(fd) != 0) return -1;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        close(fd[0]);
        char err[512] = "";
        bench_figures f;
        memset(&f, 0, sizeof f);
        int rc = run_case(bc, &f, err, sizeof err);
        if (rc != 0) fprintf(stderr, "roughgas: bench: %s\n", err);
        if (rc == 0 && write(fd[1], &f, sizeof f) != (ssize_t)sizeof f) rc = -1;
        close(fd[1]);
        _exit(rc == 0 ? 0 : 1);
    }
    close(fd[1]);
    ssize_t got = read(fd[0], fig, sizeof *fig);
    close(fd[0]);
    int status;
    waitpid(pid, &status, 0);
    if (got != (ssize_t)sizeof *fig || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0)
        return -1;
    return 0;
}

#ifdef HAVE_CALLGRIND
/* Wait for the callgrind child pid and read the instruction total of its
 * output file out (then removed); NaN when it failed. */
static double callgrind_total(pid_t pid, const char *out)
{
    int status;
    waitpid(pid, &status, 0);
    double ir = NAN;
    FILE *f = fopen(out, "r");
    if (f && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        char line[512];
        while (fgets(line, sizeof line, f)) {
            unsigned long long v;
            if (sscanf(line, "totals: %llu", &v) == 1 ||
                sscanf(line, "summary: %llu", &v) == 1)
                ir = (double)v;
        }
    }
    if (f) fclose(f);
    remove(out);
    return ir;
}
#endif

/* Instructions per collision of case bc, counted by callgrind on this very
 * program (run in-process, instrumentation only around the timed loop);
 * repeatable where times are not. Returns NAN when valgrind is missing. */
static double count_instructions(const bench_case *bc, double base_cpp,
                                 double scale, double cell)
{
#ifndef HAVE_CALLGRIND
    (void)bc;
    (void)base_cpp;
    (void)scale;
    (void)cell;
    return (double)NAN;
#else
    char self[4096], out[128], sc[64];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) return NAN;
    self[n] = '\0';
    snprintf(out, sizeof out, "/tmp/roughgas-callgrind.%d.%s", (int)getpid(),
             bc->key);
    snprintf(sc, sizeof sc, "%.6g", scale);
    char cgout[160];
    snprintf(cgout, sizeof cgout, "--callgrind-out-file=%s", out);
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) return NAN;
    if (pid == 0) {
        FILE *o1 = freopen("/dev/null", "w", stdout);
        FILE *o2 = freopen("/dev/null", "w", stderr);
        (void)o1;
        (void)o2;
        char cw[64];
        snprintf(cw, sizeof cw, "%.17g", cell >= 0.0 ? cell : 0.0);
        const char *nl = bc->p.nlist > 0 ? "on" : bc->p.nlist < 0 ? "off"
                                                                  : "auto";
        execlp("valgrind", "valgrind", "--tool=callgrind", "--instr-atstart=no",
               cgout, self, "bench", "--case", bc->key, "--scale", sc,
               "--inline", "--cell", cw, "--nlist", nl, (char *)NULL);
        _exit(127);
    }
    double ir = callgrind_total(pid, out);
    /* the child times exactly this many collisions (see run_case) */
    double coll = (double)(uint64_t)(base_cpp * scale * bc->p.N / 2);
    return ir / coll;
#endif
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *x, int n)
{
    qsort(x, (size_t)n, sizeof *x, cmp_double);
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

/* ---------------- --analysis: the cell-wise analysis' share ----------------
 *
 * The measured phase of a default `roughgas run` (rgs_params_default, the
 * run's cell-observer settings): one sample per collision per particle, the
 * engine's steps between samples against rgco_add on each sample and
 * rgco_result at the end. part: 0 times both; 1 and 2 (under callgrind,
 * --inline) count the engine's or the analysis' instructions alone. */
static int analysis_case(int samples, int part, double *t_engine,
                         double *t_analysis, char *err, size_t len)
{
    rg_params p;
    rgs_params_default(&p);
    p.T0 = 139.0; /* near the steady temperature, as case a */
    rg_sim *s = NULL;
    if (rgs_create(&p, &s, err, len) != RG_OK) return -1;
    int N = p.N, rc = -1;
    rgco_config cc;
    rgrun_cells_config(N, &cc);
    rgco *o = NULL;
    rg_vec3 *r = malloc((size_t)N * sizeof *r), *v = malloc((size_t)N * sizeof *v),
            *w = malloc((size_t)N * sizeof *w);
    if (!r || !v || !w ||
        rgco_create(&cc, N, (double[3]){rgs_L(s), rgs_L(s), rgs_L(s)},
                    p.shear, p.kappa, (size_t)samples, &o, err, len) != RG_OK)
        goto done;
    uint64_t per = (uint64_t)N / 2, next = (uint64_t)(30 * per);
    while (rgs_collisions(s) < next)
        if (rgs_step(s, NULL) != RG_OK) goto done;
    rgs_rebase(s);
    double te = 0.0, ta = 0.0;
    for (int k = 0; k < samples; k++) {
        next += per;
        double t0 = cli_cpu_seconds();
        if (part == 1) CALLGRIND_START_INSTRUMENTATION;
        while (rgs_collisions(s) < next)
            if (rgs_step(s, NULL) != RG_OK) goto done;
        rgs_rebase(s);
        if (part == 1) CALLGRIND_STOP_INSTRUMENTATION;
        double t1 = cli_cpu_seconds();
        rgs_state(s, r, v, w);
        double delta = rgs_shear_offset(s), t = rgs_time(s);
        double t2 = cli_cpu_seconds();
        if (part == 2) CALLGRIND_START_INSTRUMENTATION;
        rg_status st = rgco_add(o, r, v, w, delta, t, err, len);
        if (part == 2) CALLGRIND_STOP_INSTRUMENTATION;
        if (st != RG_OK) goto done;
        double t3 = cli_cpu_seconds();
        te += t1 - t0;
        ta += t3 - t2;
    }
    double t4 = cli_cpu_seconds();
    rgco_summary sum;
    if (part == 2) CALLGRIND_START_INSTRUMENTATION;
    rgco_result(o, &sum);
    if (part == 2) CALLGRIND_STOP_INSTRUMENTATION;
    ta += cli_cpu_seconds() - t4;
    *t_engine = te;
    *t_analysis = ta;
    rc = 0;
done:
    rgco_destroy(o);
    free(r);
    free(v);
    free(w);
    rgs_destroy(s);
    return rc;
}

static int analysis_in_child(int samples, double *te, double *ta)
{
    int fd[2];
    if (pipe(fd) != 0) return -1;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        close(fd[0]);
        char err[512] = "";
        double t[2] = {0, 0};
        int rc = analysis_case(samples, 0, &t[0], &t[1], err, sizeof err);
        if (rc != 0) fprintf(stderr, "roughgas: bench: %s\n", err);
        if (rc == 0 && write(fd[1], t, sizeof t) != (ssize_t)sizeof t) rc = -1;
        close(fd[1]);
        _exit(rc == 0 ? 0 : 1);
    }
    close(fd[1]);
    double t[2];
    ssize_t got = read(fd[0], t, sizeof t);
    close(fd[0]);
    int status;
    waitpid(pid, &status, 0);
    if (got != (ssize_t)sizeof t || !WIFEXITED(status) ||
        WEXITSTATUS(status) != 0)
        return -1;
    *te = t[0];
    *ta = t[1];
    return 0;
}

/* Instructions of one part (1 engine, 2 analysis) over samples, counted by
 * callgrind on this program; NAN without valgrind. */
static double analysis_instructions(int samples, int part)
{
#ifndef HAVE_CALLGRIND
    (void)samples;
    (void)part;
    return (double)NAN;
#else
    char self[4096], out[128], ns[32], pt[8], cgout[160];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) return NAN;
    self[n] = '\0';
    snprintf(out, sizeof out, "/tmp/roughgas-callgrind.%d.analysis%d",
             (int)getpid(), part);
    snprintf(cgout, sizeof cgout, "--callgrind-out-file=%s", out);
    snprintf(ns, sizeof ns, "%d", samples);
    snprintf(pt, sizeof pt, "%d", part);
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) return NAN;
    if (pid == 0) {
        FILE *o1 = freopen("/dev/null", "w", stdout);
        FILE *o2 = freopen("/dev/null", "w", stderr);
        (void)o1;
        (void)o2;
        execlp("valgrind", "valgrind", "--tool=callgrind", "--instr-atstart=no",
               cgout, self, "bench", "--analysis", "--samples", ns,
               "--count-part", pt, (char *)NULL);
        _exit(127);
    }
    double ir = callgrind_total(pid, out);
    return ir;
#endif
}

/* roughgas bench --analysis: CPU shares (median of runs) and, with
 * --instructions, instruction shares of a shorter run of the same kind. */
static int run_analysis(int json, int runs, int samples, int instructions)
{
    double share[99], te[99], ta[99];
    for (int k = 0; k < runs; k++) {
        if (analysis_in_child(samples, &te[k], &ta[k]) != 0) {
            cli_error("bench --analysis failed");
            return 1;
        }
        share[k] = ta[k] / (te[k] + ta[k]);
    }
    double sh = median(share, runs), me = median(te, runs), ma = median(ta, runs);
    double ie = NAN, ia = NAN;
    if (instructions) {
        /* a multiple of corr_every (10) samples keeps G_CC's proportion */
        int ns = samples / 5 < 10 ? 10 : samples / 5 / 10 * 10;
        ie = analysis_instructions(ns, 1);
        ia = analysis_instructions(ns, 2);
    }
    double ish = ia / (ia + ie);
    if (json) {
        printf(", \"analysis\": {\"samples\": %d, \"engine_cpu_seconds\": %.4g, "
               "\"analysis_cpu_seconds\": %.4g, \"cpu_share\": %.4g",
               samples, me, ma, sh);
        if (instructions) {
            printf(", \"instruction_share\": ");
            rgout_json_number(stdout, ish);
        }
        printf("}");
    } else {
        printf("analysis: default run's measured phase, %d samples (one per "
               "collision per particle), N 8000\n"
               "  CPU: engine %.3f s, cell-wise analysis %.3f s: share %.1f %% "
               "(median of %d)\n",
               samples, me, ma, 100.0 * sh, runs);
        if (instructions)
            printf("  instructions (callgrind, %d samples): engine %.4g, "
                   "analysis %.4g: share %.1f %%\n",
                   samples / 5 < 10 ? 10 : samples / 5 / 10 * 10, ie, ia,
                   100.0 * ish);
    }
    return 0;
}

/* --sizes: the N of the scaling rows (default 1e3 .. 1e6) */
#define MAX_SIZES 8
static int scaling_sizes[MAX_SIZES] = {1000, 10000, 100000, 1000000};
static int scaling_nsizes = 4;

/* "N[,N...]", each 1000..1e7: 0 and the list in scaling_sizes, else -1 */
static int parse_sizes(const char *arg)
{
    int n = 0;
    const char *q = arg;
    while (*q) {
        char *end = NULL;
        double v = strtod(q, &end);
        if (end == q || n == MAX_SIZES || !(v >= 1000 && v <= 1e7) ||
            v != floor(v) || (*end != ',' && *end != '\0'))
            return -1;
        scaling_sizes[n++] = (int)v;
        q = *end == ',' ? end + 1 : end;
        if (*end == ',' && *q == '\0') return -1;
    }
    if (n == 0) return -1;
    scaling_nsizes = n;
    return 0;
}

/* --warmup: the scaling rows' warm-up in collisions per particle (< 0:
 * each case's own) */
static double scaling_warmup = -1.0;

/* --scaling: cases a and c at the --sizes N (1e3 .. 1e6): cost per
 * collision against size. The timed collisions shrink per particle as N
 * grows (at least 2e5 and 2 N). only: "a" or "c" for that case's rows
 * alone, else both. */
static int run_scaling(int json, double scale, double cell, const char *only)
{
    /* rows of a and c; with --case a, b or c that case's rows alone (b,
     * the dilute elastic gas, only when asked: its peer is a cell code) */
    static const char *keys[] = {"a", "b", "c"};
    int failed = 0;
    if (json)
        printf(", \"scaling\": [");
    else
        printf("\nscaling (one run each)\n%-4s %9s %14s %9s %9s %11s %9s\n",
               "case", "N", "collisions/s", "ev/coll", "ns/coll", "peak MiB",
               "B/part");
    int asked = only && (strcmp(only, "a") == 0 || strcmp(only, "b") == 0 ||
                         strcmp(only, "c") == 0);
    int first = 1;
    for (int c = 0; c < 3; c++)
        for (int k = 0; k < scaling_nsizes; k++) {
            if (asked ? strcmp(only, keys[c]) != 0 : c == 1) continue;
            int N = scaling_sizes[k];
            double coll = fmax(2e5, 2.0 * N) * scale;
            /* case a warms up 20 collisions per particle, at most 1e7
             * collisions (the same up to N 1e6; 2 per particle at 1e7) */
            bench_case bc =
                c == 0   ? make_case("a", "paper", N, 0.01, 0.9, 0.0, 1.0,
                                     fmin(20.0, 2e7 / N), 2.0 * coll / N)
                : c == 1 ? make_case("b", "dilute", N, 0.01, 1.0, -1.0, 0.0, 5,
                                     2.0 * coll / N)
                         : make_case("c", "dense", N, 0.45, 1.0, -1.0, 0.0, 5,
                                     2.0 * coll / N);
            if (bench_nlist != 2) bc.p.nlist = bench_nlist;
            if (cell >= 0.0) bc.p.cell = cell;
            if (scaling_warmup >= 0.0) bc.warmup_cpp = scaling_warmup;
            bench_figures f;
            if (run_in_child(&bc, &f) != 0) {
                cli_error("bench scaling: case %s at N = %d failed", keys[c], N);
                failed = 1;
                continue;
            }
            if (json)
                printf("%s{\"case\": \"%s\", \"N\": %d, "
                       "\"collisions_per_cpu_second\": %.6g, "
                       "\"events_per_collision\": %.4g, "
                       "\"ns_per_collision\": %.4g, \"peak_rss_bytes\": %.0f, "
                       "\"engine_bytes_per_particle\": %.1f, "
                       "\"neighbour_lists\": %s}",
                       first ? "" : ", ", keys[c], N,
                       f.collisions_per_cpu_second, f.events_per_collision,
                       f.ns_per_collision, f.peak_rss_bytes,
                       f.bytes_per_particle, f.nlist >= 1.0 ? "true" : "false");
            else
                printf("%-4s %9d %14.0f %9.2f %9.1f %11.1f %9.0f   %s\n",
                       keys[c], N, f.collisions_per_cpu_second,
                       f.events_per_collision, f.ns_per_collision,
                       f.peak_rss_bytes / 1048576.0, f.bytes_per_particle,
                       nlist_name(f.nlist));
            fflush(stdout);
            first = 0;
        }
    if (json) printf("]");
    return failed;
}

/* ---------------- --memory: the machine's memory ----------------
 *
 * What bounds the engine at large N (docs/bench.md): the time of a load
 * that waits on the one before it (a walk along a random cycle through the
 * working set, one 64-byte line a step) and of loads at random addresses
 * that do not (the memory system serves many at once), for working sets in
 * the caches and beyond them. */

static uint64_t mem_rand(uint64_t *x)
{
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    return *x;
}

static volatile uint64_t mem_sink;

/* ns per dependent and per independent load over a working set of bytes;
 * 0, or -1 out of memory */
static int mem_probe(size_t bytes, double *dep, double *indep)
{
    size_t n = bytes / 64, *perm = malloc(n * sizeof *perm);
    uint64_t *line = malloc(n * 64); /* 8 words a line, the first used */
    if (!perm || !line) {
        free(perm);
        free(line);
        return -1;
    }
    uint64_t x = 0x9e3779b97f4a7c15u;
    for (size_t i = 0; i < n; i++) perm[i] = i;
    for (size_t i = n - 1; i > 0; i--) { /* Sattolo: one cycle through all */
        size_t j = (size_t)(mem_rand(&x) % i), t = perm[i];
        perm[i] = perm[j];
        perm[j] = t;
    }
    for (size_t i = 0; i < n; i++) line[8 * i] = perm[i];
    free(perm);
    const long steps = 4000000;
    uint64_t k = 0;
    for (long s = 0; s < steps / 4; s++) k = line[8 * k]; /* warm */
    double t0 = cli_cpu_seconds();
    for (long s = 0; s < steps; s++) k = line[8 * k];
    double t1 = cli_cpu_seconds();
    uint64_t sum = k;
    for (long s = 0; s < steps; s++) sum += line[8 * (mem_rand(&x) % n)];
    double t2 = cli_cpu_seconds();
    /* the loop's own cost (the random numbers) without the loads */
    for (long s = 0; s < steps; s++) sum += mem_rand(&x) % n;
    double t3 = cli_cpu_seconds();
    free(line);
    *dep = 1e9 * (t1 - t0) / (double)steps;
    *indep = 1e9 * ((t2 - t1) - (t3 - t2)) / (double)steps;
    if (*indep < 0.0) *indep = 0.0;
    mem_sink = sum; /* the loads are used: not optimised away */
    return 0;
}

static int run_memory(int json)
{
    static const int mib[] = {2, 32, 256};
    if (json) printf("{\"version\": \"%s\", \"memory\": [", RG_VERSION);
    else
        printf("roughgas %s bench --memory: ns per load, CPU time\n"
               "%10s %12s %14s\n",
               RG_VERSION, "set MiB", "dependent", "independent");
    for (int k = 0; k < 3; k++) {
        double dep, indep;
        if (mem_probe((size_t)mib[k] << 20, &dep, &indep) < 0) {
            if (json) printf("]}\n");
            cli_error("bench --memory: out of memory for %d MiB", mib[k]);
            return 1;
        }
        if (json)
            printf("%s{\"mib\": %d, \"dependent_ns\": %.4g, "
                   "\"independent_ns\": %.4g}",
                   k ? ", " : "", mib[k], dep, indep);
        else
            printf("%10d %12.1f %14.1f\n", mib[k], dep, indep);
        fflush(stdout);
    }
    if (json) printf("]}\n");
    return 0;
}

static void bench_help(FILE *f)
{
    fprintf(f,
            "usage: roughgas bench [--case a|b|c|d|e|f|g] [--analysis] [--memory] "
            "[--runs R] "
            "[--scale S] "
            "[--nlist auto|on|off] [--scaling [--sizes N,...] [--warmup W]] "
            "[--json]\n\n"
            "Times fixed cases (each in its own process, after an untimed "
            "warm-up) and\nprints collisions and events per CPU second, "
            "events per collision, ns per\ncollision, peak memory and the "
            "pair-test kernel (one-by-one, or sse2-pairs\nin dense gases):\n"
            "  a  the paper's system: N 8000, phi 0.01, e 0.9, beta 0, shear 1\n"
            "  b  elastic smooth spheres, N 8000, phi 0.01, no shear\n"
            "  c  elastic smooth spheres, N 8000, phi 0.45, no shear\n"
            "  d  sheared dense: N 8000, phi 0.3, e 0.9, beta 0, shear 1\n"
            "  e  the same as a binary mixture: diameters 1:2, masses 1:8,\n"
            "     equal numbers, N 8000, phi 0.3 (total)\n"
            "  f  case b between flat elastic walls under gravity 0.02\n"
            "  g  case c between flat elastic walls under gravity 0.05 (on\n"
            "     neighbour lists; --nlist off times it on cells)\n"
            "options:\n"
            "  --case K   run case K alone (default: a to g)\n"
            "  --runs R   runs per case, the median is reported, 1..99 "
            "(default 1)\n"
            "  --scale S  multiply the timed collisions by S, 0.01..100 "
            "(default 1)\n"
            "  --cell W   minimum cell width in d for every case, 1..100; 0 "
            "automatic\n             (default: automatic, as in roughgas "
            "run)\n"
            "  --nlist M  pair candidates from neighbour lists: auto (the "
            "engine's\n"
            "             choice: without shear from phi %g on), on (wherever "
            "there is\n"
            "             no shear) or off (cells only) (default auto)\n"
            "  --json     one JSON object, cases under their keys\n"
            "  --scaling  also cases a and c at N = 1e3, 1e4, 1e5, 1e6 "
            "(a few minutes;\n"
            "             with --case a, b or c, that case's rows alone)\n"
            "  --sizes N[,N...]  the N of the --scaling rows, each 1000..1e7\n"
            "             (default 1000,10000,100000,1000000; timed collisions\n"
            "             max(2e5, 2 N) times --scale)\n"
            "  --warmup W the --scaling rows' warm-up, collisions per particle, "
            "0..100\n"
            "             (default: a 20, at most 1e7 collisions; b and c 5)\n"
            "  --analysis the share of the cell-wise analysis (rgco_add per "
            "sample,\n"
            "             rgco_result at the end) in the measured phase of a "
            "default run,\n"
            "             CPU time against the engine's (with --instructions "
            "also\n"
            "             callgrind's instruction counts of each part)\n"
            "  --samples S  samples of --analysis (default 100, one per "
            "collision per\n"
            "             particle)\n"
            "  --instructions  also count instructions per collision with "
            "callgrind\n"
            "             (valgrind; repeatable on a noisy machine; slow)\n"
            "  --memory   the machine's memory instead: ns per load that waits "
            "on the one\n"
            "             before it and per load at a random address that does "
            "not,\n"
            "             over 2, 32 and 256 MiB (what bounds large N)\n",
            RG_NLIST_PHI);
}

/* The command's options (--nlist, --sizes and --warmup go to bench_nlist,
 * scaling_sizes and scaling_warmup). */
typedef struct {
    const char *only;  /* --case K, or NULL: every case */
    int json, instructions, scaling, analysis, memory;
    int inline_run;    /* --inline: no child process (the callgrind count) */
    long long runs, samples;
    long long count_part; /* --count-part: the part counted (callgrind child) */
    double scale;      /* --scale */
    double cell;       /* --cell, < 0: each case's own */
} bench_opts;

/* A value of argv[*a + 1] as a long in lo..hi, *a moved to it; else -1
 * after printing that option needs one. */
static int take_long(int argc, char **argv, int *a, long long lo,
                     long long hi, long long *x)
{
    if (*a + 1 >= argc || cli_parse_long(argv[*a + 1], x) != 0 || *x < lo ||
        *x > hi) {
        cli_error("option '%s' needs an integer in %lld..%lld", argv[*a], lo,
                  hi);
        return -1;
    }
    ++*a;
    return 0;
}

/* Option argv[*a] (and its value, *a moved past it) into o: -1 to go on,
 * else the exit status (0 after --help). */
static int bench_option(int argc, char **argv, int *a, bench_opts *o)
{
    const char *s = argv[*a];
    if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
        bench_help(stdout);
        return 0;
    } else if (strcmp(s, "--json") == 0) {
        o->json = 1;
    } else if (strcmp(s, "--scaling") == 0) {
        o->scaling = 1;
    } else if (strcmp(s, "--sizes") == 0) {
        if (*a + 1 >= argc || parse_sizes(argv[*a + 1]) != 0) {
            cli_error("option '--sizes' needs a list N[,N...] of up to %d "
                      "sizes, each a whole number in 1000..1e7",
                      MAX_SIZES);
            return 2;
        }
        ++*a;
    } else if (strcmp(s, "--inline") == 0) {
        o->inline_run = 1;
    } else if (strcmp(s, "--instructions") == 0) {
        o->instructions = 1;
    } else if (strcmp(s, "--analysis") == 0) {
        o->analysis = 1;
    } else if (strcmp(s, "--memory") == 0) {
        o->memory = 1;
    } else if (strcmp(s, "--warmup") == 0) {
        double w;
        if (*a + 1 >= argc || cli_parse_double(argv[*a + 1], &w) != 0 ||
            !(w >= 0.0 && w <= 100.0)) {
            cli_error("option '--warmup' needs collisions per particle in "
                      "0..100");
            return 2;
        }
        scaling_warmup = w;
        ++*a;
    } else if (strcmp(s, "--samples") == 0) {
        if (take_long(argc, argv, a, 1, 100000, &o->samples) != 0) return 2;
    } else if (strcmp(s, "--count-part") == 0) {
        /* internal: in the callgrind child, count one part (1, 2) */
        if (*a + 1 >= argc || cli_parse_long(argv[*a + 1], &o->count_part) != 0 ||
            o->count_part < 1 || o->count_part > 2) {
            cli_error("option '--count-part' needs 1 or 2");
            return 2;
        }
        ++*a;
    } else if (strcmp(s, "--nlist") == 0) {
        const char *m = *a + 1 < argc ? argv[*a + 1] : "";
        if (strcmp(m, "auto") == 0) bench_nlist = 0;
        else if (strcmp(m, "on") == 0) bench_nlist = 1;
        else if (strcmp(m, "off") == 0) bench_nlist = -1;
        else {
            cli_error("option '--nlist' needs auto, on or off");
            return 2;
        }
        ++*a;
    } else if (strcmp(s, "--case") == 0) {
        if (*a + 1 >= argc) {
            cli_error("option '--case' needs a value (a, b, c, d, e, f or g)");
            return 2;
        }
        o->only = argv[++*a];
    } else if (strcmp(s, "--runs") == 0) {
        if (take_long(argc, argv, a, 1, 99, &o->runs) != 0) return 2;
    } else if (strcmp(s, "--cell") == 0) {
        if (*a + 1 >= argc || cli_parse_double(argv[*a + 1], &o->cell) != 0 ||
            !(o->cell == 0.0 || (o->cell >= 1.0 && o->cell <= 100.0))) {
            cli_error("option '--cell' needs 0 (automatic) or a width "
                      "in 1..100");
            return 2;
        }
        ++*a;
    } else if (strcmp(s, "--scale") == 0) {
        if (*a + 1 >= argc || cli_parse_double(argv[*a + 1], &o->scale) != 0 ||
            o->scale < 0.01 || o->scale > 100) {
            cli_error("option '--scale' needs a number in 0.01..100");
            return 2;
        }
        ++*a;
    } else {
        cli_error("unknown bench option '%s' (see roughgas bench --help)", s);
        return 2;
    }
    return -1;
}

/* One row of the table (or one member of the JSON object): case bc's
 * median figures m and, with --instructions, ipc instructions per
 * collision. */
static void print_case(const bench_opts *o, const bench_case *bc,
                       const bench_figures *m, double ipc)
{
    if (o->json) {
        printf(", \"%s\": {\"title\": \"%s\", \"collisions_per_cpu_second\": "
               "%.6g, \"events_per_cpu_second\": %.6g, "
               "\"events_per_collision\": %.4g, \"ns_per_collision\": %.4g, "
               "\"peak_rss_bytes\": %.0f, \"engine_bytes_per_particle\": "
               "%.1f, \"pair_kernel\": \"%s\", \"neighbour_lists\": %s",
               bc->key, bc->title, m->collisions_per_cpu_second,
               m->events_per_cpu_second, m->events_per_collision,
               m->ns_per_collision, m->peak_rss_bytes, m->bytes_per_particle,
               kernel_name(m->simd), m->nlist ? "true" : "false");
        if (o->instructions) {
            printf(", \"instructions_per_collision\": ");
            rgout_json_number(stdout, ipc);
        }
        printf("}");
    } else {
        printf("%-4s %14.0f %14.0f %9.2f %9.1f %11.1f %9.0f", bc->key,
               m->collisions_per_cpu_second, m->events_per_cpu_second,
               m->events_per_collision, m->ns_per_collision,
               m->peak_rss_bytes / 1048576.0, m->bytes_per_particle);
        if (o->instructions) printf(" %10.0f", ipc);
        printf("   %s (pair tests %s, %s)\n", bc->title,
               kernel_name(m->simd), nlist_name(m->nlist));
    }
    fflush(stdout);
}

/* Case bc --runs times (in a child each, or inline), its medians printed;
 * 0, or 1 after printing that it failed. */
static int bench_one(const bench_opts *o, bench_case *bc)
{
    bc->measure_cpp *= o->scale;
    if (o->cell >= 0.0) bc->p.cell = o->cell;
    if (bench_nlist != 2) bc->p.nlist = bench_nlist;
    double cps[99], eps[99], epc[99], nspc[99], rss[99], bpp[99];
    double simd = 0.0, nlist = 0.0;
    for (int r = 0; r < o->runs; r++) {
        bench_figures f;
        char err[512] = "";
        if (o->inline_run ? run_case(bc, &f, err, sizeof err)
                          : run_in_child(bc, &f)) {
            if (err[0]) cli_error("bench: %s", err);
            cli_error("bench case %s failed", bc->key);
            return 1;
        }
        cps[r] = f.collisions_per_cpu_second;
        eps[r] = f.events_per_cpu_second;
        epc[r] = f.events_per_collision;
        nspc[r] = f.ns_per_collision;
        rss[r] = f.peak_rss_bytes;
        bpp[r] = f.bytes_per_particle;
        simd = f.simd;
        nlist = f.nlist;
    }
    int n = (int)o->runs;
    bench_figures m = {median(cps, n), median(eps, n), median(epc, n),
                       median(nspc, n), median(rss, n), 0, median(bpp, n),
                       simd, nlist};
    double ipc = o->instructions
                     ? count_instructions(bc, bc->measure_cpp / o->scale,
                                          /* --scale's least */
                                          fmax(0.04 * o->scale, 0.01), o->cell)
                     : (double)NAN;
    print_case(o, bc, &m, ipc);
    return 0;
}

/* --analysis: its callgrind child (--count-part), or the shares */
static int bench_analysis(const bench_opts *o)
{
    if (o->count_part) {
        char err[512] = "";
        double te, ta;
        if (analysis_case((int)o->samples, (int)o->count_part, &te, &ta, err,
                          sizeof err) != 0) {
            cli_error("bench: %s", err);
            return 1;
        }
        return 0;
    }
    if (o->json)
        printf("{\"version\": \"%s\", \"runs\": %lld", RG_VERSION, o->runs);
    int rc = run_analysis(o->json, (int)o->runs, (int)o->samples,
                          o->instructions);
    if (o->json) printf("}\n");
    return rc;
}

int cmd_bench(int argc, char **argv)
{
    bench_opts o = {NULL, 0, 0, 0, 0, 0, 0, 1, 100, 0, 1.0, -1.0};
    for (int a = 0; a < argc; a++) {
        int rc = bench_option(argc, argv, &a, &o);
        if (rc >= 0) return rc;
    }
    if (o.memory) return run_memory(o.json);
    if (o.analysis) return bench_analysis(&o);
    bench_case cases[] = {
        make_case("a", "paper: N 8000, phi 0.01, e 0.9, beta 0, shear 1", 8000,
                  0.01, 0.9, 0.0, 1.0, 30, 250),
        make_case("b", "elastic smooth, N 8000, phi 0.01, no shear", 8000, 0.01,
                  1.0, -1.0, 0.0, 5, 400),
        make_case("c", "elastic smooth, N 8000, phi 0.45, no shear", 8000, 0.45,
                  1.0, -1.0, 0.0, 20, 800),
        make_case("d", "sheared dense: N 8000, phi 0.3, e 0.9, beta 0, shear 1",
                  8000, 0.3, 0.9, 0.0, 1.0, 50, 400),
        make_binary_case(),
        make_walled_case(
            "f", "walled column: case b between flat elastic walls, gravity 0.02",
            0.01, 0.02, 5, 400),
        make_walled_case(
            "g", "dense column: case c between flat elastic walls, gravity 0.05",
            0.45, 0.05, 20, 800),
    };
    int ncase = (int)(sizeof cases / sizeof cases[0]);
    if (o.only) {
        int found = 0;
        for (int k = 0; k < ncase; k++)
            if (strcmp(cases[k].key, o.only) == 0) found = 1;
        if (!found) {
            cli_error("unknown bench case '%s' (a, b, c, d, e, f or g)", o.only);
            return 2;
        }
    }
    if (o.json)
        printf("{\"version\": \"%s\", \"runs\": %lld", RG_VERSION, o.runs);
    else
        printf("roughgas %s bench, median of %lld run(s) per case, CPU time\n"
               "%-4s %14s %14s %9s %9s %11s %9s%s\n",
               RG_VERSION, o.runs, "case", "collisions/s", "events/s",
               "ev/coll", "ns/coll", "peak MiB", "B/part",
               o.instructions ? "  instr/coll" : "");
    int failed = 0;
    for (int k = 0; k < ncase; k++)
        if (!o.only || strcmp(cases[k].key, o.only) == 0)
            failed |= bench_one(&o, &cases[k]);
    if (o.scaling) failed |= run_scaling(o.json, o.scale, o.cell, o.only);
    if (o.json) printf("}\n");
    return failed ? 1 : 0;
}
