/*
 * run.c - warm-up, sampling and time averages (see run.h).
 *
 * Invariant: scale is the product of all rescaling factors f applied so far;
 * the simulated velocities are scale times the true ones, so a simulated
 * interval dt is a true interval scale * dt and a simulated temperature is
 * scale^2 times the true one.
 */
#include "run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct rg_run {
    rg_run_config c;
    rg_sim *sim;
    int N;
    double V;              /* box volume */
    rg_vec3 *r, *v, *w;    /* scratch arrays for samples */
    rg_sample *samples;    /* every sample, warm-up included */
    size_t nsample, cap;
    uint64_t coll_warm;    /* binary collisions that end the warm-up */
    uint64_t coll_end;     /* binary collisions that end the run */
    uint64_t coll_next;    /* binary collisions at the next sample */
    long sample_index;     /* index k of the next sample, at k sample_every */
    double scale;          /* see the invariant above */
    double t_true;         /* true time at the last sample */
    double t_sim_last;     /* simulated time at the last sample */
    int measuring;
    int done;
    int rescales;
    /* accumulated over the measurement, and since the last sample */
    double virial[3][3];   /* sum of r_ij (x) J_i, true units */
    double vir_int[6];     /* the same since the last sample (xx yy zz xy xz yz) */
    double coll_int;       /* measured collisions since the last sample */
    double dissipated;     /* sum of -dE, true units */
    uint64_t coll_measured;
    double t_start;        /* true time the measurement began */
    double *prof_sum, *prof_count;
};

void rgrun_config_default(rg_run_config *c)
{
    rgs_params_default(&c->p);
    c->warmup = 200;
    c->collisions = 1000;
    c->sample_every = 1;
    c->rescale = 1;
    c->rescale_below = 0.25;
    c->profile_bins = 10;
}

rg_status rgrun_config_check(const rg_run_config *c, char *err, size_t len)
{
    rg_status st = rgs_params_check(&c->p, err, len);
    if (st != RG_OK) return st;
    if (!(c->warmup >= 0 && c->warmup <= 1e9)) {
        snprintf(err, len, "warmup = %g is out of range: need 0 <= warmup <= 1e9",
                 c->warmup);
        return RG_ERR_PARAM;
    }
    if (!(c->collisions > 0 && c->collisions <= 1e9)) {
        snprintf(err, len,
                 "collisions = %g is out of range: need 0 < collisions <= 1e9",
                 c->collisions);
        return RG_ERR_PARAM;
    }
    if (!(c->sample_every > 0 && c->sample_every <= c->collisions)) {
        snprintf(err, len,
                 "sample-every = %g is out of range: need 0 < sample-every <= "
                 "collisions (%g)",
                 c->sample_every, c->collisions);
        return RG_ERR_PARAM;
    }
    if ((c->warmup + c->collisions) / c->sample_every > 1e8) {
        snprintf(err, len,
                 "sample-every = %g gives more than 1e8 samples: sample less "
                 "often",
                 c->sample_every);
        return RG_ERR_PARAM;
    }
    if (!(c->rescale_below > 0 && c->rescale_below < 1)) {
        snprintf(err, len,
                 "rescale-below = %g is out of range: need 0 < value < 1",
                 c->rescale_below);
        return RG_ERR_PARAM;
    }
    if (c->profile_bins < 2 || c->profile_bins > 10000) {
        snprintf(err, len,
                 "profile-bins = %d is out of range: need 2 <= bins <= 10000",
                 c->profile_bins);
        return RG_ERR_PARAM;
    }
    return RG_OK;
}

static uint64_t coll_at(double cpp, int N)
{
    return (uint64_t)ceil(cpp * N / 2.0 - 1e-9);
}

void rgrun_destroy(rg_run *r)
{
    if (!r) return;
    rgs_destroy(r->sim);
    free(r->r);
    free(r->v);
    free(r->w);
    free(r->samples);
    free(r->prof_sum);
    free(r->prof_count);
    free(r);
}

static int free_cooling(const rg_run *r)
{
    const rg_params *p = &r->c.p;
    return p->shear == 0.0 && (p->e < 1.0 || fabs(p->beta) < 1.0);
}

/* Take a sample at the current event: observables of the true gas. */
static void take_sample(rg_run *r)
{
    rgs_state(r->sim, r->r, r->v, r->w);
    double t_sim = rgs_time(r->sim);
    r->t_true += (t_sim - r->t_sim_last) * r->scale;
    r->t_sim_last = t_sim;
    rg_sample *smp = &r->samples[r->nsample++];
    smp->t = r->t_true;
    smp->cpp = 2.0 * (double)rgs_collisions(r->sim) / r->N;
    smp->measuring = r->measuring;
    smp->dt = r->nsample > 1 ? r->t_true - r->samples[r->nsample - 2].t : 0.0;
    for (int k = 0; k < 6; k++) {
        smp->virial[k] = r->vir_int[k];
        r->vir_int[k] = 0.0;
    }
    smp->ncoll = r->coll_int;
    r->coll_int = 0.0;
    rgo_measure(r->N, r->r, r->v, r->w, r->c.p.shear, r->c.p.kappa, &smp->o);
    double s2 = 1.0 / (r->scale * r->scale), s1 = 1.0 / r->scale;
    rg_obs *o = &smp->o;
    o->T *= s2;
    o->Txx *= s2;
    o->Tyy *= s2;
    o->Tzz *= s2;
    o->Txy *= s2;
    o->theta *= s2;
    o->energy *= s2;
    o->mean_spin = rgv_scale(o->mean_spin, s1);
    o->mean_C = rgv_scale(o->mean_C, s1);
    if (r->measuring) {
        double L = rgs_L(r->sim);
        for (int i = 0; i < r->N; i++) r->v[i] = rgv_scale(r->v[i], s1);
        rgo_profile_add(r->N, r->r, r->v, L, r->c.profile_bins, r->prof_sum,
                        r->prof_count);
    }
    /* keep event times small; then rescale a cooling gas if it is due */
    rgs_rebase(r->sim);
    r->t_sim_last = rgs_time(r->sim);
    if (r->c.rescale && free_cooling(r) &&
        o->T * r->scale * r->scale < r->c.rescale_below * r->c.p.T0 &&
        o->T > 0.0) {
        double f = sqrt(r->c.p.T0 / (o->T * r->scale * r->scale));
        if (rgs_rescale(r->sim, f) == RG_OK) {
            r->scale *= f;
            r->rescales++;
        }
    }
}

rg_status rgrun_create(const rg_run_config *c, rg_run **out, char *err,
                       size_t len)
{
    rg_status st = rgrun_config_check(c, err, len);
    if (st != RG_OK) return st;
    rg_run *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, len, "out of memory");
        return RG_ERR_NOMEM;
    }
    r->c = *c;
    r->N = c->p.N;
    st = rgs_create(&c->p, &r->sim, err, len);
    if (st != RG_OK) {
        free(r);
        return st;
    }
    double L = rgs_L(r->sim);
    r->V = L * L * L;
    size_t n = (size_t)r->N;
    r->cap = (size_t)((c->warmup + c->collisions) / c->sample_every) + 4;
    r->r = malloc(n * sizeof *r->r);
    r->v = malloc(n * sizeof *r->v);
    r->w = malloc(n * sizeof *r->w);
    r->samples = malloc(r->cap * sizeof *r->samples);
    r->prof_sum = calloc((size_t)c->profile_bins, sizeof *r->prof_sum);
    r->prof_count = calloc((size_t)c->profile_bins, sizeof *r->prof_count);
    if (!r->r || !r->v || !r->w || !r->samples || !r->prof_sum ||
        !r->prof_count) {
        rgrun_destroy(r);
        snprintf(err, len, "out of memory for the samples");
        return RG_ERR_NOMEM;
    }
    r->scale = 1.0;
    r->coll_warm = coll_at(c->warmup, r->N);
    r->coll_end = coll_at(c->warmup + c->collisions, r->N);
    r->measuring = r->coll_warm == 0;
    take_sample(r); /* the initial state */
    r->sample_index = 1;
    r->coll_next = coll_at(c->sample_every, r->N);
    *out = r;
    return RG_OK;
}

static void add_collision(rg_run *r, const rg_event *ev)
{
    double s1 = 1.0 / r->scale;
    double rij[3] = {ev->rij.x, ev->rij.y, ev->rij.z};
    double J[3] = {ev->impulse.x * s1, ev->impulse.y * s1, ev->impulse.z * s1};
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) r->virial[a][b] += rij[a] * J[b];
    static const int ia[6] = {0, 1, 2, 0, 0, 1}, ib[6] = {0, 1, 2, 1, 2, 2};
    for (int k = 0; k < 6; k++)
        r->vir_int[k] += 0.5 * (rij[ia[k]] * J[ib[k]] + rij[ib[k]] * J[ia[k]]);
    r->coll_int += 1.0;
    r->dissipated -= ev->dE * s1 * s1;
    r->coll_measured++;
}

rg_status rgrun_advance(rg_run *r, uint64_t max_events)
{
    if (r->done) return RG_END;
    rg_event ev;
    for (uint64_t k = 0; k < max_events; k++) {
        rg_status st = rgs_step(r->sim, &ev);
        if (st == RG_END) {
            take_sample(r);
            r->done = 1;
            return RG_END;
        }
        if (st != RG_OK) return st;
        if (ev.kind != RG_EV_COLLISION) continue;
        uint64_t nc = rgs_collisions(r->sim);
        if (r->measuring) add_collision(r, &ev);
        if (nc == r->coll_warm && !r->measuring) {
            /* the warm-up ends here: the measurement starts now */
            take_sample(r);
            r->measuring = 1;
            r->t_start = r->t_true;
            r->nsample--; /* re-taken below as the first measured sample */
            take_sample(r);
        }
        if (nc >= r->coll_end) {
            take_sample(r);
            r->done = 1;
            return RG_END;
        }
        if (nc >= r->coll_next) {
            if (nc != r->coll_warm) take_sample(r);
            r->sample_index++;
            r->coll_next =
                coll_at((double)r->sample_index * r->c.sample_every, r->N);
            if (r->nsample + 2 >= r->cap) r->coll_next = r->coll_end;
        }
    }
    return RG_OK;
}

const rg_sim *rgrun_sim(const rg_run *r) { return r->sim; }
const rg_run_config *rgrun_config(const rg_run *r) { return &r->c; }

const rg_sample *rgrun_samples(const rg_run *r, size_t *n)
{
    *n = r->nsample;
    return r->samples;
}

double rgrun_cpp(const rg_run *r)
{
    return 2.0 * (double)rgs_collisions(r->sim) / r->N;
}

double rgrun_cpp_total(const rg_run *r)
{
    return r->c.warmup + r->c.collisions;
}

int rgrun_profile(const rg_run *r, double *y, double *vx)
{
    int nb = r->c.profile_bins;
    double L = rgs_L(r->sim);
    for (int b = 0; b < nb; b++) {
        if (y) y[b] = ((b + 0.5) / nb - 0.5) * L;
        if (vx)
            vx[b] = r->prof_count[b] > 0 ? r->prof_sum[b] / r->prof_count[b]
                                         : (double)NAN;
    }
    return nb;
}

/* Errors of the pressure tensor and the collision rate: the collisional
 * parts are ratios of sums over sample intervals (sum / sum of dt), blocked
 * like every other series; the kinetic part n <C C> adds its own error. */
static void pressure_errors(const rg_run *r, rg_result *res)
{
    size_t n = r->nsample, m = 0;
    double *num = malloc((n ? n : 1) * sizeof *num);
    double *den = malloc((n ? n : 1) * sizeof *den);
    double *tr = malloc((n ? n : 1) * sizeof *tr);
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
done:
    free(num);
    free(den);
    free(tr);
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

void rgrun_result(const rg_run *r, rg_result *res)
{
    memset(res, 0, sizeof *res);
    size_t n = r->nsample;
    double *a = calloc(n ? n : 1, sizeof *a), *b = calloc(n ? n : 1, sizeof *b);
    if (!a || !b) {
        free(a);
        free(b);
        return;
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
#define SERIES(field, dst)                                                  \
    do {                                                                    \
        measured_series(r, offsetof(rg_obs, field), a);                     \
        res->dst = rgst_block_mean(a, m);                                   \
    } while (0)
    SERIES(Lambda, Lambda);
    SERIES(Txx, Txx);
    SERIES(Tyy, Tyy);
    SERIES(Tzz, Tzz);
    SERIES(Txy, Txy);
#undef SERIES
    free(a);
    free(b);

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
    pressure_errors(r, res);
    res->dissipation_rate =
        dt > 0 ? r->dissipated / (r->N * dt) : (double)NAN;

    int nb = r->c.profile_bins;
    double y[nb > 0 ? nb : 1], vx[nb > 0 ? nb : 1];
    rgrun_profile(r, y, vx);
    res->profile_slope = NAN;
    res->profile_rms = NAN;
    double icpt;
    if (rgst_line_fit(y, vx, (size_t)nb, &res->profile_slope, &icpt) == 0) {
        double ss = 0;
        for (int k = 0; k < nb; k++) {
            double d = vx[k] - (icpt + res->profile_slope * y[k]);
            ss += d * d;
        }
        res->profile_rms = sqrt(ss / nb);
    }
    res->rescales = r->rescales;

    const rg_params *p = &r->c.p;
    int dissipative = p->e < 1.0 || fabs(p->beta) < 1.0;
    if (p->shear > 0.0 && !dissipative) {
        res->steady = 0;
        res->state = "heating";
        res->reason = "nothing dissipates (e = 1, beta = +-1): shear heats the "
                      "gas without bound, T grows and no steady state exists";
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
        /* sheared and dissipative: steady when T no longer drifts */
        double tol = 0.05;
        int flat = m >= 4 && fabs(res->T_drift) < tol;
        res->steady = flat;
        res->state = flat ? "sheared steady state" : "sheared, not yet steady";
        res->reason = flat ? "T of the second half of the measurement agrees "
                             "with the first half within 5%"
                           : "T of the second half of the measurement differs "
                             "from the first half by more than 5%: lengthen "
                             "the warm-up";
    }
}
