/*
 * capi.h - a flat C interface to a simulation, for foreign callers such as
 * Python's ctypes (prefix rgapi_).
 *
 * Only plain types cross it: int, uint64_t, double, char pointers and flat
 * arrays of doubles (3 N of them, x y z of particle 0 first). Every call
 * that can fail returns an rg_status value as an int (0 RG_OK, 1 RG_END,
 * >= 2 an error) and writes a one-line message into the caller's buffer
 * (err, len). The structs of sim.h and run.h may change; this interface is
 * the buffer between them and code outside the library.
 *
 * An rgapi_sim is a run (run.h) with nothing to measure: no warm-up,
 * no rescaling, no samples until 1e9 collisions per particle, so its event
 * stream is that of the bare engine (rgs_create with the same parameters,
 * then rgs_step): the same bits. It can be saved and read back as a run
 * checkpoint (checkpoint.h), and it can also read the checkpoint of a
 * `roughgas run` (which then continues that run up to its end).
 *
 * Time: events happen at discrete times; rgapi_advance_to(t) processes every
 * event up to t and then views the gas at exactly t (free flight from the
 * last event, which crosses no cell wall before the next one). rgapi_time
 * is that view time, rgapi_state and rgapi_observe describe the gas at it;
 * rgapi_step moves the view to the last event processed.
 */
#ifndef RG_CAPI_H
#define RG_CAPI_H

#include <stddef.h>
#include <stdint.h>
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef struct rgapi_sim rgapi_sim;

/* The library's version (RG_VERSION) and the text of a status. */
const char *rgapi_version(void);
const char *rgapi_status_string(int status);

/* A new random initial state (sim.h: rgs_create). cell 0 and tc 0 are the
 * defaults (automatic cell width, no TC model). */
int rgapi_create(int N, double phi, double e, double beta, double kappa,
                 double shear, double T0, uint64_t seed, double cell,
                 double tc, rgapi_sim **out, char *err, size_t len);

/* A simulation from a given state: r public positions (box centre at the
 * origin), v lab velocities (mean flow included), w spins, 3 N doubles
 * each; delta0 the Lees-Edwards offset at time 0 (0 without shear). T0 is
 * recorded as the reference temperature only. */
int rgapi_create_state(int N, double phi, double e, double beta, double kappa,
                       double shear, double T0, double cell, double tc,
                       double delta0, const double *r, const double *v,
                       const double *w, rgapi_sim **out, char *err,
                       size_t len);

/* Read a checkpoint file (a path: DIR/.checkpoint) into a new simulation. */
int rgapi_checkpoint_read(const char *path, rgapi_sim **out, char *err,
                          size_t len);
/* Write DIR/.checkpoint atomically (DIR must exist); it does not change the
 * simulation. */
int rgapi_checkpoint_write(const rgapi_sim *s, const char *dir, char *err,
                           size_t len);

void rgapi_destroy(rgapi_sim *s); /* NULL is a no-op */

/* Process n events (fewer when none is left: RG_END). A failed step (a
 * non-finite value, inelastic collapse, ...) returns its status and message,
 * and the simulation refuses to go on. */
int rgapi_step(rgapi_sim *s, uint64_t n, char *err, size_t len);
/* Process every event at or before time t (>= rgapi_time) and view the gas
 * at t; RG_END when no event is left (the gas flies on freely). */
int rgapi_advance_to(rgapi_sim *s, double t, char *err, size_t len);

/* The gas at the view time, into caller arrays of 3 N doubles (any may be
 * NULL): public positions, lab velocities, spins. */
void rgapi_state(const rgapi_sim *s, double *r, double *v, double *w);

/* Observables of the gas at the view time (observe.h), in out[8]: T, theta,
 * T_xx, T_yy, T_zz, T_xy, Lambda, kinetic energy per particle. */
void rgapi_observe(rgapi_sim *s, double *out);

/* FNV-1a 64 of the engine's state at its last event: the bits of the
 * positions, velocities and spins (3 N doubles each, in that order) and the
 * time. Equal hashes mean the same event stream so far. */
uint64_t rgapi_hash(rgapi_sim *s);

/* The parameters, in out[9]: N, phi, e, beta, kappa, shear, T0, cell, tc
 * (the seed comes apart, as it needs 64 bits). */
void rgapi_params(const rgapi_sim *s, double *out);
uint64_t rgapi_seed(const rgapi_sim *s);

int rgapi_N(const rgapi_sim *s);
double rgapi_L(const rgapi_sim *s);
double rgapi_time(const rgapi_sim *s);       /* the view time */
double rgapi_event_time(const rgapi_sim *s); /* time of the last event */
double rgapi_next_time(const rgapi_sim *s);  /* of the next (HUGE_VAL none) */
double rgapi_shear_offset(const rgapi_sim *s); /* delta at the view time */
uint64_t rgapi_events(const rgapi_sim *s);
uint64_t rgapi_collisions(const rgapi_sim *s);

/* 0 when the engine's invariants hold (sim.h: rgs_check), else 1 and a
 * one-line message. */
int rgapi_check(const rgapi_sim *s, char *msg, size_t len);

/* The parameter registry (params.h), by row k in 0 .. rgapi_param_count()
 * - 1: its name, type (0 int, 1 64-bit unsigned, 2 double, 3 0/1), default,
 * range min and max (+inf: none above), the registry's range and
 * trajectory flags, unit and one line of help; any pointer may be NULL.
 * Returns 0, or -1 past the end. */
int rgapi_param_count(void);
int rgapi_param_info(int k, const char **name, int *type, double *def,
                     double *min, double *max, unsigned *range,
                     unsigned *flags, const char **unit, const char **help);

/* A new random initial state from registry names and values as text
 * (n of each; "inf" for mu), every other parameter at rgapi_create's
 * defaults (those of roughgas run, but no warm-up, no rescaling and
 * nothing measured; naming warmup, collisions, sample-every or rescale
 * sets the run's own). Besides the registry's names, a mixture or a
 * polydisperse gas: "species" (the text of roughgas run --species,
 * NAME:FRACTION[:DIAMETER[:MASS[:KAPPA]]],...), "poly" (of --poly,
 * lognormal:WIDTH[:MIN:MAX] or uniform:...), and "species.NAME.KEY", a key
 * of a config file's [species NAME] section (fraction or count, diameter,
 * mass, kappa, distribution, width, min, max, mass_law; a species of its
 * own unless "species" names NAME), and "pair.A-B.KEY", the law of the
 * pair of species A and B (KEY e, beta or mu, as --pair.A-B.KEY). An
 * unknown name or a bad value: RG_ERR_PARAM. */
int rgapi_create_params(int n, const char *const *names,
                        const char *const *values, rgapi_sim **out,
                        char *err, size_t len);

/* The same as a run of roughgas run: its defaults (warm-up 200, 1000
 * collisions per particle measured, a sample every one, rescaling in free
 * cooling) for every parameter not named. rgapi_step then goes through
 * warm-up and measurement and returns RG_END once the run is complete;
 * rgapi_summary gives its averages. */
int rgapi_create_run(int n, const char *const *names,
                     const char *const *values, rgapi_sim **out, char *err,
                     size_t len);

/* Collisions per particle so far, those the run takes in all (warm-up and
 * measurement), and 1 once it is complete; any pointer may be NULL. */
void rgapi_progress(const rgapi_sim *s, double *cpp, double *total,
                    int *done);

/* summary.json of the run so far (the averages of its measured samples
 * with their errors, as roughgas run writes it) as text into buf (buflen
 * bytes, cut to fit and NUL-terminated; buf may be NULL), with *need the
 * bytes the whole text takes (its NUL included); wall and cpu are the
 * seconds it reports as wall_seconds and cpu_seconds. */
int rgapi_summary(const rgapi_sim *s, double wall, double cpu, char *buf,
                  size_t buflen, size_t *need, char *err, size_t len);

/* The value of the registry parameter `name` of s as text (the shortest
 * that reads back the same; "inf"); RG_ERR_PARAM for an unknown name. */
int rgapi_get_param(const rgapi_sim *s, const char *name, char *buf,
                    size_t buflen, char *err, size_t len);

RG_END_DECLS

#endif
