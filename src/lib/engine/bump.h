/*
 * bump.h - the fixed spheres of a bumpy wall (prefix rgbm_): their
 * lattice, and the first contact of a sphere in straight flight with them.
 *
 * A bumpy wall carries a layer of spheres of radius r whose centres lie in
 * the wall's plane, on a lattice commensurate with the box's periodic
 * sides Lx and Lz: nx = floor(Lx / d) bumps a row at spacing sx = Lx / nx,
 * and nz rows at spacing sz = Lz / nz. Square: nz = floor(Lz / d).
 * Hexagonal: the odd rows are offset by sx / 2 along x and nz is the
 * largest even number with sz >= sx sqrt(3) / 2, so that no two bumps
 * overlap. Bump k = j nx + i (row
 * j, place i) has its centre at x = i sx (+ sx / 2 in an odd hexagonal
 * row) + shift, z = j sz, where shift is how far the wall has moved.
 * Every function here is a pure function of its values.
 */
#ifndef RG_BUMP_H
#define RG_BUMP_H

#include "vec.h"

typedef struct {
    int nx, nz;     /* bumps a row, rows */
    double sx, sz;  /* their spacings */
    double r;       /* the bumps' radius */
    double Lx, Lz;  /* the periodic sides along x and z */
    int hex;        /* 1: odd rows offset by sx / 2 */
} rg_bumps;

/* At most this many bumps a side, so that every bump partner's code
 * (sim_impl.h) fits an int. */
#define RGBM_SIDE_MAX 30000

/* The lattice of bumps of diameter d on a wall of sides Lx by Lz (hex 0
 * square, 1 hexagonal); -1 when fewer than 2 fit a side (or 2 rows of the
 * hexagonal lattice along z), -2 when more than RGBM_SIDE_MAX would. */
int rgbm_setup(rg_bumps *b, double Lx, double Lz, double d, int hex);

/* The centre of bump k in the wall's plane: its x (in [0, Lx) when shift
 * is) and z. */
void rgbm_centre(const rg_bumps *b, int k, double shift, double *x, double *z);

/* The first contact within [0, T] of a sphere at r (x, the height above
 * the wall's plane, z), moving at u relative to the wall and falling with
 * g >= 0, with a bump at the contact distance sigma (the bump's radius
 * plus the sphere's): the least tau at which |r + u tau - (0, g tau^2 /
 * 2, 0) - c| = sigma while approaching, 0 for one already at (or, to
 * round-off, within) contact and approaching; inf when none comes by T.
 * The bump's index into *k. */
double rgbm_first(const rg_bumps *b, double shift, rg_vec3 r, rg_vec3 u,
                  double g, double sigma, double T, int *k);

/* The bump nearest to the point r (x, height, z) and the vector from its
 * centre to r through the nearest image; its index. */
int rgbm_nearest(const rg_bumps *b, double shift, rg_vec3 r, rg_vec3 *d);

/* The vector from bump k's centre to r (x, height, z), through the
 * nearest periodic image. */
rg_vec3 rgbm_offset(const rg_bumps *b, int k, double shift, rg_vec3 r);

#endif
