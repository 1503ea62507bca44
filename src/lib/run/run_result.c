/*
 * run_result.c - a run's time averages and its regime (rgrun_result, see
 * run.h) from the samples and sums the driver keeps (run_impl.h): the
 * series' block means and drifts, the pressure tensor and the rates, the
 * velocity profile's fit, a mixture's species and size classes, the
 * steady-state verdict, and the cell-wise observer's results.
 */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "cellobs.h"
#include "run.h"
#include "run_impl.h"

/* Errors of the pressure tensor and the collision rate: the collisional
 * parts are ratios of sums over sample intervals (sum / sum of dt), blocked
 * like every other series; the kinetic part n <C C> adds its own error. */
static rg_status pressure_errors(const rg_run *r, rg_result *res)
{
    size_t n = r->nsample, m = 0;
    double *num = malloc((n ? n : 1) * sizeof *num);
    double *den = malloc((n ? n : 1) * sizeof *den);
    double *tr = malloc((n ? n : 1) * sizeof *tr);
    rg_status st = RG_ERR_NOMEM;
    if (!num || !den || !tr) goto done;
    double n_dens = r->N / r->V;
    static const int ia[6] = {0, 1, 2, 0, 0, 1}, ib[6] = {0, 1, 2, 1, 2, 2};
    const rg_estimate *kin[6] = {&res->Txx, &res->Tyy, &res->Tzz,
                                 &res->Txy, NULL, NULL};
    for (int k = 0; k < 6; k++) {
        m = 0;
        for (size_t s = 0; s < n; s++)
            if (r->samples[s].measuring) {
                num[m] = r->samples[s].virial[k] / r->V;
                den[m] = r->samples[s].dt;
                m++;
            }
        rg_estimate ec = rgst_block_ratio(num, den, m);
        double ek = kin[k] ? n_dens * kin[k]->err : 0.0;
        double e = sqrt(ec.err * ec.err + ek * ek);
        res->P_err[ia[k]][ib[k]] = res->P_err[ib[k]][ia[k]] = e;
    }
    /* the mean pressure: kinetic n T plus collisional trace / 3 */
    m = 0;
    for (size_t s = 0; s < n; s++)
        if (r->samples[s].measuring) {
            const double *v = r->samples[s].virial;
            num[m] = (v[0] + v[1] + v[2]) / (3.0 * r->V);
            den[m] = r->samples[s].dt;
            tr[m] = 2.0 * r->samples[s].ncoll / r->N;
            m++;
        }
    rg_estimate ec = rgst_block_ratio(num, den, m);
    double ek = n_dens * res->T.err;
    res->Pmean.mean = (res->P[0][0] + res->P[1][1] + res->P[2][2]) / 3.0;
    res->Pmean.err = sqrt(ec.err * ec.err + ek * ek);
    res->Pmean.n = m;
    rg_estimate er = rgst_block_ratio(tr, den, m);
    res->collision_rate_err = er.err;
    st = RG_OK;
done:
    free(num);
    free(den);
    free(tr);
    return st;
}

/* Series of one field over the measured samples. */
static size_t measured_series(const rg_run *r, size_t off, double *out)
{
    size_t m = 0;
    for (size_t k = 0; k < r->nsample; k++)
        if (r->samples[k].measuring)
            out[m++] = *(const double *)((const char *)&r->samples[k].o + off);
    return m;
}

/* A mixture's per-species averages (rg_species_result) and pair counts. */
static rg_status species_result(const rg_run *r, rg_result *res)
{
    size_t n = r->nsample, ns = (size_t)r->ns;
    double *a = calloc(n ? n : 1, sizeof *a), *b = calloc(n ? n : 1, sizeof *b),
           *t0 = calloc(n ? n : 1, sizeof *t0);
    if (!a || !b || !t0) {
        free(a);
        free(b);
        free(t0);
        return RG_ERR_NOMEM;
    }
    int count[RG_SPECIES_MAX] = {0};
    for (int i = 0; i < r->N; i++) count[r->spec[i]]++;
    double dt = r->t_true - r->t_start;
    res->nspecies = r->ns;
    for (size_t sp = 0; sp < ns; sp++) {
        rg_species_result *q = &res->species[sp];
        double kin[4] = {0, 0, 0, 0};
        const size_t off[4] = {offsetof(rg_obs, Txx), offsetof(rg_obs, Tyy),
                               offsetof(rg_obs, Tzz), offsetof(rg_obs, Txy)};
        size_t m = 0;
        for (size_t k = 0; k < n; k++) {
            if (!r->samples[k].measuring) continue;
            const rg_obs *o = &r->sp_obs[k * ns + sp];
            a[m] = o->T;
            b[m] = o->theta;
            t0[m] = r->sp_obs[k * ns].T;
            m++;
        }
        q->T = rgst_block_mean(a, m);
        q->theta = rgst_block_mean(b, m);
        q->theta_over_T = rgst_block_ratio(b, a, m);
        q->T_ratio = rgst_block_ratio(a, t0, m);
        m = 0;
        for (size_t k = 0; k < n; k++)
            if (r->samples[k].measuring)
                a[m++] = r->sp_obs[k * ns + sp].Lambda;
        q->Lambda = rgst_block_mean(a, m);
        for (int c4 = 0; c4 < 4; c4++) {
            m = 0;
            for (size_t k = 0; k < n; k++)
                if (r->samples[k].measuring)
                    a[m++] = *(const double *)((const char *)&r->sp_obs[k * ns + sp] +
                                               off[c4]);
            kin[c4] = rgst_block_mean(a, m).mean;
        }
        /* n_s m <C C>_s: the species' number density times its T_ab */
        double nd = count[sp] / r->V;
        double K[3][3] = {{kin[0], kin[3], 0}, {kin[3], kin[1], 0},
                          {0, 0, kin[2]}};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                q->P_kin[i][j] = count[sp] > 0 ? nd * K[i][j] : 0.0;
                q->P[i][j] = q->P_kin[i][j] +
                             (dt > 0 ? r->sp_virial[sp][i][j] / (r->V * dt)
                                     : (double)NAN);
            }
        q->Pmean = (q->P[0][0] + q->P[1][1] + q->P[2][2]) / 3.0;
        q->Pmean_kin = (q->P_kin[0][0] + q->P_kin[1][1] + q->P_kin[2][2]) / 3.0;
    }
    for (size_t x = 0; x < ns; x++)
        for (size_t y = x; y < ns; y++)
            res->pair_collisions[x][y] = res->pair_collisions[y][x] =
                r->pair_coll[x][y];
    /* polydisperse: each size class's T and theta, its diameters */
    res->nclass = r->nclass;
    const double *dia = r->nclass > 0 ? rgs_diameters(r->sim) : NULL;
    for (int k = 0; k < r->nclass && dia; k++) {
        rg_class_result *q = &res->size_class[k];
        q->d_min = HUGE_VAL, q->d_max = 0.0, q->d_mean = 0.0, q->N = 0;
        for (int i = 0; i < r->N; i++)
            if (r->cls[i] == k) {
                q->N++;
                q->d_mean += dia[i];
                q->d_min = fmin(q->d_min, dia[i]);
                q->d_max = fmax(q->d_max, dia[i]);
            }
        q->d_mean /= q->N > 0 ? q->N : 1;
        size_t m = 0;
        for (size_t k2 = 0; k2 < n; k2++) {
            if (!r->samples[k2].measuring) continue;
            const rg_obs *o = &r->cl_obs[k2 * (size_t)r->nclass + (size_t)k];
            a[m] = o->T;
            b[m] = o->theta;
            m++;
        }
        q->T = rgst_block_mean(a, m);
        q->theta = rgst_block_mean(b, m);
    }
    free(a);
    free(b);
    free(t0);
    return RG_OK;
}

/* (mean of the second half - mean of the first half) / mean of all of
 * the m >= 4 values x (NaN when the mean is 0) */
static double half_drift(const double *x, size_t m)
{
    double h[2] = {0, 0};
    for (size_t q = 0; q < m; q++) h[q >= m / 2] += x[q];
    double all = (h[0] + h[1]) / (double)m;
    h[0] /= (double)(m / 2);
    h[1] /= (double)(m - m / 2);
    return all != 0.0 ? (h[1] - h[0]) / all : (double)NAN;
}

/* The block means of the measured samples' T, theta, Lambda and kinetic
 * tensor with the drifts of T, theta and Lambda; the measured count in
 * *m. */
static rg_status series_results(const rg_run *r, rg_result *res, size_t *mout)
{
    size_t n = r->nsample;
    double *a = calloc(n ? n : 1, sizeof *a), *b = calloc(n ? n : 1, sizeof *b);
    if (!a || !b) {
        free(a);
        free(b);
        return RG_ERR_NOMEM;
    }
    size_t m = measured_series(r, offsetof(rg_obs, T), a);
    res->T = rgst_block_mean(a, m);
    if (m >= 4) {
        rg_estimate h1 = rgst_block_mean(a, m / 2);
        rg_estimate h2 = rgst_block_mean(a + m / 2, m - m / 2);
        res->T_drift = (h2.mean - h1.mean) / res->T.mean;
    }
    measured_series(r, offsetof(rg_obs, theta), b);
    res->theta = rgst_block_mean(b, m);
    res->theta_over_T = rgst_block_ratio(b, a, m);
    res->theta_drift = res->Lambda_drift = NAN;
    if (m >= 4) res->theta_drift = half_drift(b, m);
#define SERIES(field, dst)                                                  \
    do {                                                                    \
        measured_series(r, offsetof(rg_obs, field), a);                     \
        res->dst = rgst_block_mean(a, m);                                   \
    } while (0)
    SERIES(Lambda, Lambda);
    if (m >= 4) res->Lambda_drift = half_drift(a, m);
    SERIES(Txx, Txx);
    SERIES(Tyy, Tyy);
    SERIES(Tzz, Tzz);
    SERIES(Txy, Txy);
#undef SERIES
    free(a);
    free(b);
    *mout = m;
    return RG_OK;
}

/* The pressure tensor (kinetic n <C C> plus the collisional virial over
 * the measured time) with its errors, and the rates of collisions and
 * dissipation per particle. */
static rg_status pressure_results(const rg_run *r, rg_result *res)
{
    double n_dens = r->N / r->V;
    double kin[3][3] = {{res->Txx.mean, res->Txy.mean, 0},
                        {res->Txy.mean, res->Tyy.mean, 0},
                        {0, 0, res->Tzz.mean}};
    double dt = r->t_true - r->t_start;
    res->t_measured = dt;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            res->P_kin[i][j] = n_dens * kin[i][j];
            res->P[i][j] = res->P_kin[i][j] +
                           (dt > 0 ? r->virial[i][j] / (r->V * dt) : (double)NAN);
        }
    res->collision_rate =
        dt > 0 ? 2.0 * (double)r->coll_measured / (r->N * dt) : (double)NAN;
    if (pressure_errors(r, res) != RG_OK) return RG_ERR_NOMEM;
    res->dissipation_rate =
        dt > 0 ? r->dissipated / (r->N * dt) : (double)NAN;
    res->dissipation_normal =
        dt > 0 ? r->dissipated_n / (r->N * dt) : (double)NAN;
    res->dissipation_tangential =
        dt > 0 ? r->dissipated_t / (r->N * dt) : (double)NAN;
    res->sliding_fraction =
        r->coll_measured > 0
            ? (double)r->slide_measured / (double)r->coll_measured
            : (double)NAN;
    return RG_OK;
}

/* The slope of the mean velocity profile and the rms of its residuals. */
static void profile_results(const rg_run *r, rg_result *res)
{
    int nb = r->c.profile_bins;
    double y[nb > 0 ? nb : 1], vx[nb > 0 ? nb : 1];
    rgrun_profile(r, y, vx);
    res->profile_slope = NAN;
    res->profile_rms = NAN;
    double icpt;
    if (rgst_line_fit(y, vx, (size_t)nb, &res->profile_slope, &icpt) == RG_OK) {
        double ss = 0;
        for (int k = 0; k < nb; k++) {
            double d = vx[k] - (icpt + res->profile_slope * y[k]);
            ss += d * d;
        }
        res->profile_rms = sqrt(ss / nb);
    }
}

/* Whether the contacts have Coulomb friction and whether collisions
 * dissipate: tangential impulses dissipate unless smooth (beta = -1, or
 * mu = 0) or, at constant beta only, perfectly rough: a sliding contact
 * loses energy even at beta0 = 1. A mixture: any of its pairs. */
static void contact_kind(const rg_run *r, int *friction, int *dissipative)
{
    const rg_params *p = &r->c.p;
    int fric = p->mu < HUGE_VAL;
    int tangential = p->mu > 0.0 && p->beta > -1.0 &&
                     (fabs(p->beta) < 1.0 || fric);
    int diss = p->e < 1.0 || p->visco > 0.0 || tangential;
    for (int sa = 0; sa < r->c.nspecies; sa++) {
        if (sa == 0) fric = tangential = diss = 0;
        for (int sb = sa; sb < r->c.nspecies; sb++) {
            const rg_contact *ct = &r->c.mix.pair[sa][sb];
            int fr = ct->mu < HUGE_VAL;
            int tg = ct->mu > 0.0 && ct->beta > -1.0 &&
                     (fabs(ct->beta) < 1.0 || fr);
            fric |= fr;
            tangential |= tg;
            diss |= ct->e < 1.0 || tg;
        }
    }
    *friction = fric;
    *dissipative = diss;
}

/* theta/T in the two halves of the m measured samples, as means of each
 * sample's ratio (free cooling spans decades of T); NaN below 4. */
static double theta_over_T_drift(const rg_run *r, size_t m)
{
    if (m < 4) return NAN;
    double h[2] = {0, 0};
    size_t k = 0, half = m / 2;
    for (size_t q = 0; q < r->nsample; q++) {
        if (!r->samples[q].measuring) continue;
        const rg_obs *o = &r->samples[q].o;
        h[k >= half] += o->theta / o->T;
        k++;
    }
    h[0] /= (double)half;
    h[1] /= (double)(m - half);
    return (h[1] - h[0]) / (0.5 * (h[0] + h[1]));
}

/* T of the second half of the m measured samples within 5 % of the
 * first half's, and theta too (a theta that stays 0 does not drift) */
static int flat_T(const rg_result *res, size_t m)
{
    return m >= 4 && fabs(res->T_drift) < RGRUN_STEADY_TOL_T;
}

static int flat_theta(const rg_result *res, size_t m)
{
    return m >= 4 && (res->theta.mean == 0.0 ||
                      fabs(res->theta_drift) < RGRUN_STEADY_TOL_T);
}

/* Sheared and dissipative: steady when neither temperature nor Lambda
 * drifts (theta relaxes on its own, often much longer, time near
 * beta = -1; Lambda varies little across the whole grid, so its tolerance
 * is tighter). A theta that stays 0 (beta = -1 exactly, spins never
 * touched) does not drift. */
static void sheared_verdict(rg_result *res, size_t m)
{
    int flatT = flat_T(res, m), flatth = flat_theta(res, m);
    int flatL = m >= 4 && fabs(res->Lambda_drift) < RGRUN_STEADY_TOL_LAMBDA;
    int flat = flatT && flatth && flatL;
    res->steady = flat;
    res->state = flat ? "sheared steady state" : "sheared, not yet steady";
    res->reason =
        flat ? "T and theta of the second half of the measurement agree "
               "with the first half within 5%, Lambda within 1%"
        : !flatT ? "T of the second half of the measurement differs from "
                   "the first half by more than 5%: lengthen the warm-up"
        : !flatth ? "theta of the second half of the measurement differs "
                    "from the first half by more than 5% (the spins "
                    "relax slowly when 1 + beta is small): lengthen the "
                    "warm-up or start near the steady theta (--theta0)"
                  : "Lambda of the second half of the measurement "
                    "differs from the first half by more than 1%: "
                    "lengthen the warm-up";
}

/* Walled or driven: steady when neither temperature drifts and, with
 * walls, the profiles across the gas stayed where they were. */
static void walled_verdict(const rg_run *r, rg_result *res, size_t m)
{
    int walled = r->c.p.walls != RG_WALLS_NONE;
    const char *which;
    double pd = rgrw_profile_drift(r, &which);
    int flatT = flat_T(res, m), flatth = flat_theta(res, m);
    int flatp = pd < 1.0;
    res->steady = flatT && flatth && flatp;
    res->state = walled ? (res->steady ? "walled steady state"
                                       : "walled, not yet steady")
                        : (res->steady ? "driven steady state"
                                       : "driven, not yet steady");
    res->reason =
        res->steady ? (walled ? "T and theta of the second half of the "
                                "measurement agree with the first half "
                                "within 5%, and so do the profiles of n and "
                                "T across the gas (within 5% and 3 sigma)"
                              : "T and theta of the second half of the "
                                "measurement agree with the first half "
                                "within 5%")
        : !flatT  ? "T of the second half of the measurement differs from "
                    "the first half by more than 5%: lengthen the warm-up"
        : !flatth ? "theta of the second half of the measurement differs "
                    "from the first half by more than 5%: lengthen the "
                    "warm-up"
        : strcmp(which, "n") == 0
            ? "the density profile across the gas moved between the halves "
              "of the measurement (more than 5% and 3 sigma in a bin): "
              "lengthen the warm-up"
            : "the temperature profile across the gas moved between the "
              "halves of the measurement (more than 5% and 3 sigma in a "
              "bin): lengthen the warm-up";
}

/* The regime (steady, state, reason) from the contacts, the shear and
 * the drifts of the m measured samples. */
static void regime(const rg_run *r, rg_result *res, size_t m)
{
    const rg_params *p = &r->c.p;
    int friction, dissipative;
    contact_kind(r, &friction, &dissipative);
    res->theta_over_T_drift = theta_over_T_drift(r, m);
    if (p->walls != RG_WALLS_NONE || p->drive_white > 0.0) {
        walled_verdict(r, res, m);
    } else if (p->shear > 0.0 && !dissipative) {
        res->steady = 0;
        res->state = "heating";
        res->reason =
            friction ? "nothing dissipates (e = 1 with smooth contacts: "
                       "beta0 = -1 or mu = 0): shear heats the gas without "
                       "bound, T grows and no steady state exists"
                     : "nothing dissipates (e = 1, beta = +-1): shear heats "
                       "the gas without bound, T grows and no steady state "
                       "exists";
    } else if (p->shear == 0.0 && dissipative &&
               fabs(res->theta_over_T_drift) > 0.05) {
        /* Coulomb friction at small mu (Herbst, Huthmann & Zippelius 2000):
         * rotational energy outlives translational, there is no scaling
         * state and theta/T is no converged ratio */
        res->steady = 0;
        res->state = "free cooling, theta/T not settled";
        res->reason = "no shear and dissipative collisions: the gas cools "
                      "without end, and theta/T of the second half of the "
                      "measurement differs from the first half by more than "
                      "5% (theta_over_T_drift): rotational and translational "
                      "energy decay at different rates, so theta_over_T is "
                      "an average over a drifting ratio, not a scaling-state "
                      "value";
    } else if (p->shear == 0.0 && dissipative) {
        res->steady = 0;
        res->state = "free cooling";
        res->reason = "no shear and dissipative collisions: the gas cools "
                      "without end (homogeneous cooling state); time averages "
                      "are over a cooling history";
    } else if (p->shear == 0.0) {
        res->steady = 1;
        res->state = "equilibrium";
        res->reason = "elastic collisions without shear conserve energy";
    } else {
        sheared_verdict(res, m);
    }
}

rg_status rgrun_result(const rg_run *r, rg_result *res)
{
    memset(res, 0, sizeof *res);
    size_t m = 0;
    if (series_results(r, res, &m) != RG_OK) return RG_ERR_NOMEM;
    if (pressure_results(r, res) != RG_OK ||
        (r->ns > 0 && species_result(r, res) != RG_OK)) {
        memset(res, 0, sizeof *res);
        return RG_ERR_NOMEM;
    }
    profile_results(r, res);
    res->rescales = r->rescales;
    regime(r, res, m);
    if (r->cells) rgco_result(r->cells, &res->cells);
    return RG_OK;
}
