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
#include "rgdecl.h"

RG_BEGIN_DECLS

#define RGRUN_NAME_MAX 32 /* a species' name, its NUL included */

typedef struct {
    rg_params p;          /* the system; p.mix is not read (see below) */
    /* The species table, owned by the configuration itself (a copy of the
     * configuration would otherwise point at another's table): nspecies 0
     * is one species (p.mix NULL, the single-species engine); else
     * mix holds nspecies species (species_of NULL: ids in species order)
     * and the run points its own p.mix at its own copy. A library caller
     * may instead set p.mix alone (nspecies 0): the run then copies that
     * table, naming its species s0, s1, ... */
    int nspecies;
    rg_mixture mix;
    char species_name[RG_SPECIES_MAX][RGRUN_NAME_MAX]; /* unique, non-empty:
                             letters, digits, '_', '-', '.' */
    double warmup;        /* collisions per particle discarded, >= 0 */
    double collisions;    /* collisions per particle measured, > 0 */
    double sample_every;  /* collisions per particle between samples, > 0 */
    int rescale;          /* 1: rescale in free cooling (ignored under shear) */
    double rescale_below; /* rescale when T < rescale_below T0, in (0, 1) */
    int profile_bins;     /* slabs of y for the mean velocity profile, >= 2 */
    double collapse_factor; /* inelastic collapse detector (below); 0: off */
    int snapshot_every;   /* measured samples between saved configurations
                             (rgrun_snapshot), 0..1e8; 0: none */
    double theta0;        /* rotational temperature of the random start,
                             (0, 1e12); 0: T0 (rgrun_create; one species) */
    double flow_stop;     /* free cooling: stop when the flow of 2x2x2 cells
                             carries more than this share of the kinetic
                             energy (run.h, the flow watch), (0, 1); 0: off */
    int trajectory_every; /* measured samples between trajectory frames
                             (rgrun_snapshot, as the snapshots), 0..1e8;
                             0: none */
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

/* What was measured of one species of a mixture. T = m <C.C>/3 and
 * theta = I <Omega.Omega>/3 over its particles, C against the imposed
 * shear profile and Omega against the mean spin of all particles (as the
 * global observables); its share of the pressure tensor is its kinetic
 * part n_s m <C C>_s plus half the collisional virial of every collision
 * it takes part in (so the shares add up to the total, P). */
typedef struct {
    rg_estimate T, theta, theta_over_T, Lambda;
    rg_estimate T_ratio;  /* T / T of species 0 (ratio estimator) */
    double P[3][3];       /* its share of the pressure tensor */
    double P_kin[3][3];   /* its kinetic part */
    double Pmean;         /* trace / 3 of P */
    double Pmean_kin;     /* trace / 3 of P_kin */
} rg_species_result;

/* A polydisperse run's size classes: the quartiles of the diameters (ids
 * ranked by diameter, ties by id), T = <m C.C>/3 and theta = <I W.W>/3
 * over each, as for a species. */
#define RGRUN_CLASSES 4
typedef struct {
    int N;
    double d_min, d_max, d_mean; /* its particles' diameters */
    rg_estimate T, theta;
} rg_class_result;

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
    double theta_drift;      /* the same for theta (NaN: too few samples) */
    double Lambda_drift;     /* the same for Lambda */
    int nspecies;            /* a mixture's species (0: one species) */
    rg_species_result species[RG_SPECIES_MAX];
    /* measured collisions between species a and b (a <= b; symmetric) */
    uint64_t pair_collisions[RG_SPECIES_MAX][RG_SPECIES_MAX];
    int nclass;              /* polydisperse: RGRUN_CLASSES; else 0 */
    rg_class_result size_class[RGRUN_CLASSES];
} rg_result;

typedef struct rg_run rg_run;

RG_END_DECLS

#endif
