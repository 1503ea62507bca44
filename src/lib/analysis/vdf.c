/*
 * vdf.c - velocity distributions (see vdf.h).
 *
 * Memory is obtained only in the _create functions; every other function
 * works in what they set up, so it can be called from inside a run at any
 * rate without allocating.
 */
#include "vdf.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hist.h"
#include "lsq.h"

/* the running sums: weight, then wt x^p for p = 1, 2, 3, 4, 6, 8 */
enum { S0, S1, S2, S3, S4, S6, S8, NSUM };

struct rga_vdf {
    double scale;   /* first estimate of sigma given at creation */
    double range;   /* half-range of the histogram in units of scale */
    double s[NSUM]; /* sums of wt x^p, p = 0, 1, 2, 3, 4, 6, 8 */
    rga_hist *h;    /* raw values on [-range scale, range scale) */
};

rg_status rga_vdf_create(double scale, double range, int nbin, rga_vdf **out)
{
    assert(out);
    *out = NULL;
    if (!(scale > 0.0) || !isfinite(scale) || !(range > 0.0) ||
        !isfinite(range) || nbin < 8 || nbin % 2 != 0)
        return RG_ERR_PARAM;
    rga_vdf *v = calloc(1, sizeof *v);
    if (!v) return RG_ERR_NOMEM;
    v->scale = scale;
    v->range = range;
    rg_status st = rga_hist_create(-range * scale, range * scale, nbin, &v->h);
    if (st != RG_OK) {
        free(v);
        return st;
    }
    *out = v;
    return RG_OK;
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

rg_status rga_vdf_merge(rga_vdf *dst, const rga_vdf *src)
{
    assert(dst && src);
    if (dst->scale != src->scale || dst->range != src->range)
        return RG_ERR_PARAM;
    rg_status st = rga_hist_merge(dst->h, src->h);
    if (st != RG_OK) return st;
    for (int p = 0; p < NSUM; p++) dst->s[p] += src->s[p];
    return RG_OK;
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
static rg_status vdf_finish(rga_vdf_bin *out, int nbin, double ntot,
                             double x_core, double *p0, double *p0_err)
{
    if (!(x_core > 0.0)) x_core = RGA_VDF_CORE;
    rglsq s;
    memset(&s, 0, sizeof s);
    double w2 = 0.0;
    for (int k = 0; k < nbin; k++) {
        double xc = 0.5 * (out[k].x_lo + out[k].x_hi);
        double wd = out[k].x_hi - out[k].x_lo;
        if (fabs(xc) > x_core || !(out[k].count > 0.0)) continue;
        double f[3] = {1.0, xc, xc * xc};
        rglsq_add(&s, 3, f, log(out[k].count / (ntot * wd)), out[k].count);
        w2 = wd * wd;
    }
    *p0 = *p0_err = (double)NAN;
    if (s.n < 3) return RG_ERR_DATA;
    double p[3], cov[3][3];
    if (rglsq_solve(&s, 3, p, cov)) return RG_ERR_FIT;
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
    return RG_OK;
}

rg_status rga_vdf_result(const rga_vdf *v, double x_core, rga_vdf_bin *out,
                          rga_vdf_info *info)
{
    assert(v && out);
    rga_vdf_info in;
    rga_vdf_moments(v, &in);
    rg_status st = RG_ERR_DATA;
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

rg_status rga_vdf3_create(rg_vec3 scale, double range, int nbin,
                           rga_vdf3 **out)
{
    assert(out);
    *out = NULL;
    rga_vdf3 *v = calloc(1, sizeof *v);
    if (!v) return RG_ERR_NOMEM;
    double s[3] = {scale.x, scale.y, scale.z};
    for (int a = 0; a < 3; a++) {
        rg_status st = rga_vdf_create(s[a], range, nbin, &v->c[a]);
        if (st != RG_OK) {
            rga_vdf3_destroy(v);
            return st;
        }
    }
    v->range = range;
    v->nbin = nbin;
    *out = v;
    return RG_OK;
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

/* rga_vdf_add at weight 1 of component a of every finite X[i], one pass
 * per component (a constant in each inlined copy): the moment sums in
 * locals (the products by wt = 1 are exact), so each meets the same
 * additions in the same order as with rga_vdf_add, to the bit. The
 * histogram's weights are whole numbers, so its total is counted in an
 * integer and added once (exact below 2^53, as adding 1 at a time is). */
static inline __attribute__((always_inline)) void
vdf_add_component(rga_vdf *v, int N, const rg_vec3 *X, int a)
{
    double s0 = v->s[S0], s1 = v->s[S1], s2 = v->s[S2], s3 = v->s[S3];
    double s4 = v->s[S4], s6 = v->s[S6], s8 = v->s[S8];
    rga_hist *h = v->h;
    double lo = h->lo, hi = h->hi, width = h->width;
    int nbin = h->nbin;
    long long n = 0;
    for (int i = 0; i < N; i++) {
        rg_vec3 y = X[i];
        /* a finite sum has finite terms; the full test only when it is not */
        if (!isfinite(y.x + y.y + y.z) && !rgv_isfinite(y)) continue;
        double x = a == 0 ? y.x : a == 1 ? y.y : y.z;
        double x2 = x * x, x4 = x2 * x2;
        s0 += 1.0;
        s1 += x;
        s2 += x2;
        s3 += x2 * x;
        s4 += x4;
        s6 += x4 * x2;
        s8 += x4 * x4;
        n++;
        if (x < lo) {
            h->under += 1.0;
        } else if (x >= hi) {
            h->over += 1.0;
        } else {
            int k = (int)((x - lo) / width); /* rga_hist_bin's */
            h->count[k < nbin ? k : nbin - 1] += 1.0;
        }
    }
    h->total += (double)n;
    v->s[S0] = s0;
    v->s[S1] = s1;
    v->s[S2] = s2;
    v->s[S3] = s3;
    v->s[S4] = s4;
    v->s[S6] = s6;
    v->s[S8] = s8;
}

void rga_vdf3_add(rga_vdf3 *v, int N, const rg_vec3 *X)
{
    assert(v && (N == 0 || X));
    vdf_add_component(v->c[0], N, X, 0);
    vdf_add_component(v->c[1], N, X, 1);
    vdf_add_component(v->c[2], N, X, 2);
}

rg_status rga_vdf3_merge(rga_vdf3 *dst, const rga_vdf3 *src)
{
    assert(dst && src);
    if (dst->nbin != src->nbin || dst->range != src->range)
        return RG_ERR_PARAM;
    for (int a = 0; a < 3; a++)
        if (dst->c[a]->scale != src->c[a]->scale) return RG_ERR_PARAM;
    for (int a = 0; a < 3; a++) {
        rg_status st = rga_vdf_merge(dst->c[a], src->c[a]);
        if (st != RG_OK) return st;
    }
    return RG_OK;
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

rg_status rga_vdf3_result(const rga_vdf3 *v, int a, double x_core,
                           rga_vdf_bin *out, rga_vdf_info *info)
{
    assert(v && out);
    if (a >= 0 && a < 3) return rga_vdf_result(v->c[a], x_core, out, info);
    if (a != RGA_POOLED) return RG_ERR_PARAM;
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
    rg_status st = RG_ERR_DATA;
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

/* Accumulator state as doubles, for checkpoints. */
size_t rga_vdf3_state_len(const rga_vdf3 *v)
{
    size_t n = 0;
    for (int a = 0; a < 3; a++) n += NSUM + rga_hist_state_len(v->c[a]->h);
    return n;
}

void rga_vdf3_state_get(const rga_vdf3 *v, double *out)
{
    for (int a = 0; a < 3; a++) {
        memcpy(out, v->c[a]->s, NSUM * sizeof *out);
        rga_hist_state_get(v->c[a]->h, out + NSUM);
        out += NSUM + rga_hist_state_len(v->c[a]->h);
    }
}

void rga_vdf3_state_set(rga_vdf3 *v, const double *in)
{
    for (int a = 0; a < 3; a++) {
        memcpy(v->c[a]->s, in, NSUM * sizeof *in);
        rga_hist_state_set(v->c[a]->h, in + NSUM);
        in += NSUM + rga_hist_state_len(v->c[a]->h);
    }
}
