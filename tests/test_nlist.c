/*
 * test_nlist.c - the neighbour-list engine (rg_params.nlist, rgs_nlist).
 *
 * Its lists must hold every pair whose shells overlap (rgs_check verifies
 * that and the lists' symmetry, every few hundred events); its collisions
 * must be those of the cell engine from the same state (the same pairs at
 * the same times, to round-off, until chaos parts them); both pair-test
 * kernels give the same bits; a restored engine has a bit-identical future;
 * mixtures contact at rad_i + rad_j; and the equilibrium it reaches has the
 * Carnahan-Starling pressure and the Enskog collision rate. The choice
 * itself: automatic from RG_NLIST_PHI on without shear, never under shear.
 * All seeds are fixed.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "sim.h"

static rg_params params(int N, double phi, double e, double beta, int nlist,
                        uint64_t seed)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = N;
    p.phi = phi;
    p.e = e;
    p.beta = beta;
    p.shear = 0.0;
    p.seed = seed;
    p.nlist = nlist;
    return p;
}

static rg_sim *make(const rg_params *p)
{
    char err[256] = "";
    rg_sim *s = NULL;
    rg_status st = rgs_create(p, &s, err, sizeof err);
    CHECK(st == RG_OK, "rgs_create: %s", err);
    return st == RG_OK ? s : NULL;
}

/* a binary mixture 1:2 in diameter, masses 1:8, equal numbers */
static rg_mixture mix2;
static void set_mix(rg_params *p)
{
    rgs_mixture_init(&mix2, 2, p);
    mix2.sp[0].fraction = mix2.sp[1].fraction = 0.5;
    mix2.sp[1].diameter = 2.0;
    mix2.sp[1].mass = 8.0;
    p->mix = &mix2;
}

/* run n events, the full checker every `every` events */
static int run_checked(rg_sim *s, long n, int every)
{
    char msg[256];
    for (long k = 1; k <= n; k++) {
        if (rgs_step(s, NULL) != RG_OK) {
            CHECK(0, "stopped at event %ld: %s", k, rgs_error(s));
            return 0;
        }
        if (k % every == 0 && rgs_check(s, msg, sizeof msg) != RG_OK) {
            CHECK(0, "event %ld: %s", k, msg);
            return 0;
        }
    }
    return 1;
}

/* ------------------------------------------------------------------ */

static void t_choice(void)
{
    rg_params p = params(1000, RG_NLIST_PHI, 1.0, -1.0, 0, 1);
    rg_sim *s = make(&p);
    if (s) CHECK(rgs_nlist(s) == 1 && rgs_nlist_skin(s) > 0.0,
                 "automatic: no lists at phi %g", p.phi);
    rgs_destroy(s);
    p.phi = 0.5 * RG_NLIST_PHI;
    s = make(&p);
    if (s) CHECK(rgs_nlist(s) == 0, "automatic: lists at phi %g", p.phi);
    rgs_destroy(s);
    p.nlist = 1;
    s = make(&p);
    if (s) CHECK(rgs_nlist(s) == 1, "on: no lists at phi %g", p.phi);
    rgs_destroy(s);
    p = params(1000, 0.45, 1.0, -1.0, -1, 1);
    s = make(&p);
    if (s) CHECK(rgs_nlist(s) == 0, "off: lists anyway");
    rgs_destroy(s);
    p.nlist = 1;
    p.shear = 1.0;
    s = make(&p);
    if (s) CHECK(rgs_nlist(s) == 0, "lists under shear");
    rgs_destroy(s);
    p.nlist = 2;
    char err[256] = "";
    CHECK(rgs_params_check(&p, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "nlist") != NULL,
          "nlist 2 accepted (%s)", err);
}

/* the checker (lists complete and symmetric, particles in their shells,
 * no overlaps) through many rebuilds, dense and dilute, one species and
 * a mixture, and a box of only 3 cells a side */
static void t_invariants(void)
{
    rg_params p = params(1000, 0.45, 1.0, -1.0, 1, 11);
    rg_sim *s = make(&p);
    if (s) run_checked(s, 100000, 997);
    rgs_destroy(s);
    p = params(1000, 0.05, 0.9, 0.2, 1, 12);
    s = make(&p);
    if (s) run_checked(s, 50000, 499);
    rgs_destroy(s);
    p = params(1000, 0.4, 0.95, -1.0, 1, 13);
    set_mix(&p);
    s = make(&p);
    if (s) {
        CHECK(rgs_nlist(s) == 1, "mixture without lists");
        run_checked(s, 100000, 997);
    }
    rgs_destroy(s);
    p = params(64, 0.3, 1.0, -1.0, 1, 14);
    s = make(&p);
    if (s) {
        CHECK(rgs_nlist(s) == 1 && rgs_cells_per_side(s) == 3,
              "small box: lists %d, %d cells a side", rgs_nlist(s),
              rgs_cells_per_side(s));
        run_checked(s, 30000, 101);
    }
    rgs_destroy(s);
}

/* The same state in the cell engine and the lists' engine: the same
 * collisions, pair for pair, at the same times to round-off (events other
 * than collisions differ: crossings against shell exits). */
static void same_collisions(rg_params p, int ncoll, double tol)
{
    rg_params q = p;
    p.nlist = -1;
    q.nlist = 1;
    rg_sim *a = make(&p), *b = make(&q);
    if (!a || !b) goto done;
    CHECK(rgs_nlist(a) == 0 && rgs_nlist(b) == 1, "engines %d %d",
          rgs_nlist(a), rgs_nlist(b));
    for (int c = 0; c < ncoll; c++) {
        rg_event ea, eb;
        do {
            if (rgs_step(a, &ea) != RG_OK) goto done;
        } while (ea.kind != RG_EV_COLLISION);
        do {
            if (rgs_step(b, &eb) != RG_OK) goto done;
        } while (eb.kind != RG_EV_COLLISION);
        int same = (ea.i == eb.i && ea.j == eb.j) ||
                   (ea.i == eb.j && ea.j == eb.i);
        double dt = fabs(ea.t - eb.t) / (fabs(ea.t) + 1e-300);
        if (!same || !(dt <= tol) ||
            !(fabs(ea.dE - eb.dE) <= 1e-6 * (fabs(ea.dE) + 1e-12))) {
            CHECK(0, "collision %d: cells {%d,%d} at %.17g, lists {%d,%d} at "
                  "%.17g", c, ea.i, ea.j, ea.t, eb.i, eb.j, eb.t);
            goto done;
        }
    }
done:
    rgs_destroy(a);
    rgs_destroy(b);
}

static void t_same_collisions(void)
{
    same_collisions(params(500, 0.45, 1.0, -1.0, 0, 21), 300, 1e-9);
    same_collisions(params(500, 0.38, 0.8, 0.4, 0, 22), 300, 1e-9);
    same_collisions(params(800, 0.1, 0.9, 0.0, 0, 23), 300, 1e-9);
    rg_params p = params(600, 0.4, 0.9, 0.0, 0, 24);
    set_mix(&p);
    same_collisions(p, 300, 1e-9);
}

/* FNV-1a of an event stream and the final state */
static uint64_t stream_hash(const rg_params *p, int kernel, long n)
{
    rg_sim *s = make(p);
    if (!s) return 0;
    CHECK(rgs_set_simd(s, kernel) == kernel, "kernel %d unavailable", kernel);
    uint64_t h = 0xcbf29ce484222325ULL;
#define MIX(x)                                                              \
    do {                                                                    \
        uint64_t u_;                                                        \
        double d_ = (x);                                                    \
        memcpy(&u_, &d_, sizeof u_);                                        \
        h = (h ^ u_) * 0x100000001b3ULL;                                    \
    } while (0)
    for (long k = 0; k < n; k++) {
        rg_event ev;
        if (rgs_step(s, &ev) != RG_OK) break;
        MIX(ev.t);
        MIX((double)ev.i);
        MIX((double)ev.j);
        MIX((double)ev.kind);
        MIX(ev.impulse.x);
    }
    int N = rgs_N(s);
    rg_vec3 *r = malloc((size_t)N * sizeof *r);
    rgs_state(s, r, NULL, NULL);
    for (int i = 0; i < N; i++) MIX(r[i].x + r[i].y + r[i].z);
#undef MIX
    free(r);
    rgs_destroy(s);
    return h;
}

static void t_kernels_same_bits(void)
{
#ifdef __SSE2__
    rg_params p = params(1000, 0.45, 0.95, 0.3, 1, 31);
    CHECK(stream_hash(&p, 0, 60000) == stream_hash(&p, 1, 60000),
          "one by one and SSE2 pairs differ (one species)");
    set_mix(&p);
    CHECK(stream_hash(&p, 0, 60000) == stream_hash(&p, 1, 60000),
          "one by one and SSE2 pairs differ (mixture)");
#else
    SKIP("no SSE2 kernel in this build");
#endif
}

static int same_state(const rg_sim *a, const rg_sim *b)
{
    int N = rgs_N(a);
    size_t bytes = (size_t)N * sizeof(rg_vec3);
    rg_vec3 *x = malloc(3 * bytes), *y = malloc(3 * bytes);
    rgs_state(a, x, x + N, x + 2 * N);
    rgs_state(b, y, y + N, y + 2 * N);
    int same = memcmp(x, y, 3 * bytes) == 0 && rgs_time(a) == rgs_time(b) &&
               rgs_collisions(a) == rgs_collisions(b) &&
               rgs_events(a) == rgs_events(b);
    free(x);
    free(y);
    return same;
}

/* grows: the lists must have grown (a blob of a larger capacity than a
 * new engine's) */
static void round_trip(rg_params p, int grows)
{
    char err[256] = "";
    rg_sim *a = make(&p), *b = NULL;
    if (!a) return;
    size_t bytes0 = rgs_bytes(a);
    for (int k = 0; k < 30011; k++) rgs_step(a, NULL);
    rgs_rebase(a);
    for (int k = 0; k < 1234; k++) rgs_step(a, NULL);
    if (grows)
        CHECK(rgs_bytes(a) > bytes0, "the lists did not grow (%zu bytes)",
              bytes0);
    size_t n = rgs_raw_size(a);
    unsigned char *buf = malloc(n);
    rgs_raw_write(a, buf);
    p.seed += 1000; /* the restored state must not depend on the seed */
    b = make(&p);
    if (b) {
        CHECK(rgs_raw_read(b, buf, n, err, sizeof err) == RG_OK, "%s", err);
        CHECK(same_state(a, b), "restored state differs");
        for (int k = 0; k < 40009; k++) {
            rgs_step(a, NULL);
            rgs_step(b, NULL);
        }
        CHECK(same_state(a, b), "futures differ after 40009 events");
        CHECK(rgs_check(b, err, sizeof err) == RG_OK, "%s", err);
    }
    /* a cell engine refuses the blob, and a truncated one is refused */
    rg_params q = p;
    q.nlist = -1;
    rg_sim *c = make(&q);
    if (c) {
        err[0] = '\0';
        CHECK(rgs_raw_read(c, buf, n, err, sizeof err) == RG_ERR_STATE &&
                  strstr(err, "neighbour") != NULL,
              "the cell engine took a blob with lists (%s)", err);
    }
    rgs_destroy(c);
    rg_sim *d = make(&p);
    if (d) {
        err[0] = '\0';
        CHECK(rgs_raw_read(d, buf, n - 4, err, sizeof err) == RG_ERR_STATE,
              "a truncated blob was taken");
    }
    rgs_destroy(d);
    free(buf);
    rgs_destroy(a);
    rgs_destroy(b);
}

static void t_raw_round_trip(void)
{
    round_trip(params(700, 0.45, 0.97, 0.1, 1, 41), 0);
    /* strongly inelastic: clusters grow the lists after the start */
    round_trip(params(700, 0.40, 0.5, 0.1, 1, 41), 1);
    rg_params p = params(600, 0.4, 0.9, 0.0, 1, 42);
    set_mix(&p);
    round_trip(p, 0);
}

/* elastic collisions keep the energy and the momentum */
static void t_conservation(void)
{
    rg_params p = params(1000, 0.45, 1.0, 1.0, 1, 51); /* rough, elastic */
    rg_sim *s = make(&p);
    if (!s) return;
    int N = rgs_N(s);
    rg_vec3 *v = malloc((size_t)N * sizeof *v), *w = malloc((size_t)N * sizeof *w);
    double E0 = 0, E1 = 0, P1[3] = {0, 0, 0};
    double I = rgs_inertia(s, 0);
    rgs_state(s, NULL, v, w);
    for (int i = 0; i < N; i++)
        E0 += 0.5 * (rgv_norm2(v[i]) + I * rgv_norm2(w[i]));
    for (int k = 0; k < 200000; k++) rgs_step(s, NULL);
    rgs_state(s, NULL, v, w);
    for (int i = 0; i < N; i++) {
        E1 += 0.5 * (rgv_norm2(v[i]) + I * rgv_norm2(w[i]));
        P1[0] += v[i].x, P1[1] += v[i].y, P1[2] += v[i].z;
    }
    CHECK_NEAR(E1 / E0, 1.0, 1e-10, "energy");
    double pmax = fmax(fabs(P1[0]), fmax(fabs(P1[1]), fabs(P1[2])));
    CHECK(pmax < 1e-9 * sqrt(E0), "momentum %g", pmax);
    free(v);
    free(w);
    rgs_destroy(s);
}

/* Equilibrium of elastic smooth spheres with the lists: the collisional
 * virial gives Z = 1 + sum(r_ij . dp_i) / (3 N T t), the collision rate
 * nu = 2 collisions / (N t); at phi 0.3 Z must be Carnahan-Starling's and
 * nu Enskog's 4 chi n sqrt(pi T) (chi = (1 - phi/2) / (1 - phi)^3) to
 * 0.5 % and 1 %; at 0.45 both give the same contact value g(1+) (an exact
 * identity of hard spheres in equilibrium), to 0.3 %. */
static void equilibrium(double phi, int check_cs)
{
    enum { NRUN = 4 };
    double Z[NRUN], R[NRUN], G[NRUN];
    int N = 2000;
    for (int k = 0; k < NRUN; k++) {
        rg_params p = params(N, phi, 1.0, -1.0, 1, 61 + (uint64_t)k);
        rg_sim *s = make(&p);
        if (!s) return;
        CHECK(rgs_nlist(s) == 1, "no lists");
        uint64_t warm = 50 * (uint64_t)N / 2, meas = 400 * (uint64_t)N / 2;
        while (rgs_collisions(s) < warm) rgs_step(s, NULL);
        rgs_rebase(s);
        double t0 = rgs_time(s), vir = 0.0;
        uint64_t c0 = rgs_collisions(s);
        while (rgs_collisions(s) - c0 < meas) {
            rg_event ev;
            if (rgs_step(s, &ev) != RG_OK) break;
            if (ev.kind == RG_EV_COLLISION) vir += rgv_dot(ev.rij, ev.impulse);
        }
        double t = rgs_time(s) - t0, L = rgs_L(s), n = N / (L * L * L);
        rg_vec3 *v = malloc((size_t)N * sizeof *v);
        rgs_state(s, NULL, v, NULL);
        double T = 0.0;
        for (int i = 0; i < N; i++) T += rgv_norm2(v[i]);
        T /= 3.0 * N;
        free(v);
        Z[k] = 1.0 + vir / (3.0 * N * T * t);
        double nu = 2.0 * (double)(rgs_collisions(s) - c0) / (N * t);
        double chi = (1.0 - 0.5 * phi) / pow(1.0 - phi, 3.0);
        R[k] = nu / (4.0 * chi * n * sqrt(M_PI * T));
        G[k] = ((Z[k] - 1.0) / (4.0 * phi)) / (nu / (4.0 * n * sqrt(M_PI * T)));
        rgs_destroy(s);
    }
    double zm = 0, rm = 0, gm = 0;
    for (int k = 0; k < NRUN; k++) zm += Z[k] / NRUN, rm += R[k] / NRUN,
                                   gm += G[k] / NRUN;
    double zcs = (1 + phi + phi * phi - phi * phi * phi) / pow(1 - phi, 3.0);
    fprintf(stderr, "  phi %g: Z %.5f (Carnahan-Starling %.5f), nu/nu_Enskog "
            "%.5f, g(1+) virial / rate %.5f\n", phi, zm, zcs, rm, gm);
    CHECK_NEAR(gm, 1.0, 0.003, "virial vs collision-rate contact value");
    if (check_cs) {
        CHECK_NEAR(zm / zcs, 1.0, 0.005, "Z / Z_CS");
        CHECK_NEAR(rm, 1.0, 0.01, "collision rate / Enskog");
    }
}

static void t_equilibrium(void)
{
    equilibrium(0.3, 1);
    equilibrium(0.45, 0);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"nlist_choice", t_choice},
        {"nlist_invariants", t_invariants},
        {"nlist_same_collisions", t_same_collisions},
        {"nlist_kernels_same_bits", t_kernels_same_bits},
        {"nlist_raw_round_trip", t_raw_round_trip},
        {"nlist_conservation", t_conservation},
        {"nlist_equilibrium", t_equilibrium},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
