/*
 * test_checkpoint.c - runs that survive: the run driver's raw state round
 * trip (a restored run's future is bit-identical, samples and averages
 * included), checkpoint files (every changed byte and every truncation
 * refused, no crash on a corrupt payload with a valid checksum, atomic
 * writes keep the old file), the fault detectors (inelastic collapse, the
 * TC model, no false alarms), the extended XYZ reader, and the regression
 * inputs under tests/regress/ fed to their readers.
 */
#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "harness.h"
#include "checkpoint.h"
#include "output.h"
#include "run.h"
#include "xyzread.h"
#include "xyzwrite.h"

/* the option parsers live in the command line (linked from its objects);
   the regression inputs of the INI and command-line fuzzers go through
   them */
#include "cli_opts.h"
#include "durable.h"

static rg_run_config config(double shear, double e, double beta)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 200;
    c.p.phi = 0.05;
    c.p.e = e;
    c.p.beta = beta;
    c.p.kappa = 0.47;
    c.p.shear = shear;
    c.p.seed = 2385;
    c.warmup = 3;
    c.collisions = 60;
    c.sample_every = 0.5;
    return c;
}

static rg_status to_end(rg_run *r)
{
    rg_status st;
    while ((st = rgrun_advance(r, 997)) == RG_OK) {
    }
    return st;
}

/* 1 when a and b hold the same samples, averages and final state, bit for
 * bit. */
static int same_run(const rg_run *a, const rg_run *b, char *why, size_t len)
{
    size_t na, nb;
    const rg_sample *sa = rgrun_samples(a, &na), *sb = rgrun_samples(b, &nb);
    if (na != nb) {
        snprintf(why, len, "%zu vs %zu samples", na, nb);
        return 0;
    }
    for (size_t k = 0; k < na; k++) {
        const rg_obs *x = &sa[k].o, *y = &sb[k].o;
        double u[] = {sa[k].t, sa[k].cpp, sa[k].dt, sa[k].ncoll, x->T, x->Txx,
                      x->Tyy, x->Tzz, x->Txy, x->theta, x->Lambda, x->energy,
                      x->mean_spin.z, sa[k].virial[3]};
        double v[] = {sb[k].t, sb[k].cpp, sb[k].dt, sb[k].ncoll, y->T, y->Txx,
                      y->Tyy, y->Tzz, y->Txy, y->theta, y->Lambda, y->energy,
                      y->mean_spin.z, sb[k].virial[3]};
        if (memcmp(u, v, sizeof u) != 0 || sa[k].measuring != sb[k].measuring) {
            snprintf(why, len, "sample %zu differs (T %.17g vs %.17g)", k,
                     x->T, y->T);
            return 0;
        }
    }
    rg_result ra, rb;
    rgrun_result(a, &ra);
    rgrun_result(b, &rb);
    double u[] = {ra.T.mean, ra.T.err, ra.theta.mean, ra.Lambda.mean,
                  ra.P[0][1], ra.P[1][1], ra.Pmean.err, ra.collision_rate,
                  ra.dissipation_rate, ra.profile_slope, ra.t_measured,
                  (double)ra.rescales};
    double v[] = {rb.T.mean, rb.T.err, rb.theta.mean, rb.Lambda.mean,
                  rb.P[0][1], rb.P[1][1], rb.Pmean.err, rb.collision_rate,
                  rb.dissipation_rate, rb.profile_slope, rb.t_measured,
                  (double)rb.rescales};
    if (memcmp(u, v, sizeof u) != 0) {
        snprintf(why, len, "averages differ (P_xy %.17g vs %.17g)", ra.P[0][1],
                 rb.P[0][1]);
        return 0;
    }
    const rg_sim *x = rgrun_sim(a), *y = rgrun_sim(b);
    int N = rgs_N(x);
    size_t bytes = 3 * (size_t)N * sizeof(rg_vec3);
    rg_vec3 *p = malloc(bytes), *q = malloc(bytes);
    rgs_state(x, p, p + N, p + 2 * N);
    rgs_state(y, q, q + N, q + 2 * N);
    int same = memcmp(p, q, bytes) == 0 && rgs_events(x) == rgs_events(y) &&
               rgs_time(x) == rgs_time(y);
    free(p);
    free(q);
    if (!same) snprintf(why, len, "final states differ");
    return same;
}

/* Run c to the end; restore copies from snapshots taken after several
 * event counts and run each to the end too: all must agree. */
static void round_trip(const rg_run_config *c, const char *what,
                       int want_rescales)
{
    char err[400], why[200];
    rg_run *a = NULL;
    CHECK(rgrun_create(c, &a, err, sizeof err) == RG_OK, "%s: %s", what, err);
    if (!a) return;
    static const uint64_t at[] = {0, 1, 613, 7919, 20011};
    rg_run *b[5] = {NULL};
    uint64_t done = 0;
    for (int k = 0; k < 5; k++) {
        if (at[k] > done) {
            rg_status st = rgrun_advance(a, at[k] - done);
            CHECK(st == RG_OK, "%s: status %d before event %llu", what, (int)st,
                  (unsigned long long)at[k]);
            done = at[k];
        }
        size_t n = rgrun_raw_size(a);
        unsigned char *buf = malloc(n);
        rgrun_raw_write(a, buf);
        CHECK(rgrun_raw_size(a) == n, "%s: size changed by writing", what);
        rg_status st = rgrun_raw_read(buf, n, &b[k], err, sizeof err);
        CHECK(st == RG_OK, "%s: restore at %llu: %s", what,
              (unsigned long long)at[k], err);
        /* the copy writes the same bytes */
        if (st == RG_OK) {
            unsigned char *buf2 = malloc(n);
            CHECK(rgrun_raw_size(b[k]) == n, "%s: restored size", what);
            rgrun_raw_write(b[k], buf2);
            CHECK(memcmp(buf, buf2, n) == 0, "%s: restored run saves other "
                  "bytes (at %llu)", what, (unsigned long long)at[k]);
            free(buf2);
        }
        free(buf);
    }
    CHECK(to_end(a) == RG_END, "%s: the run failed: %s", what, rgrun_error(a));
    for (int k = 0; k < 5; k++) {
        if (!b[k]) continue;
        CHECK(to_end(b[k]) == RG_END, "%s: the copy failed: %s", what,
              rgrun_error(b[k]));
        CHECK(same_run(a, b[k], why, sizeof why), "%s: copy from event %llu: "
              "%s", what, (unsigned long long)at[k], why);
        rgrun_destroy(b[k]);
    }
    rg_result res;
    rgrun_result(a, &res);
    if (want_rescales)
        CHECK(res.rescales > 0, "%s: no rescale happened", what);
    rgrun_destroy(a);
}

static void t_round_trip_shear(void)
{
    rg_run_config c = config(1.3, 0.83, 0.27);
    round_trip(&c, "sheared", 0);
}

static void t_round_trip_cooling(void)
{
    rg_run_config c = config(0.0, 0.6, -0.4);
    c.collisions = 80;
    round_trip(&c, "free cooling with rescaling", 1);
}

static void t_round_trip_tc(void)
{
    rg_run_config c = config(1.0, 0.5, 0.1);
    c.p.tc = 0.01;
    round_trip(&c, "TC model", 0);
}

/* a run from a given state keeps that state for its checkpoints */
static void t_round_trip_state(void)
{
    rg_run_config c = config(0.7, 0.9, 0.5);
    char err[400], why[200];
    rg_sim *s = NULL;
    CHECK(rgs_create(&c.p, &s, err, sizeof err) == RG_OK, "%s", err);
    if (!s) return;
    int N = c.p.N;
    rg_vec3 *x = malloc(3 * (size_t)N * sizeof *x);
    rgs_state(s, x, x + N, x + 2 * N);
    rgs_destroy(s);
    for (int i = 0; i < N; i++) x[2 * N + i].x += 0.3; /* not the seed's */
    rg_run *a = NULL, *b = NULL;
    CHECK(rgrun_create_state(&c, x, x + N, x + 2 * N, &a, err, sizeof err) ==
              RG_OK, "%s", err);
    free(x);
    if (!a) return;
    CHECK(rgrun_advance(a, 4321) == RG_OK, "advance");
    size_t n = rgrun_raw_size(a);
    unsigned char *buf = malloc(n);
    rgrun_raw_write(a, buf);
    CHECK(rgrun_raw_read(buf, n, &b, err, sizeof err) == RG_OK, "%s", err);
    free(buf);
    if (b) {
        CHECK(to_end(a) == RG_END && to_end(b) == RG_END, "runs failed");
        CHECK(same_run(a, b, why, sizeof why), "%s", why);
    }
    rgrun_destroy(a);
    rgrun_destroy(b);
}

/* A small run's checkpoint image (caller frees). */
static unsigned char *small_checkpoint(size_t *len, rg_run **keep)
{
    rg_run_config c = config(1.0, 0.9, 0.0);
    c.p.N = 30;
    c.p.phi = 0.1;
    c.warmup = 1;
    c.collisions = 2;
    c.sample_every = 1;
    char err[400];
    rg_run *r = NULL;
    if (rgrun_create(&c, &r, err, sizeof err) != RG_OK) {
        CHECK(0, "%s", err);
        return NULL;
    }
    rgrun_advance(r, 40);
    rgck_meta m = {12.5, 11.25, 2, "test", 0};
    *len = rgck_encode_size(r);
    unsigned char *buf = malloc(*len);
    rgck_encode(r, &m, buf);
    if (keep)
        *keep = r;
    else
        rgrun_destroy(r);
    return buf;
}

static void t_checkpoint_decode(void)
{
    size_t len;
    rg_run *r = NULL;
    unsigned char *buf = small_checkpoint(&len, &r);
    if (!buf) return;
    char err[400];
    rg_run *b = NULL;
    rgck_meta m;
    CHECK(rgck_decode(buf, len, "x", &b, &m, err, sizeof err) == RG_OK, "%s",
          err);
    CHECK(m.wall_seconds == 12.5 && m.cpu_seconds == 11.25 && m.sessions == 2 &&
              strcmp(m.version, "test") == 0,
          "meta %g %g %llu %s", m.wall_seconds, m.cpu_seconds,
          (unsigned long long)m.sessions, m.version);
    if (b) {
        char why[200];
        CHECK(to_end(r) == RG_END && to_end(b) == RG_END, "runs failed");
        CHECK(same_run(r, b, why, sizeof why), "%s", why);
    }
    rgrun_destroy(b);
    rgrun_destroy(r);
    free(buf);
}

/* Every changed byte and every truncation is refused with a message. */
static void t_checkpoint_corrupt(void)
{
    size_t len;
    unsigned char *buf = small_checkpoint(&len, NULL);
    if (!buf) return;
    char err[400];
    int accepted = 0, silent = 0;
    for (size_t k = 0; k < len; k++) {
        unsigned char old = buf[k];
        buf[k] = (unsigned char)(old ^ (1u << (k % 8)));
        rg_run *b = NULL;
        err[0] = '\0';
        if (rgck_decode(buf, len, "x", &b, NULL, err, sizeof err) == RG_OK)
            accepted++;
        if (!err[0]) silent++;
        rgrun_destroy(b);
        buf[k] = old;
    }
    CHECK(accepted == 0, "%d changed bytes accepted (of %zu)", accepted, len);
    CHECK(silent == 0, "%d refusals without a message", silent);
    accepted = 0;
    for (size_t n = 0; n < len; n++) {
        rg_run *b = NULL;
        if (rgck_decode(buf, n, "x", &b, NULL, err, sizeof err) == RG_OK)
            accepted++;
        rgrun_destroy(b);
    }
    CHECK(accepted == 0, "%d truncations accepted", accepted);
    free(buf);
}

/* Recompute the checksum of a checkpoint image (what a fuzzer's input gets
 * before it reaches the decoder). */
static void fix_checksum(unsigned char *buf, size_t len)
{
    if (len < RGCK_HEADER) return;
    uint64_t h = rgck_fnv1a(buf, 24, RGCK_FNV_OFFSET);
    h = rgck_fnv1a(buf + RGCK_HEADER, len - RGCK_HEADER, h);
    memcpy(buf + 24, &h, sizeof h);
}

/* A corrupt payload behind a valid checksum: refused or accepted, never a
 * crash; an accepted run can go on. Bytes of the run driver's part only:
 * the engine's own blob is the fuzzer's (fuzz/), and its findings are in
 * tests/regress/pending until the engine refuses them. */
static void t_checkpoint_valid_sum(void)
{
    size_t len;
    rg_run *r = NULL;
    unsigned char *buf = small_checkpoint(&len, &r);
    if (!buf) return;
    size_t engine = rgs_raw_size(rgrun_sim(r));
    rgrun_destroy(r);
    unsigned char *bad = malloc(len);
    char err[400];
    int refused = 0, total = 0;
    static const unsigned char vals[] = {0x00, 0xff, 0x7f, 0x80};
    for (size_t k = RGCK_HEADER; k < len - engine; k++) {
        memcpy(bad, buf, len);
        bad[k] = vals[k % 4];
        if (bad[k] == buf[k]) bad[k] ^= 1;
        fix_checksum(bad, len);
        rg_run *b = NULL;
        total++;
        if (rgck_decode(bad, len, "x", &b, NULL, err, sizeof err) != RG_OK) {
            refused++;
            CHECK(err[0] != '\0', "byte %zu: refused without a message", k);
        } else {
            rg_status st = rgrun_advance(b, 500);
            CHECK(st == RG_OK || st == RG_END || st == RG_ERR_STATE,
                  "byte %zu: status %d", k, (int)st);
        }
        rgrun_destroy(b);
    }
    fprintf(stderr, "  %d of %d corrupt payloads refused, the others ran\n",
            refused, total);
    CHECK(refused > 0, "none of %d refused", total);
    free(bad);
    free(buf);
}

/* A checkpoint claiming 1e8 particles (checksum valid) is refused before
 * anything of that size is allocated (the fuzzer found the reader taking
 * seconds and gigabytes on such inputs). */
static void t_checkpoint_huge_n(void)
{
    size_t len;
    unsigned char *buf = small_checkpoint(&len, NULL);
    if (!buf) return;
    /* header 32, meta 48, run magic 8, the configuration's record count
     * 8, then its first record: key length 8, "N", value length 8, and N
     * as a 64-bit integer */
    const size_t at = 88 + 8 + 8 + 1 + 8;
    int64_t N;
    CHECK(buf[88 + 16] == 'N', "the first record is not N");
    memcpy(&N, buf + at, sizeof N);
    CHECK(N == 30, "N not at offset %zu (%lld)", at, (long long)N);
    N = 100000000;
    memcpy(buf + at, &N, sizeof N);
    fix_checksum(buf, len);
    char err[400];
    rg_run *b = NULL;
    double t0 = (double)clock() / CLOCKS_PER_SEC;
    CHECK(rgck_decode(buf, len, "x", &b, NULL, err, sizeof err) ==
              RG_ERR_FORMAT, "accepted");
    double dt = (double)clock() / CLOCKS_PER_SEC - t0;
    CHECK(dt < 0.05, "took %.3g s", dt);
    CHECK(strstr(err, "too short") != NULL, "message: %s", err);
    rgrun_destroy(b);
    free(buf);
}

/* A failed write leaves the previous checkpoint as it was. */
static void t_checkpoint_atomic(void)
{
    char dir[] = "/tmp/rg-test-ck-XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    rg_run *r = NULL;
    size_t len;
    unsigned char *buf = small_checkpoint(&len, &r);
    if (!buf) return;
    free(buf);
    char err[400], path[256], tmp[256];
    rgck_meta m = {1, 1, 1, "t", 0};
    CHECK(rgck_write(dir, r, &m, err, sizeof err) == RG_OK, "%s", err);
    snprintf(path, sizeof path, "%s/%s", dir, RGCK_FILE);
    /* rgd_write's temporary name (durable.c): .<name>.<host>.<pid>.tmp */
    char host[64] = "host";
    if (gethostname(host, sizeof host) != 0) strcpy(host, "host");
    host[sizeof host - 1] = '\0';
    snprintf(tmp, sizeof tmp, "%s/.%s.%s.%ld.tmp", dir, RGCK_FILE, host,
             (long)getpid());
    char *before = NULL, *after = NULL;
    size_t n1 = 0, n2 = 0;
    rgd_read(path, 1 << 24, &before, &n1, err, sizeof err);
    rgrun_advance(r, 100);
    CHECK(mkdir(tmp, 0700) == 0, "mkdir %s", tmp);
    err[0] = '\0';
    CHECK(rgck_write(dir, r, &m, err, sizeof err) == RG_ERR_IO,
          "a blocked write succeeded");
    CHECK(strstr(err, "checkpoint") != NULL, "message: %s", err);
    rgd_read(path, 1 << 24, &after, &n2, err, sizeof err);
    CHECK(before && after && n1 == n2 && memcmp(before, after, n1) == 0,
          "the previous checkpoint changed");
    rg_run *b = NULL;
    CHECK(rgck_read(path, &b, NULL, err, sizeof err) == RG_OK, "%s", err);
    rgrun_destroy(b);
    rmdir(tmp);
    CHECK(rgck_write(dir, r, &m, err, sizeof err) == RG_OK, "%s", err);
    CHECK(access(tmp, F_OK) != 0, "a temporary file was left behind");
    unlink(path);
    rmdir(dir);
    free(before);
    free(after);
    rgrun_destroy(r);
}

/* The known case stops advancing time within ~20 collisions per particle;
 * the TC model carries it on. */
static void t_collapse(void)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 8000;
    c.p.phi = 0.3;
    c.p.e = 0.5;
    c.p.beta = 0.0;
    c.warmup = 40;
    c.collisions = 10;
    char err[400];
    rg_run *r = NULL;
    CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return;
    rg_status st = to_end(r);
    CHECK(st == RG_ERR_STATE && rgrun_collapsed(r), "status %d collapsed %d", (int)st,
          rgrun_collapsed(r));
    CHECK(strstr(rgrun_error(r), "inelastic collapse at event") != NULL,
          "message: %s", rgrun_error(r));
    CHECK(rgrun_cpp(r) < 40, "detected late, at %g cpp", rgrun_cpp(r));
    CHECK(rgrun_advance(r, 10) == RG_ERR_STATE, "a failed run went on");
    fprintf(stderr, "  %s\n", rgrun_error(r));
    rgrun_destroy(r);
    c.p.tc = 1e-5;
    r = NULL;
    CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return;
    st = to_end(r);
    CHECK(st == RG_END, "with tc: status %d: %s", (int)st, rgrun_error(r));
    rgrun_destroy(r);
}

/* No alarm where the rate changes honestly: heating, free cooling with
 * and without rescaling, two spheres, a dense elastic gas. */
static void t_no_false_collapse(void)
{
    struct {
        int N;
        double phi, e, beta, shear, cpp;
        int rescale;
        const char *what;
    } cases[] = {{300, 0.05, 1.0, 1.0, 1.0, 800, 1, "sheared heating"},
                 {500, 0.02, 0.8, 0.0, 0.0, 150, 1, "free cooling, rescaled"},
                 {500, 0.02, 0.8, 0.0, 0.0, 150, 0, "free cooling"},
                 {400, 0.45, 1.0, -1.0, 0.0, 100, 1, "dense elastic"},
                 {30, 0.1, 0.9, 0.0, 1.0, 3000, 1, "N = 30"}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        rg_run_config c;
        rgrun_config_default(&c);
        c.p.N = cases[k].N;
        c.p.phi = cases[k].phi;
        c.p.e = cases[k].e;
        c.p.beta = cases[k].beta;
        c.p.shear = cases[k].shear;
        c.rescale = cases[k].rescale;
        c.collapse_factor = 100; /* ten times stricter than the default */
        c.warmup = 0;
        c.collisions = cases[k].cpp;
        char err[400];
        rg_run *r = NULL;
        CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
        if (!r) continue;
        rg_status st = to_end(r);
        CHECK(st == RG_END, "%s: status %d: %s", cases[k].what, (int)st,
              rgrun_error(r));
        rgrun_destroy(r);
    }
}

/* The NaN hook stops the run at the first collision from its event on. */
static void t_nan_hook(void)
{
    rg_run_config c = config(1.0, 0.9, 0.0);
    char err[400];
    rg_run *r = NULL;
    CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return;
    rgrun_debug_nan_at(r, 5000);
    rg_status st = to_end(r);
    const rg_sim *s = rgrun_sim(r);
    CHECK(st == RG_ERR_STATE && !rgrun_collapsed(r), "status %d", (int)st);
    CHECK(rgs_events(s) >= 5000 && rgs_events(s) < 5200, "stopped at event %llu",
          (unsigned long long)rgs_events(s));
    CHECK(strstr(rgrun_error(r), "non-finite") != NULL, "%s", rgrun_error(r));
    rgrun_destroy(r);
}

/* final.xyz reads back to the very bits of the state it was written from. */
static void t_xyz_round_trip(void)
{
    rg_run_config c = config(1.0, 0.9, 0.3);
    char err[400], dir[] = "/tmp/rg-test-xyz-XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    rg_run *r = NULL;
    CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return;
    rgrun_advance(r, 3000);
    const rg_sim *s = rgrun_sim(r);
    CHECK(rgout_xyz(dir, "f.xyz", s, err, sizeof err) == 0, "%s", err);
    char path[256], *text = NULL;
    size_t len = 0;
    snprintf(path, sizeof path, "%s/f.xyz", dir);
    CHECK(rgd_read(path, 1 << 26, &text, &len, err, sizeof err) == RG_OK,
          "%s", err);
    rgx_config x;
    CHECK(text && rgx_parse(text, len, &x, err, sizeof err) == 0, "%s", err);
    int N = rgs_N(s);
    rg_vec3 *a = malloc(3 * (size_t)N * sizeof *a);
    rgs_state(s, a, a + N, a + 2 * N);
    CHECK(x.N == N && x.box[0] == rgs_L(s) && x.box[1] == rgs_L(s) &&
              x.box[2] == rgs_L(s),
          "N %d box %.17g %.17g %.17g", x.N, x.box[0], x.box[1], x.box[2]);
    if (x.N == N && x.v && x.w) {
        CHECK(memcmp(a, x.r, (size_t)N * sizeof *a) == 0, "positions differ");
        CHECK(memcmp(a + N, x.v, (size_t)N * sizeof *a) == 0, "velocities differ");
        CHECK(memcmp(a + 2 * N, x.w, (size_t)N * sizeof *a) == 0, "spins differ");
        CHECK(x.shear == 1.0 && x.e == 0.9 && x.beta == 0.3 && x.kappa == 0.47,
              "comment values %g %g %g %g", x.shear, x.e, x.beta, x.kappa);
    }
    free(a);
    rgx_free(&x);
    free(text);
    unlink(path);
    rmdir(dir);
    rgrun_destroy(r);
}

/* A box of sides LX != LY != LZ: Lattice and Origin per axis, read back
 * to the same sides and the very bits of the positions; the fold takes
 * each axis by its own side. */
static void t_xyz_box(void)
{
    char err[400], dir[] = "/tmp/rg-test-xyzbox-XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    enum { N = 4 };
    const double box[3] = {6.5, 9.25, 7.75};
    rg_vec3 r[N] = {rgv_make(3.2, -4.6, 3.8), rgv_make(-3.25, 4.5, -3.875),
                    rgv_make(0.1, 0.2, 0.3), rgv_make(-1.7, 2.9, 1.1)};
    rg_vec3 v[N] = {rgv_make(1, 2, 3), rgv_make(-1, 0.5, 0),
                    rgv_make(0, 0, 0.25), rgv_make(2.5, -1, 1)};
    rgxw_frame f;
    memset(&f, 0, sizeof f);
    f.N = N;
    for (int a = 0; a < 3; a++) f.box[a] = box[a];
    f.r = r, f.v = v, f.w = v;
    f.time = 1.5, f.e = 0.9, f.kappa = 0.4, f.mu = HUGE_VAL;
    CHECK(rgxw_frame_write(dir, "b.xyz", &f, err, sizeof err) == RG_OK, "%s",
          err);
    char path[256], *text = NULL;
    size_t len = 0;
    snprintf(path, sizeof path, "%s/b.xyz", dir);
    CHECK(rgd_read(path, 1 << 20, &text, &len, err, sizeof err) == RG_OK,
          "%s", err);
    CHECK(text && strstr(text, "Lattice=\"6.5 0 0 0 9.25 0 0 0 7.75\" "
                               "Origin=\"-3.25 -4.625 -3.875\""),
          "Lattice and Origin per axis");
    rgx_config x;
    memset(&x, 0, sizeof x);
    CHECK(text && rgx_parse(text, len, &x, err, sizeof err) == RG_OK, "%s",
          err);
    CHECK(x.box[0] == box[0] && x.box[1] == box[1] && x.box[2] == box[2],
          "box %g %g %g", x.box[0], x.box[1], x.box[2]);
    CHECK(x.N == N && memcmp(x.r, r, sizeof r) == 0, "positions differ");
    if (x.N == N) {
        /* z = -LZ/2 (on the edge) stays; x = LX/2 + 1e-9 LX folds to the
         * other side; y = LY/2 + 1e-9 LY is clamped below LY/2 */
        x.r[0] = rgv_make(0.5 * box[0] * (1 + 2e-9), 0.5 * box[1] * (1 + 1e-9),
                          0.5 * box[2] * (1 + 1e-9));
        rgx_fold(&x, box);
        CHECK(x.r[0].x < -0.5 * box[0] * (1 - 1e-8) &&
                  x.r[0].y < 0.5 * box[1] && x.r[0].y > 0.49 * box[1] &&
                  x.r[0].z < -0.5 * box[2] * (1 - 1e-8),
              "folded per axis: %.17g %.17g %.17g", x.r[0].x, x.r[0].y,
              x.r[0].z);
        CHECK(x.r[1].z == -3.875, "the edge -LZ/2 stays: %.17g", x.r[1].z);
    }
    rgx_free(&x);
    free(text);
    /* a Lattice with a shear component: one line naming it */
    const char *tilt = "2\nLattice=\"10 0 0 1 10 0 0 0 9\" "
                       "Properties=pos:R:3\n0 0 0\n2 0 0\n";
    err[0] = '\0';
    CHECK(rgx_parse(tilt, strlen(tilt), &x, err, sizeof err) ==
                  RG_ERR_FORMAT &&
              strstr(err, "not diagonal") && !strchr(err, '\n'),
          "tilted Lattice: %s", err);
    unlink(path);
    rmdir(dir);
}

static void t_xyz_refusals(void)
{
    static const char *const bad[] = {
        "",
        "x\n",
        "2\n",
        "2\nProperties=pos:R:3\n0 0 0\n1.5 0 0\n",
        /* a box must be rectangular (diagonal Lattice), every side > 0 */
        "2\nLattice=\"10 0 0 0 10 0.5 0 0 9\" Properties=pos:R:3\n0 0 0\n2 0 0\n",
        "2\nLattice=\"10 0 0 0 0 0 0 0 9\" Properties=pos:R:3\n0 0 0\n2 0 0\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\"\n0 0 0\n2 0 0\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:R:2\n0 0\n2 0\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:R:3\n0 0 0\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:R:3\n0 0 0\n2 0\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:R:3\n0 0 0\n2 0 nan\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:R:3\n0 0 0\n2 0 1e999\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:R:3\n0 0 0\n2 0 0\n9 9 9\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10 Properties=pos:R:3\n0 0 0\n2 0 0\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:R:3:pos:R:3\n0 0 0 0 0 0\n2 0 0 2 0 0\n",
        /* radius and mass > 0 (another radius: another species) */
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:R:3:radius:R:1\n0 0 0 0.5\n2 0 0 -1\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:R:3:mass:R:1\n0 0 0 0\n2 0 0 1\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\" N=3 Properties=pos:R:3\n0 0 0\n2 0 0\n",
        "1\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:R:3\n0 0 0\n",
        "2\nLattice=\"-10 0 0 0 -10 0 0 0 -10\" Properties=pos:R:3\n0 0 0\n2 0 0\n",
        "2\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:X:3\n0 0 0\n2 0 0\n",
        "99999999999999999999\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=pos:R:3\n",
    };
    char err[400];
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        rgx_config x;
        err[0] = '\0';
        int rc = rgx_parse(bad[k], strlen(bad[k]), &x, err, sizeof err);
        CHECK(rc != 0 && err[0] != '\0', "case %zu accepted: %s", k, bad[k]);
        CHECK(x.r == NULL, "case %zu: arrays left allocated", k);
    }
    const char *good = "2\r\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=species:S:1:pos:R:3:id:I:1\r\nA 5 5 5 1\r\nB 7 5 5 2\r\n\r\n";
    rgx_config x;
    CHECK(rgx_parse(good, strlen(good), &x, err, sizeof err) == 0, "%s", err);
    CHECK(x.N == 2 && x.r && x.r[0].x == 0.0 && x.r[1].x == 2.0 && !x.v && !x.w,
          "parsed wrongly");
    CHECK(x.nkind == 1 && x.kind_radius[0] == 0.5 && isnan(x.kind_mass[0]),
          "one kind of unit spheres, %d kinds", x.nkind);
    rgx_free(&x);
    /* a mixture: kinds by radius and mass, named by the species column */
    const char *mix = "3\nLattice=\"10 0 0 0 10 0 0 0 10\" Properties=species:S:1:pos:R:3:radius:R:1:mass:R:1\nbig 5 5 5 1 8\nsmall 7 5 5 0.5 1\nbig 2 5 5 1 8\n";
    CHECK(rgx_parse(mix, strlen(mix), &x, err, sizeof err) == 0, "%s", err);
    CHECK(x.nkind == 2 && strcmp(x.kind_name[0], "big") == 0 &&
              x.kind_radius[0] == 1.0 && x.kind_mass[0] == 8.0 &&
              strcmp(x.kind_name[1], "small") == 0 && x.kind[0] == 0 &&
              x.kind[1] == 1 && x.kind[2] == 0,
          "the kinds of a mixture: %d", x.nkind);
    rgx_free(&x);
}

/* ------------------------------------------------------------------ */
/* regression inputs: tests/regress/<reader>-<name>                    */

static long feed_xyz(const char *text, size_t len, char *err, size_t errlen)
{
    rgx_config x;
    if (rgx_parse(text, len, &x, err, errlen) != 0) return 0;
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = x.N;
    c.p.phi = x.N * (M_PI / 6.0) / (x.box[0] * x.box[1] * x.box[2]);
    c.p.shear = 0.0;
    c.warmup = 0;
    c.collisions = 10;
    long steps = 0;
    if (rgrun_config_check(&c, err, errlen) == RG_OK) {
        double L = rgs_box_side(c.p.N, c.p.phi);
        rgx_fold(&x, RGT_CUBE(L));
        size_t n = (size_t)x.N;
        rg_vec3 *z = calloc(n, sizeof *z);
        rg_run *r = NULL;
        if (z && rgrun_create_state(&c, x.r, x.v ? x.v : z, x.w ? x.w : z, &r,
                                    err, errlen) == RG_OK) {
            /* must end, succeed or fail, within a bounded number of events */
            rg_status st;
            while ((st = rgrun_advance(r, 1 << 16)) == RG_OK && steps < 2000)
                steps++;
            if (st == RG_OK) steps = -1;
        }
        rgrun_destroy(r);
        free(z);
    }
    rgx_free(&x);
    return steps;
}

/* NUL-separated arguments, as the command-line fuzzer gives them */
static void feed_cli(const char *text, size_t len)
{
    char *copy = malloc(len + 1);
    char *argv[65];
    int argc = 0;
    memcpy(copy, text, len);
    copy[len] = '\0';
    for (size_t k = 0; k <= len && argc < 64;) {
        argv[argc++] = copy + k;
        k += strlen(copy + k) + 1;
    }
    argv[argc] = NULL;
    static cli_run_opts o;
    char err[8800];
    if (cli_opts_parse(argc, argv, &o, err, sizeof err) == RG_OK) {
        rgrun_config_check(&o.c, err, sizeof err);
    }
    free(copy);
}

static void t_regress(void)
{
    const char *dir = "tests/regress";
    DIR *d = opendir(dir);
    CHECK(d != NULL, "cannot open %s (run from the repository root): %s", dir,
          strerror(errno));
    if (!d) return;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' || strcmp(e->d_name, "README") == 0) continue;
        char path[600], *text = NULL, err[600];
        size_t len = 0;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat sb;
        if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode)) continue; /* pending/ */
        if (rgd_read(path, 1 << 26, &text, &len, err, sizeof err) != RG_OK) {
            CHECK(0, "%s", err);
            continue;
        }
        n++;
        if (strncmp(e->d_name, "checkpoint-", 11) == 0) {
            fix_checksum((unsigned char *)text, len);
            rg_run *r = NULL;
            rg_status st =
                rgck_decode(text, len, path, &r, NULL, err, sizeof err);
            if (st == RG_OK) rgrun_advance(r, 1000);
            rgrun_destroy(r);
            /* crafted engine states must reach the engine's own checks: a
             * change of the run state's layout that stops them earlier
             * would leave the engine's refusal untested */
            if (strstr(e->d_name, "cross-dir") || strstr(e->d_name, "orig-index"))
                CHECK(st != RG_OK && strstr(err, "engine state") != NULL,
                      "%s: not refused by the engine: %s", path,
                      st == RG_OK ? "accepted" : err);
        } else if (strncmp(e->d_name, "xyz-", 4) == 0) {
            long steps = feed_xyz(text, len, err, sizeof err);
            CHECK(steps >= 0, "%s: the run did not end", path);
        } else if (strncmp(e->d_name, "ini-", 4) == 0) {
            static cli_run_opts o;
            cli_run_defaults(&o);
            cli_run_ini(text, path, &o, err, sizeof err);
        } else if (strncmp(e->d_name, "cli-", 4) == 0) {
            feed_cli(text, len);
        } else {
            CHECK(0, "%s: unknown reader (want checkpoint-, xyz-, ini-, cli-)",
                  path);
        }
        free(text);
    }
    closedir(d);
    fprintf(stderr, "  %d regression inputs fed to their readers\n", n);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"round_trip_shear", t_round_trip_shear},
        {"round_trip_cooling", t_round_trip_cooling},
        {"round_trip_tc", t_round_trip_tc},
        {"round_trip_state", t_round_trip_state},
        {"checkpoint_decode", t_checkpoint_decode},
        {"checkpoint_corrupt", t_checkpoint_corrupt},
        {"checkpoint_valid_sum", t_checkpoint_valid_sum},
        {"checkpoint_huge_n", t_checkpoint_huge_n},
        {"checkpoint_atomic", t_checkpoint_atomic},
        {"collapse", t_collapse},
        {"no_false_collapse", t_no_false_collapse},
        {"nan_hook", t_nan_hook},
        {"xyz_round_trip", t_xyz_round_trip},
        {"xyz_refusals", t_xyz_refusals},
        {"xyz_box", t_xyz_box},
        {"regress", t_regress},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
