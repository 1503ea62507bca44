/*
 * flowshare.c - the box-scale flow's share of the kinetic energy (see
 * flowshare.h).
 *
 * Two passes: the mass-weighted mean velocity U of the gas, then each
 * cell's mass and momentum relative to U, so that F and E are sums of
 * squares of differences (no cancellation between two large sums). The
 * cells live on the stack (at most RGA_FLOWSHARE_MAXN^3).
 */
#include "flowshare.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>

#define MAXC (RGA_FLOWSHARE_MAXN * RGA_FLOWSHARE_MAXN * RGA_FLOWSHARE_MAXN)

/* the cell of coordinate x along one axis of side L: periodic, 0 .. n-1
 * (u = n (x / L + 1/2), the cell index unless x lies outside the box) */
static int side_index(double x, double L, double inv, int n)
{
    int k = (int)((x + 0.5 * L) * inv);
    if (k >= 0 && k < n && x >= -0.5 * L) return k;
    double u = x / L + 0.5;
    u -= floor(u); /* [0, 1] (1 only by round-off) */
    k = (int)(u * n);
    return k < 0 ? 0 : k >= n ? n - 1 : k;
}

/* F over the cells (mass cm, momentum cp relative to U), and K */
static void cells_sum(const double *cm, const double (*cp)[3], int nc,
                      double E, int N, rga_flowshare_result *out)
{
    double F = 0.0;
    int K = 0;
    for (int c = 0; c < nc; c++) {
        if (cm[c] <= 0.0) continue;
        K++;
        F += (cp[c][0] * cp[c][0] + cp[c][1] * cp[c][1] +
              cp[c][2] * cp[c][2]) / cm[c];
    }
    out->flow = 0.5 * F;
    out->energy = 0.5 * E;
    out->share = E > 0.0 ? fmin(F / E, 1.0) : (double)NAN;
    out->expected = (double)(K - 1) / (double)(N - 1);
    out->occupied = K;
}

rg_status rga_flowshare(int N, const rg_vec3 *r, const rg_vec3 *v,
                        const double *m, const double box[3], int n,
                        rga_flowshare_result *out,
                        rga_flowshare_result *coarse, char *err, size_t len)
{
    assert(r && v && out && box);
    int sides = 1;
    for (int a = 0; a < 3; a++) sides &= box[a] > 0.0 && isfinite(box[a]);
    if (n < 1 || n > RGA_FLOWSHARE_MAXN || (coarse && n % 2 != 0) || N < 2 ||
        !sides) {
        snprintf(err, len,
                 "flow share: need 1 <= cells per side <= %d (even with the "
                 "coarse grid), N >= 2 and finite sides > 0 (have %d, %d, "
                 "%g %g %g)",
                 RGA_FLOWSHARE_MAXN, n, N, box[0], box[1], box[2]);
        return RG_ERR_PARAM;
    }
    double M = 0.0, P[3] = {0, 0, 0};
    for (int i = 0; i < N; i++) {
        double mi = m ? m[i] : 1.0;
        if (!(mi > 0.0) || !isfinite(mi) || !rgv_isfinite(v[i]) ||
            !rgv_isfinite(r[i])) {
            snprintf(err, len,
                     "flow share: particle %d has a non-finite position or "
                     "velocity, or a mass %g (need a finite m > 0)",
                     i, mi);
            return RG_ERR_PARAM;
        }
        M += mi;
        P[0] += mi * v[i].x;
        P[1] += mi * v[i].y;
        P[2] += mi * v[i].z;
    }
    double U[3] = {P[0] / M, P[1] / M, P[2] / M};
    double cm[MAXC], cp[MAXC][3];
    int nc = n * n * n;
    for (int c = 0; c < nc; c++) cm[c] = cp[c][0] = cp[c][1] = cp[c][2] = 0.0;
    double E = 0.0;
    double inv[3] = {n / box[0], n / box[1], n / box[2]};
    for (int i = 0; i < N; i++) {
        double mi = m ? m[i] : 1.0;
        double d[3] = {v[i].x - U[0], v[i].y - U[1], v[i].z - U[2]};
        int c = (side_index(r[i].x, box[0], inv[0], n) * n +
                 side_index(r[i].y, box[1], inv[1], n)) * n +
                side_index(r[i].z, box[2], inv[2], n);
        cm[c] += mi;
        for (int a = 0; a < 3; a++) {
            cp[c][a] += mi * d[a];
            E += mi * d[a] * d[a];
        }
    }
    cells_sum(cm, (const double (*)[3])cp, nc, E, N, out);
    if (!coarse) return RG_OK;
    /* the coarse grid: fine cell (i, j, k) lies in (i/2, j/2, k/2) */
    int h = n / 2;
    double qm[MAXC], qp[MAXC][3];
    for (int c = 0; c < h * h * h; c++)
        qm[c] = qp[c][0] = qp[c][1] = qp[c][2] = 0.0;
    for (int c = 0; c < nc; c++) {
        int i = c / (n * n), j = (c / n) % n, k = c % n;
        int q = ((i / 2) * h + j / 2) * h + k / 2;
        qm[q] += cm[c];
        for (int a = 0; a < 3; a++) qp[q][a] += cp[c][a];
    }
    cells_sum(qm, (const double (*)[3])qp, h * h * h, E, N, coarse);
    return RG_OK;
}
