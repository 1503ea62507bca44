/*
 * lsq.c - weighted linear least squares (see lsq.h).
 *
 * Gauss-Jordan on at most 3x6 doubles on the stack: nothing is allocated.
 */
#include "lsq.h"

#include <math.h>

rg_status rglsq_inverse(int n, double A[3][3], double inv[3][3])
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
    if (!(big > 0.0) || !isfinite(big)) return RG_ERR_FIT;
    for (int col = 0; col < n; col++) {
        int p = col;
        for (int i = col + 1; i < n; i++)
            if (fabs(a[i][col]) > fabs(a[p][col])) p = i;
        if (!(fabs(a[p][col]) > 1e-13 * big)) return RG_ERR_FIT;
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
    return RG_OK;
}

void rglsq_add(rglsq *s, int np, const double *f, double y, double w)
{
    for (int a = 0; a < np; a++) {
        s->v[a] += w * f[a] * y;
        for (int b = 0; b < np; b++) s->m[a][b] += w * f[a] * f[b];
    }
    s->n++;
}

rg_status rglsq_solve(rglsq *s, int np, double *p, double cov[3][3])
{
    if (rglsq_inverse(np, s->m, cov) != RG_OK) return RG_ERR_FIT;
    for (int a = 0; a < np; a++) {
        p[a] = 0.0;
        for (int b = 0; b < np; b++) p[a] += cov[a][b] * s->v[b];
    }
    return RG_OK;
}
