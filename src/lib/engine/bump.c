/*
 * bump.c - a bumpy wall's lattice and the first contact with its bumps
 * (bump.h). The contact search walks the lattice rows and places within
 * sigma of the flight's box in x and z, over the part of the flight that
 * lies within sigma of the plane; each bump is the root of a quadratic,
 * or under gravity found by steps that cannot pass it.
 */
#include "bump.h"

#include <math.h>

#include "boundary.h"

int rgbm_setup(rg_bumps *b, double Lx, double Lz, double d, int hex)
{
    if (!(d > 0.0) || !(Lx / d >= 2.0) || !(Lz / d >= 2.0)) return -1;
    if (Lx / d >= RGBM_SIDE_MAX + 1.0 || Lz / d >= RGBM_SIDE_MAX + 1.0)
        return -2;
    int nx = (int)floor(Lx / d);
    int nz = (int)floor(Lz / d);
    double sx = Lx / nx;
    if (hex) { /* an even number of rows at least sx sqrt(3) / 2 apart */
        nz = 2 * (int)floor(Lz / (sx * sqrt(3.0)));
        if (nz < 2) return -1;
    }
    *b = (rg_bumps){nx, nz, sx, Lz / nz, 0.5 * d, Lx, Lz, hex != 0};
    return 0;
}

/* row j's x offset (j >= 0): half a spacing in odd hexagonal rows */
static double row_x0(const rg_bumps *b, int j, double shift)
{
    return shift + (b->hex && (j & 1) ? 0.5 * b->sx : 0.0);
}

void rgbm_centre(const rg_bumps *b, int k, double shift, double *x, double *z)
{
    int j = k / b->nx, i = k - j * b->nx;
    *x = i * b->sx + row_x0(b, j, shift);
    *z = j * b->sz;
}

static int wrap_index(int i, int n)
{
    int m = i % n;
    return m < 0 ? m + n : m;
}

/* The first approach to contact of d + u tau (d from the bump's centre)
 * at sigma: the smaller root of |d + u tau|^2 = sigma^2 in the form that
 * keeps its digits; 0 when already within contact and approaching; inf
 * when receding or missing. */
static double contact_time(rg_vec3 d, rg_vec3 u, double sigma)
{
    double bq = rgv_dot(d, u);
    if (!(bq < 0.0)) return (double)INFINITY;
    double c = rgv_norm2(d) - sigma * sigma;
    if (c <= 0.0) return 0.0;
    double uu = rgv_norm2(u), disc = bq * bq - uu * c;
    if (disc < 0.0) return (double)INFINITY;
    return c / (-bq + sqrt(disc));
}

/* The same falling with g: d(tau) = d + u tau - (0, g tau^2 / 2, 0). The
 * gap f = |d| - sigma has f'' = (|d'|^2 - (d'.n)^2) / |d| + d''.n >= -g,
 * so f stays above f + f' s - g s^2 / 2 over a step s, whose first root
 * (rgb_floor_time) is a step that cannot pass the contact; the steps
 * close on it quadratically and carry a grazing sphere past its nearest
 * approach. inf when none comes by T. */
static double fall_contact_time(rg_vec3 d0, rg_vec3 u, double g,
                                double sigma, double T)
{
    double tau = 0.0;
    for (int it = 0; it < 1000000; it++) {
        rg_vec3 d = rgv_make(d0.x + u.x * tau,
                             d0.y + tau * (u.y - 0.5 * g * tau),
                             d0.z + u.z * tau);
        rg_vec3 dv = rgv_make(u.x, u.y - g * tau, u.z);
        double dn = sqrt(rgv_norm2(d)), f = dn - sigma;
        double df = rgv_dot(d, dv) / dn;
        if (f <= 1e-12 && df < 0.0) return tau; /* touching, approaching */
        double step = rgb_floor_time(f, df, g);
        if (!(step > 1e-15)) step = 1e-15; /* receding from a touch */
        tau += step;
        if (tau > T) return (double)INFINITY;
    }
    return tau;
}

double rgbm_first(const rg_bumps *b, double shift, rg_vec3 r, rg_vec3 u,
                  double g, double sigma, double T, int *k)
{
    /* the part of [0, T] within sigma of the plane (under gravity all of
     * it: the caller bounds the flight's heights) */
    double t0 = 0.0, t1 = T;
    if (g == 0.0 && u.y != 0.0) {
        double ta = (-sigma - r.y) / u.y, tb = (sigma - r.y) / u.y;
        if (ta > tb) {
            double x = ta;
            ta = tb;
            tb = x;
        }
        if (ta > t0) t0 = ta;
        if (tb < t1) t1 = tb;
    } else if (g == 0.0 && !(fabs(r.y) < sigma))
        return (double)INFINITY;
    if (!(t0 <= t1)) return (double)INFINITY;
    double xa = r.x + u.x * t0, xb = r.x + u.x * t1;
    double za = r.z + u.z * t0, zb = r.z + u.z * t1;
    double xlo = fmin(xa, xb) - sigma, xhi = fmax(xa, xb) + sigma;
    double zlo = fmin(za, zb) - sigma, zhi = fmax(za, zb) + sigma;
    int jlo = (int)ceil(zlo / b->sz), jhi = (int)floor(zhi / b->sz);
    double best = (double)INFINITY;
    for (int j = jlo; j <= jhi; j++) {
        int jw = wrap_index(j, b->nz); /* nz is even: j and jw alike */
        double x0 = row_x0(b, jw, shift);
        int ilo = (int)ceil((xlo - x0) / b->sx),
            ihi = (int)floor((xhi - x0) / b->sx);
        for (int i = ilo; i <= ihi; i++) {
            rg_vec3 d = rgv_make(r.x - (x0 + i * b->sx), r.y, r.z - j * b->sz);
            double tau = g > 0.0 ? fall_contact_time(d, u, g, sigma,
                                                     best < T ? best : T)
                                 : contact_time(d, u, sigma);
            if (tau <= T && tau < best) {
                best = tau;
                *k = jw * b->nx + wrap_index(i, b->nx);
            }
        }
    }
    return best;
}

int rgbm_nearest(const rg_bumps *b, double shift, rg_vec3 r, rg_vec3 *d)
{
    double best = (double)INFINITY;
    int jc = (int)floor(r.z / b->sz + 0.5), kbest = 0;
    for (int j = jc - 1; j <= jc + 1; j++) {
        int jw = wrap_index(j, b->nz);
        double x0 = row_x0(b, jw, shift);
        int ic = (int)floor((r.x - x0) / b->sx + 0.5);
        for (int i = ic - 1; i <= ic + 1; i++) {
            rg_vec3 e = rgv_make(r.x - (x0 + i * b->sx), r.y, r.z - j * b->sz);
            double e2 = rgv_norm2(e);
            if (e2 < best) {
                best = e2;
                *d = e;
                kbest = jw * b->nx + wrap_index(i, b->nx);
            }
        }
    }
    return kbest;
}

rg_vec3 rgbm_offset(const rg_bumps *b, int k, double shift, rg_vec3 r)
{
    double x, z;
    rgbm_centre(b, k, shift, &x, &z);
    double dx = r.x - x, dz = r.z - z;
    dx -= b->Lx * floor(dx / b->Lx + 0.5);
    dz -= b->Lz * floor(dz / b->Lz + 0.5);
    return rgv_make(dx, r.y, dz);
}
