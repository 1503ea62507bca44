/*
 * dsmc.c - the homogeneous DSMC oracle of dsmc.h.
 *
 * The collision kernel of hard spheres: a pair with relative velocity u
 * collides at a rate proportional to |u|, and the unit vector n (from j
 * to i) of its contact is distributed over the approaching half sphere
 * (u.n < 0) with density proportional to |u.n|. Bird's no-time-counter
 * scheme draws 0.5 (N - 1) gmax dt candidate pairs a step (the rate
 * |u| / N of each of the N (N - 1) / 2 pairs against the majorant gmax)
 * and accepts each with probability |u| / gmax.
 */
#include "dsmc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void dsmc_collide(const dsmc_law *law, const double n[3], double vi[3],
                  double vj[3], double wi[3], double wj[3], dsmc_event *ev)
{
    const double kappa = law->kappa, e = law->e, beta = law->beta;
    const double I = kappa / 4.0;
    /* g = (v_i - v_j) + (d/2) n x (w_i + w_j), split along n */
    double ws[3] = {wi[0] + wj[0], wi[1] + wj[1], wi[2] + wj[2]}, s[3];
    cross(n, ws, s);
    double g[3], gt[3];
    for (int k = 0; k < 3; k++) g[k] = vi[k] - vj[k] + 0.5 * s[k];
    double gn = dot(n, g);
    for (int k = 0; k < 3; k++) gt[k] = g[k] - gn * n[k];
    double gt2 = dot(gt, gt);
    /* reduced mass 1/2; tangential inverse mass K = 2 + 2 (1/2)^2 / I */
    const double K = 2.0 + 0.5 / I;
    double Jn = -0.5 * (1.0 + e) * gn; /* impulse on i along n */
    double Jt[3], ft = -(1.0 + beta) / K;
    int slid = 0;
    for (int k = 0; k < 3; k++) Jt[k] = ft * gt[k];
    if (!isinf(law->mu)) {
        double jt = sqrt(dot(Jt, Jt)), lim = law->mu * fabs(Jn);
        if (jt > lim) {
            slid = 1;
            double gtn = sqrt(gt2);
            for (int k = 0; k < 3; k++)
                Jt[k] = gtn > 0.0 ? -lim * gt[k] / gtn : 0.0;
        }
    }
    double J[3], nJ[3];
    for (int k = 0; k < 3; k++) J[k] = Jn * n[k] + Jt[k];
    cross(n, J, nJ);
    for (int k = 0; k < 3; k++) {
        vi[k] += J[k];
        vj[k] -= J[k];
        /* each sphere's surface point at -/+ (d/2) n takes -/+ J */
        wi[k] -= 0.5 * nJ[k] / I;
        wj[k] -= 0.5 * nJ[k] / I;
    }
    if (ev) {
        ev->slid = slid;
        ev->gn_before = gn;
        memcpy(ev->gt_before, gt, sizeof gt);
        double ws2[3] = {wi[0] + wj[0], wi[1] + wj[1], wi[2] + wj[2]};
        cross(n, ws2, s);
        for (int k = 0; k < 3; k++) g[k] = vi[k] - vj[k] + 0.5 * s[k];
        ev->gn_after = dot(n, g);
        for (int k = 0; k < 3; k++)
            ev->gt_after[k] = g[k] - ev->gn_after * n[k];
        /* dE = J.(g + g')/2 over the pair's effective mass relations:
         * the normal part -(1/4)(1 - e^2) gn^2; the tangential part from
         * the work of Jt on the mean of the slip before and after */
        double gta[3];
        for (int k = 0; k < 3; k++) gta[k] = 0.5 * (gt[k] + ev->gt_after[k]);
        ev->dE = -0.25 * (1.0 - e * e) * gn * gn + dot(Jt, gta);
    }
}

/* ---- random numbers ---------------------------------------------- */

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

void dsmc_rng_seed(dsmc_rng *r, uint64_t seed)
{
    for (int k = 0; k < 4; k++) r->s[k] = splitmix64(&seed);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static uint64_t next64(dsmc_rng *r)
{
    uint64_t *s = r->s;
    uint64_t out = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return out;
}

double dsmc_uniform(dsmc_rng *r)
{
    return ((double)(next64(r) >> 11) + 0.5) * 0x1.0p-53;
}

double dsmc_gauss(dsmc_rng *r)
{
    double u = dsmc_uniform(r), v = dsmc_uniform(r);
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

/* uniform integer in [0, n) */
static int below(dsmc_rng *r, int n)
{
    return (int)(((next64(r) >> 32) * (uint64_t)n) >> 32);
}

/* ---- the gas ------------------------------------------------------ */

static void remove_mean(int N, double *x)
{
    double m[3] = {0, 0, 0};
    for (int i = 0; i < N; i++)
        for (int k = 0; k < 3; k++) m[k] += x[3 * i + k] / N;
    for (int i = 0; i < N; i++)
        for (int k = 0; k < 3; k++) x[3 * i + k] -= m[k];
}

/* The majorant: |u| > 8 sqrt(T) has probability about 5e-7 for a
 * Maxwellian pair (chi^2 of 3 degrees above 32); such a candidate is
 * simply accepted, a bias far below anything measured here. */
static void set_gmax(dsmc *d)
{
    double T, th;
    dsmc_temps(d, &T, &th);
    d->gmax = 8.0 * sqrt(T);
}

int dsmc_init(dsmc *d, int N, const dsmc_law *law, double shear, double T0,
              double theta0, uint64_t seed)
{
    memset(d, 0, sizeof *d);
    d->N = N;
    d->law = *law;
    d->shear = shear;
    d->v = malloc(3 * (size_t)N * sizeof *d->v);
    d->w = malloc(3 * (size_t)N * sizeof *d->w);
    if (!d->v || !d->w) {
        dsmc_free(d);
        return -1;
    }
    dsmc_rng_seed(&d->rng, seed);
    double sw = sqrt(theta0 / (law->kappa / 4.0)), sv = sqrt(T0);
    for (int k = 0; k < 3 * N; k++) {
        d->v[k] = sv * dsmc_gauss(&d->rng);
        d->w[k] = sw * dsmc_gauss(&d->rng);
    }
    remove_mean(N, d->v);
    remove_mean(N, d->w);
    set_gmax(d);
    return 0;
}

void dsmc_free(dsmc *d)
{
    free(d->v);
    free(d->w);
    d->v = d->w = NULL;
}

void dsmc_temps(const dsmc *d, double *T, double *theta)
{
    int N = d->N;
    double mv[3] = {0, 0, 0}, mw[3] = {0, 0, 0}, sv = 0, sw = 0;
    for (int i = 0; i < N; i++)
        for (int k = 0; k < 3; k++) {
            mv[k] += d->v[3 * i + k] / N;
            mw[k] += d->w[3 * i + k] / N;
        }
    for (int i = 0; i < N; i++)
        for (int k = 0; k < 3; k++) {
            double a = d->v[3 * i + k] - mv[k], b = d->w[3 * i + k] - mw[k];
            sv += a * a;
            sw += b * b;
        }
    *T = sv / (3.0 * N);
    *theta = (d->law.kappa / 4.0) * sw / (3.0 * N);
}

void dsmc_rescale(dsmc *d, double T)
{
    double T1, th;
    dsmc_temps(d, &T1, &th);
    double f = sqrt(T / T1);
    /* about the mean velocity: collisions conserve it, so its round-off
     * would otherwise grow by f at every rescale until, after some 1e16 of
     * cooling, it swamps the thermal motion */
    remove_mean(d->N, d->v);
    for (int k = 0; k < 3 * d->N; k++) {
        d->v[k] *= f;
        d->w[k] *= f;
    }
    d->gmax *= f;
}

void dsmc_step(dsmc *d, double dt)
{
    const int N = d->N;
    double *v = d->v, *w = d->w;
    if (d->shear != 0.0)
        for (int i = 0; i < N; i++) v[3 * i] -= d->shear * v[3 * i + 1] * dt;
    double want = 0.5 * (N - 1) * d->gmax * dt + d->carry;
    long nc = (long)floor(want);
    d->carry = want - (double)nc;
    for (long c = 0; c < nc; c++) {
        int i = below(&d->rng, N), j = below(&d->rng, N - 1);
        if (j >= i) j++;
        double *vi = v + 3 * i, *vj = v + 3 * j;
        double u[3] = {vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]};
        double g = sqrt(dot(u, u));
        if (g < dsmc_uniform(&d->rng) * d->gmax || g == 0.0) continue;
        /* n: cos of the angle between -n and u/|u| is sqrt(U) (density
         * proportional to it over the approaching half sphere) */
        double uh[3] = {u[0] / g, u[1] / g, u[2] / g}, a[3], e1[3], e2[3];
        if (fabs(uh[0]) < 0.6) a[0] = 1, a[1] = 0, a[2] = 0;
        else a[0] = 0, a[1] = 1, a[2] = 0;
        cross(uh, a, e1);
        double l = sqrt(dot(e1, e1));
        for (int k = 0; k < 3; k++) e1[k] /= l;
        cross(uh, e1, e2);
        double c2 = dsmc_uniform(&d->rng), ca = sqrt(c2), sa = sqrt(1.0 - c2);
        double ph = 6.283185307179586 * dsmc_uniform(&d->rng);
        double cp = cos(ph), sp = sin(ph), n[3];
        for (int k = 0; k < 3; k++)
            n[k] = -(ca * uh[k] + sa * (cp * e1[k] + sp * e2[k]));
        dsmc_event ev;
        dsmc_collide(&d->law, n, vi, vj, w + 3 * i, w + 3 * j,
                     isinf(d->law.mu) ? NULL : &ev);
        d->ncoll += 1.0;
        if (!isinf(d->law.mu) && ev.slid) d->nslid += 1.0;
    }
    d->t += dt;
    /* the majorant follows T as the gas heats or cools */
    if ((++d->steps & 31) == 0) set_gmax(d);
}
