/*
 * run.h - run control: warm-up, measurement, sampling, averages (prefix
 * rgrun_).
 *
 * INITIALIZE (rgrun_create) / ITERATE (rgrun_advance) / TEST (the status it
 * returns): the caller owns the loop and decides how often to report
 * progress. Collisions per particle count each binary collision for both
 * partners, 2 C / N. Samples are taken every sample_every collisions per
 * particle; the first `warmup` collisions per particle are discarded.
 *
 * Free cooling (shear = 0 with dissipation): whenever the simulated T has
 * fallen below rescale_below T0, velocities, spins and the clock are rescaled
 * together (hard-sphere dynamics are invariant under that). Every reported
 * quantity is converted back to the true, unrescaled gas: its time, its
 * temperatures, its pressure, its dissipation.
 */
#ifndef RG_RUN_H
#define RG_RUN_H

#include <stddef.h>
#include <stdint.h>

#include "observe.h"
#include "sim.h"
#include "stats.h"

typedef struct {
    rg_params p;          /* the system */
    double warmup;        /* collisions per particle discarded, >= 0 */
    double collisions;    /* collisions per particle measured, > 0 */
    double sample_every;  /* collisions per particle between samples, > 0 */
    int rescale;          /* 1: rescale in free cooling (ignored under shear) */
    double rescale_below; /* rescale when T < rescale_below T0, in (0, 1) */
    int profile_bins;     /* slabs of y for the mean velocity profile, >= 2 */
} rg_run_config;

/* Defaults: rgs_params_default, warm-up 200, 1000 measured, a sample every
 * collision per particle, rescaling on below T0/4, 10 profile bins. */
void rgrun_config_default(rg_run_config *c);
rg_status rgrun_config_check(const rg_run_config *c, char *err, size_t len);

typedef struct {
    double t;       /* true time since the start */
    double cpp;     /* collisions per particle since the start */
    int measuring;  /* 0 during warm-up */
    rg_obs o;       /* observables of the true gas */
    /* measured collisions since the previous sample (zero in warm-up) */
    double dt;         /* true time since the previous sample */
    double virial[6];  /* sum of r_ij J_i: xx, yy, zz, xy, xz, yz */
    double ncoll;      /* binary collisions */
} rg_sample;

typedef struct {
    rg_estimate T, theta, theta_over_T, Lambda;
    rg_estimate Txx, Tyy, Tzz, Txy;
    double P[3][3];          /* pressure tensor, kinetic + collisional */
    double P_err[3][3];      /* its standard error */
    double P_kin[3][3];      /* its kinetic part n <C C> */
    rg_estimate Pmean;       /* trace / 3 with its error */
    double collision_rate;   /* collisions per particle per unit true time */
    double collision_rate_err;
    double dissipation_rate; /* energy lost per particle per unit time */
    double t_measured;       /* true duration of the measurement */
    double profile_slope;    /* fitted d<v_x>/dy */
    double profile_rms;      /* rms deviation of the profile from the fit */
    int steady;              /* 1 when a steady state was measured */
    const char *state;       /* "sheared steady state", "heating", ... */
    const char *reason;      /* one sentence on why steady is what it is */
    int rescales;            /* how often velocities were rescaled */
    double T_drift;          /* (T second half - T first half) / T */
} rg_result;

typedef struct rg_run rg_run;

rg_status rgrun_create(const rg_run_config *c, rg_run **out, char *err,
                       size_t len);
void rgrun_destroy(rg_run *r); /* NULL is a no-op */

/* Process up to max_events events. Returns RG_OK while the run goes on and
 * RG_END once it is complete (or no event is left); errors otherwise. */
rg_status rgrun_advance(rg_run *r, uint64_t max_events);

const rg_sim *rgrun_sim(const rg_run *r);
const rg_run_config *rgrun_config(const rg_run *r);
const rg_sample *rgrun_samples(const rg_run *r, size_t *n);
double rgrun_cpp(const rg_run *r);        /* collisions per particle so far */
double rgrun_cpp_total(const rg_run *r);  /* warm-up + measured */
/* Profile bins: mean v_x of the true gas and bin centres (y); NULL-safe. */
int rgrun_profile(const rg_run *r, double *y, double *vx);

/* Averages over the measured samples. */
void rgrun_result(const rg_run *r, rg_result *res);

#endif
