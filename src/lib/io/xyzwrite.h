/*
 * xyzwrite.h - configurations as extended XYZ files (prefix rgxw_), the
 * format OVITO and ASE read and xyzread.h reads back: one line per sphere
 * with its species, position, lab velocity, spin, radius, (mass) and
 * momentum, the box (Lattice="LX 0 0 0 LY 0 0 0 LZ", Origin -box/2 per
 * axis) and the run's parameters on the comment line. Each file
 * is written durably (durable.h).
 *
 * The species column is named type (OVITO's particle type), not species:
 * ASE takes a species column for chemical symbols, and the spheres are
 * none (in ASE they are dummy atoms X, their names in arrays["type"]).
 * ASE's velocities are its momenta over its masses: the momenta column
 * holds m v and the masses column (written when a mass is not 1; a dummy
 * atom's mass in ASE is 1) m, so that Atoms.get_velocities() is the lab
 * velocity.
 */
#ifndef RG_XYZWRITE_H
#define RG_XYZWRITE_H

#include <stddef.h>

#include "status.h"
#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

#define RGXW_SPECIES_MAX 8 /* RG_SPECIES_MAX */

/* One configuration for rgxw_frame_write (rgout_xyz writes the engine's). */
typedef struct {
    int N;
    double box[3];            /* box sides LX, LY, LZ (x, y, z) */
    const rg_vec3 *r, *v, *w; /* [N] public positions, lab velocities, spins */
    double time, shear, shear_offset, e, beta, kappa; /* the comment line */
    double mu; /* friction coefficient, written (mu=) only when finite */
    /* a mixture (nspecies > 0): each particle's species name in the type
     * column (OVITO colours by it), its radius, and a masses column when a
     * mass or a diameter is not 1; nspecies 0: type "S", radius 0.5, no
     * masses column */
    int nspecies;
    const int *species;                  /* [N] species of each particle */
    const char *name[RGXW_SPECIES_MAX];  /* each species' name */
    double diameter[RGXW_SPECIES_MAX], mass[RGXW_SPECIES_MAX];
    /* polydisperse: each particle's own diameter and mass ([N], by
     * particle), written in place of its species' (a mass column then
     * always); NULL: the species' */
    const double *diameter_of, *mass_of;
    int walled; /* 1: walls normal to y, written pbc="T F T" */
} rgxw_frame;
rg_status rgxw_frame_write(const char *dir, const char *name, const rgxw_frame *x,
                               char *err, size_t len);
/* The same with further KEY=VALUE pairs (separated by blanks, keys of
 * letters, digits and '_') on the comment line before N=, e.g. the run's
 * other parameters; extra NULL or "": none. */
rg_status rgxw_frame_write_extra(const char *dir, const char *name,
                                 const rgxw_frame *x, const char *extra,
                                 char *err, size_t len);

/* Saved configurations of a run: RGXW_SNAPSHOTS/snap-NNNNNN.xyz inside the
 * run directory (NNNNNN the snapshot's number, from 0). rgxw_snapshot_dir
 * creates dir/RGXW_SNAPSHOTS (its path in path), removes the temporary
 * .snap-*.tmp a killed writer left there (the caller holds the run
 * directory's lock: no other writer is at work) and, with clear, the
 * snap-*.xyz an earlier run left there. */
#define RGXW_SNAPSHOTS "snapshots"
rg_status rgxw_snapshot_dir(const char *dir, int clear, char *path, size_t plen,
                                  char *err, size_t len);

RG_END_DECLS

#endif
