/*
 * run_impl.h - the inside of a run (struct rg_run), shared by the driver
 * (run.c), its time averages (run_result.c), its flow watch (run_flow.c)
 * and the checkpoint codec of its state (run_raw.c); nothing else includes
 * it. The public interface
 * is run.h.
 *
 * Invariant: scale is the product of all rescaling factors f applied so far;
 * the simulated velocities are scale times the true ones, so a simulated
 * interval dt is a true interval scale * dt and a simulated temperature is
 * scale^2 times the true one.
 */
#ifndef RG_RUN_IMPL_H
#define RG_RUN_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "cellobs.h"
#include "runtypes.h"
#include "sim.h"
#include "wire.h"
#include "yprofile.h"

#define CW_HIST 8 /* collapse detector: windows remembered */

/* A walled or driven gas's measurement (run_walls.c): per batch of samples (the
 * profile's), the impulse, heat and dissipation of each wall (0 floor, 1
 * ceiling); the potential energy at the first and last measured sample. */
typedef struct {
    rgyp *prof;
    double J[RGYP_NBATCH][2][3];
    double heat[RGYP_NBATCH][2];
    double diss[RGYP_NBATCH][2];
    uint64_t n[2];
    double pe_start, pe_end;
    double drive_start, drive_end; /* the kicks' energy (rgs_drive_energy) */
    double *diam; /* [N] a mixture's diameters by id (the profile's phi) */
} rgrw;

struct rg_run {
    rg_run_config c;
    rg_sim *sim;
    rgco *cells;           /* the paper's cell-wise observables (measured) */
    int N;
    double V;              /* box volume */
    rg_vec3 *r, *v, *w;    /* scratch arrays for samples */
    rg_vec3 *init;         /* [3 N] the given initial state (r, v, w), or
                              NULL for a random start from the seed */
    double init_offset;    /* the given state's shear offset (0 without) */
    rg_sample *samples;    /* every sample, warm-up included */
    size_t nsample;        /* samples taken */
    size_t alloc;          /* samples allocated (grows up to cap) */
    size_t cap;            /* most samples the run can take */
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
    size_t nmeasured;      /* measured samples taken (the cell observer's) */
    /* snapshots due since the last rgrun_advance began (rgrun_snapshot):
       the newest is in r, v, w; an older one of the same call (at most
       one, see rgrun_snapshots_due) was copied into snap_keep */
    size_t snap_n;         /* 0, 1 or 2 */
    size_t snap_kept;      /* 1: the first of them is in snap_keep */
    size_t snap_num[2];    /* their measured samples (nmeasured then) */
    uint64_t snap_step[2]; /* binary collisions then */
    double snap_t[2], snap_delta[2]; /* their true time and shear offset */
    rg_vec3 *snap_keep;    /* [3 N] r, v, w of the older one (allocated
                              when first needed) */
    /* accumulated over the measurement, and since the last sample */
    double virial[3][3];   /* sum of r_ij (x) J_i, true units */
    double vir_int[6];     /* the same since the last sample (xx yy zz xy xz yz) */
    double coll_int;       /* measured collisions since the last sample */
    double dissipated;     /* sum of -dE, true units */
    double dissipated_n, dissipated_t; /* sums of -dE_n and -dE_t (NaN:
                              unknown, resumed from a format-2 state) */
    uint64_t coll_measured;
    uint64_t slide_measured; /* measured collisions that slid */
    double t_start;        /* true time the measurement began */
    double *prof_sum, *prof_count;
    /* the collapse detector: windows of cw_size binary collisions */
    uint64_t cw_size;      /* collisions per window, N/2 (at least 64) */
    uint64_t cw_end;       /* collision count that closes the window */
    double cw_t0;          /* simulated time the window opened */
    double cw_dt[CW_HIST]; /* simulated durations of the windows before */
    int cw_n;              /* how many of cw_dt are known */
    uint64_t ew_size;      /* events per stalled-clock window */
    uint64_t ew_end;       /* event count that closes it */
    double ew_t0;          /* simulated time it opened */
    uint64_t last_coll_ev; /* event count at the last collision */
    uint64_t nocoll_limit; /* events without a collision that stop the run */
    uint64_t poison_event; /* test hook: a NaN from this event on (0: off) */
    /* a mixture (c.nspecies > 0; else ns 0 and the arrays NULL) */
    int ns;                /* species */
    int *spec;             /* [N] species of each id (from the engine) */
    double *mass, *inertia; /* [N] each particle's m and I */
    /* polydisperse (sizes per particle): nclass size classes, the
       quartiles of the diameters, measured as the species are */
    int nclass;            /* RGRUN_CLASSES, or 0 */
    int *cls;              /* [N] size class of each id */
    rg_obs *cl_obs;        /* [alloc * nclass] each sample's, per class */
    rg_obs *sp_obs;        /* [alloc * ns] each sample's observables of
                              each species (true units) */
    /* measured, true units: half of each collision's r_ij (x) J_i to the
       species of each partner (the shares add up to virial), and the
       collisions of each pair of species (a <= b) */
    double sp_virial[RG_SPECIES_MAX][3][3];
    uint64_t pair_coll[RG_SPECIES_MAX][RG_SPECIES_MAX];
    rgrw *wl;              /* walls or driving, else NULL */
    /* the flow watch of free cooling (run_flow.c; saved but for the
       note, which a resumed run does not give again); [k]: 2^3 and 4^3
       cells */
    double flow_share[2];    /* at the last sample (NaN: none watched) */
    double flow_expected[2]; /* its homogeneous value then */
    double flow_max[2];      /* the largest so far */
    double flow_max_cpp[2];  /* at what collisions per particle */
    int flow_warned;         /* 1 once flow_note is set */
    int flow_stopped;        /* 1 when the run failed by flow_stop */
    char flow_note[400];     /* the warning ("" until it is due) */
    char flow_carry[400];    /* under the TC model, past flow_stop: the
                                line that the run carries on ("" before) */
    /* faults (not saved: a failed run is never checkpointed) */
    int failed;            /* 1 after an error: no further step */
    int collapsed;         /* 1 when that error was inelastic collapse */
    char error[512];       /* its message */
};

/* Everything but the engine (scratch, profile, a first block of samples)
 * for a valid configuration; the checked configuration's message in err. */
rg_status rgrun_impl_alloc(const rg_run_config *c, rg_run **out, char *err,
                           size_t len);
/* The cell-wise observer of the measured samples, from the configuration
 * alone (a checkpoint rebuilds it before the engine). */
rg_status rgrun_impl_cells(rg_run *r, char *err, size_t len);
/* A mixture's species, masses and inertias of each id, from the engine
 * (once r->sim exists). */
void rgrun_impl_species(rg_run *r);
/* The flow watch: reset (every value NaN), and its look at the sample
 * just taken into r->r, r->v (run_flow.c); RG_ERR_STATE with the message in
 * r->error when the share passes flow_stop. */
void rgrun_impl_flow_reset(rg_run *r);
rg_status rgrun_impl_flow(rg_run *r, double cpp);
/* Its fields in a run blob (run_raw.c, format 7): put, and get (0, or -1
 * for a truncated or inconsistent record). */
void rgrun_impl_flow_put(const rg_run *r, rgw_out *w);
int rgrun_impl_flow_get(rg_run *r, rgw_in *in);
/* Room for n samples (and their per-species observables); RG_ERR_NOMEM
 * leaves the arrays as they were. */
rg_status rgrun_impl_room(rg_run *r, size_t n);

/* run_walls.c: a walled gas's measurement (nothing without walls) */
rg_status rgrw_create(rg_run *r);
void rgrw_destroy(rg_run *r);
void rgrw_event(rg_run *r, const rg_event *ev);
void rgrw_sample(rg_run *r, double dt, int first);
/* How far the profiles of n and T across a walled gas moved between the
 * two halves of the measurement: the largest over bins of |x2 - x1| / (5 %
 * of x + 3 sigma), so that below 1 they are stationary; the column in
 * *which. 0 without walls. */
double rgrw_profile_drift(const rg_run *r, const char **which);
void rgrw_state_put(const rg_run *r, rgw_out *o);
rg_status rgrw_state_get(rg_run *r, rgw_in *in, char *err, size_t len);

#endif
