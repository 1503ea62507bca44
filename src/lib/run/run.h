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
 *
 * Faults stop the run with RG_ERR_STATE and a message naming the event
 * (rgrun_error): a non-finite value anywhere (engine, collision impulse or
 * energy, a sample); no collision in 1000 mean free paths' worth of events
 * (the spheres no longer meet); and inelastic collapse - the collisions of a window of
 * N/2 (one per particle) taking collapse_factor times less simulated time
 * than the slowest of the 8 windows before, or less than 1e-12 of the clock;
 * and, in free cooling, a box-scale flow above flow_stop (the flow watch,
 * below).
 *
 * Checkpoints: rgrun_raw_write stores the complete run (configuration, the
 * initial state when one was given, every driver field and sample, the
 * engine); rgrun_raw_read rebuilds it, and the restored run's future is
 * bit-identical to the saved one's. Writing never changes the run. (The
 * codec is run_raw.c.)
 *
 * The driver writes no file: a snapshot that falls due is handed back
 * (rgrun_snapshot) and the caller writes it.
 */
#ifndef RG_RUN_H
#define RG_RUN_H

#include <stddef.h>
#include <stdint.h>

#include "runtypes.h"
#include "xyzwrite.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

/* Defaults: rgs_params_default, warm-up 200, 1000 measured, a sample every
 * collision per particle, rescaling on below T0/4, 10 profile bins, collapse
 * factor 1000, no snapshots. */
void rgrun_config_default(rg_run_config *c);
rg_status rgrun_config_check(const rg_run_config *c, char *err, size_t len);
/* Bind c's species table to c itself (see rg_run_config): afterwards
 * p.mix is &c->mix with nspecies > 0, or NULL; a table set on p.mix alone
 * is first copied into c (species named s0, s1, ...). A copied
 * configuration is to be bound again before its p is used. */
void rgrun_config_own(rg_run_config *c);

/* A run from the seed's random start; with c->theta0 > 0 its spins
 * rescaled to that rotational temperature (the run then keeps that start
 * as a given state, as rgrun_create_state). */
rg_status rgrun_create(const rg_run_config *c, rg_run **out, char *err,
                       size_t len);
/* A run from a given state (public positions, lab velocities, spins; see
 * rgs_create_state): c->p.N and c->p.phi fix the box, c->p.seed and
 * c->theta0 are not used (kept as a record).
 * The state is copied and kept for checkpoints. */
rg_status rgrun_create_state(const rg_run_config *c, const rg_vec3 *r,
                             const rg_vec3 *v, const rg_vec3 *w, rg_run **out,
                             char *err, size_t len);
/* The same from a sheared state whose image above is shifted by delta0 in
 * [0, L) at time 0 (rgs_create_state_at; a sheared run's final.xyz). */
rg_status rgrun_create_state_at(const rg_run_config *c, double delta0,
                                const rg_vec3 *r, const rg_vec3 *v,
                                const rg_vec3 *w, rg_run **out, char *err,
                                size_t len);
void rgrun_destroy(rg_run *r); /* NULL is a no-op */

/* Process up to max_events events, fewer when a snapshot falls due (it
 * returns after that event; see rgrun_snapshot). Returns RG_OK while the
 * run goes on and RG_END once it is complete (or no event is left); errors
 * otherwise, after which the run refuses to go on. */
rg_status rgrun_advance(rg_run *r, uint64_t max_events);

/* The last error of rgrun_advance, one line naming the event ("" if none);
 * rgrun_collapsed is 1 when that error was inelastic collapse. */
const char *rgrun_error(const rg_run *r);
int rgrun_collapsed(const rg_run *r);
int rgrun_done(const rg_run *r); /* 1 once rgrun_advance returned RG_END */
/* 1 when the run ended before its last collision: no event was left */
int rgrun_ended_early(const rg_run *r);

/* The complete run as one blob (see above). rgrun_raw_read validates it
 * (the configuration, every field, the engine's state) and refuses a
 * corrupt or inconsistent blob with a one-line message. Do not save a run
 * whose rgrun_advance has failed. */
size_t rgrun_raw_size(const rg_run *r);
void rgrun_raw_write(const rg_run *r, void *buf);
rg_status rgrun_raw_read(const void *buf, size_t len, rg_run **out, char *err,
                         size_t errlen);
/* Largest box side rgrun_config_check accepts (phi >= N (pi/6) / L^3):
 * beyond it spheres hardly ever meet and the box side loses precision. */
#define RGRUN_MAX_BOX 1e5

/* A sheared dissipative run is steady when the second half of its
 * measurement agrees with the first half within these fractions of the
 * mean: T and theta within 5 %, Lambda within 1 % (Lambda spans only 0.26
 * to 1/3 over the paper's whole grid). rg_result's T_drift, theta_drift
 * and Lambda_drift are the measured fractions. */
#define RGRUN_STEADY_TOL_T 0.05
#define RGRUN_STEADY_TOL_LAMBDA 0.01

/* Largest velocity or spin component rgrun_create_state accepts. */
#define RGRUN_MAX_SPEED 1e15

/* Test hook: from the first collision at or after this event on, the
 * collision's energy change reads NaN, as if it had overflowed (0: off). */
void rgrun_debug_nan_at(rg_run *r, uint64_t event);

/* Change the collapse factor (it decides only when to stop, never the
 * trajectory); the value must pass rgrun_config_check. */
void rgrun_set_collapse_factor(rg_run *r, double f);

/* The flow watch of free cooling (shear 0 with dissipation): at every
 * sample, the share of the peculiar kinetic energy carried by the mean
 * velocities of 2 x 2 x 2 and of 4 x 4 x 4 cells (flowshare.h), and the
 * value of each in a homogeneous gas, (K - 1)/(N - 1) (about 8/N and 64/N).
 * A gas in a box beyond the shear mode's critical size leaves the
 * homogeneous cooling state and the shares grow towards 1. rgrun_flow
 * gives, for cells = 2 or 4 per side, the last share, its homogeneous
 * value and the largest share since the run was created or resumed, with
 * the collisions per particle of that sample (any pointer may be NULL; NaN
 * before the first watched sample); it returns 1 when a share is known.
 * rgrun_flow_warning is "" until a share first passes RGRUN_FLOW_WARN
 * times its homogeneous value and RGRUN_FLOW_WARN_MIN, then one line saying
 * so (for the caller to print once). A share above flow_stop (and
 * RGRUN_FLOW_WARN times its homogeneous value) stops the run with
 * RG_ERR_STATE, its message in rgrun_error and rgrun_flow_stopped 1; the
 * samples before it stay for rgrun_result. Under the TC model (p.tc > 0)
 * the run is not stopped: rgrun_flow_carry_note is "" until then, and
 * then one line saying that the run carries on (for the caller to print
 * once). */
#define RGRUN_FLOW_WARN 10.0
#define RGRUN_FLOW_WARN_MIN 0.05
int rgrun_flow(const rg_run *r, int cells, double *share, double *expected,
               double *max, double *max_cpp);
const char *rgrun_flow_warning(const rg_run *r);
const char *rgrun_flow_carry_note(const rg_run *r);
int rgrun_flow_stopped(const rg_run *r);
/* Change flow_stop (it decides only when to stop); the value must pass
 * rgrun_config_check. */
void rgrun_set_flow_stop(rg_run *r, double share);

const rg_sim *rgrun_sim(const rg_run *r);
/* The true gas now (what the samples see): public positions, lab velocities
 * and spins with every free-cooling rescale undone, and its true time; any
 * pointer may be NULL. Under shear nothing is rescaled and this is the
 * engine's state (rgs_state). */
void rgrun_state(const rg_run *r, rg_vec3 *pos, rg_vec3 *v, rg_vec3 *w,
                 double *t);
const rg_run_config *rgrun_config(const rg_run *r);
const rg_sample *rgrun_samples(const rg_run *r, size_t *n);
double rgrun_cpp(const rg_run *r);        /* collisions per particle so far */
double rgrun_cpp_total(const rg_run *r);  /* warm-up + measured */
/* Profile bins: mean v_x of the true gas and bin centres (y); NULL-safe. */
int rgrun_profile(const rg_run *r, double *y, double *vx);

/* Averages over the measured samples: RG_OK, or RG_ERR_NOMEM (res then
 * holds no estimate). */
rg_status rgrun_result(const rg_run *r, rg_result *res);

/* The cell-wise observer of the measured samples: its data files are written
 * with rgco_write. rgrun_cells_config gives the settings a run of N
 * particles uses (about ten particles a cell), for analyses that must
 * agree with it. */
const rgco *rgrun_cells(const rg_run *r);
void rgrun_cells_config(int N, rgco_config *cc);

/* Snapshots: with snapshot_every = K > 0, measured samples 0, K, 2K, ...
 * (the configurations the cell observer is given: public positions, lab
 * velocities and spins of the true gas, its time and shear offset) fall due
 * as they are taken; number k of them is to be saved as
 * snapshots/snap-NNNNNN.xyz with NNNNNN = k (rgout_snapshots does it). The
 * run writes nothing: rgrun_snapshots_due says how many fell due in
 * rgrun_create (the initial state of a run without warm-up) or in the last
 * rgrun_advance (which stops after the event that made one due): 0, 1, or
 * 2 when the warm-up ends with the run's last collision. rgrun_snapshot
 * gives the k-th of them (oldest first) as a frame whose arrays belong to
 * the run and are valid until the next rgrun_advance, and its number. A
 * resumed run hands back the snapshots after its checkpoint again, the same
 * configurations. */
/* A mixture's species in a frame of the run (rgxw_frame's nspecies,
 * species, name, diameter, mass; arrays the run's, valid while it lives);
 * one species: nspecies 0. */
void rgrun_species_frame(const rg_run *r, rgxw_frame *f);
size_t rgrun_snapshots_due(const rg_run *r);
void rgrun_snapshot(const rg_run *r, size_t k, rgxw_frame *f, size_t *number);
/* The trajectory (trajectory_every = K > 0, rgout_trajectory): measured
 * samples 0, K, 2K, ... fall due the same way, with the snapshots' (a
 * sample due for either is handed back; number is then that of a snapshot
 * only when snapshot_every divides it). rgrun_frame_due: whether measured
 * sample `sample` (from 0) is due for either; rgrun_snapshot_when: the
 * k-th due one's measured sample and the binary collisions then;
 * rgrun_measured: measured samples taken so far (a checkpoint's run has
 * handed back every frame before it: ceil(measured / K) of them). */
int rgrun_frame_due(const rg_run_config *c, size_t sample);
void rgrun_snapshot_when(const rg_run *r, size_t k, size_t *sample,
                         uint64_t *collisions);
size_t rgrun_measured(const rg_run *r);

RG_END_DECLS

#endif
