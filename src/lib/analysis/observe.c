/*
 * observe.c - temperatures, orientational correlation and the flow profile
 * (definitions of docs/physics.md, with the global peculiar velocity).
 */
#include "observe.h"

#include <math.h>

#include "boundary.h"

/* The observables from the sums of rgo_measure and rgo_measure_mix (each
 * keeps its own arithmetic for the sums: one species' bits are those of
 * the monodisperse formulas). */
static void finish(rg_obs *o, int N, double sxx, double syy, double szz,
                   double sxy, double theta, double lam, int nlam, rg_vec3 mw,
                   rg_vec3 mc, double energy)
{
    o->Txx = sxx / N;
    o->Tyy = syy / N;
    o->Tzz = szz / N;
    o->Txy = sxy / N;
    o->T = (o->Txx + o->Tyy + o->Tzz) / 3.0;
    o->theta = theta;
    o->Lambda = nlam > 0 ? lam / nlam : (double)NAN;
    o->mean_spin = mw;
    o->mean_C = mc;
    o->energy = energy;
}

void rgo_measure(int N, const rg_vec3 *r, const rg_vec3 *v, const rg_vec3 *w,
                 double shear, double kappa, rg_obs *o)
{
    rg_vec3 mw = {0, 0, 0}, mc = {0, 0, 0};
    double energy = 0.0, inertia = 0.25 * kappa;
    for (int i = 0; i < N; i++) {
        mw = rgv_add(mw, w[i]);
        mc = rgv_add(mc, v[i]);
        mc.x -= rgb_flow(shear, r[i].y);
        energy += 0.5 * (rgv_norm2(v[i]) + inertia * rgv_norm2(w[i]));
    }
    mw = rgv_scale(mw, 1.0 / N);
    mc = rgv_scale(mc, 1.0 / N);
    double sxx = 0, syy = 0, szz = 0, sxy = 0, sww = 0, lam = 0;
    int nlam = 0;
    for (int i = 0; i < N; i++) {
        rg_vec3 c = v[i];
        c.x -= rgb_flow(shear, r[i].y);
        rg_vec3 om = rgv_sub(w[i], mw);
        sxx += c.x * c.x;
        syy += c.y * c.y;
        szz += c.z * c.z;
        sxy += c.x * c.y;
        double oo = rgv_norm2(om), cc = rgv_norm2(c);
        sww += oo;
        if (oo > 0.0 && cc > 0.0) {
            double co = rgv_dot(c, om);
            lam += co * co / (cc * oo);
            nlam++;
        }
    }
    finish(o, N, sxx, syy, szz, sxy, inertia * sww / (3.0 * N), lam, nlam,
           mw, mc, energy);
}

void rgo_measure_mix(int N, const rg_vec3 *r, const rg_vec3 *v,
                     const rg_vec3 *w, double shear, const double *m,
                     const double *I, rg_obs *o)
{
    rg_vec3 mw = {0, 0, 0}, mc = {0, 0, 0};
    double energy = 0.0;
    for (int i = 0; i < N; i++) {
        mw = rgv_add(mw, w[i]);
        mc = rgv_add(mc, v[i]);
        mc.x -= rgb_flow(shear, r[i].y);
        energy += 0.5 * (m[i] * rgv_norm2(v[i]) + I[i] * rgv_norm2(w[i]));
    }
    mw = rgv_scale(mw, 1.0 / N);
    mc = rgv_scale(mc, 1.0 / N);
    double sxx = 0, syy = 0, szz = 0, sxy = 0, sww = 0, lam = 0;
    int nlam = 0;
    for (int i = 0; i < N; i++) {
        rg_vec3 c = v[i];
        c.x -= rgb_flow(shear, r[i].y);
        rg_vec3 om = rgv_sub(w[i], mw);
        sxx += m[i] * c.x * c.x;
        syy += m[i] * c.y * c.y;
        szz += m[i] * c.z * c.z;
        sxy += m[i] * c.x * c.y;
        double oo = rgv_norm2(om), cc = rgv_norm2(c);
        sww += I[i] * oo;
        if (oo > 0.0 && cc > 0.0) {
            double co = rgv_dot(c, om);
            lam += co * co / (cc * oo);
            nlam++;
        }
    }
    finish(o, N, sxx, syy, szz, sxy, sww / (3.0 * N), lam, nlam, mw, mc,
           energy);
}

void rgo_measure_species(int N, const rg_vec3 *r, const rg_vec3 *v,
                         const rg_vec3 *w, double shear, const double *m,
                         const double *I, const int *species, int ns,
                         rg_vec3 mean_spin, rg_obs *o)
{
    enum { MAXS = 64 };
    double sxx[MAXS] = {0}, syy[MAXS] = {0}, szz[MAXS] = {0}, sxy[MAXS] = {0},
           sww[MAXS] = {0}, lam[MAXS] = {0}, en[MAXS] = {0};
    rg_vec3 mw[MAXS], mc[MAXS];
    int cnt[MAXS] = {0}, nlam[MAXS] = {0};
    if (ns > MAXS) ns = MAXS;
    for (int a = 0; a < ns; a++) mw[a] = mc[a] = rgv_make(0, 0, 0);
    for (int i = 0; i < N; i++) {
        int a = species[i];
        if (a < 0 || a >= ns) continue;
        rg_vec3 c = v[i];
        c.x -= rgb_flow(shear, r[i].y);
        rg_vec3 om = rgv_sub(w[i], mean_spin);
        cnt[a]++;
        mw[a] = rgv_add(mw[a], w[i]);
        mc[a] = rgv_add(mc[a], c);
        en[a] += 0.5 * (m[i] * rgv_norm2(v[i]) + I[i] * rgv_norm2(w[i]));
        sxx[a] += m[i] * c.x * c.x;
        syy[a] += m[i] * c.y * c.y;
        szz[a] += m[i] * c.z * c.z;
        sxy[a] += m[i] * c.x * c.y;
        double oo = rgv_norm2(om), cc = rgv_norm2(c);
        sww[a] += I[i] * oo;
        if (oo > 0.0 && cc > 0.0) {
            double co = rgv_dot(c, om);
            lam[a] += co * co / (cc * oo);
            nlam[a]++;
        }
    }
    for (int a = 0; a < ns; a++) {
        double n = cnt[a] > 0 ? (double)cnt[a] : (double)NAN;
        o[a].Txx = sxx[a] / n;
        o[a].Tyy = syy[a] / n;
        o[a].Tzz = szz[a] / n;
        o[a].Txy = sxy[a] / n;
        o[a].T = (o[a].Txx + o[a].Tyy + o[a].Tzz) / 3.0;
        o[a].theta = sww[a] / (3.0 * n);
        o[a].Lambda = nlam[a] > 0 ? lam[a] / nlam[a] : (double)NAN;
        o[a].mean_spin = rgv_scale(mw[a], 1.0 / n);
        o[a].mean_C = rgv_scale(mc[a], 1.0 / n);
        o[a].energy = en[a];
    }
}

void rgo_profile_add(int N, const rg_vec3 *r, const rg_vec3 *v,
                     const double box[3], int nbin, double *sum,
                     double *count)
{
    double LY = box[1];
    for (int i = 0; i < N; i++) {
        int b = (int)((r[i].y / LY + 0.5) * nbin);
        if (b < 0) b = 0;
        if (b >= nbin) b = nbin - 1;
        sum[b] += v[i].x;
        count[b] += 1.0;
    }
}
