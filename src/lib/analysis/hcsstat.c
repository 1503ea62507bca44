/*
 * hcsstat.c - the cooling state's estimators and theory (see hcsstat.h).
 *
 * The moments are sums over the particles in one pass after the means;
 * the cumulants are ratios of them, so the velocities' scale cancels.
 */
#include "hcsstat.h"

#include <assert.h>
#include <math.h>

static int finite3(rg_vec3 a) { return isfinite(a.x + a.y + a.z); }

/* the mean of the finite vectors of x (zero when none) */
static rg_vec3 mean_of(int N, const rg_vec3 *x)
{
    double sx = 0, sy = 0, sz = 0;
    int n = 0;
    for (int i = 0; i < N; i++) {
        if (!finite3(x[i])) continue;
        sx += x[i].x;
        sy += x[i].y;
        sz += x[i].z;
        n++;
    }
    return n ? rgv_make(sx / n, sy / n, sz / n) : rgv_make(0, 0, 0);
}

void rga_hcs_snapshot(int N, const rg_vec3 *v, const rg_vec3 *w, double kappa,
                      rga_hist *cosp, rga_hcs_snap *s)
{
    assert(N == 0 || (v && w));
    rg_vec3 mv = mean_of(N, v), mw = mean_of(N, w);
    double c2 = 0, c4 = 0, w2 = 0, w4 = 0, cw = 0, q2 = 0, q4 = 0;
    int n = 0, m = 0;
    for (int i = 0; i < N; i++) {
        if (!finite3(v[i]) || !finite3(w[i])) continue;
        rg_vec3 C = rgv_sub(v[i], mv), O = rgv_sub(w[i], mw);
        double cc = rgv_norm2(C), oo = rgv_norm2(O);
        c2 += cc;
        c4 += cc * cc;
        w2 += oo;
        w4 += oo * oo;
        cw += cc * oo;
        n++;
        if (!(cc > 0) || !(oo > 0)) continue;
        double co = rgv_dot(C, O) / sqrt(cc * oo);
        if (co > 1) co = 1;
        if (co < -1) co = -1;
        double x2 = co * co;
        q2 += x2;
        q4 += x2 * x2;
        m++;
        if (cosp) {
            if (co == cosp->hi) co = nextafter(co, cosp->lo); /* closed range */
            rga_hist_add(cosp, co, 1.0);
        }
    }
    double nan = (double)NAN;
    if (n == 0) {
        s->T = s->theta = s->a20 = s->a02 = s->a11 = nan;
    } else {
        c2 /= n, c4 /= n, w2 /= n, w4 /= n, cw /= n;
        s->T = c2 / 3;
        s->theta = kappa / 4 * w2 / 3;
        s->a20 = c2 > 0 ? 0.6 * c4 / (c2 * c2) - 1 : nan;
        s->a02 = w2 > 0 ? 0.6 * w4 / (w2 * w2) - 1 : nan;
        s->a11 = c2 > 0 && w2 > 0 ? cw / (c2 * w2) - 1 : nan;
    }
    s->n = m;
    if (m == 0) {
        s->cos2 = s->P2 = s->P4 = nan;
        return;
    }
    q2 /= m, q4 /= m;
    s->cos2 = q2;
    s->P2 = 1.5 * q2 - 0.5;
    s->P4 = (35 * q4 - 30 * q2 + 3) / 8;
}

/* mean of the finite x[lo, hi); *m the count */
static double window_mean(const double *x, size_t lo, size_t hi, size_t *m)
{
    double s = 0;
    *m = 0;
    for (size_t i = lo; i < hi; i++) {
        if (!isfinite(x[i])) continue;
        s += x[i];
        (*m)++;
    }
    return *m ? s / (double)*m : (double)NAN;
}

size_t rga_hcs_settle(const double *x, size_t n, size_t width, double final,
                      double final_err, double k)
{
    if (width < 2) width = 2;
    if (!isfinite(final_err)) final_err = 0;
    /* the scatter of the window means in the second half */
    size_t nw = 0, m;
    double s = 0, ss = 0;
    for (size_t j = (n / 2 + width - 1) / width * width; j + width <= n;
         j += width) {
        double w = window_mean(x, j, j + width, &m);
        if (!m) continue;
        s += w;
        ss += w * w;
        nw++;
    }
    double var = nw > 1 ? (ss - s * s / (double)nw) / (double)(nw - 1) : 0;
    double tol = k * sqrt((var > 0 ? var : 0) + final_err * final_err);
    size_t settled = 0; /* the first sample of the run of windows within */
    for (size_t j = 0; j < n; j += width) {
        size_t hi = j + width < n ? j + width : n;
        double w = window_mean(x, j, hi, &m);
        if (m && fabs(w - final) > tol) settled = hi;
    }
    return settled;
}

/* the closure's coefficients A, B, C */
static void hz_abc(double kappa, double e, double beta, double *A, double *B,
                   double *C)
{
    double eta = kappa * (1 + beta) / (2 * (1 + kappa)), q = eta / kappa;
    *A = (1 - e * e) / 4 + eta * (1 - eta);
    *B = eta * eta / kappa;
    *C = q * (1 - q);
}

double rga_hcs_theta_over_T(double kappa, double e, double beta)
{
    double A, B, C;
    hz_abc(kappa, e, beta, &A, &B, &C);
    double d = A - C;
    if (!(B > 0)) return d > 0 ? (double)INFINITY : 0.0;
    /* the positive root, in the form that keeps its digits when d > 0
     * and B is small: r = 2B / (sqrt(d^2 + 4B^2) - d) */
    double s = sqrt(d * d + 4 * B * B);
    return d > 0 ? (d + s) / (2 * B) : 2 * B / (s - d);
}

double rga_hcs_relax_rate(double kappa, double e, double beta)
{
    double A, B, C;
    hz_abc(kappa, e, beta, &A, &B, &C);
    return 4.0 / 3.0 * sqrt((A - C) * (A - C) + 4 * B * B);
}

double rga_hcs_cooling_rate(double kappa, double e, double beta, double r)
{
    double A, B, C;
    hz_abc(kappa, e, beta, &A, &B, &C);
    return 4.0 / 3.0 * (A - B * r);
}

double rga_hcs_white_theta_over_T(double kappa, double beta)
{
    double eta = kappa * (1 + beta) / (2 * (1 + kappa));
    return eta * kappa / (kappa - eta);
}

double rga_hcs_a2_cooling(double e)
{
    return 16 * (1 - e) * (1 - 2 * e * e) /
           (81 - 17 * e + 30 * e * e * (1 - e));
}

double rga_hcs_a2_white(double e)
{
    return 16 * (1 - e) * (1 - 2 * e * e) /
           (241 - 177 * e + 30 * e * e * (1 - e));
}
