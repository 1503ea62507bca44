/*
 * cells.c - cell-wise averages (see cells.h).
 *
 * Memory is obtained only in the _create functions; every other function
 * works in what they set up, so it can be called from inside a run at any
 * rate without allocating.
 */
#include "cells.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "boundary.h"

#define PI 3.14159265358979323846

rg_status rga_cells_create(int n, int nmax, unsigned flags, rga_cells **out)
{
    assert(out);
    *out = NULL;
    if (n < 1 || n > 1000 || nmax < 0) return RG_ERR_PARAM;
    rga_cells *c = calloc(1, sizeof *c);
    if (!c) return RG_ERR_NOMEM;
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
    c->msum = malloc(nc * sizeof *c->msum);
    c->isum = malloc(nc * sizeof *c->isum);
    if (!c->cell_of || !c->count || !c->phi || !c->mean_v || !c->mean_y ||
        !c->mean_w || !c->T || !c->theta || !c->msum || !c->isum) {
        rga_cells_destroy(c);
        return RG_ERR_NOMEM;
    }
    c->T_mean = c->theta_mean = (double)NAN;
    *out = c;
    return RG_OK;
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
    free(c->msum);
    free(c->isum);
    free(c);
}

/* Cell coordinate of x in [-side/2, side/2) among n, clamped into the box. */
int rga_cell_coord(double x, double side, int n)
{
    double t = (x / side + 0.5) * n;
    if (!(t >= 0.0)) return 0;
    if (t >= n) return n - 1;
    return (int)t;
}

/* Every side finite and > 0. */
static int box_ok(const double box[3])
{
    for (int a = 0; a < 3; a++)
        if (!(box[a] > 0.0) || !isfinite(box[a])) return 0;
    return 1;
}

/* The volume of one of the n^3 cells, box[0]/n x box[1]/n x box[2]/n. */
static double cell_volume(const double box[3], int n)
{
    return (box[0] / n) * (box[1] / n) * (box[2] / n);
}

/* The cell of position x: ix + n (iy + n iz), each axis by its own side. */
static int cell_index(rg_vec3 x, const double box[3], int n)
{
    return rga_cell_coord(x.x, box[0], n) +
           n * (rga_cell_coord(x.y, box[1], n) +
                n * rga_cell_coord(x.z, box[2], n));
}

rg_status rga_cells_compute(rga_cells *c, int N, const rg_vec3 *r,
                             const rg_vec3 *v, const rg_vec3 *w,
                             const double box[3], double shear, double kappa,
                             rg_vec3 *C, rg_vec3 *Om)
{
    assert(c && (N == 0 || (r && v)));
    if (N < 0 || N > c->nmax || !box_ok(box) || !isfinite(shear) ||
        !(kappa >= 0.0) || !isfinite(kappa))
        return RG_ERR_PARAM;
    int n = c->n, nc = c->ncell;
    double inertia = 0.25 * kappa;
    c->N = N;
    for (int a = 0; a < 3; a++) c->box[a] = box[a];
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
        if (!rgv_isfinite(r[i])) return RG_ERR_PARAM;
        int k = cell_index(r[i], box, n);
        c->cell_of[i] = k;
        c->count[k]++;
        c->mean_y[k] += r[i].y;
        c->mean_v[k] = rgv_add(c->mean_v[k], v[i]);
        if (w) c->mean_w[k] = rgv_add(c->mean_w[k], w[i]);
    }
    double vol = cell_volume(box, n);
    c->nused = c->nlone = c->nempty = 0;
    for (int k = 0; k < nc; k++) {
        int m = c->count[k];
        c->phi[k] = m * (PI / 6.0) / vol;
        if (m == 0) {
            c->mean_v[k] = c->mean_w[k] = rgv_nan();
            c->mean_y[k] = (double)NAN;
            c->nempty++;
            continue;
        }
        c->mean_y[k] /= m;
        c->mean_v[k] = rgv_scale(c->mean_v[k], 1.0 / m);
        c->mean_w[k] = w ? rgv_scale(c->mean_w[k], 1.0 / m) : rgv_nan();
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
            if (C) C[i] = rgv_nan();
            if (Om) Om[i] = rgv_nan();
            continue;
        }
        double f2 = c->bessel ? (double)m / (m - 1) : 1.0, f = sqrt(f2);
        rg_vec3 ci = rgv_sub(v[i], c->mean_v[k]);
        if (c->detrend) ci.x -= rgb_flow(shear, r[i].y - c->mean_y[k]);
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
            Om[i] = rgv_nan();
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
    return RG_OK;
}

rg_status rga_cells_compute_mix(rga_cells *c, int N, const rg_vec3 *r,
                                const rg_vec3 *v, const rg_vec3 *w,
                                const double box[3], double shear,
                                const double *m,
                                const double *I, const double *d3, rg_vec3 *C,
                                rg_vec3 *Om)
{
    assert(c && (N == 0 || (r && v && m && I && d3)));
    if (N < 0 || N > c->nmax || !box_ok(box) || !isfinite(shear))
        return RG_ERR_PARAM;
    int n = c->n, nc = c->ncell;
    c->N = N;
    for (int a = 0; a < 3; a++) c->box[a] = box[a];
    c->shear = shear;
    for (int k = 0; k < nc; k++) {
        c->count[k] = 0;
        c->mean_y[k] = c->msum[k] = c->isum[k] = c->phi[k] = 0.0;
        c->mean_v[k] = rgv_make(0, 0, 0);
        c->mean_w[k] = rgv_make(0, 0, 0);
        c->T[k] = c->theta[k] = 0.0;
    }
    /* pass 1: membership and the weighted sums */
    for (int i = 0; i < N; i++) {
        if (!rgv_isfinite(r[i]) || !(m[i] > 0.0) || !(I[i] > 0.0) ||
            !(d3[i] > 0.0))
            return RG_ERR_PARAM;
        int k = cell_index(r[i], box, n);
        c->cell_of[i] = k;
        c->count[k]++;
        c->msum[k] += m[i];
        c->isum[k] += I[i];
        c->phi[k] += d3[i];
        c->mean_y[k] += m[i] * r[i].y;
        c->mean_v[k] = rgv_add(c->mean_v[k], rgv_scale(v[i], m[i]));
        if (w) c->mean_w[k] = rgv_add(c->mean_w[k], rgv_scale(w[i], I[i]));
    }
    double vol = cell_volume(box, n);
    c->nused = c->nlone = c->nempty = 0;
    for (int k = 0; k < nc; k++) {
        int cnt = c->count[k];
        c->phi[k] *= (PI / 6.0) / vol;
        if (cnt == 0) {
            c->mean_v[k] = c->mean_w[k] = rgv_nan();
            c->mean_y[k] = (double)NAN;
            c->nempty++;
            continue;
        }
        c->mean_y[k] /= c->msum[k];
        c->mean_v[k] = rgv_scale(c->mean_v[k], 1.0 / c->msum[k]);
        c->mean_w[k] = w ? rgv_scale(c->mean_w[k], 1.0 / c->isum[k]) : rgv_nan();
        if (cnt == 1) c->nlone++;
        else c->nused++;
    }
    /* pass 2: deviations from the own cell's means */
    double sc = 0.0, so = 0.0;
    int nvalid = 0;
    for (int i = 0; i < N; i++) {
        int k = c->cell_of[i];
        if (c->count[k] < 2) {
            if (C) C[i] = rgv_nan();
            if (Om) Om[i] = rgv_nan();
            continue;
        }
        double fc = c->bessel ? c->msum[k] / (c->msum[k] - m[i]) : 1.0;
        double fo = c->bessel ? c->isum[k] / (c->isum[k] - I[i]) : 1.0;
        rg_vec3 ci = rgv_sub(v[i], c->mean_v[k]);
        if (c->detrend) ci.x -= rgb_flow(shear, r[i].y - c->mean_y[k]);
        double cc = fc * m[i] * rgv_norm2(ci);
        c->T[k] += cc;
        sc += cc;
        if (C) C[i] = rgv_scale(ci, sqrt(fc));
        if (w) {
            rg_vec3 oi = rgv_sub(w[i], c->mean_w[k]);
            double oo = fo * I[i] * rgv_norm2(oi);
            c->theta[k] += oo;
            so += oo;
            if (Om) Om[i] = rgv_scale(oi, sqrt(fo));
        } else if (Om) {
            Om[i] = rgv_nan();
        }
        nvalid++;
    }
    for (int k = 0; k < nc; k++) {
        int cnt = c->count[k];
        if (cnt < 2) {
            c->T[k] = c->theta[k] = (double)NAN;
            continue;
        }
        c->T[k] /= 3.0 * cnt;
        c->theta[k] = w ? c->theta[k] / (3.0 * cnt) : (double)NAN;
    }
    c->nvalid = nvalid;
    c->T_mean = nvalid > 0 ? sc / (3.0 * nvalid) : (double)NAN;
    c->theta_mean = (nvalid > 0 && w) ? so / (3.0 * nvalid) : (double)NAN;
    return RG_OK;
}

void rga_cells_hist(const rga_cells *c, rga_hist *phi, rga_hist *T,
                    rga_hist *theta)
{
    assert(c);
    for (int k = 0; k < c->ncell; k++) {
        if (phi) rga_hist_add_in(phi, c->phi[k], 1.0);
        if (c->count[k] < 2) continue;
        if (T) rga_hist_add_in(T, c->T[k], 1.0);
        if (theta && !isnan(c->theta[k])) rga_hist_add_in(theta, c->theta[k], 1.0);
    }
}
