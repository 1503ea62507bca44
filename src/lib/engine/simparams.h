/*
 * simparams.h - the parameters of a system as plain data (rg_params) and
 * its species table (rg_mixture, rg_species), apart from the engine's
 * functions (sim.h), so that the contact laws (law.h) read them without
 * depending on the engine that calls them. rgs_params_default and
 * rgs_params_check (sim.h) give the defaults and the ranges.
 */
#ifndef RG_SIMPARAMS_H
#define RG_SIMPARAMS_H

#include <stddef.h>
#include <stdint.h>

#include "collide.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

/* Mixtures. Species k has its own diameter, mass and kappa; each pair of
 * species its own e, beta and mu. Lengths are in units of species 0's
 * diameter (so species 0 has diameter 1); phi is the total volume fraction
 * sum_k N_k (pi/6) d_k^3 / L^3. A particle's species is an array indexed by
 * particle id. The engine copies the table: the caller keeps its own. */
#define RG_SPECIES_MAX 8


/* Continuous polydispersity: a species' diameters drawn from a
 * distribution of mean `diameter` and relative width `width` (standard
 * deviation / mean), optionally cut to [dmin, dmax] (draws outside are
 * drawn again); each particle's mass follows the mass law, its I =
 * kappa m d^2 / 4 with the species' kappa. */
typedef enum {
    RG_DIST_NONE = 0,  /* every particle of the species has `diameter` */
    RG_DIST_UNIFORM,   /* uniform on mean (1 -+ sqrt(3) width) */
    RG_DIST_LOGNORMAL  /* log-normal of that mean and relative width */
} rg_dist;

typedef enum {
    RG_MASS_VOLUME = 0, /* m = mass (d / diameter)^3: equal density */
    RG_MASS_EQUAL       /* m = mass whatever d */
} rg_mass_law;

typedef struct {
    int count;       /* particles of this species; 0 in every species: from
                        the fractions */
    double fraction; /* number fraction (when every count is 0) */
    double diameter; /* in units of species 0's diameter, (0, 100]; with a
                        distribution its mean (species 0: the length unit) */
    double mass;     /* > 0 (species 0: the mass unit, usually 1); with a
                        distribution that of a sphere of the mean diameter */
    double kappa;    /* 4 I / (m d^2), (0, 2/3] */
    int dist;        /* rg_dist: RG_DIST_NONE (0) is a discrete species */
    double width;    /* relative width std/mean: uniform (0, 1/sqrt(3)),
                        log-normal (0, 1] */
    double dmin, dmax; /* cut of the draws, 0: none; dmin < diameter < dmax */
    int mass_law;    /* rg_mass_law (distributions and diameter_of) */
} rg_species;

typedef struct {
    int n;                          /* species, 1 .. RG_SPECIES_MAX */
    rg_species sp[RG_SPECIES_MAX];  /* species 0 .. n-1 */
    /* the contact law of each pair (e, beta, mu as in rg_params);
     * symmetric: pair[a][b] == pair[b][a] */
    rg_contact pair[RG_SPECIES_MAX][RG_SPECIES_MAX];
    const int *species_of; /* [N] species of each particle id, or NULL:
                              ids in species order, the counts of species 0
                              first; read by rgs_create* only */
    /* Each particle's own diameter and mass by id (polydisperse states,
     * e.g. an XYZ file with a radius column), or NULL: diameters drawn
     * from each species' distribution with p->seed (rgs_mixture_sizes),
     * or the species' diameter; masses by the species' mass law. Read by
     * rgs_create* only (the engine keeps copies). */
    const double *diameter_of; /* [N] in (0, 100] */
    const double *mass_of;     /* [N] > 0 */
} rg_mixture;

/* The box's faces normal to y (rg_params.walls). */
typedef enum {
    RG_WALLS_NONE = 0, /* periodic in y, or Lees-Edwards under shear */
    RG_WALLS_FLAT,     /* planes, met by the contact law of wall_e,
                          wall_beta, wall_mu (infinite mass and inertia) */
    RG_WALLS_THERMAL,  /* planes that send each sphere back with a velocity
                          drawn from the Maxwellian flux at their temperature
                          and a spin from the Maxwellian at it */
    RG_WALLS_BUMPY     /* planes carrying a layer of fixed spheres
                          (wall_bump_d, wall_bump_lattice; bump.h), met by
                          the flat walls' law */
} rg_walls;

typedef struct rg_params {
    int N;           /* number of spheres, >= 2 */
    double phi;      /* volume fraction N (pi/6) / L^3, (0, 0.74) */
    double e;        /* normal restitution [0, 1] */
    double beta;     /* tangential restitution [-1, 1]; with a finite mu,
                        beta0: that of a sticking contact (Walton) */
    double kappa;    /* 4 I / (m d^2), (0, 2/3] */
    double shear;    /* shear rate gamma_dot >= 0; 0: periodic box, no shear */
    double T0;       /* initial translational temperature (and theta), > 0 */
    uint64_t seed;   /* random seed of the initial state */
    double cell;     /* minimum cell width in d (>= 1); 0: chosen from phi
                        and N (design.md, "Cell lists");
                        mixtures: never below the largest diameter */
    double tc;       /* TC model (Luding & McNamara 1998): a collision within
                        tc of either partner's previous one is elastic and
                        frictionless (e = 1, beta = -1); 0: off */
    double mu;       /* Coulomb friction coefficient >= 0 (Walton's rule,
                        rgc_collide_walton); HUGE_VAL (inf): constant beta,
                        rgc_collide; 0: smooth */
    const rg_mixture *mix; /* NULL: one species (d = 1, m = 1, kappa, e,
                              beta, mu above); else the species table
                              (copied by rgs_create*; e, beta, mu, kappa
                              above are then not used) */
    int nlist;       /* pair candidates from neighbour lists (Verlet shells,
                        rgs_nlist): 0 automatic (without shear at phi >=
                        RG_NLIST_PHI), 1 wherever possible (without shear),
                        -1 never (cells alone) */
    double visco;    /* viscoelastic spheres (law_visco.c): the dissipative
                        constant b of e(g_n) = 1 - C_1 b g_n^(1/5) + ...,
                        in (velocity unit)^(-1/5), with constant beta;
                        0: off (constant e) */
    /* Walls (docs/walls.md): with walls != RG_WALLS_NONE the gas lies
     * between a floor and a ceiling normal to y, LY apart (the box's x and
     * z side L, periodic; LY = L - 1: the cells span L, the last diameter
     * an empty gap); phi is the gas's N (pi/6) / (L^2 LY). One species,
     * no shear (the walls' motion shears the gas). */
    int walls;          /* rg_walls */
    double wall_e;      /* flat and bumpy walls: normal restitution; NaN: e */
    double wall_beta;   /* flat and bumpy walls: tangential restitution
                           (beta0 with a finite wall_mu); NaN: beta */
    double wall_mu;     /* flat and bumpy walls: Coulomb coefficient; NaN:
                           mu */
    double wall_T;      /* thermal walls: the floor's temperature, > 0 */
    double wall_T_top;  /* thermal walls: the ceiling's; 0: wall_T */
    double wall_speed;  /* U: the ceiling moves along +x at U/2, the floor
                           along -x at U/2 (Couette flow) */
    double gravity;     /* g >= 0 along -y, or along -x or -z by
                           gravity_axis (walls needed) */
    /* White-noise driving (docs/walls.md, "Driving"): every drive_dt,
     * independent Gaussian kicks to every velocity of variance drive_white
     * drive_dt per component (chi^2 of the stochastic thermostat), less
     * their mass-weighted mean so that the total momentum stays; 0: off. */
    double drive_white;
    double drive_dt;    /* the kicks' interval; 0: a quarter of the mean
                           free time at T0 (rgs_drive_dt_params) */
    /* A vibrated floor (walls needed): it moves along y as A sin(2 pi F t)
     * (vibrate_kind 0), or stays at y = 0 and strikes every sphere that
     * touches it as if moving up at 2 pi A F (1, the sawtooth's ideal);
     * vibrate_A 0: at rest. */
    double vibrate_A, vibrate_F;
    int vibrate_kind;
    int drive_spin;     /* 1: kicks to the spins as well, of variance
                           drive_white drive_dt / I per component */
    int gravity_axis;   /* gravity along -x (0), -y (1, the default: the
                           gas falls on the floor) or -z (2: along the
                           walls, held back by their friction) */
    /* Bumpy walls (walls RG_WALLS_BUMPY, docs/walls.md): the bumps'
     * diameter, > 0 with at least 2 bumps a side, and their lattice, 0
     * square or 1 hexagonal */
    double wall_bump_d;
    int wall_bump_lattice;
    double wall_bump_shift; /* the ceiling's bumps' offset along x at time
                               0 (the floor's: its negative), so that a
                               run from a saved state finds them where
                               they were */
    /* The box's sides along x, y and z in diameters of the first species;
     * between walls box[1] is the floor-to-ceiling height. All 0: a cube of
     * the volume N and phi give (between walls L by L - gap by L, the gap
     * rgs_wall_gap_params). Given, phi must be the spheres' volume over
     * the box's (rgs_box_phi); under Lees-Edwards shear box[0] = box[1]. */
    double box[3];
} rg_params;

RG_END_DECLS

#endif
