/*
 * test_golden.c - golden event streams: the engine's "same bits" claims,
 * checked by the suite itself.
 *
 * tests/golden/events.tsv lists six small systems (dilute and dense,
 * sheared and not, with and without the TC model) and, for each, 64-bit
 * FNV-1a hashes of its event stream: every event's kind, time, particles and
 * (collisions) image, contact vector, impulse, n.g and energy change, bit for
 * bit, taken after each quarter of the events; the last hash also covers
 * the final positions, velocities, spins, clock and shear offset. Each
 * system is run with both pair-test kernels (rgs_set_simd 0 and 1), which
 * must give the same bits. The hashes were computed by the engine of commit
 * dd020e8 (the reference); a change of the stream on purpose means a new
 * table:
 *   build/test_golden --print > tests/golden/events.tsv
 * (and saying so in the commit). tests/golden/runs.tsv does the same for
 * two driver runs (rgrun: samples and results; --print-runs; run_cooling's
 * line from the engine whose rescale takes out the centre-of-mass velocity). A failure names the system, the kernel and
 * the quarter of the stream in which it parted from the table.
 *
 * tests/golden/events_mix.tsv adds the engine's other collision rules:
 * Walton friction (a finite mu), a binary mixture (two species of their own
 * diameter, mass and kappa, each pair of species its own e, beta and mu)
 * and a polydisperse gas (log-normal diameters, a finite mu). Its lines
 * also give mu and the species table by name (mixture_table below); the
 * hashes also cover each collision's dE_n, dE_t and slid, and the final
 * hash each particle's species, diameter and mass. Those hashes were
 * computed by the engine of commit 61c4330 (the reference):
 *   build/test_golden --print-mix > tests/golden/events_mix.tsv
 */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "run.h"
#include "sim.h"

#define NQ 4 /* hashes per stream: after each quarter */

typedef struct {
    char name[64];
    rg_params p;
    long events;
    uint64_t h[NQ];
    int ext;          /* a line of events_mix.tsv: the wider hash */
    char mixname[32]; /* its species table (mixture_table), or "none" */
    rg_mixture mix;   /* p.mix points here when there is one */
} golden;

/* FNV-1a over the bytes of 64-bit words, least significant first, so the
 * table is the same on any byte order. */
static void fnv_u64(uint64_t *h, uint64_t x)
{
    for (int k = 0; k < 8; k++) {
        *h ^= (x >> (8 * k)) & 0xffu;
        *h *= 0x100000001b3ULL;
    }
}

static void fnv_f64(uint64_t *h, double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    fnv_u64(h, u);
}

static void fnv_vec(uint64_t *h, rg_vec3 v)
{
    fnv_f64(h, v.x);
    fnv_f64(h, v.y);
    fnv_f64(h, v.z);
}

/* Runs g's system with the given kernel; fills h[NQ]. Returns the kernel in
 * use, or -1 when the system could not be made or stopped early. */
static int stream_hash(const golden *g, int kernel, uint64_t h[NQ])
{
    char err[256] = "";
    rg_sim *s = NULL;
    rg_status st = rgs_create(&g->p, &s, err, sizeof err);
    CHECK(st == RG_OK, "%s: rgs_create: %s", g->name, err);
    if (st != RG_OK) return -1;
    int used = rgs_set_simd(s, kernel);
    uint64_t x = 0xcbf29ce484222325ULL;
    int ok = 1, qdone = 0;
    for (long k = 0; k < g->events && ok; k++) {
        rg_event ev;
        if (rgs_step(s, &ev) != RG_OK) {
            CHECK(0, "%s: stopped at event %ld: %s", g->name, k, rgs_error(s));
            ok = 0;
            break;
        }
        fnv_u64(&x, (uint64_t)ev.kind);
        fnv_f64(&x, ev.t);
        fnv_u64(&x, (uint64_t)(int64_t)ev.i);
        fnv_u64(&x, (uint64_t)(int64_t)ev.j);
        if (ev.kind == RG_EV_COLLISION) {
            fnv_u64(&x, (uint64_t)(int64_t)ev.image);
            fnv_vec(&x, ev.rij);
            fnv_vec(&x, ev.impulse);
            fnv_f64(&x, ev.gn);
            fnv_f64(&x, ev.dE);
            if (g->ext) {
                fnv_f64(&x, ev.dE_n);
                fnv_f64(&x, ev.dE_t);
                fnv_u64(&x, (uint64_t)(int64_t)ev.slid);
            }
        }
        if (qdone < NQ - 1 && (k + 1) * NQ >= (qdone + 1) * g->events)
            h[qdone++] = x; /* a quarter of the stream done */
    }
    if (ok) {
        int N = g->p.N;
        rg_vec3 *r = malloc((size_t)N * sizeof *r);
        rg_vec3 *v = malloc((size_t)N * sizeof *v);
        rg_vec3 *w = malloc((size_t)N * sizeof *w);
        if (r && v && w) {
            rgs_state(s, r, v, w);
            for (int i = 0; i < N; i++) {
                fnv_vec(&x, r[i]);
                fnv_vec(&x, v[i]);
                fnv_vec(&x, w[i]);
            }
        }
        free(r);
        free(v);
        free(w);
        if (g->ext)
            for (int i = 0; i < N; i++) {
                fnv_u64(&x, (uint64_t)(int64_t)rgs_species(s, i));
                fnv_f64(&x, rgs_diameter(s, i));
                fnv_f64(&x, rgs_mass(s, i));
            }
        fnv_f64(&x, rgs_time(s));
        fnv_f64(&x, rgs_shear_offset(s));
        fnv_u64(&x, rgs_collisions(s));
        h[NQ - 1] = x;
    }
    rgs_destroy(s);
    return ok ? used : -1;
}

/* ------------------------------------------------------------------ */
/* The table                                                           */

/* A golden table: $env when set, else tests/golden/name beside this source
 * file (its path from the top, as the compiler saw it). */
static const char *golden_path(const char *env_name, const char *name,
                               char *path, size_t len)
{
    const char *env = getenv(env_name);
    if (env && *env) return env;
    const char *f = __FILE__, *slash = strrchr(f, '/');
    int dir = slash ? (int)(slash - f + 1) : 0;
    snprintf(path, len, "%.*sgolden/%s", dir, f, name);
    return path;
}

static const char *table_path(void)
{
    static char path[4096];
    return golden_path("RG_GOLDEN_EVENTS", "events.tsv", path, sizeof path);
}

#define MAXG 16
static golden table[MAXG];
static int ntable = -1; /* -1: not read yet */

static int read_table(void)
{
    if (ntable >= 0) return ntable;
    ntable = 0;
    const char *path = table_path();
    FILE *f = fopen(path, "r");
    CHECK(f != NULL, "cannot open %s (run from the top of the tree, or set "
          "RG_GOLDEN_EVENTS)", path);
    if (!f) return 0;
    char line[1024];
    int lineno = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (line[0] == '#' || line[0] == '\n') continue;
        golden g;
        memset(&g, 0, sizeof g);
        rgs_params_default(&g.p);
        unsigned long long seed;
        char hs[NQ][24];
        int got = sscanf(line,
                         "%63s %d %lf %lf %lf %lf %lf %lf %llu %ld %23s %23s "
                         "%23s %23s",
                         g.name, &g.p.N, &g.p.phi, &g.p.e, &g.p.beta,
                         &g.p.kappa, &g.p.shear, &g.p.tc, &seed, &g.events,
                         hs[0], hs[1], hs[2], hs[3]);
        CHECK(got == 10 + NQ, "%s:%d: %d fields, want %d", path, lineno, got,
              10 + NQ);
        if (got != 10 + NQ || ntable == MAXG) continue;
        g.p.seed = seed;
        for (int q = 0; q < NQ; q++) g.h[q] = strtoull(hs[q], NULL, 16);
        table[ntable++] = g;
    }
    fclose(f);
    return ntable;
}

/* events_mix.tsv: name N phi e beta kappa shear tc mu mix seed events and
 * the hashes; mix names a species table built here. */
static const char *mix_path(void)
{
    static char path[4096];
    return golden_path("RG_GOLDEN_EVENTS_MIX", "events_mix.tsv", path,
                       sizeof path);
}

/* The species table called name for p (p's e, beta, mu, kappa as the
 * default law), into m: 0, or -1 for an unknown name.
 *   none       one species, p.mix NULL
 *   binary     70 % spheres of d 1, m 1; 30 % of d 1.5, m 1.5^3, kappa
 *              0.5; the unlike pair e 0.8, beta 0.2, mu 0.3, the large
 *              pair e 0.85, beta 0.5 at constant beta
 *   lognormal  one species of log-normal diameters, relative width 0.2,
 *              masses d^3 */
static int mixture_table(const char *name, const rg_params *p, rg_mixture *m)
{
    if (strcmp(name, "none") == 0) return 0;
    if (strcmp(name, "binary") == 0) {
        rgs_mixture_init(m, 2, p);
        m->sp[0].fraction = 0.7;
        m->sp[1].fraction = 0.3;
        m->sp[1].diameter = 1.5;
        m->sp[1].mass = 1.5 * 1.5 * 1.5;
        m->sp[1].kappa = 0.5;
        rg_contact ab = {0.8, 0.2, 0.3}, bb = {0.85, 0.5, HUGE_VAL};
        m->pair[0][1] = m->pair[1][0] = ab;
        m->pair[1][1] = bb;
        return 0;
    }
    if (strcmp(name, "lognormal") == 0) {
        rgs_mixture_init(m, 1, p);
        m->sp[0].dist = RG_DIST_LOGNORMAL;
        m->sp[0].width = 0.2;
        return 0;
    }
    return -1;
}

static golden mtable[MAXG];
static int nmtable = -1;

static int read_mix_table(void)
{
    if (nmtable >= 0) return nmtable;
    nmtable = 0;
    const char *path = mix_path();
    FILE *f = fopen(path, "r");
    CHECK(f != NULL, "cannot open %s (run from the top of the tree, or set "
          "RG_GOLDEN_EVENTS_MIX)", path);
    if (!f) return 0;
    char line[1024];
    int lineno = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (line[0] == '#' || line[0] == '\n') continue;
        golden *g = &mtable[nmtable];
        if (nmtable == MAXG) break;
        memset(g, 0, sizeof *g);
        rgs_params_default(&g->p);
        unsigned long long seed;
        char hs[NQ][24];
        int got = sscanf(line,
                         "%63s %d %lf %lf %lf %lf %lf %lf %lf %31s %llu %ld "
                         "%23s %23s %23s %23s",
                         g->name, &g->p.N, &g->p.phi, &g->p.e, &g->p.beta,
                         &g->p.kappa, &g->p.shear, &g->p.tc, &g->p.mu,
                         g->mixname, &seed, &g->events, hs[0], hs[1], hs[2],
                         hs[3]);
        CHECK(got == 12 + NQ, "%s:%d: %d fields, want %d", path, lineno, got,
              12 + NQ);
        if (got != 12 + NQ) continue;
        g->p.seed = seed;
        g->ext = 1;
        CHECK(mixture_table(g->mixname, &g->p, &g->mix) == 0,
              "%s:%d: no species table %s", path, lineno, g->mixname);
        g->p.mix = strcmp(g->mixname, "none") == 0 ? NULL : &g->mix;
        for (int q = 0; q < NQ; q++) g->h[q] = strtoull(hs[q], NULL, 16);
        nmtable++;
    }
    fclose(f);
    return nmtable;
}

static const golden *find(const char *name)
{
    read_table();
    read_mix_table();
    for (int k = 0; k < ntable; k++)
        if (strcmp(table[k].name, name) == 0) return &table[k];
    for (int k = 0; k < nmtable; k++)
        if (strcmp(mtable[k].name, name) == 0) return &mtable[k];
    CHECK(0, "system %s is not in %s nor %s", name, table_path(), mix_path());
    return NULL;
}

/* x in the fewest digits that read back as the same double */
static void print_num(FILE *out, double x)
{
    char b[40];
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(b, sizeof b, "%.*g", prec, x);
        if (strtod(b, NULL) == x) break;
    }
    fprintf(out, "\t%s", b);
}

static void print_line(FILE *out, const golden *g, const uint64_t h[NQ])
{
    fprintf(out, "%s\t%d", g->name, g->p.N);
    print_num(out, g->p.phi);
    print_num(out, g->p.e);
    print_num(out, g->p.beta);
    print_num(out, g->p.kappa);
    print_num(out, g->p.shear);
    print_num(out, g->p.tc);
    if (g->ext) {
        print_num(out, g->p.mu);
        fprintf(out, "\t%s", g->mixname);
    }
    fprintf(out, "\t%" PRIu64 "\t%ld", g->p.seed, g->events);
    for (int q = 0; q < NQ; q++) fprintf(out, "\t%016" PRIx64, h[q]);
    fputc('\n', out);
}

/* One system, both kernels, against the table. */
static void check_system(const char *name)
{
    const golden *g = find(name);
    if (!g) return;
    int simd_missing = 0;
    for (int kernel = 0; kernel <= 1; kernel++) {
        uint64_t h[NQ] = {0, 0, 0, 0};
        int used = stream_hash(g, kernel, h);
        if (used < 0) return;
        if (used != kernel) {
            simd_missing = 1; /* this build has only the one-by-one kernel */
            continue;
        }
        int q = 0;
        while (q < NQ && h[q] == g->h[q]) q++;
        if (q < NQ) {
            CHECK(0,
                  "%s, kernel %d: the event stream parted from %s in quarter "
                  "%d (events %ld to %ld)%s; table %016" PRIx64 ", now %016"
                  PRIx64,
                  name, kernel, table_path(), q + 1, q * g->events / NQ,
                  (q + 1) * g->events / NQ,
                  q == NQ - 1 ? " (or only the final state differs)" : "",
                  g->h[q], h[q]);
            fprintf(stderr, "  the line this engine gives:\n  ");
            print_line(stderr, g, h);
        } else {
            fprintf(stderr, "  %s kernel %d: %ld events, %016" PRIx64 "\n",
                    name, kernel, g->events, h[NQ - 1]);
        }
    }
    if (simd_missing) SKIP("%s: no SIMD pair-test kernel in this build", name);
}

/* ------------------------------------------------------------------ */
/* Driver runs: tests/golden/runs.tsv                                  */

/* The run driver's "same output" claims: two small runs (rgrun, as
 * `roughgas run` makes them), a sheared steady state and free cooling with
 * rescales, hashed over every sample (time, collisions per particle, the
 * observables, the measured intervals' virial and collisions) and every
 * number and sentence of rgrun_result, cell-wise results included. */
typedef struct {
    char name[64];
    rg_run_config c;
    uint64_t h_samples, h_result;
} golden_run;

static void fnv_est(uint64_t *h, rg_estimate e)
{
    fnv_f64(h, e.mean);
    fnv_f64(h, e.err);
    fnv_u64(h, (uint64_t)e.n);
}

static void fnv_str(uint64_t *h, const char *s)
{
    for (; s && *s; s++) fnv_u64(h, (uint64_t)(unsigned char)*s);
    fnv_u64(h, 0);
}

static void hash_obs(uint64_t *h, const rg_obs *o)
{
    fnv_f64(h, o->T);
    fnv_f64(h, o->Txx);
    fnv_f64(h, o->Tyy);
    fnv_f64(h, o->Tzz);
    fnv_f64(h, o->Txy);
    fnv_f64(h, o->theta);
    fnv_f64(h, o->Lambda);
    fnv_vec(h, o->mean_spin);
    fnv_vec(h, o->mean_C);
    fnv_f64(h, o->energy);
}

static void hash_result(uint64_t *h, const rg_result *r)
{
    fnv_est(h, r->T);
    fnv_est(h, r->theta);
    fnv_est(h, r->theta_over_T);
    fnv_est(h, r->Lambda);
    fnv_est(h, r->Txx);
    fnv_est(h, r->Tyy);
    fnv_est(h, r->Tzz);
    fnv_est(h, r->Txy);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            fnv_f64(h, r->P[a][b]);
            fnv_f64(h, r->P_err[a][b]);
            fnv_f64(h, r->P_kin[a][b]);
        }
    fnv_est(h, r->Pmean);
    fnv_f64(h, r->collision_rate);
    fnv_f64(h, r->collision_rate_err);
    fnv_f64(h, r->dissipation_rate);
    fnv_f64(h, r->dissipation_normal);
    fnv_f64(h, r->dissipation_tangential);
    fnv_f64(h, r->sliding_fraction);
    fnv_f64(h, r->theta_over_T_drift);
    fnv_f64(h, r->t_measured);
    fnv_f64(h, r->profile_slope);
    fnv_f64(h, r->profile_rms);
    fnv_u64(h, (uint64_t)(int64_t)r->steady);
    fnv_str(h, r->state);
    fnv_str(h, r->reason);
    fnv_u64(h, (uint64_t)(int64_t)r->rescales);
    fnv_f64(h, r->T_drift);
    const rgco_summary *c = &r->cells;
    fnv_u64(h, (uint64_t)c->samples);
    fnv_est(h, c->Lambda);
    fnv_est(h, c->T);
    fnv_est(h, c->theta);
    fnv_est(h, c->theta_over_T);
    fnv_f64(h, c->alpha_C);
    fnv_f64(h, c->alpha_C_err);
    fnv_f64(h, c->gamma_C);
    fnv_f64(h, c->gamma_C_err);
    fnv_f64(h, c->alpha_Omega);
    fnv_f64(h, c->alpha_Omega_err);
    fnv_f64(h, c->gamma_Omega);
    fnv_f64(h, c->gamma_Omega_err);
    fnv_u64(h, (uint64_t)(int64_t)c->alpha_blocks_C);
    fnv_u64(h, (uint64_t)(int64_t)c->alpha_blocks_Omega);
    for (int k = 0; k < 4; k++) {
        fnv_f64(h, c->flatness_C[k]);
        fnv_f64(h, c->flatness_Omega[k]);
    }
}

/* Runs g to its end; 0 and the two hashes, or -1. */
static int run_hash(const golden_run *g, uint64_t *hs, uint64_t *hr)
{
    char err[256] = "";
    rg_run *r = NULL;
    rg_status st = rgrun_create(&g->c, &r, err, sizeof err);
    CHECK(st == RG_OK, "%s: rgrun_create: %s", g->name, err);
    if (st != RG_OK) return -1;
    while ((st = rgrun_advance(r, 1u << 16)) == RG_OK) {
    }
    CHECK(st == RG_END, "%s: the run stopped: %s", g->name, rgrun_error(r));
    if (st != RG_END) {
        rgrun_destroy(r);
        return -1;
    }
    size_t ns;
    const rg_sample *smp = rgrun_samples(r, &ns);
    uint64_t x = 0xcbf29ce484222325ULL;
    for (size_t k = 0; k < ns; k++) {
        fnv_f64(&x, smp[k].t);
        fnv_f64(&x, smp[k].cpp);
        fnv_u64(&x, (uint64_t)(int64_t)smp[k].measuring);
        hash_obs(&x, &smp[k].o);
        fnv_f64(&x, smp[k].dt);
        for (int v = 0; v < 6; v++) fnv_f64(&x, smp[k].virial[v]);
        fnv_f64(&x, smp[k].ncoll);
    }
    *hs = x;
    rg_result res;
    rgrun_result(r, &res);
    x = 0xcbf29ce484222325ULL;
    hash_result(&x, &res);
    *hr = x;
    rgrun_destroy(r);
    return 0;
}

static const char *runs_path(void)
{
    static char path[4096];
    return golden_path("RG_GOLDEN_RUNS", "runs.tsv", path, sizeof path);
}

static golden_run runs[MAXG];
static int nruns = -1;

/* name N phi e beta kappa shear seed warmup collisions sample_every
 * h_samples h_result */
static int read_runs(void)
{
    if (nruns >= 0) return nruns;
    nruns = 0;
    FILE *f = fopen(runs_path(), "r");
    CHECK(f != NULL, "cannot open %s", runs_path());
    if (!f) return 0;
    char line[1024];
    int lineno = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (line[0] == '#' || line[0] == '\n') continue;
        golden_run g;
        memset(&g, 0, sizeof g);
        rgrun_config_default(&g.c);
        unsigned long long seed;
        char h1[24], h2[24];
        int got = sscanf(line,
                         "%63s %d %lf %lf %lf %lf %lf %llu %lf %lf %lf %23s "
                         "%23s",
                         g.name, &g.c.p.N, &g.c.p.phi, &g.c.p.e, &g.c.p.beta,
                         &g.c.p.kappa, &g.c.p.shear, &seed, &g.c.warmup,
                         &g.c.collisions, &g.c.sample_every, h1, h2);
        CHECK(got == 13, "%s:%d: %d fields, want 13", runs_path(), lineno,
              got);
        if (got != 13 || nruns == MAXG) continue;
        g.c.p.seed = seed;
        g.h_samples = strtoull(h1, NULL, 16);
        g.h_result = strtoull(h2, NULL, 16);
        runs[nruns++] = g;
    }
    fclose(f);
    return nruns;
}

static void print_run_line(FILE *out, const golden_run *g, uint64_t hs,
                           uint64_t hr)
{
    fprintf(out, "%s\t%d", g->name, g->c.p.N);
    print_num(out, g->c.p.phi);
    print_num(out, g->c.p.e);
    print_num(out, g->c.p.beta);
    print_num(out, g->c.p.kappa);
    print_num(out, g->c.p.shear);
    fprintf(out, "\t%" PRIu64, g->c.p.seed);
    print_num(out, g->c.warmup);
    print_num(out, g->c.collisions);
    print_num(out, g->c.sample_every);
    fprintf(out, "\t%016" PRIx64 "\t%016" PRIx64 "\n", hs, hr);
}

static void check_run(const char *name)
{
    read_runs();
    const golden_run *g = NULL;
    for (int k = 0; k < nruns; k++)
        if (strcmp(runs[k].name, name) == 0) g = &runs[k];
    CHECK(g != NULL, "run %s is not in %s", name, runs_path());
    if (!g) return;
    uint64_t hs = 0, hr = 0;
    if (run_hash(g, &hs, &hr) != 0) return;
    if (hs != g->h_samples || hr != g->h_result) {
        CHECK(0, "%s: %s differ from %s (samples %016" PRIx64 " vs %016" PRIx64
              ", result %016" PRIx64 " vs %016" PRIx64 ")",
              name,
              hs != g->h_samples ? (hr != g->h_result ? "the samples and the "
                                                        "result"
                                                      : "the samples")
                                 : "the result (the samples agree)",
              runs_path(), hs, g->h_samples, hr, g->h_result);
        fprintf(stderr, "  the line this driver gives:\n  ");
        print_run_line(stderr, g, hs, hr);
    } else {
        fprintf(stderr, "  %s: samples %016" PRIx64 ", result %016" PRIx64
                "\n", name, hs, hr);
    }
}

static void t_run_shear(void) { check_run("run_shear"); }
static void t_run_cooling(void) { check_run("run_cooling"); }

/* The table covers what it claims to: six systems, dilute and dense, with
 * and without shear, one with the TC model. */
static void t_table(void)
{
    int n = read_table();
    int dilute_still = 0, dilute_shear = 0, dense_still = 0, dense_shear = 0,
        tc = 0;
    for (int k = 0; k < n; k++) {
        const rg_params *p = &table[k].p;
        int dense = p->phi >= 0.15, sheared = p->shear > 0.0;
        dilute_still += !dense && !sheared;
        dilute_shear += !dense && sheared;
        dense_still += dense && !sheared;
        dense_shear += dense && sheared;
        tc += p->tc > 0.0;
        char err[256] = "";
        CHECK(rgs_params_check(p, err, sizeof err) == RG_OK, "%s: %s",
              table[k].name, err);
        CHECK(table[k].events >= 4 * NQ, "%s: %ld events", table[k].name,
              table[k].events);
    }
    CHECK(n == 6, "%d systems in %s, want 6", n, table_path());
    CHECK(dilute_still && dilute_shear && dense_still && dense_shear && tc,
          "the table lacks a kind of system: dilute %d/%d, dense %d/%d "
          "(still/sheared), TC %d",
          dilute_still, dilute_shear, dense_still, dense_shear, tc);
}

/* events_mix.tsv covers what it claims to: a finite mu, a discrete
 * mixture of two species and a polydisperse gas, sheared and not. */
static void t_table_mix(void)
{
    int n = read_mix_table();
    int friction = 0, binary = 0, poly = 0, sheared = 0, still = 0;
    for (int k = 0; k < n; k++) {
        const golden *g = &mtable[k];
        const rg_mixture *m = g->p.mix;
        friction += g->p.mu < HUGE_VAL && !m;
        binary += m && m->n == 2 && !rgs_mixture_is_poly(m);
        poly += m && rgs_mixture_is_poly(m);
        sheared += g->p.shear > 0.0;
        still += g->p.shear == 0.0;
        char err[256] = "";
        CHECK(rgs_params_check(&g->p, err, sizeof err) == RG_OK, "%s: %s",
              g->name, err);
        CHECK(g->events >= 4 * NQ, "%s: %ld events", g->name, g->events);
    }
    CHECK(n == 3, "%d systems in %s, want 3", n, mix_path());
    CHECK(friction && binary && poly && sheared && still,
          "the table lacks a kind of system: friction %d, binary %d, poly "
          "%d, sheared %d, still %d",
          friction, binary, poly, sheared, still);
}

static void t_dilute(void) { check_system("dilute"); }
static void t_dilute_shear(void) { check_system("dilute_shear"); }
static void t_dense(void) { check_system("dense"); }
static void t_dense_shear(void) { check_system("dense_shear"); }
static void t_packed_shear(void) { check_system("packed_shear"); }
static void t_tc_cooling(void) { check_system("tc_cooling"); }
static void t_friction_shear(void) { check_system("friction_shear"); }
static void t_binary_shear(void) { check_system("binary_shear"); }
static void t_poly_cooling(void) { check_system("poly_cooling"); }

static const rgt_case cases[] = {
    {"table", t_table},
    {"dilute", t_dilute},
    {"dilute_shear", t_dilute_shear},
    {"dense", t_dense},
    {"dense_shear", t_dense_shear},
    {"packed_shear", t_packed_shear},
    {"tc_cooling", t_tc_cooling},
    {"table_mix", t_table_mix},
    {"friction_shear", t_friction_shear},
    {"binary_shear", t_binary_shear},
    {"poly_cooling", t_poly_cooling},
    {"run_shear", t_run_shear},
    {"run_cooling", t_run_cooling},
};

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--print") == 0) {
        /* the table of this engine (kernel 0), same systems */
        int n = read_table();
        printf("# golden event streams (tests/test_golden.c): name N phi e "
               "beta kappa shear tc seed events, then FNV-1a hashes after "
               "each quarter\n");
        for (int k = 0; k < n; k++) {
            uint64_t h[NQ] = {0, 0, 0, 0};
            if (stream_hash(&table[k], 0, h) < 0) return 1;
            print_line(stdout, &table[k], h);
        }
        return rgt_failures_in_case != 0;
    }
    if (argc > 1 && strcmp(argv[1], "--print-mix") == 0) {
        /* the same for events_mix.tsv */
        int n = read_mix_table();
        printf("# golden event streams with friction, mixtures and "
               "polydispersity (tests/test_golden.c): name N phi e beta kappa "
               "shear tc mu mix seed events, then FNV-1a hashes after each "
               "quarter\n");
        for (int k = 0; k < n; k++) {
            uint64_t h[NQ] = {0, 0, 0, 0};
            if (stream_hash(&mtable[k], 0, h) < 0) return 1;
            print_line(stdout, &mtable[k], h);
        }
        return rgt_failures_in_case != 0;
    }
    if (argc > 1 && strcmp(argv[1], "--print-runs") == 0) {
        int n = read_runs();
        printf("# golden driver runs (tests/test_golden.c): name N phi e beta "
               "kappa shear seed warmup collisions sample_every, then FNV-1a "
               "hashes of the samples and of the result\n");
        for (int k = 0; k < n; k++) {
            uint64_t hs = 0, hr = 0;
            if (run_hash(&runs[k], &hs, &hr) != 0) return 1;
            print_run_line(stdout, &runs[k], hs, hr);
        }
        return rgt_failures_in_case != 0;
    }
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
