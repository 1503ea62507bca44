/*
 * test_poly.c - continuous polydispersity: every particle its own diameter
 * and mass.
 *
 * The draws (rgs_mixture_sizes) against the distributions' own moments:
 * uniform and log-normal of a given mean and relative width, the cut, the
 * mass laws (d^3, equal), the same draws for the same seed.
 *
 * The engine with per-particle sizes given (diameter_of, mass_of drawn
 * here): every collision conserves the pair's momentum and its angular
 * momentum about the contact point, and changes the kinetic energy by the
 * closed form of the rule (normal part -(1 - e^2) m_ij (n.g)^2 / 2,
 * tangential part -(1 - beta^2) |g_t|^2 / (2 K) with this pair's reduced
 * mass and K), all from the test's own arrays, never the engine's; an
 * all-pairs reference (contact at (d_i + d_j)/2 over every periodic and
 * Lees-Edwards image) finds each next collision; slots re-sorted many times
 * keep their own sizes; the dense states (phi 0.4 at log-normal width 0.2).
 *
 * Physics: an elastic log-normal gas shares one temperature between size
 * classes (equipartition, exact in equilibrium), started with its large
 * half four times hotter; its pressure against the BMCSL equation through
 * the moments xi_k = (pi/6) n <d^k> of the actual diameters (1 %).
 *
 * The run layer: a polydisperse run's state (rgrun_raw_write) resumes bit
 * for bit, drawn from the seed and given per particle (an XYZ file's); a
 * discrete mixture's state in format 4 (1RGSRUN4, without polydispersity)
 * reads and goes on bit for bit.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "collide.h"
#include "harness.h"
#include "rng.h"
#include "run.h"
#include "sim.h"
#include "vec.h"

#ifndef PCPP
#define PCPP 400.0 /* collisions per particle of the pressure measurement */
#endif

static double vnorm(rg_vec3 a) { return sqrt(rgv_norm2(a)); }

static double dmax_of(const double *d, int n)
{
    double x = 0.0;
    for (int i = 0; i < n; i++) x = fmax(x, d[i]);
    return x;
}

/* one species of the given distribution, every pair with p's law */
static void poly_table(rg_mixture *m, const rg_params *p, int dist,
                       double width, double dmin, double dmax)
{
    rgs_mixture_init(m, 1, p);
    m->sp[0].dist = dist;
    m->sp[0].width = width;
    m->sp[0].dmin = dmin;
    m->sp[0].dmax = dmax;
}

static void moments(const double *d, int n, double mom[4])
{
    for (int k = 0; k < 4; k++) mom[k] = 0.0;
    for (int i = 0; i < n; i++)
        for (int k = 1; k < 4; k++) mom[k] += pow(d[i], k) / n;
}

/* ------------------------------------------------------------------ */
/* draws                                                                */

static void t_draw_moments(void)
{
    enum { N = 200000 };
    double *d = malloc(2 * N * sizeof *d);
    rg_params p;
    rgs_params_default(&p);
    p.N = N, p.seed = 5;
    char err[200];
    /* uniform of mean 1, width w: <d^2> = 1 + w^2, <d^3> = 1 + 3 w^2;
     * log-normal: <d^k> = exp(k mu + k^2 s^2 / 2), s^2 = ln(1 + w^2),
     * mu = -s^2 / 2: <d^2> = 1 + w^2, <d^3> = (1 + w^2)^3 */
    static const int dist[2] = {RG_DIST_UNIFORM, RG_DIST_LOGNORMAL};
    for (int k = 0; k < 2; k++) {
        double w = 0.2;
        rg_mixture m;
        poly_table(&m, &p, dist[k], w, 0.0, 0.0);
        p.mix = &m;
        CHECK(rgs_mixture_sizes(&p, d, d + N, err, sizeof err) == 0, "%s", err);
        double mom[4];
        moments(d, N, mom);
        double s2 = log1p(w * w);
        double m2 = 1 + w * w, m3 = k == 0 ? 1 + 3 * w * w : exp(3 * s2);
        /* standard errors: sd(d^k) / sqrt(N), at most ~ 3 k w / sqrt(N) */
        double tol = 5.0 * 3.0 * w / sqrt(N);
        CHECK_NEAR(mom[1], 1.0, tol, "<d>");
        CHECK_NEAR(mom[2], m2, 2 * tol, "<d^2>");
        CHECK_NEAR(mom[3], m3, 3 * tol, "<d^3>");
        double lo = 1e9, hi = 0, mmax = 0;
        for (int i = 0; i < N; i++) {
            lo = fmin(lo, d[i]), hi = fmax(hi, d[i]);
            mmax = fmax(mmax, fabs(d[N + i] / (d[i] * d[i] * d[i]) - 1.0));
        }
        if (k == 0) {
            CHECK(lo >= 1 - sqrt(3) * w && hi <= 1 + sqrt(3) * w,
                  "uniform range [%g, %g]", lo, hi);
            CHECK(lo < 1 - 0.99 * sqrt(3) * w && hi > 1 + 0.99 * sqrt(3) * w,
                  "uniform range covered [%g, %g]", lo, hi);
        }
        CHECK(mmax < 1e-14, "mass d^3: off by %g", mmax);
        fprintf(stderr, "  %s: <d> %.5f <d^2> %.5f (%.5f) <d^3> %.5f (%.5f)\n",
                k ? "lognormal" : "uniform", mom[1], mom[2], m2, mom[3], m3);
    }
    /* the cut, the equal-mass law, the same draws for the same seed */
    rg_mixture m;
    poly_table(&m, &p, RG_DIST_LOGNORMAL, 0.3, 0.8, 1.3);
    m.sp[0].mass_law = RG_MASS_EQUAL;
    m.sp[0].mass = 2.0;
    p.mix = &m;
    CHECK(rgs_mixture_sizes(&p, d, d + N, err, sizeof err) == 0, "%s", err);
    int out = 0, mass = 0;
    for (int i = 0; i < N; i++) {
        out += d[i] < 0.8 || d[i] > 1.3;
        mass += d[N + i] != 2.0;
    }
    CHECK(out == 0 && mass == 0, "%d outside the cut, %d of another mass", out,
          mass);
    double *e = malloc(2 * N * sizeof *e);
    rgs_mixture_sizes(&p, e, e + N, err, sizeof err);
    CHECK(memcmp(d, e, 2 * N * sizeof *d) == 0, "the same seed, other draws");
    p.seed = 6;
    rgs_mixture_sizes(&p, e, e + N, err, sizeof err);
    CHECK(memcmp(d, e, N * sizeof *d) != 0, "another seed, the same draws");
    free(d);
    free(e);
}

/* refused tables: each with a message naming the field */
static void t_draw_refused(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 1000, p.phi = 0.2;
    struct {
        int dist;
        double w, lo, hi;
        const char *word;
    } bad[] = {
        {RG_DIST_UNIFORM, 0.6, 0, 0, "width"},   /* above 1/sqrt(3) */
        {RG_DIST_LOGNORMAL, 0.0, 0, 0, "width"},
        {RG_DIST_LOGNORMAL, 1.5, 0, 0, "width"},
        {RG_DIST_LOGNORMAL, 0.2, 1.1, 0, "cut"}, /* dmin above the mean */
        {RG_DIST_LOGNORMAL, 0.2, 0, 0.9, "cut"},
        {7, 0.2, 0, 0, "distribution"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        rg_mixture m;
        poly_table(&m, &p, bad[k].dist, bad[k].w, bad[k].lo, bad[k].hi);
        p.mix = &m;
        char err[200] = "";
        CHECK(rgs_params_check(&p, err, sizeof err) == RG_ERR_PARAM &&
                  strstr(err, bad[k].word),
              "case %zu: '%s'", k, err);
    }
}

/* ------------------------------------------------------------------ */
/* the engine                                                           */

typedef struct {
    int N;
    double *d, *m, *I; /* the test's own sizes, masses, inertias by id */
    int *sp;           /* species by id (ids in species order) */
} sizes;

/* N particles in two species (kappa 0.4 and 2/3), diameters log-uniform in
 * [dlo, dhi], masses log-uniform in [0.2, 5] d^3 (not d^3: every pair its
 * own mass ratio), given to the engine per particle */
static void random_sizes(sizes *z, rg_mixture *m, const rg_params *p,
                         double dlo, double dhi, uint64_t seed)
{
    int N = p->N;
    z->N = N;
    z->d = malloc((size_t)N * sizeof *z->d);
    z->m = malloc((size_t)N * sizeof *z->m);
    z->I = malloc((size_t)N * sizeof *z->I);
    z->sp = malloc((size_t)N * sizeof *z->sp);
    rgs_mixture_init(m, 2, p);
    m->sp[0].kappa = 0.4;
    m->sp[1].kappa = 2.0 / 3.0;
    m->pair[0][1].e = m->pair[1][0].e = 0.7;
    m->pair[1][1].beta = 0.8;
    m->pair[0][0].mu = 0.3; /* Walton's rule on one pair */
    rg_rng g;
    rgrng_seed(&g, seed);
    for (int i = 0; i < N; i++) {
        z->sp[i] = i < N / 2 ? 0 : 1;
        z->d[i] = dlo * exp(rgrng_uniform(&g) * log(dhi / dlo));
        z->m[i] = z->d[i] * z->d[i] * z->d[i] * 0.2 * exp(rgrng_uniform(&g) *
                                                          log(25.0));
        z->I[i] = 0.25 * m->sp[z->sp[i]].kappa * z->m[i] * z->d[i] * z->d[i];
    }
    m->diameter_of = z->d;
    m->mass_of = z->m;
}

static void sizes_free(sizes *z)
{
    free(z->d), free(z->m), free(z->I), free(z->sp);
}

static rg_sim *make(rg_params *p, const rg_mixture *m)
{
    p->mix = m;
    rg_sim *s = NULL;
    char err[256] = "";
    rg_status st = rgs_create(p, &s, err, sizeof err);
    CHECK(st == RG_OK, "rgs_create: %s", err);
    return st == RG_OK ? s : NULL;
}

/* every collision of a polydisperse gas without shear: the pair's momentum,
 * its angular momentum about the contact point and its energy change in
 * closed form (from the velocities just before, the test's masses and
 * inertias and the pair's law) */
static void t_engine_invariants(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 300, p.phi = 0.2, p.e = 0.85, p.beta = 0.3, p.shear = 0.0,
    p.seed = 3;
    rg_mixture m;
    sizes z;
    random_sizes(&z, &m, &p, 0.5, 1.6, 77);
    rg_sim *s = make(&p, &m);
    if (!s) {
        sizes_free(&z);
        return;
    }
    size_t n = (size_t)p.N;
    rg_vec3 *v0 = malloc(n * sizeof *v0), *w0 = malloc(n * sizeof *w0),
            *v1 = malloc(n * sizeof *v1), *w1 = malloc(n * sizeof *w1);
    int ncoll = 0, bad = 0, slid = 0;
    double worst[4] = {0, 0, 0, 0};
    rgs_state(s, NULL, v0, w0);
    while (ncoll < 6000 && !bad) {
        rg_event ev;
        if (rgs_step(s, &ev) != RG_OK) {
            CHECK(0, "step failed: %s", rgs_error(s));
            break;
        }
        if (ev.kind != RG_EV_COLLISION) continue;
        rgs_state(s, NULL, v1, w1);
        int i = ev.i, j = ev.j;
        double sig = 0.5 * (z.d[i] + z.d[j]);
        rg_vec3 nv = rgv_scale(ev.rij, 1.0 / vnorm(ev.rij));
        double ri = 0.5 * z.d[i], rj = 0.5 * z.d[j];
        /* contact distance */
        worst[0] = fmax(worst[0], fabs(vnorm(ev.rij) / sig - 1.0));
        /* momentum */
        rg_vec3 P0 = rgv_add(rgv_scale(v0[i], z.m[i]), rgv_scale(v0[j], z.m[j]));
        rg_vec3 P1 = rgv_add(rgv_scale(v1[i], z.m[i]), rgv_scale(v1[j], z.m[j]));
        double pscale = z.m[i] * vnorm(v0[i]) + z.m[j] * vnorm(v0[j]);
        worst[1] = fmax(worst[1], vnorm(rgv_sub(P1, P0)) / pscale);
        /* angular momentum about the contact point c: r_i - c = r_i n,
         * r_j - c = -r_j n */
        rg_vec3 L0 = rgv_add(
            rgv_add(rgv_scale(rgv_cross(rgv_scale(nv, ri), v0[i]), z.m[i]),
                    rgv_scale(rgv_cross(rgv_scale(nv, -rj), v0[j]), z.m[j])),
            rgv_add(rgv_scale(w0[i], z.I[i]), rgv_scale(w0[j], z.I[j])));
        rg_vec3 L1 = rgv_add(
            rgv_add(rgv_scale(rgv_cross(rgv_scale(nv, ri), v1[i]), z.m[i]),
                    rgv_scale(rgv_cross(rgv_scale(nv, -rj), v1[j]), z.m[j])),
            rgv_add(rgv_scale(w1[i], z.I[i]), rgv_scale(w1[j], z.I[j])));
        double lscale = pscale * sig + z.I[i] * vnorm(w0[i]) +
                        z.I[j] * vnorm(w0[j]);
        worst[2] = fmax(worst[2], vnorm(rgv_sub(L1, L0)) / lscale);
        /* energy: the closed form of the pair's rule */
        double E0 = 0.5 * (z.m[i] * rgv_norm2(v0[i]) + z.m[j] * rgv_norm2(v0[j]) +
                           z.I[i] * rgv_norm2(w0[i]) + z.I[j] * rgv_norm2(w0[j]));
        double E1 = 0.5 * (z.m[i] * rgv_norm2(v1[i]) + z.m[j] * rgv_norm2(v1[j]) +
                           z.I[i] * rgv_norm2(w1[i]) + z.I[j] * rgv_norm2(w1[j]));
        rg_vec3 g = rgv_sub(v0[i], v0[j]);
        g = rgv_sub(g, rgv_cross(rgv_add(rgv_scale(w0[i], ri),
                                         rgv_scale(w0[j], rj)), nv));
        double gn = rgv_dot(nv, g);
        rg_vec3 gt = rgv_axpy(g, -gn, nv);
        double mij = z.m[i] * z.m[j] / (z.m[i] + z.m[j]);
        double K = 1 / z.m[i] + 1 / z.m[j] + ri * ri / z.I[i] + rj * rj / z.I[j];
        const rg_contact *c = &m.pair[z.sp[i]][z.sp[j]];
        double dEn = -0.5 * (1 - c->e * c->e) * mij * gn * gn;
        double dE = E1 - E0, want;
        if (ev.slid) {
            /* sliding: J_t = -mu J_n t_hat, J_n = (1 + e) m_ij |gn| */
            double Jn = (1 + c->e) * mij * fabs(gn), gtn = vnorm(gt);
            double Jt = c->mu * Jn;
            want = dEn - Jt * gtn + 0.5 * K * Jt * Jt;
            slid++;
            CHECK(c->mu < HUGE_VAL, "slid with mu inf");
        } else {
            want = dEn - 0.5 * (1 - c->beta * c->beta) * rgv_norm2(gt) / K;
        }
        worst[3] = fmax(worst[3], fabs(dE - want) / E0);
        if (worst[1] > 1e-13 || worst[2] > 1e-13 || worst[3] > 1e-12 ||
            worst[0] > 1e-9) {
            CHECK(0, "collision %d {%d, %d}: |rij|/sig - 1 %g, dP %g, dL %g, "
                     "dE %.6g vs %.6g",
                  ncoll, i, j, worst[0], worst[1], worst[2], dE, want);
            bad = 1;
        }
        CHECK_NEAR(ev.dE, dE, 1e-11 * E0, "the event's dE");
        memcpy(v0, v1, n * sizeof *v0);
        memcpy(w0, w1, n * sizeof *w0);
        ncoll++;
    }
    fprintf(stderr, "  %d collisions (%d slid): contact %.2g, momentum %.2g, "
                    "angular momentum %.2g, energy %.2g\n",
            ncoll, slid, worst[0], worst[1], worst[2], worst[3]);
    CHECK(slid > 100, "sliding exercised: %d", slid);
    /* the engine's accessors give the particles' own values */
    double off = 0;
    for (int i = 0; i < p.N; i++)
        off = fmax(off, fabs(rgs_diameter(s, i) - z.d[i]) +
                            fabs(rgs_mass(s, i) - z.m[i]) +
                            fabs(rgs_inertia(s, i) / z.I[i] - 1.0));
    CHECK(off < 1e-15, "accessors off by %g", off);
    free(v0), free(w0), free(v1), free(w1);
    sizes_free(&z);
    rgs_destroy(s);
}

typedef struct {
    int i, j, k; /* pair, y image of j (-1, 0, 1) */
    double t;    /* time to contact */
} hit;

/* earliest contact of (i, j) at distance sig over all 27 images (the y
 * images carry the Lees-Edwards offset delta and velocity shear L) */
static int ref_pair(int i, int j, const rg_vec3 *r, const rg_vec3 *v,
                    double L, double shear, double delta, double sig, hit *h)
{
    int found = 0;
    for (int k = -1; k <= 1; k++)
        for (int a = -1; a <= 1; a++)
            for (int c = -1; c <= 1; c++) {
                rg_vec3 dr = rgv_sub(r[i], r[j]);
                dr.y -= k * L;
                dr.x -= k * delta;
                dr.x -= L * round(dr.x / L) + a * L;
                dr.z -= L * round(dr.z / L) + c * L;
                rg_vec3 dv = rgv_sub(v[i], v[j]);
                dv.x -= k * shear * L;
                double b = rgv_dot(dr, dv);
                if (b >= 0.0) continue;
                double cc = rgv_norm2(dr) - sig * sig, t;
                if (cc <= 0.0)
                    t = 0.0;
                else {
                    double D = b * b - rgv_norm2(dv) * cc;
                    if (D < 0.0) continue;
                    t = cc / (-b + sqrt(D));
                }
                if (!found || t < h->t) {
                    found = 1;
                    h->i = i, h->j = j, h->k = k, h->t = t;
                }
            }
    return found;
}

/* every collision against the all-pairs reference with the test's own
 * diameters; nsort re-sorts of the slots on the way must not matter */
static void brute(double shear, uint64_t seed)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 160, p.phi = 0.2, p.e = 0.9, p.beta = 0.0, p.shear = shear,
    p.seed = seed;
    rg_mixture m;
    sizes z;
    random_sizes(&z, &m, &p, 0.6, 1.8, seed + 100);
    rg_sim *s = make(&p, &m);
    if (!s) {
        sizes_free(&z);
        return;
    }
    /* both pair-test kernels: SSE2 pairs without shear, one by one with */
    int kernel = rgs_set_simd(s, shear > 0.0 ? 0 : 1);
    CHECK(kernel == (shear > 0.0 ? 0 : rgs_simd(s)), "kernel %d", kernel);
    int N = p.N, nacross = 0, ncoll = 600;
    double L = rgs_L(s);
    rg_vec3 *r = calloc((size_t)N, sizeof *r), *v = calloc((size_t)N, sizeof *v);
    for (int c = 0; c < ncoll; c++) {
        rgs_state(s, r, v, NULL);
        double t0 = rgs_time(s), delta = rgs_shear_offset(s);
        hit best = {-1, -1, 0, INFINITY};
        for (int i = 0; i < N; i++)
            for (int j = i + 1; j < N; j++) {
                hit h = {-1, -1, 0, INFINITY};
                if (ref_pair(i, j, r, v, L, shear, delta, 0.5 * (z.d[i] + z.d[j]),
                             &h) &&
                    h.t < best.t)
                    best = h;
            }
        rg_event ev;
        int got = 0;
        for (long q = 0; q < 1000000 && !got; q++) {
            if (rgs_step(s, &ev) != RG_OK) break;
            got = ev.kind == RG_EV_COLLISION;
        }
        int same = got && ((ev.i == best.i && ev.j == best.j) ||
                           (ev.i == best.j && ev.j == best.i));
        double tref = t0 + best.t;
        if (!same || fabs(ev.t - tref) > 1e-9 * fmax(1.0, fabs(tref))) {
            CHECK(0, "collision %d: engine {%d,%d} at %.17g, reference "
                     "{%d,%d} at %.17g",
                  c, got ? ev.i : -1, got ? ev.j : -1, got ? ev.t : (double)NAN,
                  best.i, best.j, tref);
            break;
        }
        nacross += ev.image != 0;
    }
    char msg[256];
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "checker: %s", msg);
    fprintf(stderr, "  shear %g, kernel %d: %d collisions, %d across the "
                    "boundary, cells %.3g wide (largest d %.3g)\n",
            shear, kernel, ncoll, nacross, L / rgs_cells_per_side(s),
            dmax_of(z.d, N));
    double dmax = dmax_of(z.d, N);
    CHECK(L / rgs_cells_per_side(s) >= dmax, "cells %g below d_max %g",
          L / rgs_cells_per_side(s), dmax);
    if (shear > 0) CHECK(nacross > 10, "images exercised: %d", nacross);
    free(r), free(v);
    sizes_free(&z);
    rgs_destroy(s);
}

static void t_engine_brute(void) { brute(0.0, 12); }
static void t_engine_brute_shear(void) { brute(1.0, 13); }

/* a long sheared run re-sorts its slots many times: each particle keeps
 * its own diameter (the checker tests every pair at r_i + r_j) and mass
 * (the momentum of an unsheared twin stays put) */
static void t_engine_resorted(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 1200, p.phi = 0.3, p.e = 0.9, p.beta = 0.2, p.shear = 0.0,
    p.seed = 8;
    rg_mixture m;
    sizes z;
    random_sizes(&z, &m, &p, 0.5, 1.5, 9);
    rg_sim *s = make(&p, &m);
    if (!s) {
        sizes_free(&z);
        return;
    }
    size_t n = (size_t)p.N;
    rg_vec3 *v = malloc(n * sizeof *v);
    rgs_state(s, NULL, v, NULL);
    rg_vec3 P0 = {0, 0, 0};
    double ps = 0;
    for (size_t i = 0; i < n; i++) {
        P0 = rgv_axpy(P0, z.m[i], v[i]);
        ps += z.m[i] * vnorm(v[i]);
    }
    char msg[256];
    for (int k = 0; k < 10; k++) {
        while (rgs_collisions(s) < (uint64_t)(k + 1) * 20 * n)
            if (rgs_step(s, NULL) != RG_OK) break;
        CHECK(rgs_check(s, msg, sizeof msg) == 0, "block %d: %s", k, msg);
    }
    rgs_state(s, NULL, v, NULL);
    rg_vec3 P1 = {0, 0, 0};
    for (size_t i = 0; i < n; i++) P1 = rgv_axpy(P1, z.m[i], v[i]);
    CHECK(vnorm(rgv_sub(P1, P0)) < 1e-10 * ps, "momentum moved by %g",
          vnorm(rgv_sub(P1, P0)) / ps);
    CHECK(rgs_collisions(s) >= 200 * n, "%llu collisions",
          (unsigned long long)rgs_collisions(s));
    free(v);
    sizes_free(&z);
    rgs_destroy(s);
}

/* dense polydisperse states: log-normal width 0.2 up to phi 0.45, uniform
 * width 0.15 at phi 0.45; the checker passes and the gas runs */
static void t_engine_dense(void)
{
    struct {
        int dist;
        double w, phi;
    } c[] = {{RG_DIST_LOGNORMAL, 0.2, 0.3},
             {RG_DIST_LOGNORMAL, 0.2, 0.4},
             {RG_DIST_LOGNORMAL, 0.2, 0.45},
             {RG_DIST_UNIFORM, 0.15, 0.45}};
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        rg_params p;
        rgs_params_default(&p);
        p.N = 2000, p.phi = c[k].phi, p.e = 1.0, p.beta = -1.0, p.shear = 0.0;
        rg_mixture m;
        poly_table(&m, &p, c[k].dist, c[k].w, 0.0, 0.0);
        rg_sim *s = make(&p, &m);
        if (!s) continue;
        char msg[256];
        CHECK(rgs_check(s, msg, sizeof msg) == 0, "phi %g: %s", c[k].phi, msg);
        double vol = 0, dmax = 0;
        for (int i = 0; i < p.N; i++) {
            double d = rgs_diameter(s, i);
            vol += M_PI / 6 * d * d * d;
            dmax = fmax(dmax, d);
        }
        double L = rgs_L(s);
        CHECK_NEAR(vol / (L * L * L), c[k].phi, 1e-12, "phi of the state");
        CHECK(L / rgs_cells_per_side(s) >= dmax, "cells %g below d_max %g",
              L / rgs_cells_per_side(s), dmax);
        while (rgs_collisions(s) < 3 * (uint64_t)p.N)
            if (rgs_step(s, NULL) != RG_OK) break;
        CHECK(rgs_collisions(s) >= 3 * (uint64_t)p.N &&
                  rgs_check(s, msg, sizeof msg) == 0,
              "phi %g: %s", c[k].phi, msg);
        rgs_destroy(s);
    }
}

/* ------------------------------------------------------------------ */
/* physics                                                              */

/* mean T = m C.C / 3 of each diameter quartile over samples */
#define NQ 4
static void quartiles(const rg_sim *s, int *q)
{
    int N = rgs_N(s);
    double *d = malloc((size_t)N * sizeof *d);
    for (int i = 0; i < N; i++) d[i] = rgs_diameter(s, i);
    for (int i = 0; i < N; i++) {
        int below = 0;
        for (int j = 0; j < N; j++) below += d[j] < d[i] || (d[j] == d[i] && j < i);
        q[i] = below * NQ / N;
    }
    free(d);
}

/* Elastic, smooth: the larger half starts four times hotter; after
 * relaxing every quartile of diameters has one temperature (exact in
 * equilibrium) */
static void t_phys_equipartition(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 1000, p.phi = 0.2, p.e = 1.0, p.beta = -1.0, p.shear = 0.0,
    p.seed = 21;
    rg_mixture m;
    poly_table(&m, &p, RG_DIST_LOGNORMAL, 0.25, 0.0, 0.0);
    rg_sim *s0 = make(&p, &m);
    if (!s0) return;
    int N = p.N;
    rg_vec3 *r = calloc((size_t)N, sizeof *r), *v = calloc((size_t)N, sizeof *v),
            *w = calloc((size_t)N, sizeof *w);
    int *q = malloc((size_t)N * sizeof *q);
    quartiles(s0, q);
    rgs_state(s0, r, v, w);
    rg_vec3 P = {0, 0, 0};
    double M = 0;
    for (int i = 0; i < N; i++) {
        if (q[i] >= NQ / 2) v[i] = rgv_scale(v[i], 2.0);
        P = rgv_axpy(P, rgs_mass(s0, i), v[i]);
        M += rgs_mass(s0, i);
    }
    for (int i = 0; i < N; i++) v[i] = rgv_axpy(v[i], -1.0 / M, P);
    /* the engine's sizes, handed back as given sizes */
    double *d = malloc((size_t)N * sizeof *d), *mm = malloc((size_t)N * sizeof *mm);
    for (int i = 0; i < N; i++) d[i] = rgs_diameter(s0, i), mm[i] = rgs_mass(s0, i);
    rgs_destroy(s0);
    m.diameter_of = d;
    m.mass_of = mm;
    rg_sim *s = NULL;
    char err[256];
    CHECK(rgs_create_state(&p, r, v, w, &s, err, sizeof err) == RG_OK, "%s", err);
    if (!s) return;
    double T[NQ] = {0}, T2[NQ] = {0}, start[NQ] = {0};
    int cnt[NQ] = {0}, ns = 0;
    for (int i = 0; i < N; i++) {
        start[q[i]] += mm[i] * rgv_norm2(v[i]) / 3;
        cnt[q[i]]++;
    }
    uint64_t next = 15 * (uint64_t)N;
    while (ns < 2000) {
        if (rgs_step(s, NULL) != RG_OK) break;
        if (rgs_collisions(s) < next) continue;
        next += (uint64_t)N / 4;
        rgs_state(s, NULL, v, NULL);
        double t[NQ] = {0};
        for (int i = 0; i < N; i++) t[q[i]] += mm[i] * rgv_norm2(v[i]) / 3;
        for (int k = 0; k < NQ; k++) {
            T[k] += t[k] / cnt[k];
            T2[k] += (t[k] / cnt[k]) * (t[k] / cnt[k]);
        }
        ns++;
    }
    double Tall = 0;
    for (int k = 0; k < NQ; k++) Tall += T[k] / ns / NQ;
    for (int k = 0; k < NQ; k++) {
        double mean = T[k] / ns;
        fprintf(stderr, "  quartile %d: start T %.3f, relaxed T %.4f (%.4f of "
                        "the mean)\n",
                k, start[k] / cnt[k], mean, mean / Tall);
        /* samples N/4 collisions apart are nearly independent: 250
         * particles a quartile, 2000 samples: sd of the mean ~ 0.2 % */
        CHECK(fabs(mean / Tall - 1.0) < 0.015, "quartile %d: T / <T> %.4f", k,
              mean / Tall);
    }
    CHECK(start[NQ - 1] / cnt[NQ - 1] > 3 * start[0] / cnt[0],
          "the start is unequal");
    free(r), free(v), free(w), free(q), free(d), free(mm);
    rgs_destroy(s);
}

/* BMCSL for a continuous distribution: Z = P / (n T) with xi_k =
 * (pi/6) n <d^k> (Boublik 1970, Mansoori et al. 1971; the sum over
 * species of the discrete form is the mean over particles) */
static double bmcsl_Z(double n, double m1, double m2, double m3)
{
    double xi0 = M_PI / 6 * n, xi1 = xi0 * m1, xi2 = xi0 * m2, xi3 = xi0 * m3;
    double y = 1.0 - xi3;
    double P = (6.0 / M_PI) * (xi0 / y + 3.0 * xi1 * xi2 / (y * y) +
                               (3.0 - xi3) * xi2 * xi2 * xi2 / (y * y * y));
    return P / n;
}

static void pressure(int dist, double width, double phi, uint64_t seed)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 2000, p.phi = phi, p.e = 1.0, p.beta = -1.0, p.shear = 0.0,
    p.seed = seed;
    rg_mixture m;
    poly_table(&m, &p, dist, width, 0.0, 0.0);
    rg_sim *s = make(&p, &m);
    if (!s) return;
    /* from phi 0.35 without shear the engine takes neighbour lists */
    CHECK(rgs_nlist(s) == (phi >= 0.35), "neighbour lists %d at phi %g",
          rgs_nlist(s), phi);
    int N = p.N;
    rg_vec3 *v = calloc((size_t)N, sizeof *v);
    rgs_state(s, NULL, v, NULL);
    double K = 0.0, mom[4] = {0};
    for (int i = 0; i < N; i++) {
        K += 0.5 * rgs_mass(s, i) * rgv_norm2(v[i]);
        double d = rgs_diameter(s, i);
        mom[1] += d / N, mom[2] += d * d / N, mom[3] += d * d * d / N;
    }
    double T = 2.0 * K / (3.0 * N);
    while (rgs_collisions(s) < 20 * (uint64_t)N)
        if (rgs_step(s, NULL) != RG_OK) break;
    double t0 = rgs_time(s), vir = 0.0;
    uint64_t c0 = rgs_collisions(s), ncoll = (uint64_t)(PCPP * N / 2);
    rg_event ev;
    while (rgs_collisions(s) - c0 < ncoll) {
        if (rgs_step(s, &ev) != RG_OK) break;
        if (ev.kind == RG_EV_COLLISION) vir += rgv_dot(ev.rij, ev.impulse);
    }
    double dt = rgs_time(s) - t0;
    double Z = 1.0 + vir / (3.0 * N * T * dt);
    double L = rgs_L(s), n = N / (L * L * L);
    double Zt = bmcsl_Z(n, mom[1], mom[2], mom[3]);
    /* the same phi monodisperse, to show the test can tell them apart */
    double Zmono = bmcsl_Z(M_PI / 6 * n * mom[3] / (M_PI / 6), 1, 1, 1);
    fprintf(stderr, "  %s width %g phi %g: <d> %.4f <d^2> %.4f <d^3> %.4f; Z "
                    "%.5f, BMCSL %.5f (%+.3f %%; one size %.5f)\n",
            dist == RG_DIST_UNIFORM ? "uniform" : "lognormal", width, phi,
            mom[1], mom[2], mom[3], Z, Zt, 100.0 * (Z / Zt - 1.0), Zmono);
    CHECK(fabs(Z / Zt - 1.0) < 0.007, "Z %.5f against BMCSL %.5f", Z, Zt);
    free(v);
    rgs_destroy(s);
}

static void t_phys_pressure_lognormal(void)
{
    pressure(RG_DIST_LOGNORMAL, 0.2, 0.3, 31);
}
static void t_phys_pressure_uniform(void)
{
    pressure(RG_DIST_UNIFORM, 0.25, 0.3, 32);
}
/* the same through the neighbour lists (phi 0.4, no shear) */
static void t_phys_pressure_nlist(void)
{
    pressure(RG_DIST_UNIFORM, 0.25, 0.4, 33);
}

/* ------------------------------------------------------------------ */
/* the run layer: checkpoints                                           */

static void run_config(rg_run_config *c, double shear)
{
    rgrun_config_default(c);
    c->p.N = 500, c->p.phi = 0.25, c->p.e = 0.9, c->p.beta = 0.2,
    c->p.shear = shear, c->p.seed = 17;
    c->warmup = 5, c->collisions = 30, c->sample_every = 1;
    c->nspecies = 1;
    rgs_mixture_init(&c->mix, 1, &c->p);
    c->mix.sp[0].dist = RG_DIST_LOGNORMAL;
    c->mix.sp[0].width = 0.2;
    snprintf(c->species_name[0], RGRUN_NAME_MAX, "poly");
}

/* the run advanced to its end in one go and through a blob written at
 * about a third: the same engine state and the same averages, bit for bit */
static void resume_same(const rg_run_config *c, const rg_vec3 *r0,
                        const rg_vec3 *v0, const rg_vec3 *w0)
{
    char err[300] = "";
    rg_run *a = NULL, *b = NULL, *b2 = NULL;
    rg_status st = r0 ? rgrun_create_state(c, r0, v0, w0, &a, err, sizeof err)
                      : rgrun_create(c, &a, err, sizeof err);
    CHECK(st == RG_OK, "create: %s", err);
    if (st != RG_OK) return;
    r0 ? rgrun_create_state(c, r0, v0, w0, &b, err, sizeof err)
       : rgrun_create(c, &b, err, sizeof err);
    while (rgrun_advance(a, 1000) == RG_OK) {}
    while (rgrun_cpp(b) < 0.3 * rgrun_cpp_total(b))
        if (rgrun_advance(b, 1000) != RG_OK) break;
    size_t len = rgrun_raw_size(b);
    void *buf = malloc(len);
    rgrun_raw_write(b, buf);
    rgrun_destroy(b);
    st = rgrun_raw_read(buf, len, &b2, err, sizeof err);
    CHECK(st == RG_OK, "resume: %s", err);
    free(buf);
    if (st != RG_OK) {
        rgrun_destroy(a);
        return;
    }
    while (rgrun_advance(b2, 1000) == RG_OK) {}
    const rg_sim *sa = rgrun_sim(a), *sb = rgrun_sim(b2);
    size_t n = (size_t)c->p.N;
    rg_vec3 *x = malloc(6 * n * sizeof *x), *y = x + 3 * n;
    rgs_state(sa, x, x + n, x + 2 * n);
    rgs_state(sb, y, y + n, y + 2 * n);
    CHECK(rgs_collisions(sa) == rgs_collisions(sb) &&
              memcmp(x, y, 3 * n * sizeof *x) == 0,
          "resumed state differs (collisions %llu, %llu)",
          (unsigned long long)rgs_collisions(sa),
          (unsigned long long)rgs_collisions(sb));
    int same = 1;
    for (int i = 0; i < c->p.N; i++)
        same &= rgs_diameter(sa, i) == rgs_diameter(sb, i) &&
                rgs_mass(sa, i) == rgs_mass(sb, i);
    CHECK(same, "resumed sizes differ");
    rg_result ra, rb;
    rgrun_result(a, &ra);
    rgrun_result(b2, &rb);
    CHECK(memcmp(&ra.T, &rb.T, sizeof ra.T) == 0 &&
              memcmp(&ra.theta, &rb.theta, sizeof ra.theta) == 0 &&
              memcmp(&ra.species[0].T, &rb.species[0].T, sizeof ra.T) == 0,
          "averages differ: T %.17g %.17g", ra.T.mean, rb.T.mean);
    CHECK(ra.nclass == RGRUN_CLASSES &&
              memcmp(ra.size_class, rb.size_class, sizeof ra.size_class) == 0,
          "size classes differ (%d classes)", ra.nclass);
    int nsum = 0;
    for (int k = 0; k < ra.nclass; k++) {
        nsum += ra.size_class[k].N;
        CHECK(ra.size_class[k].T.mean > 0 && ra.size_class[k].d_min <=
                                                 ra.size_class[k].d_max,
              "class %d: T %g, d %g .. %g", k, ra.size_class[k].T.mean,
              ra.size_class[k].d_min, ra.size_class[k].d_max);
        if (k > 0)
            CHECK(ra.size_class[k - 1].d_max <= ra.size_class[k].d_min,
                  "classes %d and %d overlap", k - 1, k);
    }
    CHECK(nsum == c->p.N, "the classes hold %d of %d", nsum, c->p.N);
    free(x);
    rgrun_destroy(a);
    rgrun_destroy(b2);
}

static void t_run_resume_drawn(void)
{
    rg_run_config c;
    run_config(&c, 1.0);
    resume_same(&c, NULL, NULL, NULL);
}

/* a given state with each particle's own diameter and mass (as --from an
 * XYZ file): the sizes travel in the blob */
static void t_run_resume_given(void)
{
    rg_run_config c;
    run_config(&c, 0.0);
    c.p.e = 0.95;
    rgrun_config_own(&c);
    rg_sim *s = NULL;
    char err[300];
    CHECK(rgs_create(&c.p, &s, err, sizeof err) == RG_OK, "%s", err);
    if (!s) return;
    size_t n = (size_t)c.p.N;
    rg_vec3 *x = malloc(3 * n * sizeof *x);
    double *d = malloc(2 * n * sizeof *d);
    rgs_state(s, x, x + n, x + 2 * n);
    for (size_t i = 0; i < n; i++) {
        d[i] = rgs_diameter(s, (int)i);
        d[n + i] = 2.0 * rgs_mass(s, (int)i) * (1.0 + 0.5 * (double)(i % 3));
    }
    rgs_destroy(s);
    c.mix.sp[0].dist = RG_DIST_NONE; /* the sizes are given */
    c.mix.diameter_of = d;
    c.mix.mass_of = d + n;
    resume_same(&c, x, x + n, x + 2 * n);
    free(x);
    free(d);
}

/* A discrete mixture's state in the format before polydispersity
 * (1RGSRUN4: positional configuration fields, no distribution fields, no
 * sizes flag, no flow watch), made from a format-7 blob: its configuration
 * records and sizes flag replaced by the format-4 fields and its flow watch
 * cut out, still reads and goes on bit for bit. */
static void put8(unsigned char *b, size_t *at, const void *x)
{
    memcpy(b + *at, x, 8);
    *at += 8;
}

static void t_run_read_v4(void)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 400, c.p.phi = 0.2, c.p.shear = 1.0, c.p.seed = 3;
    c.warmup = 2, c.collisions = 10;
    c.nspecies = 2;
    rgs_mixture_init(&c.mix, 2, &c.p);
    c.mix.sp[1].diameter = 1.5, c.mix.sp[1].mass = 3.375;
    snprintf(c.species_name[0], RGRUN_NAME_MAX, "a");
    snprintf(c.species_name[1], RGRUN_NAME_MAX, "b");
    char err[300] = "";
    rg_run *a = NULL, *b = NULL;
    CHECK(rgrun_create(&c, &a, err, sizeof err) == RG_OK, "%s", err);
    if (!a) return;
    while (rgrun_cpp(a) < 5.0)
        if (rgrun_advance(a, 500) != RG_OK) break;
    size_t len = rgrun_raw_size(a);
    unsigned char *v6 = malloc(len), *v4 = malloc(len + 4096);
    rgrun_raw_write(a, v6);
    /* the end of format 6's configuration records, then its sizes flag */
    uint64_t nrec, kl, vl, flag;
    size_t at = 8;
    memcpy(&nrec, v6 + at, 8);
    at += 8;
    for (uint64_t k = 0; k < nrec && at < len; k++) {
        memcpy(&kl, v6 + at, 8);
        memcpy(&vl, v6 + at + 8 + kl, 8);
        at += 8 + kl + 8 + vl;
    }
    memcpy(&flag, v6 + at, 8);
    at += 8;
    CHECK(flag == 0, "the sizes flag where it should be: %llu",
          (unsigned long long)flag);
    /* format 4: magic, 20 configuration fields, per species a 32-byte name
     * and 5 fields, the 3 pairs */
    const uint64_t magic4 = 0x344e555253475231ULL; /* "1RGSRUN4" */
    const rg_run_config *q = rgrun_config(a);
    const rg_params *p = &q->p;
    int64_t i64[] = {p->N, q->rescale, q->profile_bins, q->snapshot_every,
                     q->nspecies};
    size_t out = 0;
    put8(v4, &out, &magic4);
    put8(v4, &out, &i64[0]);
    const double *f1[] = {&p->phi, &p->e, &p->beta, &p->kappa, &p->shear,
                          &p->T0};
    for (int k = 0; k < 6; k++) put8(v4, &out, f1[k]);
    put8(v4, &out, &p->seed);
    const double *f2[] = {&p->cell, &p->tc, &q->warmup, &q->collisions,
                          &q->sample_every};
    for (int k = 0; k < 5; k++) put8(v4, &out, f2[k]);
    put8(v4, &out, &i64[1]);
    put8(v4, &out, &q->rescale_below);
    put8(v4, &out, &i64[2]);
    put8(v4, &out, &q->collapse_factor);
    put8(v4, &out, &i64[3]);
    put8(v4, &out, &p->mu);
    put8(v4, &out, &i64[4]);
    for (int s = 0; s < 2; s++) {
        char name[RGRUN_NAME_MAX] = {0};
        snprintf(name, sizeof name, "%s", q->species_name[s]);
        memcpy(v4 + out, name, sizeof name);
        out += sizeof name;
        const rg_species *sp = &q->mix.sp[s];
        int64_t count = sp->count;
        put8(v4, &out, &count);
        put8(v4, &out, &sp->fraction);
        put8(v4, &out, &sp->diameter);
        put8(v4, &out, &sp->mass);
        put8(v4, &out, &sp->kappa);
    }
    for (int x = 0; x < 2; x++)
        for (int y = x; y < 2; y++) {
            put8(v4, &out, &q->mix.pair[x][y].e);
            put8(v4, &out, &q->mix.pair[x][y].beta);
            put8(v4, &out, &q->mix.pair[x][y].mu);
        }
    /* the rest but the flow watch (9 words after the initial state's kind,
     * 46 driver fields and the profile sums) */
    size_t flow = at + 8 * (1 + 46 + 2 * (size_t)q->profile_bins);
    memcpy(v4 + out, v6 + at, flow - at);
    out += flow - at;
    memcpy(v4 + out, v6 + flow + 72, len - flow - 72);
    out += len - flow - 72;
    rg_status st = rgrun_raw_read(v4, out, &b, err, sizeof err);
    CHECK(st == RG_OK, "format 4: %s", err);
    if (st == RG_OK) {
        while (rgrun_advance(a, 1000) == RG_OK) {}
        while (rgrun_advance(b, 1000) == RG_OK) {}
        size_t n = (size_t)c.p.N;
        rg_vec3 *x = malloc(6 * n * sizeof *x);
        rgs_state(rgrun_sim(a), x, NULL, NULL);
        rgs_state(rgrun_sim(b), x + n, NULL, NULL);
        CHECK(memcmp(x, x + n, n * sizeof *x) == 0 &&
                  rgs_collisions(rgrun_sim(a)) == rgs_collisions(rgrun_sim(b)),
              "a format-4 state goes on otherwise");
        free(x);
    }
    /* a format-4 blob with a kappa out of range is refused */
    v4[8 + 20 * 8 + 64 + 7] ^= 0x40; /* species 0's kappa's top byte */
    rg_run *bad = NULL;
    CHECK(rgrun_raw_read(v4, out, &bad, err, sizeof err) != RG_OK,
          "a corrupt kappa accepted");
    rgrun_destroy(bad);
    free(v6);
    free(v4);
    rgrun_destroy(a);
    rgrun_destroy(b);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"draw_moments", t_draw_moments},
        {"draw_refused", t_draw_refused},
        {"engine_invariants", t_engine_invariants},
        {"engine_brute", t_engine_brute},
        {"engine_brute_shear", t_engine_brute_shear},
        {"engine_resorted", t_engine_resorted},
        {"engine_dense", t_engine_dense},
        {"phys_equipartition", t_phys_equipartition},
        {"phys_pressure_lognormal", t_phys_pressure_lognormal},
        {"phys_pressure_uniform", t_phys_pressure_uniform},
        {"phys_pressure_nlist", t_phys_pressure_nlist},
        {"run_resume_drawn", t_run_resume_drawn},
        {"run_resume_given", t_run_resume_given},
        {"run_read_v4", t_run_read_v4},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
