/*
 * tailfit.c - stretched-exponential tail fits (see tailfit.h).
 *
 * No memory is obtained: the fit works in the caller's bins and on the stack.
 */
#include "tailfit.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lsq.h"

/* 4-point Gauss-Legendre nodes and weights on [-1, 1] (the model is
 * integrated over each bin) */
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

static rg_status fit_bins(const tail_data *tp, rga_tail *out);

/* Checks shared by the fits: 0 when the nbin bins are even in number and
 * symmetric about 0. */
static int bins_ok(const rga_vdf_bin *b, int nbin)
{
    if (nbin < 4 || nbin % 2 != 0) return -1;
    int half = nbin / 2;
    for (int k = 0; k < half; k++) {
        const rga_vdf_bin *m = &b[k], *p = &b[nbin - 1 - k];
        double tol = 1e-9 * (p->x_hi - p->x_lo);
        if (!(fabs(m->x_lo + p->x_hi) <= tol) || !(fabs(m->x_hi + p->x_lo) <= tol))
            return -1;
    }
    return 0;
}

rg_status rga_tail_fit(const rga_vdf_bin *b, int nbin,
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
        return RG_ERR_PARAM;
    int half = nbin / 2;
    for (int k = 0; k < half; k++) {
        const rga_vdf_bin *m = &b[k], *p = &b[nbin - 1 - k];
        double tol = 1e-9 * (p->x_hi - p->x_lo);
        if (!(fabs(m->x_lo + p->x_hi) <= tol) || !(fabs(m->x_hi + p->x_lo) <= tol))
            return RG_ERR_PARAM;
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
    return fit_bins(&t, out);
}

/* The fit of the folded bins t->j0 <= j < t->j1 into out (out already
 * cleared, alpha and the rest NaN). */
static rg_status fit_bins(const tail_data *tp, rga_tail *out)
{
    tail_data t = *tp;
    const rga_vdf_bin *b = t.b;
    int half = t.half;
    int nfit = t.j1 - t.j0;
    out->nbin = nfit;
    if (nfit < t.np + 2) return RG_ERR_DATA;
    out->x_lo = b[half + t.j0].x_lo;
    out->x_hi = b[half + t.j1 - 1].x_hi;
    /* start: weighted line ln(-ln P) = ln gamma + alpha ln x, var of the
     * left side 1 / (n ln^2 P) */
    rglsq s;
    memset(&s, 0, sizeof s);
    for (int j = t.j0; j < t.j1; j++) {
        double lo, hi, n, norm;
        fold(&t, j, &lo, &hi, &n, &norm);
        out->counts += n;
        double P = n / norm;
        if (!(P > 0.0) || !(P < 1.0)) continue;
        double lp = log(P), f[2] = {1.0, log(0.5 * (lo + hi))};
        rglsq_add(&s, 2, f, log(-lp), n * lp * lp);
    }
    double p[3] = {log(0.5), 2.0, 0.0}, cov[3][3], q[2];
    if (s.n >= 2 && rglsq_solve(&s, 2, q, cov) == 0 && q[1] > 0.1 && q[1] < 10.0) {
        p[0] = q[0];
        p[1] = q[1];
    }
    double U[3], F[3][3], D = tail_pass(&t, p, U, F);
    if (!isfinite(D)) {
        p[0] = log(0.5);
        p[1] = 2.0;
        D = tail_pass(&t, p, U, F);
        if (!isfinite(D)) return RG_ERR_FIT;
    }
    int it, converged = 0;
    for (it = 1; it <= 200 && !converged; it++) {
        double inv[3][3], step[3] = {0.0, 0.0, 0.0}, pt[3] = {0.0, 0.0, 0.0};
        if (rglsq_inverse(t.np, F, inv)) return RG_ERR_FIT;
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
            else return RG_ERR_FIT;
            break;
        }
        for (int a = 0; a < t.np; a++) p[a] = pt[a];
        D = tail_pass(&t, p, U, F);
        if (dmax < 1e-10) converged = 1;
    }
    if (!converged) return RG_ERR_FIT;
    if (rglsq_inverse(t.np, F, cov)) return RG_ERR_FIT;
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
    return RG_OK;
}

/* ---------------------------------------------------------------------- */
/* fit windows and the local exponent (tailfit.h)                         */

static void tail_clear(rga_tail *out)
{
    memset(out, 0, sizeof *out);
    out->alpha = out->alpha_err = out->gamma = out->gamma_err = (double)NAN;
    out->corr = (double)NAN;
}

double rga_tail_cut(const rga_vdf_bin *b, int nbin, double x_min,
                    double min_count)
{
    if (bins_ok(b, nbin) != 0 || !(min_count >= 1.0)) return (double)NAN;
    int half = nbin / 2, j = 0;
    while (j < half && 0.5 * (b[half + j].x_lo + b[half + j].x_hi) < x_min) j++;
    double hi = (double)NAN;
    for (; j < half; j++) {
        if (b[half + j].count + b[half - 1 - j].count < min_count) break;
        hi = b[half + j].x_hi;
    }
    return hi;
}

rg_status rga_tail_fit_range(const rga_vdf_bin *b, int nbin, double x_min,
                             double x_max, rga_tail *out)
{
    assert(b && out);
    tail_clear(out);
    if (bins_ok(b, nbin) != 0 || !(x_min >= 0.0) || !(x_max > x_min))
        return RG_ERR_PARAM;
    int half = nbin / 2;
    tail_data t = {b, half, 0, 0, 2};
    while (t.j0 < half &&
           0.5 * (b[half + t.j0].x_lo + b[half + t.j0].x_hi) < x_min)
        t.j0++;
    t.j1 = t.j0;
    while (t.j1 < half && b[half + t.j1].x_hi <= x_max * (1.0 + 1e-12)) t.j1++;
    return fit_bins(&t, out);
}

int rga_tail_local(const rga_vdf_bin *b, int nbin, double width,
                   double min_count, rga_tail_local_pt *pt, int max)
{
    if (bins_ok(b, nbin) != 0 || !(width > 0.0) || !(min_count >= 1.0))
        return -1;
    int half = nbin / 2, np = 0;
    /* coarse folded bins of the given width from x = 0: counts, expected
     * counts per unit P (norm), and the mean ln x weighted by counts */
    double py = 0, pey = 0, plx = 0; /* the previous coarse bin */
    int have = 0;
    int j = 0;
    while (j < half && np < max) {
        double lo = b[half + j].x_lo, n = 0, norm = 0, slx = 0;
        int k = j;
        while (k < half && b[half + k].x_hi <= lo + width * (1.0 + 1e-9)) {
            const rga_vdf_bin *p = &b[half + k], *m = &b[half - 1 - k];
            double c = p->count + m->count;
            n += c;
            norm += p->norm + m->norm;
            slx += log(0.5 * (p->x_lo + p->x_hi)) * (c > 0 ? c : 0);
            k++;
        }
        if (k == j) break;
        j = k;
        if (n < min_count) break;
        double P = n / norm;
        if (!(P > 0.0 && P < 1.0)) {
            have = 0;
            continue;
        }
        double cur = log(-log(P));
        /* var ln P = 1/n (Poisson); ln(-ln P) has that over (ln P)^2 */
        double cur_e = 1.0 / (sqrt(n) * fabs(log(P)));
        double cur_lx = slx / n;
        if (have) {
            double dx = cur_lx - plx;
            if (dx > 0) {
                pt[np].x = exp(0.5 * (cur_lx + plx));
                pt[np].slope = (cur - py) / dx;
                pt[np].err = sqrt(cur_e * cur_e + pey * pey) / dx;
                np++;
            }
        }
        py = cur, pey = cur_e, plx = cur_lx;
        have = 1;
    }
    return np;
}
