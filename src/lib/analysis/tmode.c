/*
 * tmode.c - the box's longest-wavelength velocity and density modes, and
 * the linear theory of the shear mode (see tmode.h).
 *
 * Two passes over the particles: the mass-weighted mean velocity U, then
 * the phases exp(-i 2 pi x_a / L_a) of every particle along each axis a of
 * side L_a (one
 * sine and cosine per axis, whatever the periodic image) and the sums of
 * m_i C_i times them.
 */
#include "tmode.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>

#include "hcsstat.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double comp(rg_vec3 a, int k)
{
    return k == 0 ? a.x : k == 1 ? a.y : a.z;
}

/* The mean velocity U and mass M; -1 (with err) on bad input */
static int mean_velocity(int N, const rg_vec3 *r, const rg_vec3 *v,
                         const double *m, double U[3], double *M, char *err,
                         size_t len)
{
    double P[3] = {0, 0, 0}, Ms = 0.0;
    for (int i = 0; i < N; i++) {
        double mi = m ? m[i] : 1.0;
        if (!(mi > 0.0) || !isfinite(mi) || !rgv_isfinite(v[i]) ||
            !rgv_isfinite(r[i])) {
            snprintf(err, len,
                     "modes: particle %d has a non-finite position or "
                     "velocity, or a mass %g (need a finite m > 0)",
                     i, mi);
            return -1;
        }
        Ms += mi;
        for (int b = 0; b < 3; b++) P[b] += mi * comp(v[i], b);
    }
    for (int b = 0; b < 3; b++) U[b] = P[b] / Ms;
    *M = Ms;
    return 0;
}

rg_status rga_tmode(int N, const rg_vec3 *r, const rg_vec3 *v,
                    const double *m, const double box[3],
                    rga_tmode_result *out, char *err, size_t len)
{
    assert(r && v && out && box);
    int sides = 1;
    for (int a = 0; a < 3; a++) sides &= box[a] > 0.0 && isfinite(box[a]);
    if (N < 2 || !sides) {
        snprintf(err, len, "modes: need N >= 2 and finite box sides > 0 "
                 "(have %d, %g %g %g)", N, box[0], box[1], box[2]);
        return RG_ERR_PARAM;
    }
    double U[3], M;
    if (mean_velocity(N, r, v, m, U, &M, err, len) != 0) return RG_ERR_PARAM;
    double wr[3][3] = {{0}}, wi[3][3] = {{0}}, dr[3] = {0}, di[3] = {0};
    double E2 = 0.0;
    double q[3] = {2.0 * M_PI / box[0], 2.0 * M_PI / box[1],
                   2.0 * M_PI / box[2]};
    for (int i = 0; i < N; i++) {
        double mi = m ? m[i] : 1.0;
        double c[3];
        for (int b = 0; b < 3; b++) {
            c[b] = comp(v[i], b) - U[b];
            E2 += mi * c[b] * c[b];
        }
        for (int a = 0; a < 3; a++) {
            double ph = q[a] * comp(r[i], a);
            double cs = cos(ph), sn = -sin(ph); /* exp(-i k x) */
            dr[a] += cs;
            di[a] += sn;
            for (int b = 0; b < 3; b++) {
                wr[a][b] += mi * c[b] * cs;
                wi[a][b] += mi * c[b] * sn;
            }
        }
    }
    double T = E2 / (3.0 * N);
    if (!(T > 0.0)) {
        snprintf(err, len, "modes: no peculiar motion (T = 0)");
        return RG_ERR_PARAM;
    }
    out->T = T;
    out->M = M;
    out->perp = out->longi = out->dens = 0.0;
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++) {
            out->re[a][b] = wr[a][b] / M;
            out->im[a][b] = wi[a][b] / M;
            double w2 = out->re[a][b] * out->re[a][b] +
                        out->im[a][b] * out->im[a][b];
            out->E[a][b] = M * w2 / T;
            if (a == b)
                out->longi += out->E[a][b] / 3.0;
            else
                out->perp += out->E[a][b] / 6.0;
        }
        out->rho_re[a] = dr[a] / N;
        out->rho_im[a] = di[a] / N;
        out->S[a] = N * (out->rho_re[a] * out->rho_re[a] +
                         out->rho_im[a] * out->rho_im[a]);
        out->dens += out->S[a] / 3.0;
    }
    return RG_OK;
}

double rga_tmode_stress_rate(double kappa, double e, double beta, double r)
{
    double a = 0.5 * (1.0 + e), b = kappa * (1.0 + beta) / (2.0 * (1.0 + kappa));
    return 0.8 * (a + b) * (2.0 - a - b) + 2.0 / 15.0 * b * b * r / kappa;
}

rg_status rga_tmode_theory(double e, double beta, double kappa, double phi,
                           double L, rga_tmode_theory_result *out, char *err,
                           size_t len)
{
    assert(out);
    if (!(e >= 0 && e <= 1) || !(beta >= -1 && beta <= 1) ||
        !(kappa > 0 && kappa <= 2.0 / 3.0) || !(phi > 0 && phi < 0.5) ||
        !(L > 0) || !isfinite(L)) {
        snprintf(err, len,
                 "mode theory: need 0 <= e <= 1, -1 <= beta <= 1, 0 < kappa "
                 "<= 2/3, 0 < phi < 0.5 and a finite L > 0 (have %g, %g, %g, "
                 "%g, %g)",
                 e, beta, kappa, phi, L);
        return RG_ERR_PARAM;
    }
    double r = rga_hcs_theta_over_T(kappa, e, beta);
    if (!isfinite(r)) r = 0.0; /* smooth spheres: the spins do not enter */
    double zeta = rga_hcs_cooling_rate(kappa, e, beta, r);
    double h = rga_tmode_stress_rate(kappa, e, beta, r);
    double chi = (1.0 - 0.5 * phi) / ((1.0 - phi) * (1.0 - phi) * (1.0 - phi));
    double pc = phi * chi, n = 6.0 * phi / M_PI;
    double F = 1.0 + 3.2 * pc + 12.18 * pc * pc;
    /* eta / (n nu) = F T / (nu^2 (h - zeta/2)), nu^2 = 16 pi chi^2 n^2 T */
    double D = F / (16.0 * M_PI * chi * chi * n * n * (h - 0.5 * zeta));
    out->theta_over_T = r;
    out->zeta = zeta;
    out->h = h;
    out->chi = chi;
    out->F = F;
    out->D = D;
    out->kc = sqrt(0.5 * zeta / D);
    out->Lc = out->kc > 0 ? 2.0 * M_PI / out->kc : (double)INFINITY;
    out->k = 2.0 * M_PI / L;
    out->s_perp = 0.5 * zeta - D * out->k * out->k;
    return RG_OK;
}
