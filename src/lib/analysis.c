/*
 * analysis.c - the paper's estimators on particle arrays (see analysis.h).
 *
 * Invariant: memory is obtained only in the _create functions; every other
 * function works in what they set up (fits and results included), so the
 * analysis can be called from inside a run at any rate without allocating.
 */
#include "analysis.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

const char *rga_status_string(rga_status s)
{
    switch (s) {
    case RGA_OK: return "ok";
    case RGA_ERR_PARAM: return "argument out of range or mismatched objects";
    case RGA_ERR_NOMEM: return "out of memory";
    case RGA_ERR_DATA: return "too few data for the estimate";
    case RGA_ERR_FIT: return "fit degenerate or not converged";
    }
    return "unknown status";
}

static int finite3(rg_vec3 a)
{
    return isfinite(a.x) && isfinite(a.y) && isfinite(a.z);
}

static rg_vec3 nan3(void)
{
    return rgv_make((double)NAN, (double)NAN, (double)NAN);
}

/* inv = A^-1 for n <= 3 (Gauss-Jordan, partial pivoting). Returns 0, or -1
 * when a pivot falls below 1e-13 of the largest diagonal element. */
static int mat_inverse(int n, double A[3][3], double inv[3][3])
{
    double a[3][6];
    double big = 0.0;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            a[i][j] = A[i][j];
            a[i][n + j] = i == j ? 1.0 : 0.0;
        }
        if (fabs(A[i][i]) > big) big = fabs(A[i][i]);
    }
    if (!(big > 0.0) || !isfinite(big)) return -1;
    for (int col = 0; col < n; col++) {
        int p = col;
        for (int i = col + 1; i < n; i++)
            if (fabs(a[i][col]) > fabs(a[p][col])) p = i;
        if (!(fabs(a[p][col]) > 1e-13 * big)) return -1;
        if (p != col)
            for (int j = 0; j < 2 * n; j++) {
                double t = a[p][j];
                a[p][j] = a[col][j];
                a[col][j] = t;
            }
        double d = a[col][col];
        for (int j = 0; j < 2 * n; j++) a[col][j] /= d;
        for (int i = 0; i < n; i++) {
            if (i == col) continue;
            double f = a[i][col];
            for (int j = 0; j < 2 * n; j++) a[i][j] -= f * a[col][j];
        }
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) inv[i][j] = a[i][n + j];
    return 0;
}

/* Weighted linear least squares in up to 3 basis functions f_a: accumulate
 * the normal equations, then solve; cov receives the inverse normal matrix
 * (the parameter covariance when w = 1/variance). */
typedef struct {
    double m[3][3]; /* normal matrix sum w f_a f_b */
    double v[3];    /* sum w f_a y */
    int n;          /* points added */
} lsq;

static void lsq_add(lsq *s, int np, const double *f, double y, double w)
{
    for (int a = 0; a < np; a++) {
        s->v[a] += w * f[a] * y;
        for (int b = 0; b < np; b++) s->m[a][b] += w * f[a] * f[b];
    }
    s->n++;
}

static int lsq_solve(lsq *s, int np, double *p, double cov[3][3])
{
    if (mat_inverse(np, s->m, cov)) return -1;
    for (int a = 0; a < np; a++) {
        p[a] = 0.0;
        for (int b = 0; b < np; b++) p[a] += cov[a][b] * s->v[b];
    }
    return 0;
}

/* ======================================================================
 * Histogram
 */
rga_status rga_hist_create(double lo, double hi, int nbin, rga_hist **out)
{
    assert(out);
    *out = NULL;
    if (nbin < 1 || !isfinite(lo) || !isfinite(hi) || !(hi > lo))
        return RGA_ERR_PARAM;
    rga_hist *h = malloc(sizeof *h + (size_t)nbin * sizeof h->count[0]);
    if (!h) return RGA_ERR_NOMEM;
    h->lo = lo;
    h->hi = hi;
    h->nbin = nbin;
    h->width = (hi - lo) / nbin;
    rga_hist_reset(h);
    *out = h;
    return RGA_OK;
}

void rga_hist_destroy(rga_hist *h)
{
    free(h);
}

void rga_hist_reset(rga_hist *h)
{
    assert(h);
    h->under = h->over = h->nan = h->total = 0.0;
    for (int k = 0; k < h->nbin; k++) h->count[k] = 0.0;
}

int rga_hist_bin(const rga_hist *h, double x)
{
    if (isnan(x)) return -2;
    if (x < h->lo) return -1;
    if (x >= h->hi) return h->nbin;
    int k = (int)((x - h->lo) / h->width);
    return k < h->nbin ? k : h->nbin - 1;
}

void rga_hist_add(rga_hist *h, double x, double w)
{
    int k = rga_hist_bin(h, x);
    if (k == -2) {
        h->nan += w;
        return;
    }
    if (k < 0) h->under += w;
    else if (k >= h->nbin) h->over += w;
    else h->count[k] += w;
    h->total += w;
}

double rga_hist_center(const rga_hist *h, int k)
{
    return h->lo + (k + 0.5) * h->width;
}

double rga_hist_density(const rga_hist *h, int k)
{
    if (!(h->total > 0.0) || k < 0 || k >= h->nbin) return 0.0;
    return h->count[k] / (h->total * h->width);
}

rga_status rga_hist_merge(rga_hist *dst, const rga_hist *src)
{
    assert(dst && src);
    if (dst->nbin != src->nbin || dst->lo != src->lo || dst->hi != src->hi)
        return RGA_ERR_PARAM;
    for (int k = 0; k < dst->nbin; k++) dst->count[k] += src->count[k];
    dst->under += src->under;
    dst->over += src->over;
    dst->nan += src->nan;
    dst->total += src->total;
    return RGA_OK;
}

/* ======================================================================
 * Cell-wise averaging
 */
rga_status rga_cells_create(int n, int nmax, unsigned flags, rga_cells **out)
{
    assert(out);
    *out = NULL;
    if (n < 1 || n > 1000 || nmax < 0) return RGA_ERR_PARAM;
    rga_cells *c = calloc(1, sizeof *c);
    if (!c) return RGA_ERR_NOMEM;
    c->n = n;
    c->ncell = n * n * n;
    c->nmax = nmax;
    c->bessel = (flags & RGA_CELLS_BESSEL) != 0;
    c->detrend = (flags & RGA_CELLS_DETREND) != 0;
    size_t nc = (size_t)c->ncell, np = nmax > 0 ? (size_t)nmax : 1;
    c->cell_of = malloc(np * sizeof *c->cell_of);
    c->count = malloc(nc * sizeof *c->count);
    c->phi = malloc(nc * sizeof *c->phi);
    c->mean_v = malloc(nc * sizeof *c->mean_v);
    c->mean_y = malloc(nc * sizeof *c->mean_y);
    c->mean_w = malloc(nc * sizeof *c->mean_w);
    c->T = malloc(nc * sizeof *c->T);
    c->theta = malloc(nc * sizeof *c->theta);
    if (!c->cell_of || !c->count || !c->phi || !c->mean_v || !c->mean_y ||
        !c->mean_w || !c->T || !c->theta) {
        rga_cells_destroy(c);
        return RGA_ERR_NOMEM;
    }
    c->T_mean = c->theta_mean = (double)NAN;
    *out = c;
    return RGA_OK;
}

void rga_cells_destroy(rga_cells *c)
{
    if (!c) return;
    free(c->cell_of);
    free(c->count);
    free(c->phi);
    free(c->mean_v);
    free(c->mean_y);
    free(c->mean_w);
    free(c->T);
    free(c->theta);
    free(c);
}

/* Cell coordinate of x in [-L/2, L/2) among n, clamped into the box. */
static int cell_coord(double x, double L, int n)
{
    double t = (x / L + 0.5) * n;
    if (!(t >= 0.0)) return 0;
    if (t >= n) return n - 1;
    return (int)t;
}

rga_status rga_cells_compute(rga_cells *c, int N, const rg_vec3 *r,
                             const rg_vec3 *v, const rg_vec3 *w, double L,
                             double shear, double kappa, rg_vec3 *C,
                             rg_vec3 *Om)
{
    assert(c && (N == 0 || (r && v)));
    if (N < 0 || N > c->nmax || !(L > 0.0) || !isfinite(L) ||
        !isfinite(shear) || !(kappa >= 0.0) || !isfinite(kappa))
        return RGA_ERR_PARAM;
    int n = c->n, nc = c->ncell;
    double h = L / n, inertia = 0.25 * kappa;
    c->N = N;
    c->L = L;
    c->shear = shear;
    for (int k = 0; k < nc; k++) {
        c->count[k] = 0;
        c->mean_y[k] = 0.0;
        c->mean_v[k] = rgv_make(0, 0, 0);
        c->mean_w[k] = rgv_make(0, 0, 0);
        c->T[k] = c->theta[k] = 0.0;
    }
    /* pass 1: membership and sums */
    for (int i = 0; i < N; i++) {
        if (!finite3(r[i])) return RGA_ERR_PARAM;
        int k = cell_coord(r[i].x, L, n) +
                n * (cell_coord(r[i].y, L, n) + n * cell_coord(r[i].z, L, n));
        c->cell_of[i] = k;
        c->count[k]++;
        c->mean_y[k] += r[i].y;
        c->mean_v[k] = rgv_add(c->mean_v[k], v[i]);
        if (w) c->mean_w[k] = rgv_add(c->mean_w[k], w[i]);
    }
    double vol = h * h * h;
    c->nused = c->nlone = c->nempty = 0;
    for (int k = 0; k < nc; k++) {
        int m = c->count[k];
        c->phi[k] = m * (PI / 6.0) / vol;
        if (m == 0) {
            c->mean_v[k] = c->mean_w[k] = nan3();
            c->mean_y[k] = (double)NAN;
            c->nempty++;
            continue;
        }
        c->mean_y[k] /= m;
        c->mean_v[k] = rgv_scale(c->mean_v[k], 1.0 / m);
        c->mean_w[k] = w ? rgv_scale(c->mean_w[k], 1.0 / m) : nan3();
        if (m == 1) c->nlone++;
        else c->nused++;
    }
    /* pass 2: deviations from the own cell's means (two passes for
     * accuracy: the means are far larger than the fluctuations) */
    double sc = 0.0, so = 0.0;
    int nvalid = 0;
    for (int i = 0; i < N; i++) {
        int k = c->cell_of[i], m = c->count[k];
        if (m < 2) {
            if (C) C[i] = nan3();
            if (Om) Om[i] = nan3();
            continue;
        }
        double f2 = c->bessel ? (double)m / (m - 1) : 1.0, f = sqrt(f2);
        rg_vec3 ci = rgv_sub(v[i], c->mean_v[k]);
        if (c->detrend) ci.x -= shear * (r[i].y - c->mean_y[k]);
        double cc = rgv_norm2(ci);
        c->T[k] += cc;
        sc += f2 * cc;
        if (C) C[i] = rgv_scale(ci, f);
        if (w) {
            rg_vec3 oi = rgv_sub(w[i], c->mean_w[k]);
            double oo = rgv_norm2(oi);
            c->theta[k] += oo;
            so += f2 * oo;
            if (Om) Om[i] = rgv_scale(oi, f);
        } else if (Om) {
            Om[i] = nan3();
        }
        nvalid++;
    }
    for (int k = 0; k < nc; k++) {
        int m = c->count[k];
        if (m < 2) {
            c->T[k] = c->theta[k] = (double)NAN;
            continue;
        }
        double f2 = c->bessel ? (double)m / (m - 1) : 1.0;
        c->T[k] = f2 * c->T[k] / (3.0 * m);
        c->theta[k] = w ? f2 * inertia * c->theta[k] / (3.0 * m) : (double)NAN;
    }
    c->nvalid = nvalid;
    c->T_mean = nvalid > 0 ? sc / (3.0 * nvalid) : (double)NAN;
    c->theta_mean = (nvalid > 0 && w) ? inertia * so / (3.0 * nvalid) : (double)NAN;
    return RGA_OK;
}

void rga_cells_hist(const rga_cells *c, rga_hist *phi, rga_hist *T,
                    rga_hist *theta)
{
    assert(c);
    for (int k = 0; k < c->ncell; k++) {
        if (phi) rga_hist_add(phi, c->phi[k], 1.0);
        if (c->count[k] < 2) continue;
        if (T) rga_hist_add(T, c->T[k], 1.0);
        if (theta && !isnan(c->theta[k])) rga_hist_add(theta, c->theta[k], 1.0);
    }
}

/* ======================================================================
 * Orientational correlation
 */

/* A sample exactly at the upper edge (cos^2 = 1, cos = 1: parallel vectors)
 * belongs to the last bin of a closed range, not to the overflow. */
static void add_closed(rga_hist *h, double x)
{
    if (x == h->hi) {
        h->count[h->nbin - 1] += 1.0;
        h->total += 1.0;
    } else {
        rga_hist_add(h, x, 1.0);
    }
}
double rga_lambda(int N, const rg_vec3 *C, const rg_vec3 *Om, rga_hist *cos2,
                  rga_hist *cosp, int *nused)
{
    assert(N == 0 || (C && Om));
    double sum = 0.0;
    int used = 0;
    for (int i = 0; i < N; i++) {
        if (!finite3(C[i]) || !finite3(Om[i])) continue;
        double cc = rgv_norm2(C[i]), oo = rgv_norm2(Om[i]);
        if (!(cc > 0.0) || !(oo > 0.0)) continue;
        double co = rgv_dot(C[i], Om[i]);
        double c2 = co * co / (cc * oo);
        if (c2 > 1.0) c2 = 1.0; /* round-off */
        sum += c2;
        used++;
        if (cos2) add_closed(cos2, c2);
        if (cosp) {
            double cs = co / sqrt(cc * oo);
            if (cs > 1.0) cs = 1.0;
            if (cs < -1.0) cs = -1.0;
            add_closed(cosp, cs);
        }
    }
    if (nused) *nused = used;
    return used > 0 ? sum / used : (double)NAN;
}

/* ======================================================================
 * Velocity distributions
 */
enum { S0, S1, S2, S3, S4, S6, S8, NSUM };

struct rga_vdf {
    double scale;   /* first estimate of sigma given at creation */
    double range;   /* half-range of the histogram in units of scale */
    double s[NSUM]; /* sums of wt x^p, p = 0, 1, 2, 3, 4, 6, 8 */
    rga_hist *h;    /* raw values on [-range scale, range scale) */
};

rga_status rga_vdf_create(double scale, double range, int nbin, rga_vdf **out)
{
    assert(out);
    *out = NULL;
    if (!(scale > 0.0) || !isfinite(scale) || !(range > 0.0) ||
        !isfinite(range) || nbin < 8 || nbin % 2 != 0)
        return RGA_ERR_PARAM;
    rga_vdf *v = calloc(1, sizeof *v);
    if (!v) return RGA_ERR_NOMEM;
    v->scale = scale;
    v->range = range;
    rga_status st = rga_hist_create(-range * scale, range * scale, nbin, &v->h);
    if (st != RGA_OK) {
        free(v);
        return st;
    }
    *out = v;
    return RGA_OK;
}

void rga_vdf_destroy(rga_vdf *v)
{
    if (!v) return;
    rga_hist_destroy(v->h);
    free(v);
}

void rga_vdf_reset(rga_vdf *v)
{
    assert(v);
    for (int p = 0; p < NSUM; p++) v->s[p] = 0.0;
    rga_hist_reset(v->h);
}

void rga_vdf_add(rga_vdf *v, double x, double wt)
{
    if (!isfinite(x)) return;
    double x2 = x * x, x4 = x2 * x2;
    v->s[S0] += wt;
    v->s[S1] += wt * x;
    v->s[S2] += wt * x2;
    v->s[S3] += wt * x2 * x;
    v->s[S4] += wt * x4;
    v->s[S6] += wt * x4 * x2;
    v->s[S8] += wt * x4 * x4;
    rga_hist_add(v->h, x, wt);
}

rga_status rga_vdf_merge(rga_vdf *dst, const rga_vdf *src)
{
    assert(dst && src);
    if (dst->scale != src->scale || dst->range != src->range)
        return RGA_ERR_PARAM;
    rga_status st = rga_hist_merge(dst->h, src->h);
    if (st != RGA_OK) return st;
    for (int p = 0; p < NSUM; p++) dst->s[p] += src->s[p];
    return RGA_OK;
}

int rga_vdf_nbin(const rga_vdf *v)
{
    return v->h->nbin;
}

void rga_vdf_moments(const rga_vdf *v, rga_vdf_info *info)
{
    assert(v && info);
    double n = v->s[S0];
    info->n = n;
    info->p0 = info->p0_err = (double)NAN;
    info->under = v->h->under;
    info->over = v->h->over;
    info->nbin = v->h->nbin;
    info->mean = info->sigma = info->skewness = info->flatness = (double)NAN;
    info->flatness_err = info->bin_width = (double)NAN;
    if (!(n > 0.0)) return;
    double m1 = v->s[S1] / n, m2 = v->s[S2] / n, m3 = v->s[S3] / n;
    double m4 = v->s[S4] / n, m6 = v->s[S6] / n, m8 = v->s[S8] / n;
    double var = m2 - m1 * m1;
    info->mean = m1;
    info->sigma = var > 0.0 ? sqrt(var) : 0.0;
    if (!(var > 0.0)) return;
    double c3 = m3 - 3.0 * m1 * m2 + 2.0 * m1 * m1 * m1;
    double c4 = m4 - 4.0 * m1 * m3 + 6.0 * m1 * m1 * m2 - 3.0 * m1 * m1 * m1 * m1;
    info->skewness = c3 / (var * info->sigma);
    info->flatness = c4 / (var * var);
    info->bin_width = v->h->width / info->sigma;
    /* delta method for F = m4/m2^2 about zero mean (peculiar velocities):
     * var F = [var m4 / m2^4 - 4 m4 cov(m4,m2) / m2^5 + 4 m4^2 var m2 / m2^6] / n
     * (24/n for a Gaussian) */
    double q2 = m2 * m2, q4 = q2 * q2;
    double vf = ((m8 - m4 * m4) / q4 - 4.0 * m4 * (m6 - m2 * m4) / (q4 * m2) +
                 4.0 * m4 * m4 * (m4 - q2) / (q4 * q2)) / n;
    info->flatness_err = vf > 0.0 ? sqrt(vf) : 0.0;
}

/* exp(-x^2/2) averaged over [lo, hi]; erfc on each side of 0 so that far
 * tails keep their relative precision. */
static double gauss_bin(double lo, double hi)
{
    const double s = 0.70710678118654752440, k = 1.25331413731550025121;
    double d;
    if (lo >= 0.0) d = erfc(lo * s) - erfc(hi * s);
    else if (hi <= 0.0) d = erfc(-hi * s) - erfc(-lo * s);
    else d = erf(hi * s) - erf(lo * s);
    return k * d / (hi - lo);
}

/* Given edges (in sigma) and counts of out[nbin], and the number of samples
 * ntot, fit p0 in the core and fill norm, P, err, gauss, dP. */
static rga_status vdf_finish(rga_vdf_bin *out, int nbin, double ntot,
                             double x_core, double *p0, double *p0_err)
{
    if (!(x_core > 0.0)) x_core = RGA_VDF_CORE;
    lsq s;
    memset(&s, 0, sizeof s);
    double w2 = 0.0;
    for (int k = 0; k < nbin; k++) {
        double xc = 0.5 * (out[k].x_lo + out[k].x_hi);
        double wd = out[k].x_hi - out[k].x_lo;
        if (fabs(xc) > x_core || !(out[k].count > 0.0)) continue;
        double f[3] = {1.0, xc, xc * xc};
        lsq_add(&s, 3, f, log(out[k].count / (ntot * wd)), out[k].count);
        w2 = wd * wd;
    }
    *p0 = *p0_err = (double)NAN;
    if (s.n < 3) return RGA_ERR_DATA;
    double p[3], cov[3][3];
    if (lsq_solve(&s, 3, p, cov)) return RGA_ERR_FIT;
    /* the counts are bin averages: for ln p = a + b x + c x^2 the average
     * over a bin of width w at 0 is p(0) (1 + (b^2 + 2c) w^2/24 + O(w^4)) */
    double a = exp(p[0]) / (1.0 + (p[1] * p[1] + 2.0 * p[2]) * w2 / 24.0);
    *p0 = a;
    *p0_err = cov[0][0] > 0.0 ? a * sqrt(cov[0][0]) : 0.0;
    for (int k = 0; k < nbin; k++) {
        rga_vdf_bin *b = &out[k];
        b->x = 0.5 * (b->x_lo + b->x_hi);
        b->norm = ntot * (b->x_hi - b->x_lo) * a;
        b->P = b->count / b->norm;
        b->err = b->count > 0.0 ? sqrt(b->count) / b->norm : 0.0;
        b->gauss = gauss_bin(b->x_lo, b->x_hi);
        b->dP = b->P - b->gauss;
    }
    return RGA_OK;
}

rga_status rga_vdf_result(const rga_vdf *v, double x_core, rga_vdf_bin *out,
                          rga_vdf_info *info)
{
    assert(v && out);
    rga_vdf_info in;
    rga_vdf_moments(v, &in);
    rga_status st = RGA_ERR_DATA;
    if (in.n >= 2.0 && in.sigma > 0.0) {
        const rga_hist *h = v->h;
        double is = 1.0 / in.sigma;
        for (int k = 0; k < h->nbin; k++) {
            out[k].x_lo = (h->lo + k * h->width) * is;
            out[k].x_hi = (h->lo + (k + 1) * h->width) * is;
            out[k].count = h->count[k];
        }
        st = vdf_finish(out, h->nbin, h->total, x_core, &in.p0, &in.p0_err);
    }
    if (info) *info = in;
    return st;
}

struct rga_vdf3 {
    rga_vdf *c[3]; /* x, y, z components */
    double range;  /* half-range of the pooled grid, in sigma */
    int nbin;      /* bins of each component and of the pooled grid */
};

rga_status rga_vdf3_create(rg_vec3 scale, double range, int nbin,
                           rga_vdf3 **out)
{
    assert(out);
    *out = NULL;
    rga_vdf3 *v = calloc(1, sizeof *v);
    if (!v) return RGA_ERR_NOMEM;
    double s[3] = {scale.x, scale.y, scale.z};
    for (int a = 0; a < 3; a++) {
        rga_status st = rga_vdf_create(s[a], range, nbin, &v->c[a]);
        if (st != RGA_OK) {
            rga_vdf3_destroy(v);
            return st;
        }
    }
    v->range = range;
    v->nbin = nbin;
    *out = v;
    return RGA_OK;
}

void rga_vdf3_destroy(rga_vdf3 *v)
{
    if (!v) return;
    for (int a = 0; a < 3; a++) rga_vdf_destroy(v->c[a]);
    free(v);
}

void rga_vdf3_reset(rga_vdf3 *v)
{
    for (int a = 0; a < 3; a++) rga_vdf_reset(v->c[a]);
}

void rga_vdf3_add(rga_vdf3 *v, int N, const rg_vec3 *X)
{
    assert(v && (N == 0 || X));
    for (int i = 0; i < N; i++) {
        if (!finite3(X[i])) continue;
        rga_vdf_add(v->c[0], X[i].x, 1.0);
        rga_vdf_add(v->c[1], X[i].y, 1.0);
        rga_vdf_add(v->c[2], X[i].z, 1.0);
    }
}

rga_status rga_vdf3_merge(rga_vdf3 *dst, const rga_vdf3 *src)
{
    assert(dst && src);
    if (dst->nbin != src->nbin || dst->range != src->range)
        return RGA_ERR_PARAM;
    for (int a = 0; a < 3; a++)
        if (dst->c[a]->scale != src->c[a]->scale) return RGA_ERR_PARAM;
    for (int a = 0; a < 3; a++) {
        rga_status st = rga_vdf_merge(dst->c[a], src->c[a]);
        if (st != RGA_OK) return st;
    }
    return RGA_OK;
}

int rga_vdf3_nbin(const rga_vdf3 *v)
{
    return v->nbin;
}

const rga_vdf *rga_vdf3_component(const rga_vdf3 *v, int a)
{
    assert(v && a >= 0 && a < 3);
    return v->c[a];
}

/* Spread weight cnt, uniform on [e0, e1), over the grid lo + j W (nbin bins);
 * what falls outside goes to *under / *over. */
static void spread(rga_vdf_bin *out, int nbin, double lo, double W, double e0,
                   double e1, double cnt, double *under, double *over)
{
    double len = e1 - e0, hi = lo + nbin * W;
    if (!(len > 0.0)) return;
    if (e0 < lo) *under += cnt * (fmin(e1, lo) - e0) / len;
    if (e1 > hi) *over += cnt * (e1 - fmax(e0, hi)) / len;
    double a = fmax(e0, lo), b = fmin(e1, hi);
    if (!(b > a)) return;
    int j0 = (int)((a - lo) / W), j1 = (int)((b - lo) / W);
    if (j1 >= nbin) j1 = nbin - 1;
    for (int j = j0; j <= j1; j++) {
        double blo = lo + j * W, bhi = lo + (j + 1) * W;
        double ov = fmin(b, bhi) - fmax(a, blo);
        if (ov > 0.0) out[j].count += cnt * ov / len;
    }
}

rga_status rga_vdf3_result(const rga_vdf3 *v, int a, double x_core,
                           rga_vdf_bin *out, rga_vdf_info *info)
{
    assert(v && out);
    if (a >= 0 && a < 3) return rga_vdf_result(v->c[a], x_core, out, info);
    if (a != RGA_POOLED) return RGA_ERR_PARAM;
    int nbin = v->nbin;
    double R = v->range, W = 2.0 * R / nbin;
    rga_vdf_info ci[3], in;
    memset(&in, 0, sizeof in);
    in.nbin = nbin;
    in.sigma = 1.0;
    in.bin_width = W;
    in.p0 = in.p0_err = (double)NAN;
    int ok = 1;
    double fe2 = 0.0;
    for (int c = 0; c < 3; c++) {
        rga_vdf_moments(v->c[c], &ci[c]);
        if (!(ci[c].n >= 2.0) || !(ci[c].sigma > 0.0)) ok = 0;
        in.n += ci[c].n;
        in.mean += ci[c].mean / ci[c].sigma / 3.0;
        in.skewness += ci[c].skewness / 3.0;
        in.flatness += ci[c].flatness / 3.0;
        fe2 += ci[c].flatness_err * ci[c].flatness_err;
    }
    in.flatness_err = sqrt(fe2) / 3.0;
    rga_status st = RGA_ERR_DATA;
    if (ok) {
        for (int k = 0; k < nbin; k++) {
            out[k].x_lo = -R + k * W;
            out[k].x_hi = -R + (k + 1) * W;
            out[k].count = 0.0;
        }
        for (int c = 0; c < 3; c++) {
            const rga_hist *h = v->c[c]->h;
            double is = 1.0 / ci[c].sigma;
            in.under += h->under;
            in.over += h->over;
            for (int k = 0; k < h->nbin; k++)
                if (h->count[k] > 0.0)
                    spread(out, nbin, -R, W, (h->lo + k * h->width) * is,
                           (h->lo + (k + 1) * h->width) * is, h->count[k],
                           &in.under, &in.over);
        }
        st = vdf_finish(out, nbin, in.n, x_core, &in.p0, &in.p0_err);
    } else {
        in.mean = in.skewness = in.flatness = in.flatness_err = (double)NAN;
    }
    if (info) *info = in;
    return st;
}

void rga_flatness3(int N, const rg_vec3 *X, double F[4])
{
    double s[3] = {0, 0, 0}, m2[3] = {0, 0, 0}, m4[3] = {0, 0, 0};
    int n = 0;
    for (int i = 0; i < N; i++) {
        if (!finite3(X[i])) continue;
        s[0] += X[i].x;
        s[1] += X[i].y;
        s[2] += X[i].z;
        n++;
    }
    if (n < 2) {
        for (int a = 0; a < 4; a++) F[a] = (double)NAN;
        return;
    }
    for (int a = 0; a < 3; a++) s[a] /= n;
    for (int i = 0; i < N; i++) {
        if (!finite3(X[i])) continue;
        double d[3] = {X[i].x - s[0], X[i].y - s[1], X[i].z - s[2]};
        for (int a = 0; a < 3; a++) {
            double d2 = d[a] * d[a];
            m2[a] += d2;
            m4[a] += d2 * d2;
        }
    }
    F[3] = 0.0;
    for (int a = 0; a < 3; a++) {
        F[a] = m2[a] > 0.0 ? (m4[a] / n) / ((m2[a] / n) * (m2[a] / n)) : (double)NAN;
        F[3] += F[a] / 3.0;
    }
}

/* ======================================================================
 * Tail fit
 */
static const double GL_X[4] = {-0.86113631159405257522, -0.33998104358485626480,
                               0.33998104358485626480, 0.86113631159405257522};
static const double GL_W[4] = {0.34785484513745385737, 0.65214515486254614263,
                               0.65214515486254614263, 0.34785484513745385737};

void rga_tail_defaults(rga_tail_opts *o)
{
    o->x_min = 2.0;
    o->x_max = 0.0;
    o->min_count = 20.0;
    o->free_prefactor = 0;
}

/* The folded tail: bins half + j (positive side) and half - 1 - j. */
typedef struct {
    const rga_vdf_bin *b; /* the scaled bins */
    int half;             /* nbin / 2 */
    int j0, j1;           /* folded bins j0 <= j < j1 are fitted */
    int np;               /* parameters: ln gamma, alpha[, c] */
} tail_data;

static void fold(const tail_data *t, int j, double *lo, double *hi, double *n,
                 double *norm)
{
    const rga_vdf_bin *p = &t->b[t->half + j], *m = &t->b[t->half - 1 - j];
    *lo = p->x_lo;
    *hi = p->x_hi;
    *n = p->count + m->count;
    *norm = p->norm + m->norm;
}

/* Poisson deviance of the model exp(c - gamma x^alpha), averaged over each
 * bin, against the folded counts; with U and F also the score and the Fisher
 * information in (ln gamma, alpha, c). (double)INFINITY when the model breaks down.
 */
static double tail_pass(const tail_data *t, const double *p, double U[3],
                        double F[3][3])
{
    double g = exp(p[0]), al = p[1], c = t->np > 2 ? p[2] : 0.0, D = 0.0;
    if (U)
        for (int a = 0; a < 3; a++) {
            U[a] = 0.0;
            for (int b = 0; b < 3; b++) F[a][b] = 0.0;
        }
    for (int j = t->j0; j < t->j1; j++) {
        double lo, hi, n, norm;
        fold(t, j, &lo, &hi, &n, &norm);
        double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
        double f = 0.0, d[3] = {0.0, 0.0, 0.0};
        for (int q = 0; q < 4; q++) {
            double x = mid + half * GL_X[q], lx = log(x), gx = g * exp(al * lx);
            double e = 0.5 * GL_W[q] * exp(c - gx);
            f += e;
            d[0] -= gx * e;
            d[1] -= gx * lx * e;
            d[2] += e;
        }
        double mu = norm * f;
        if (!(mu > 0.0) || !isfinite(mu)) return (double)INFINITY;
        /* 2 [mu - n + n ln(n/mu)] = 2 n [t - ln(1 + t)], t = mu/n - 1: no
         * cancellation when the counts are huge and the fit close */
        if (n > 0.0) {
            double tt = (mu - n) / n;
            D += 2.0 * n * (tt - log1p(tt));
        } else {
            D += 2.0 * mu;
        }
        if (U) {
            double r = n / mu - 1.0;
            for (int a = 0; a < t->np; a++) {
                U[a] += r * norm * d[a];
                for (int b = 0; b < t->np; b++)
                    F[a][b] += norm * d[a] * norm * d[b] / mu;
            }
        }
    }
    return D;
}

rga_status rga_tail_fit(const rga_vdf_bin *b, int nbin,
                        const rga_tail_opts *opt, rga_tail *out)
{
    assert(b && out);
    rga_tail_opts o;
    if (opt) o = *opt;
    else rga_tail_defaults(&o);
    memset(out, 0, sizeof *out);
    out->alpha = out->alpha_err = out->gamma = out->gamma_err = (double)NAN;
    out->corr = (double)NAN;
    if (nbin < 4 || nbin % 2 != 0 || !(o.x_min >= 0.0) ||
        !(o.min_count >= 1.0))
        return RGA_ERR_PARAM;
    int half = nbin / 2;
    for (int k = 0; k < half; k++) {
        const rga_vdf_bin *m = &b[k], *p = &b[nbin - 1 - k];
        double tol = 1e-9 * (p->x_hi - p->x_lo);
        if (!(fabs(m->x_lo + p->x_hi) <= tol) || !(fabs(m->x_hi + p->x_lo) <= tol))
            return RGA_ERR_PARAM;
    }
    tail_data t = {b, half, 0, 0, o.free_prefactor ? 3 : 2};
    while (t.j0 < half &&
           0.5 * (b[half + t.j0].x_lo + b[half + t.j0].x_hi) < o.x_min)
        t.j0++;
    t.j1 = t.j0;
    while (t.j1 < half) {
        double lo, hi, n, norm;
        fold(&t, t.j1, &lo, &hi, &n, &norm);
        if (n < o.min_count) break;
        if (o.x_max > 0.0 && hi > o.x_max * (1.0 + 1e-12)) break;
        t.j1++;
    }
    int nfit = t.j1 - t.j0;
    out->nbin = nfit;
    if (nfit < t.np + 2) return RGA_ERR_DATA;
    out->x_lo = b[half + t.j0].x_lo;
    out->x_hi = b[half + t.j1 - 1].x_hi;
    /* start: weighted line ln(-ln P) = ln gamma + alpha ln x, var of the
     * left side 1 / (n ln^2 P) */
    lsq s;
    memset(&s, 0, sizeof s);
    for (int j = t.j0; j < t.j1; j++) {
        double lo, hi, n, norm;
        fold(&t, j, &lo, &hi, &n, &norm);
        out->counts += n;
        double P = n / norm;
        if (!(P > 0.0) || !(P < 1.0)) continue;
        double lp = log(P), f[2] = {1.0, log(0.5 * (lo + hi))};
        lsq_add(&s, 2, f, log(-lp), n * lp * lp);
    }
    double p[3] = {log(0.5), 2.0, 0.0}, cov[3][3], q[2];
    if (s.n >= 2 && lsq_solve(&s, 2, q, cov) == 0 && q[1] > 0.1 && q[1] < 10.0) {
        p[0] = q[0];
        p[1] = q[1];
    }
    double U[3], F[3][3], D = tail_pass(&t, p, U, F);
    if (!isfinite(D)) {
        p[0] = log(0.5);
        p[1] = 2.0;
        D = tail_pass(&t, p, U, F);
        if (!isfinite(D)) return RGA_ERR_FIT;
    }
    int it, converged = 0;
    for (it = 1; it <= 200 && !converged; it++) {
        double inv[3][3], step[3] = {0.0, 0.0, 0.0}, pt[3] = {0.0, 0.0, 0.0};
        if (mat_inverse(t.np, F, inv)) return RGA_ERR_FIT;
        for (int a = 0; a < t.np; a++)
            for (int c = 0; c < t.np; c++) step[a] += inv[a][c] * U[c];
        double lam = 1.0, Dt = (double)INFINITY;
        for (;;) {
            for (int a = 0; a < t.np; a++) pt[a] = p[a] + lam * step[a];
            Dt = (pt[1] > 0.01 && pt[1] < 20.0) ? tail_pass(&t, pt, NULL, NULL)
                                                : (double)INFINITY;
            if (Dt <= D + 1e-11 * (1.0 + fabs(D))) break;
            lam *= 0.5;
            if (lam < 1e-10) break;
        }
        double dmax = 0.0;
        for (int a = 0; a < t.np; a++) dmax = fmax(dmax, fabs(lam * step[a]));
        if (!(Dt <= D + 1e-11 * (1.0 + fabs(D)))) {
            /* no descent possible: converged if the step was already tiny */
            if (dmax < 1e-7) converged = 1;
            else return RGA_ERR_FIT;
            break;
        }
        for (int a = 0; a < t.np; a++) p[a] = pt[a];
        D = tail_pass(&t, p, U, F);
        if (dmax < 1e-10) converged = 1;
    }
    if (!converged) return RGA_ERR_FIT;
    if (mat_inverse(t.np, F, cov)) return RGA_ERR_FIT;
    out->iterations = it - 1;
    out->alpha = p[1];
    out->alpha_err = sqrt(fmax(cov[1][1], 0.0));
    out->gamma = exp(p[0]);
    out->gamma_err = out->gamma * sqrt(fmax(cov[0][0], 0.0));
    out->c = t.np > 2 ? p[2] : 0.0;
    out->c_err = t.np > 2 ? sqrt(fmax(cov[2][2], 0.0)) : 0.0;
    out->corr = cov[0][1] / sqrt(cov[0][0] * cov[1][1]);
    out->deviance = D;
    out->dof = nfit - t.np;
    return RGA_OK;
}

rga_combined rga_combine(int n, const double *x, const double *err)
{
    const double none = (double)NAN;
    rga_combined c = {0, none, none, none, none, none, none};
    double s = 0.0, sw = 0.0, swx = 0.0;
    for (int k = 0; k < n; k++) {
        if (!isfinite(x[k])) continue;
        if (err && !(err[k] > 0.0 && isfinite(err[k]))) continue;
        c.n++;
        s += x[k];
        if (err) {
            double w = 1.0 / (err[k] * err[k]);
            sw += w;
            swx += w * x[k];
        }
    }
    if (c.n == 0) return c;
    c.mean = s / c.n;
    if (err) {
        c.wmean = swx / sw;
        c.werr = 1.0 / sqrt(sw);
    }
    double ss = 0.0, chi = 0.0;
    for (int k = 0; k < n; k++) {
        if (!isfinite(x[k])) continue;
        if (err && !(err[k] > 0.0 && isfinite(err[k]))) continue;
        ss += (x[k] - c.mean) * (x[k] - c.mean);
        if (err) chi += (x[k] - c.wmean) * (x[k] - c.wmean) / (err[k] * err[k]);
    }
    if (c.n >= 2) {
        c.sd = sqrt(ss / (c.n - 1));
        c.err = c.sd / sqrt((double)c.n);
        if (err) c.chi2_dof = chi / (c.n - 1);
    }
    return c;
}

rga_status rga_ab_fit(int n, const double *e, const double *alpha,
                      const double *alpha_err, rga_abfit *out)
{
    assert(out && (n == 0 || (e && alpha)));
    memset(out, 0, sizeof *out);
    out->A = out->A_err = out->B = out->B_err = out->cov_lnA_B = (double)NAN;
    out->chi2 = (double)NAN;
    lsq s;
    memset(&s, 0, sizeof s);
    for (int k = 0; k < n; k++) {
        if (!isfinite(e[k]) || !isfinite(alpha[k])) continue;
        if (!(e[k] >= 0.0 && e[k] < 1.0) || !(alpha[k] < 2.0)) continue;
        double w = 1.0;
        if (alpha_err) {
            if (!(alpha_err[k] > 0.0) || !isfinite(alpha_err[k])) continue;
            w = (2.0 - alpha[k]) / alpha_err[k];
            w *= w;
        }
        double f[2] = {1.0, log(1.0 - e[k] * e[k])};
        lsq_add(&s, 2, f, log(2.0 - alpha[k]), w);
    }
    out->nused = s.n;
    out->dof = s.n - 2;
    if (s.n < (alpha_err ? 2 : 3)) return RGA_ERR_DATA;
    double p[2], cov[3][3];
    if (lsq_solve(&s, 2, p, cov)) return RGA_ERR_FIT;
    double chi = 0.0;
    for (int k = 0; k < n; k++) {
        if (!isfinite(e[k]) || !isfinite(alpha[k])) continue;
        if (!(e[k] >= 0.0 && e[k] < 1.0) || !(alpha[k] < 2.0)) continue;
        double w = 1.0;
        if (alpha_err) {
            if (!(alpha_err[k] > 0.0) || !isfinite(alpha_err[k])) continue;
            w = (2.0 - alpha[k]) / alpha_err[k];
            w *= w;
        }
        double res = log(2.0 - alpha[k]) - p[0] - p[1] * log(1.0 - e[k] * e[k]);
        chi += w * res * res;
    }
    double f = 1.0;
    if (!alpha_err) f = out->dof > 0 ? chi / out->dof : (double)NAN;
    out->chi2 = chi;
    out->A = exp(p[0]);
    out->A_err = out->A * sqrt(f * cov[0][0]);
    out->B = p[1];
    out->B_err = sqrt(f * cov[1][1]);
    out->cov_lnA_B = f * cov[0][1];
    return RGA_OK;
}

/* ======================================================================
 * Pair and spatial velocity correlations
 */
#define CORR_MAX_CELLS 64 /* cells per side at most (memory m^3 ints) */

struct rga_corr {
    double L;       /* box side */
    double r_max;   /* pairs with |r| < r_max are binned */
    double dr;      /* bin width r_max / nbin */
    int nbin;       /* bins */
    int nmax;       /* particle capacity */
    int m;          /* cells per side (>= 4), 0: all pairs */
    double h;       /* cell side L / m (> r_max) */
    int *start;     /* [m^3 + 1] cell k holds sorted slots start[k] ..
                       start[k+1] - 1 */
    int *id;        /* [nmax] particle in each sorted slot */
    int *cell;      /* [nmax] cell of each particle */
    rg_vec3 *pos;   /* [nmax] positions in sorted order (contiguous cells) */
    double nconf;   /* configurations added */
    double ideal;   /* sum over configurations of N (N - 1) / (2 L^3) */
    double *pairs;  /* [nbin] pair counts */
    double *vpairs; /* [nbin] pairs with both C finite */
    double *sum;    /* [3 nbin] sum of C_a(i) C_a(j), a-major */
    double *sum2;   /* [3 nbin] sum of (C_a(i) C_a(j))^2 */
    double c2[3];   /* sum of C_a^2 over particles with finite C */
    double nc;      /* particles with finite C */
};

/* x - L round(x / L), branch-free for |x| < 3 L (the values met here: the
 * conversion to int truncates, which is floor for the positive argument);
 * floor beyond. Branch-free matters: this runs once per candidate pair, on
 * random signs, and floor is a library call on plain x86-64. */
static inline double min_image(double x, double L, double invL)
{
    if (fabs(x) > 3.0 * L) return x - L * floor(x * invL + 0.5);
    int k = (int)(x * invL + 4.5) - 4;
    return x - k * L;
}

static inline rg_vec3 le_sep(rg_vec3 ri, rg_vec3 rj, double L, double invL,
                             double delta)
{
    rg_vec3 d = rgv_sub(rj, ri);
    /* s = +1: the partner's image below (y - L, x - delta); -1: above */
    int s = (d.y > 0.5 * L) - (d.y < -0.5 * L);
    d.y -= s * L;
    d.x = min_image(d.x - s * delta, L, invL);
    d.z = min_image(d.z, L, invL);
    return d;
}

rg_vec3 rga_le_separation(rg_vec3 ri, rg_vec3 rj, double L, double delta)
{
    return le_sep(ri, rj, L, 1.0 / L, delta);
}

rga_status rga_corr_create(double L, double r_max, int nbin, int nmax,
                           int all_pairs, rga_corr **out)
{
    assert(out);
    *out = NULL;
    if (!(L > 0.0) || !isfinite(L) || !(r_max > 0.0) || !(r_max < 0.5 * L) ||
        nbin < 1 || nmax < 0)
        return RGA_ERR_PARAM;
    rga_corr *c = calloc(1, sizeof *c);
    if (!c) return RGA_ERR_NOMEM;
    c->L = L;
    c->r_max = r_max;
    c->nbin = nbin;
    c->dr = r_max / nbin;
    c->nmax = nmax;
    /* cell side h slightly above r_max, so that a window widened against
     * round-off (reach = r_max (1 + 1e-7)) still meets at most 3 columns, or
     * 4 when shifted across the y boundary (width h + 2 reach < 3 h). With
     * 3 cells per side every cell neighbours every other (nothing saved over
     * the plain loop) and 4 shifted columns would not be distinct: the cell
     * list starts at 4. */
    double mf = floor(L / (r_max * (1.0 + 1e-6)));
    int m = mf > CORR_MAX_CELLS ? CORR_MAX_CELLS : (int)mf;
    c->m = (all_pairs || m < 4) ? 0 : m;
    c->h = c->m ? L / c->m : 0.0;
    size_t np = nmax > 0 ? (size_t)nmax : 1, nb = (size_t)nbin;
    size_t ncell = c->m ? (size_t)c->m * (size_t)c->m * (size_t)c->m : 1;
    c->start = malloc((ncell + 1) * sizeof *c->start);
    c->id = malloc(np * sizeof *c->id);
    c->cell = malloc(np * sizeof *c->cell);
    c->pos = malloc(np * sizeof *c->pos);
    c->pairs = malloc(nb * sizeof *c->pairs);
    c->vpairs = malloc(nb * sizeof *c->vpairs);
    c->sum = malloc(3 * nb * sizeof *c->sum);
    c->sum2 = malloc(3 * nb * sizeof *c->sum2);
    if (!c->start || !c->id || !c->cell || !c->pos || !c->pairs ||
        !c->vpairs || !c->sum || !c->sum2) {
        rga_corr_destroy(c);
        return RGA_ERR_NOMEM;
    }
    rga_corr_reset(c);
    *out = c;
    return RGA_OK;
}

void rga_corr_destroy(rga_corr *c)
{
    if (!c) return;
    free(c->start);
    free(c->id);
    free(c->cell);
    free(c->pos);
    free(c->pairs);
    free(c->vpairs);
    free(c->sum);
    free(c->sum2);
    free(c);
}

void rga_corr_reset(rga_corr *c)
{
    assert(c);
    c->nconf = c->ideal = c->nc = 0.0;
    c->c2[0] = c->c2[1] = c->c2[2] = 0.0;
    for (int k = 0; k < c->nbin; k++) c->pairs[k] = c->vpairs[k] = 0.0;
    for (int k = 0; k < 3 * c->nbin; k++) c->sum[k] = c->sum2[k] = 0.0;
}

int rga_corr_nbin(const rga_corr *c)
{
    return c->nbin;
}

int rga_corr_cells(const rga_corr *c)
{
    return c->m;
}

/* Pair (i, j) at squared distance r2 < r_max^2 into c. */
static inline void pair_in(rga_corr *c, const rg_vec3 *C, int i, int j,
                           double r2)
{
    int k = (int)(sqrt(r2) / c->dr);
    if (k >= c->nbin) k = c->nbin - 1;
    c->pairs[k] += 1.0;
    if (!C || !finite3(C[i]) || !finite3(C[j])) return;
    c->vpairs[k] += 1.0;
    double p[3] = {C[i].x * C[j].x, C[i].y * C[j].y, C[i].z * C[j].z};
    for (int a = 0; a < 3; a++) {
        c->sum[a * c->nbin + k] += p[a];
        c->sum2[a * c->nbin + k] += p[a] * p[a];
    }
}

static inline void pair_add(rga_corr *c, const rg_vec3 *C, int i, int j, rg_vec3 d)
{
    double r2 = rgv_norm2(d);
    if (r2 < c->r_max * c->r_max) pair_in(c, C, i, j, r2);
}

static int wrap(int i, int m)
{
    i %= m;
    return i < 0 ? i + m : i;
}

/* The cells that can hold a partner within r_max of some point of cell
 * (ax, ay, az): layers az - 1 .. az + 1, rows ay - 1 .. ay + 1 and, in a row
 * inside the box, columns ax - 1 .. ax + 1. Across the y boundary the
 * partner is seen through its shifted image (above: x + delta, below:
 * x - delta), so there the columns are those meeting the cell's x range
 * moved by -delta (top row looking up) or +delta (bottom row looking down),
 * widened by r_max + eps: up to 4 columns, distinct since m >= 4. The
 * relation is symmetric (B is listed for A iff A is listed for B, up to
 * cells further apart than r_max + eps), so visiting each listed pair of
 * cells once, from the lower index, visits every close pair once. Returns
 * the number of cells written to nb (at most 3 x 3 x 4). */
static int corr_neighbours(const rga_corr *c, int ax, int ay, int az,
                           double delta, int *nb)
{
    int m = c->m, n = 0;
    double h = c->h, reach = c->r_max * (1.0 + 1e-7);
    for (int dz = -1; dz <= 1; dz++) {
        int jz = wrap(az + dz, m);
        for (int dy = -1; dy <= 1; dy++) {
            int jy = ay + dy, x0 = ax - 1, x1 = ax + 1;
            double shift = 0.0;
            if (jy == m) {
                jy = 0;
                shift = -delta;
            } else if (jy < 0) {
                jy = m - 1;
                shift = delta;
            }
            if (shift != 0.0) {
                x0 = (int)floor((ax * h + shift - reach) / h);
                x1 = (int)floor(((ax + 1) * h + shift + reach) / h);
            }
            for (int jx = x0; jx <= x1; jx++)
                nb[n++] = wrap(jx, m) + m * (jy + m * jz);
        }
    }
    return n;
}

/* The velocity sums of one configuration into c (g's normalisation too). */
static void corr_conf(rga_corr *c, int N, const rg_vec3 *C)
{
    double L = c->L;
    c->nconf += 1.0;
    c->ideal += (double)N * (N - 1) / (2.0 * L * L * L);
    if (C)
        for (int i = 0; i < N; i++) {
            if (!finite3(C[i])) continue;
            c->c2[0] += C[i].x * C[i].x;
            c->c2[1] += C[i].y * C[i].y;
            c->c2[2] += C[i].z * C[i].z;
            c->nc += 1.0;
        }
}

/* One pass over the pairs of a configuration for c and, when d is not
 * NULL, for d too (velocities D): d has c's geometry, so the pairs and
 * separations are found once. */
static rga_status corr_add2(rga_corr *c, const rg_vec3 *C, rga_corr *d,
                            const rg_vec3 *D, int N, const rg_vec3 *r,
                            double delta)
{
    assert(c && (N == 0 || r));
    if (N < 0 || N > c->nmax || !isfinite(delta)) return RGA_ERR_PARAM;
    if (d && (d->L != c->L || d->r_max != c->r_max || d->nbin != c->nbin ||
              d->m != c->m || N > d->nmax))
        return RGA_ERR_PARAM;
    for (int i = 0; i < N; i++)
        if (!finite3(r[i])) return RGA_ERR_PARAM;
    double L = c->L, invL = 1.0 / L;
    delta -= L * floor(delta / L);
    if (delta >= L) delta = 0.0; /* round-off of a tiny negative delta */
    corr_conf(c, N, C);
    if (d) corr_conf(d, N, D);
    if (c->m == 0) {
        for (int i = 0; i < N; i++)
            for (int j = i + 1; j < N; j++) {
                rg_vec3 sep = le_sep(r[i], r[j], L, invL, delta);
                pair_add(c, C, i, j, sep);
                if (d) pair_add(d, D, i, j, sep);
            }
        return RGA_OK;
    }
    /* counting sort of the particles by cell: contiguous cells */
    int m = c->m, ncell = m * m * m;
    for (int k = 0; k <= ncell; k++) c->start[k] = 0;
    for (int i = 0; i < N; i++) {
        int k = cell_coord(r[i].x, L, m) +
                m * (cell_coord(r[i].y, L, m) + m * cell_coord(r[i].z, L, m));
        c->cell[i] = k;
        c->start[k + 1]++;
    }
    for (int k = 0; k < ncell; k++) c->start[k + 1] += c->start[k];
    for (int i = N - 1; i >= 0; i--) {
        int slot = --c->start[c->cell[i] + 1];
        c->id[slot] = i;
        c->pos[slot] = r[i];
    }
    /* start[k + 1] went down once per member of cell k, to the first slot
     * of k: shift down by one */
    for (int k = 0; k < ncell; k++) c->start[k] = c->start[k + 1];
    c->start[ncell] = N;
    int nb[36];
    for (int A = 0; A < ncell; A++) {
        int a0 = c->start[A], a1 = c->start[A + 1];
        if (a0 == a1) continue;
        int nn = corr_neighbours(c, A % m, (A / m) % m, A / (m * m), delta, nb);
        int ax = A % m, ay = (A / m) % m, az = A / (m * m);
        double r2max = c->r_max * c->r_max;
        for (int q = 0; q < nn; q++) {
            int B = nb[q];
            if (B < A) continue;
            int b1 = c->start[B + 1];
            /* neighbours inside the box (no periodic or Lees-Edwards wrap,
             * m >= 4): the separation is the plain difference, the value
             * le_sep gives there to the bit */
            int bx = B % m, by = (B / m) % m, bz = B / (m * m);
            int plain = abs(ax - bx) <= 1 && abs(ay - by) <= 1 &&
                        abs(az - bz) <= 1;
            for (int sa = a0; sa < a1; sa++) {
                rg_vec3 ra = c->pos[sa];
                int ia = c->id[sa];
                for (int sb = B == A ? sa + 1 : c->start[B]; sb < b1; sb++) {
                    rg_vec3 sep = plain ? rgv_sub(c->pos[sb], ra)
                                        : le_sep(ra, c->pos[sb], L, invL, delta);
                    double r2 = rgv_norm2(sep);
                    if (!(r2 < r2max)) continue;
                    pair_in(c, C, ia, c->id[sb], r2);
                    if (d) pair_in(d, D, ia, c->id[sb], r2);
                }
            }
        }
    }
    return RGA_OK;
}

rga_status rga_corr_add(rga_corr *c, int N, const rg_vec3 *r,
                        const rg_vec3 *C, double delta)
{
    return corr_add2(c, C, NULL, NULL, N, r, delta);
}

rga_status rga_corr_add2(rga_corr *c, const rg_vec3 *C, rga_corr *d,
                         const rg_vec3 *D, int N, const rg_vec3 *r,
                         double delta)
{
    assert(d);
    return corr_add2(c, C, d, D, N, r, delta);
}

rga_status rga_corr_merge(rga_corr *dst, const rga_corr *src)
{
    assert(dst && src);
    if (dst->L != src->L || dst->r_max != src->r_max || dst->nbin != src->nbin)
        return RGA_ERR_PARAM;
    dst->nconf += src->nconf;
    dst->ideal += src->ideal;
    dst->nc += src->nc;
    for (int a = 0; a < 3; a++) dst->c2[a] += src->c2[a];
    for (int k = 0; k < dst->nbin; k++) {
        dst->pairs[k] += src->pairs[k];
        dst->vpairs[k] += src->vpairs[k];
    }
    for (int k = 0; k < 3 * dst->nbin; k++) {
        dst->sum[k] += src->sum[k];
        dst->sum2[k] += src->sum2[k];
    }
    return RGA_OK;
}

rga_status rga_corr_result(const rga_corr *c, rga_corr_bin *out, double C2[3])
{
    assert(c && out);
    double c2[3];
    for (int a = 0; a < 3; a++) c2[a] = c->nc > 0.0 ? c->c2[a] / c->nc : (double)NAN;
    if (C2)
        for (int a = 0; a < 3; a++) C2[a] = c2[a];
    if (!(c->nconf > 0.0)) return RGA_ERR_DATA;
    for (int k = 0; k < c->nbin; k++) {
        rga_corr_bin *b = &out[k];
        b->r_lo = k * c->dr;
        b->r_hi = (k + 1) * c->dr;
        b->r = 0.5 * (b->r_lo + b->r_hi);
        b->pairs = c->pairs[k];
        double shell = (4.0 * PI / 3.0) *
                       (b->r_hi * b->r_hi * b->r_hi - b->r_lo * b->r_lo * b->r_lo);
        b->ideal = c->ideal * shell;
        b->g = b->ideal > 0.0 ? b->pairs / b->ideal : (double)NAN;
        b->g_err = b->ideal > 0.0 ? sqrt(b->pairs) / b->ideal : (double)NAN;
        b->vpairs = c->vpairs[k];
        for (int a = 0; a < 3; a++) {
            double vp = b->vpairs, s = c->sum[a * c->nbin + k];
            double s2 = c->sum2[a * c->nbin + k];
            b->G[a] = vp > 0.0 ? s / vp : (double)NAN;
            double var = vp > 1.0 ? s2 / vp - b->G[a] * b->G[a] : (double)NAN;
            b->G_err[a] = vp > 1.0 ? sqrt(fmax(var, 0.0) / vp) : (double)NAN;
            b->Gn[a] = b->G[a] / c2[a];
        }
    }
    return RGA_OK;
}

/* ======================================================================
 * Accumulator state as arrays of doubles, for checkpoints: what the
 * accumulators have summed, not their fixed set-up (given at creation).
 */
static size_t hist_state_len(const rga_hist *h) { return 4 + (size_t)h->nbin; }

static double *hist_state_get(const rga_hist *h, double *p)
{
    *p++ = h->under;
    *p++ = h->over;
    *p++ = h->nan;
    *p++ = h->total;
    memcpy(p, h->count, (size_t)h->nbin * sizeof *p);
    return p + h->nbin;
}

static const double *hist_state_set(rga_hist *h, const double *p)
{
    h->under = *p++;
    h->over = *p++;
    h->nan = *p++;
    h->total = *p++;
    memcpy(h->count, p, (size_t)h->nbin * sizeof *p);
    return p + h->nbin;
}

size_t rga_hist_state_len(const rga_hist *h) { return hist_state_len(h); }
void rga_hist_state_get(const rga_hist *h, double *out)
{
    hist_state_get(h, out);
}
void rga_hist_state_set(rga_hist *h, const double *in) { hist_state_set(h, in); }

size_t rga_vdf3_state_len(const rga_vdf3 *v)
{
    size_t n = 0;
    for (int a = 0; a < 3; a++) n += NSUM + hist_state_len(v->c[a]->h);
    return n;
}

void rga_vdf3_state_get(const rga_vdf3 *v, double *out)
{
    for (int a = 0; a < 3; a++) {
        memcpy(out, v->c[a]->s, NSUM * sizeof *out);
        out = hist_state_get(v->c[a]->h, out + NSUM);
    }
}

void rga_vdf3_state_set(rga_vdf3 *v, const double *in)
{
    for (int a = 0; a < 3; a++) {
        memcpy(v->c[a]->s, in, NSUM * sizeof *in);
        in = hist_state_set(v->c[a]->h, in + NSUM);
    }
}

size_t rga_corr_state_len(const rga_corr *c) { return 6 + 8 * (size_t)c->nbin; }

void rga_corr_state_get(const rga_corr *c, double *p)
{
    size_t nb = (size_t)c->nbin;
    *p++ = c->nconf;
    *p++ = c->ideal;
    *p++ = c->nc;
    for (int a = 0; a < 3; a++) *p++ = c->c2[a];
    memcpy(p, c->pairs, nb * sizeof *p);
    memcpy(p + nb, c->vpairs, nb * sizeof *p);
    memcpy(p + 2 * nb, c->sum, 3 * nb * sizeof *p);
    memcpy(p + 5 * nb, c->sum2, 3 * nb * sizeof *p);
}

void rga_corr_state_set(rga_corr *c, const double *p)
{
    size_t nb = (size_t)c->nbin;
    c->nconf = *p++;
    c->ideal = *p++;
    c->nc = *p++;
    for (int a = 0; a < 3; a++) c->c2[a] = *p++;
    memcpy(c->pairs, p, nb * sizeof *p);
    memcpy(c->vpairs, p + nb, nb * sizeof *p);
    memcpy(c->sum, p + 2 * nb, 3 * nb * sizeof *p);
    memcpy(c->sum2, p + 5 * nb, 3 * nb * sizeof *p);
}
