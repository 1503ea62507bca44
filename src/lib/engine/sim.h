/*
 * sim.h - the event-driven engine (prefix rgs_).
 *
 * N rough inelastic hard spheres (d = 1, m = 1; or a mixture of species of
 * their own diameters and masses, rg_mixture) in a cubic box of side L,
 * periodic in x and z; in y either periodic (shear = 0), Lees-Edwards
 * (shear > 0: the image above moves with +shear L in x and is shifted by
 * delta(t) = shear L t mod L), or between a floor and a ceiling (walls,
 * one species: flat or thermal, moving along x, a vibrated floor, gravity
 * along -y); optionally heated by white noise (rg_params).
 *
 * Invariants (checked by rgs_check): no two spheres overlap beyond round-off;
 * every particle lies in the cell it is listed in; every particle has exactly
 * one scheduled event, none earlier than the clock; the shear offset lies in
 * [0, L) and agrees with the cell-window counter.
 *
 * Public coordinates have their origin at the box centre: -L_k/2 <= r_k <
 * L_k/2 along each axis k of the box's sides L_k (rgs_box),
 * so the imposed flow is u(y) = shear y x_hat (docs/physics.md).
 *
 * Algorithm (Smallenburg's EDMD design, with Lees-Edwards cell windows):
 * each particle carries its own time and is moved only when an event involves
 * it; each has one scheduled event, the earliest of its next collision within
 * the neighbouring cells and its next cell crossing; an event whose partner
 * has collided since the prediction is stale (collision counters) and only
 * triggers a new prediction. Rows next to the sheared boundary see four image
 * cells per z-layer; a global "window shift" event fires each time delta(t)
 * passes a multiple of the cell width so those windows stay complete.
 */
#ifndef RG_SIM_H
#define RG_SIM_H

#include <stddef.h>
#include <stdint.h>

#include "collide.h"
#include "status.h"
#include "simparams.h"
#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

/* The system's parameters and the mixture table (rg_params, rg_mixture,
 * rg_species): simparams.h. */

/* 1 when the table gives particles sizes of their own (a distribution,
 * diameter_of or mass_of): the engine then keeps a diameter, mass and
 * inertia per particle. */
int rgs_mixture_is_poly(const rg_mixture *m);

/* Each particle id's diameter and mass for p (p->mix may be NULL: d 1,
 * m 1): diameter_of, or draws from the species' distributions in id order
 * from a stream of p->seed of their own, or the species' diameter; then
 * mass_of or the mass law. Returns 0, or -1 with a message (the counts). */
int rgs_mixture_sizes(const struct rg_params *p, double *diam, double *mass,
                      char *err, size_t errlen);

/* Fill m with n species (1 .. RG_SPECIES_MAX) of diameter 1, mass 1, kappa
 * p->kappa, equal fractions, every pair with p's e, beta and mu, and
 * species_of NULL; the caller then sets what differs. */
void rgs_mixture_init(rg_mixture *m, int n, const struct rg_params *p);

/* Particles of each species for N particles: the counts, or the fractions
 * rounded (the last species takes what remains). Returns 0, or -1 with a
 * message when they do not add up to N. */
int rgs_mixture_counts(const rg_mixture *m, int N, int counts[RG_SPECIES_MAX],
                       char *err, size_t errlen);


/* The automatic choice of rg_params.nlist: neighbour lists from this
 * volume fraction on (without shear; docs/bench.md). */
#define RG_NLIST_PHI 0.35

/* Fill p with roughgas defaults: N 8000, phi 0.01, e 0.9, beta 0, kappa 0.4,
 * shear 1, T0 1, seed 1, cell 0 (automatic), tc 0 (off), mu inf, nlist 0
 * (automatic). */
void rgs_params_default(rg_params *p);

/* Check every field; on failure writes one line naming the field and its
 * allowed range into err and returns RG_ERR_PARAM. */
rg_status rgs_params_check(const rg_params *p, char *err, size_t errlen);

/* With walls (rg_params.walls) the cells span the box's side L in y as in
 * x and z, and the gas fills the height LY = L - RG_WALL_GAP above the
 * floor: the empty gap keeps every sphere out of contact with the images
 * of those across the walls. */
#define RG_WALL_GAP 1.0

/* The height of the cells' span that the gas does not fill: RG_WALL_GAP,
 * and a sine-vibrated floor's amplitude, which the floor needs below its
 * rest position (0 without walls). */
double rgs_wall_gap_params(const struct rg_params *p);

/* Box side for N spheres at volume fraction phi. */
double rgs_box_side(int N, double phi);

/* The cube's side for the parameters, the mixture's species included,
 * when p->box is not given. */
double rgs_box_side_params(const rg_params *p);

/* Is p->box given (a side not 0)? */
int rgs_box_given(const rg_params *p);

/* The engine's periodic box for p along x, y, z: p->box, or the cube
 * rgs_box_side_params gives; between walls L[1] holds the gas's height and
 * the gap (rgs_wall_gap_params). */
void rgs_box_params(const rg_params *p, double L[3]);

/* The volume fraction of N spheres (the mixture's species included) in
 * the given box p->box: their volume over box[0] box[1] box[2]. */
double rgs_box_phi(const rg_params *p);

typedef enum {
    RG_EV_COLLISION = 0, /* binary collision of i and j */
    RG_EV_CELL,          /* i crossed a cell wall (maybe the box boundary);
                            with neighbour lists: i left its shell and
                            rebuilt its list */
    RG_EV_SHIFT,         /* the Lees-Edwards cell window advanced by one cell */
    RG_EV_STALE,         /* i's event was invalidated; i was re-predicted */
    RG_EV_KICK,          /* white-noise driving kicked every sphere */
    RG_EV_WALL           /* i met a wall: image 0 the floor, 1 the ceiling;
                            impulse, dE (the change of i's kinetic energy,
                            translation and spin, in the lab frame: the
                            heat the wall gave), dE_n and dE_t (what the
                            contact dissipated, in the wall's frame) */
} rg_event_kind;

typedef struct {
    rg_event_kind kind; /* what happened */
    double t;           /* simulation time of the event */
    int i, j;           /* particles (j = -1 unless a collision) */
    int image;          /* collisions: j's image is above (+1), below (-1) or
                           in the box (0) */
    rg_vec3 rij;        /* collisions: r_i - r_j(image) at contact, |rij| = d */
    rg_vec3 impulse;    /* collisions: momentum given to i (j gets minus) */
    double gn;          /* collisions: n.g before (< 0) */
    double dE;          /* collisions: kinetic energy change (<= 0) */
    double dE_n, dE_t;  /* collisions: its normal and tangential parts */
    int slid;           /* collisions: 1 when the contact slid (finite mu) */
    double y;           /* collisions and wall events of walled boxes: i's
                           public y at contact (0 otherwise) */
    double dE_i;        /* collisions of walled boxes: the change of i's
                           kinetic energy (j's is dE - dE_i) */
} rg_event;

typedef struct rg_sim rg_sim;

/* Walls: the floor is at public y = rgs_floor_y (at rest, or its mean
 * position when it vibrates), the ceiling LY above it. */

/* A new random initial state: non-overlapping positions (random insertion,
 * or an FCC lattice for dense systems), Gaussian velocities and spins at T0
 * with zero net peculiar momentum, plus the mean shear flow. */
rg_status rgs_create(const rg_params *p, rg_sim **out, char *err,
                     size_t errlen);

/* A simulation from a given state (public coordinates; velocities in the lab
 * frame, mean flow included). p->N and p->phi (with p->mix, the species of
 * each id: species_of or species order) fix the box; p->seed unused. */
rg_status rgs_create_state(const rg_params *p, const rg_vec3 *r,
                           const rg_vec3 *v, const rg_vec3 *w, rg_sim **out,
                           char *err, size_t errlen);

/* The same, with the Lees-Edwards image above already shifted by delta0 in
 * [0, L) at time 0 (the offset of the state's own time, rgs_shear_offset,
 * as in a sheared run's final.xyz); delta0 must be 0 without shear. The
 * future is that of the run the state was taken from, to round-off. */
rg_status rgs_create_state_at(const rg_params *p, double delta0,
                              const rg_vec3 *r, const rg_vec3 *v,
                              const rg_vec3 *w, rg_sim **out, char *err,
                              size_t errlen);

void rgs_destroy(rg_sim *s); /* NULL is a no-op */

/* Process the next event and describe it in *ev (may be NULL). Returns RG_OK,
 * RG_END when no event will ever happen, or RG_ERR_STATE (see rgs_error)
 * when a collision produced a non-finite value or a debug check failed;
 * the simulation then refuses every further step. */
rg_status rgs_step(rg_sim *s, rg_event *ev);

/* RG_OK when every invariant holds; otherwise RG_ERR_STATE and a one-line
 * message. */
rg_status rgs_check(const rg_sim *s, char *msg, size_t len);

/* Copy the state at the current time into caller-owned arrays of N vectors
 * (any may be NULL): public positions, lab velocities, spins. */
void rgs_state(const rg_sim *s, rg_vec3 *r, rg_vec3 *v, rg_vec3 *w);

/* Multiply every velocity and spin by f > 0 (no shear only: hard-sphere
 * dynamics are invariant under v -> f v, t -> t / f), after taking out the
 * centre-of-mass velocity (round-off that rescaling would otherwise grow
 * into a bulk drift). Future event times are rescaled with them. */
rg_status rgs_rescale(rg_sim *s, double f);

/* Bring all particles to the current time and move the time origin there, so
 * that event times stay small and precise on long runs. rgs_time() keeps
 * counting from the start. */
void rgs_rebase(rg_sim *s);

/* What the last RG_ERR_STATE from rgs_step was about ("" if none). Debug
 * builds (-DRG_CHECK_EVERY=n) run rgs_check every n events and stop with
 * RG_ERR_STATE when it fails. */
const char *rgs_error(const rg_sim *s);

/* The complete engine state as one blob, for checkpoints: rgs_raw_size
 * bytes written by rgs_raw_write. rgs_raw_read restores it into a simulation
 * created with the same parameters (rgs_create_state or rgs_create); the
 * future then is bit-identical to that of the saved one. Corrupt or
 * inconsistent blobs are refused with a message (RG_ERR_STATE); a refused
 * read leaves s unusable, to be destroyed. */
size_t rgs_raw_size(const rg_sim *s);
void rgs_raw_write(const rg_sim *s, void *buf);
rg_status rgs_raw_read(rg_sim *s, const void *buf, size_t len, char *err,
                       size_t errlen);
/* Whether a blob of rgs_raw_write holds neighbour lists (1) or not (0): a
 * state written by an engine of cells alone (rg_params.nlist -1, or a
 * version without neighbour lists) is restored into an engine created
 * with nlist -1, one with lists into one with nlist 1. */
int rgs_raw_nlist(const void *buf, size_t len);

/* The kernel of the pair tests: 0 one pair at a time, straight from the
 * cell lists; 1 candidates gathered, then tested two at a time with SSE2
 * (x86-64). Both give the same bits (the same IEEE operations in the same
 * order). The default is 1 where a full neighbour scan meets about 8
 * candidates or more (phi above about 0.15), else 0. rgs_set_simd asks for
 * one and returns the one in use (at most what the build has). */
int rgs_set_simd(rg_sim *s, int level);
int rgs_simd(const rg_sim *s);

/* Neighbour lists (rg_params.nlist): each particle keeps a shell, a sphere
 * of radius rad + skin around a centre fixed when its list was built, and
 * the list of every particle whose shell overlaps its own (contact possible
 * while both stay inside). Pair tests read that list; instead of cell
 * crossings a particle has one shell-exit event (reported as RG_EV_CELL),
 * at which it rebuilds its list from cells of centres. Returns 1 when the
 * engine uses them (then rgs_nlist_skin is the skin, in d), else 0. */
int rgs_nlist(const rg_sim *s);
double rgs_nlist_skin(const rg_sim *s);

/* The species table in use: NULL for one species (rg_params.mix NULL);
 * its species_of points at the engine's own array of N species by
 * particle id (rgs_species). */
const rg_mixture *rgs_mixture(const rg_sim *s);
int rgs_species(const rg_sim *s, int id); /* species of particle id (0) */
double rgs_mass(const rg_sim *s, int id);     /* its mass (1 without mix) */
double rgs_diameter(const rg_sim *s, int id); /* its diameter (1) */
double rgs_inertia(const rg_sim *s, int id);  /* kappa m d^2 / 4 */
/* Polydisperse (rgs_mixture_is_poly): the engine's [N] diameters and
 * masses by id (also rgs_mixture(s)->diameter_of, ->mass_of); else NULL. */
const double *rgs_diameters(const rg_sim *s);
const double *rgs_masses(const rg_sim *s);

const rg_params *rgs_params(const rg_sim *s);
const rg_material *rgs_material(const rg_sim *s);
int rgs_N(const rg_sim *s);
/* The box's side along x (the side of a cubic box). */
double rgs_L(const rg_sim *s);
/* The gas's height: the box's side along y, or with walls the
 * floor-to-ceiling distance LY (the floor at public y = rgs_floor_y). */
double rgs_LY(const rg_sim *s);
/* The gas's box: rgs_L, rgs_LY and the side along z (public positions lie
 * in [-L[0]/2, L[0]/2) x and z alike, y from rgs_floor_y between walls). */
void rgs_box(const rg_sim *s, double L[3]);
/* The engine's periodic box (rgs_box_params): rgs_box, between walls with
 * the gap above the ceiling in L[1]; what final.xyz's Lattice records. */
void rgs_box_cells(const rg_sim *s, double L[3]);
/* The public y of the floor at rest: -L/2, or above it by the amplitude
 * of a sine-vibrated floor (heights above the floor are y - rgs_floor_y;
 * 0 without walls). */
double rgs_floor_y(const rg_sim *s);
/* Wall collisions processed (0 without walls). */
uint64_t rgs_wall_collisions(const rg_sim *s);
/* The kinetic energy white-noise driving has put in since the start (0
 * without). */
double rgs_drive_energy(const rg_sim *s);
/* The work gravity along x or z (gravity_axis 0 or 2) has done on the gas
 * since the start, -g times the time integral of the total momentum along
 * the axis, exact between events (0 for gravity along y, whose work is
 * the fall of the potential energy m g y). */
double rgs_gravity_work(const rg_sim *s);
/* The interval of the driving's kicks for p: drive_dt, or when 0 a quarter
 * of the mean free time 1 / (4 n sqrt(pi T0) chi(phi)) (Enskog's
 * collision rate, Carnahan-Starling chi). */
double rgs_drive_dt_params(const struct rg_params *p);
double rgs_time(const rg_sim *s);        /* simulation time since the start */
double rgs_shear_offset(const rg_sim *s); /* delta(t) in [0, L) */
/* Time of the next event rgs_step would process (HUGE_VAL if none), without
 * processing it: a driver that must stop at a given time (the flat API's
 * rgapi_advance_to) looks before it steps. The same bits either way. */
double rgs_next_time(const rg_sim *s);
uint64_t rgs_collisions(const rg_sim *s); /* binary collisions processed */
uint64_t rgs_sliding(const rg_sim *s);    /* of which slid (finite mu) */
uint64_t rgs_events(const rg_sim *s);     /* all events processed */
int rgs_cells_per_side(const rg_sim *s); /* cells along x */
size_t rgs_bytes(const rg_sim *s);        /* heap memory held by s */

RG_END_DECLS

#endif
