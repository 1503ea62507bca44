/*
 * runtypes.h - the plain data of a run (run.h): its configuration, one
 * sample, the averages, and the opaque run's name. Apart from run.h so that
 * the run's inside (run_impl.h) can be declared without including run.h.
 */
#ifndef RG_RUNTYPES_H
#define RG_RUNTYPES_H

#include "cellobs.h"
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
    double collapse_factor; /* inelastic collapse detector (below); 0: off */
    int snapshot_every;   /* measured samples between saved configurations
                             (rgrun_snapshot), 0..1e8; 0: none */
} rg_run_config;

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
    double dissipation_normal;     /* its part from normal impulses */
    double dissipation_tangential; /* its part from tangential impulses;
                                      the two sum to dissipation_rate to
                                      round-off (NaN: unknown, a run resumed
                                      from a format-2 state mid-measurement) */
    double sliding_fraction; /* sliding / all collisions of the measurement */
    double theta_over_T_drift; /* (theta/T second half - first half) / mean */
    double t_measured;       /* true duration of the measurement */
    double profile_slope;    /* fitted d<v_x>/dy */
    double profile_rms;      /* rms deviation of the profile from the fit */
    int steady;              /* 1 when a steady state was measured */
    const char *state;       /* "sheared steady state", "heating", ... */
    const char *reason;      /* one sentence on why steady is what it is */
    int rescales;            /* how often velocities were rescaled */
    rgco_summary cells;      /* the paper's cell-wise results (cellobs.h) */
    double T_drift;          /* (T second half - T first half) / T */
} rg_result;

typedef struct rg_run rg_run;

#endif
