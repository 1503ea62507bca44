/*
 * xyzread.h - a configuration from extended XYZ (prefix rgx_), the format
 * rgout_xyz writes (final.xyz) and OVITO and ASE read.
 *
 * Accepted: line 1 the particle count; line 2 key=value pairs with a
 * diagonal Lattice="LX 0 0 0 LY 0 0 0 LZ" (a rectangular box, every side
 * > 0; a cube has LX = LY = LZ), an optional Origin (default 0 0 0) and
 * Properties naming the columns (pos:R:3 required; velo:R:3, omega:R:3 and
 * radius:R:1, mass:R:1 (or masses:R:1) and species:S:1 (or type:S:1)
 * optional, at most one of each pair; any others, momenta among them,
 * skipped);
 * then one line per particle with exactly those columns, every real finite,
 * every radius and mass > 0; then nothing but blank lines. Particles of
 * the same radius and mass are of one kind (a species of a mixture, at
 * most RGX_KINDS), named by the species column of its first particle; a
 * file of more kinds than that is polydisperse (poly 1): its kinds are the
 * species column's names alone (at most RGX_KINDS), and every particle
 * keeps its own radius and mass (radius[], mass[]). Anything else is refused with one line naming
 * the line and the problem. Physics (overlaps, the box) is checked by
 * rgs_create_state, not here.
 */
#ifndef RG_XYZREAD_H
#define RG_XYZREAD_H

#include <stddef.h>

#include "status.h"
#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

#define RGX_KINDS 8 /* RG_SPECIES_MAX */

typedef struct {
    int N;         /* particles */
    double box[3]; /* box sides LX, LY, LZ from Lattice */
    rg_vec3 *r;    /* [N] public positions: file position - Origin - box/2
                    * (per axis) */
    rg_vec3 *v;    /* [N] velocities, NULL when the file has no velo */
    rg_vec3 *w;    /* [N] spins, NULL when the file has no omega */
    /* from the comment line, NaN when absent */
    double time, shear, shear_offset, e, beta, kappa;
    double mu; /* friction coefficient; NaN (absent): constant beta */
    /* a walled or driven run's (NaN when absent): walls (0 none, 1 flat,
     * 2 thermal, 3 bumpy), their temperatures and speed, gravity and its
     * axis (0 x, 1 y, 2 z), the floor's
     * vibration, white-noise driving */
    double walls, wall_T, wall_T_top, wall_speed, gravity, gravity_axis;
    double vibrate_A, vibrate_F, vibrate_kind, drive_white;
    double wall_bump_d, wall_bump_lattice, wall_bump_shift; /* bumps */
    /* kinds of particle: one, radius 0.5 and mass 1 (or no such columns),
     * is the monodisperse gas */
    int nkind;     /* 1 .. RGX_KINDS, in the order they first appear */
    int *kind;     /* [N] kind of each particle */
    char kind_name[RGX_KINDS][32]; /* the species column ("S" without) */
    double kind_radius[RGX_KINDS];  /* radius column (0.5 without) */
    double kind_mass[RGX_KINDS];    /* mass column (NaN without) */
    /* polydisperse (poly 1): kind_radius and kind_mass are the means of
     * the kind's particles; radius[] and mass[] each particle's own (the
     * radius column or 0.5, the mass column or NaN), also when poly is 0 */
    int poly;
    double *radius, *mass; /* [N] */
} rgx_config;

/* Parse len bytes of text (no terminating NUL needed). RG_OK (c then owns
 * arrays for rgx_free), or RG_ERR_FORMAT / RG_ERR_NOMEM with a message. */
rg_status rgx_parse(const char *text, size_t len, rgx_config *c, char *err,
                    size_t errlen);
void rgx_free(rgx_config *c); /* frees the arrays; NULL-safe */

/* Fold positions that lie outside [-box[a]/2, box[a]/2) along axis a by no
 * more than round-off (1e-9 box[a]) back in: periodic in x and z, clamped
 * in y (under shear an image in y is shifted; between walls y is not
 * periodic). Positions further out are left for the engine to refuse. */
void rgx_fold(rgx_config *c, const double box[3]);

RG_END_DECLS

#endif
