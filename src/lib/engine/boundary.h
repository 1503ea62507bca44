/*
 * boundary.h - the box's boundaries and free flight (prefix rgb_).
 *
 * Every rule of how a particle moves between events and how the box's
 * faces map it back lives here, as pure functions of values: the imposed
 * flow u(y) = shear y, free flight (position and velocity after dt), the
 * next cell crossing and the exit from a neighbour-list shell, the wraps
 * of cell indices and coordinates, and the Lees-Edwards slide of the
 * cell rows, their windows and the image offset delta(t). The engine
 * (sim.c and its parts), the initial state (init.c) and the flat C API
 * (capi.c) call these and write none of it out themselves.
 *
 * The box is periodic in x and z; in y periodic (shear 0) or Lees-Edwards
 * (shear > 0: the image above moves with +shear L in x and is shifted by
 * delta(t) = shear L t mod L). Under shear the engine keeps each row of
 * cells in a frame that moves with the flow at the row's centre (sim.c's
 * file comment): adjacent rows slide by s(t) = S(t) mod L, S = k w +
 * vrow (t - t_ref), vrow = shear w, and a particle that crosses a row
 * boundary changes frame (rgb_row_change).
 *
 * Hot functions are static inline here (each kernel's inner loop inlines
 * them); the cold ones are in boundary.c.
 *
 * Walls normal to y keep the cells periodic in y: the gas fills LY = L -
 * gap of the cells' span, and the empty gap keeps every sphere out of
 * contact with the images across the walls, so the scans, wraps and
 * crossings are those of the periodic box. The walls' contact times are
 * rgb_floor_time and rgb_ceiling_time, of a sphere's height above the
 * floor (rgb_wall_height). Gravity is taken out of the flights: the engine
 * keeps the particles in the frame that falls with them (sim_impl.h), where
 * every flight is straight, so that a uniform field changes no pair test
 * and no crossing; only the walls' times are roots of quadratics.
 */
#ifndef RG_BOUNDARY_H
#define RG_BOUNDARY_H

#include <math.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "predict.h"
#include "vec.h"

/* ---------------- the imposed flow ---------------- */

/* The mean flow's x velocity at height y (public coordinates, origin at
 * the box centre): u(y) = shear y; also the relative velocity of two
 * heights y apart (docs/physics.md). */
static inline double rgb_flow(double shear, double y) { return shear * y; }

/* ---------------- free flight ---------------- */

/* Position after dt of free flight from r with velocity v. */
static inline rg_vec3 rgb_flight_pos(rg_vec3 r, double dt, rg_vec3 v)
{
    return rgv_axpy(r, dt, v);
}

/* Velocity after dt of free flight (straight lines: unchanged). */
static inline rg_vec3 rgb_flight_vel(rg_vec3 v, double dt)
{
    (void)dt;
    return v;
}

#ifdef __SSE2__
/* One coordinate of two particles after their flights dt: r + dt v, the
 * same operations as rgb_flight_pos. */
static inline __attribute__((always_inline)) __m128d
rgb_flight_pos2(__m128d r, __m128d dt, __m128d v)
{
    return _mm_add_pd(r, _mm_mul_pd(dt, v));
}
#endif

/* Time and wall of the next crossing of a particle at r with velocity v
 * out of cell idx (cells of width w[k], nc[k] along axis k, the last one
 * up to L[k];
 * walls at rest in the particle's frame): the wall 2 k + (1 if moving
 * up) of the first axis k it reaches. The three divisions are
 * independent, and the choice is made without branches on their results
 * (the wall is a coin toss). */
static inline double rgb_crossing(const int idx[3], const rg_vec3 *r,
                                  const rg_vec3 *v, const double w[3],
                                  const int nc[3], const double L[3],
                                  int *dir)
{
    double vk[3] = {v->x, v->y, v->z}, tk[3];
#define RGB_WALL_TIME(k, pos)                                               \
    tk[k] = rgp_wall_time(pos, vk[k], idx[k] * w[k],                        \
                          idx[k] == nc[k] - 1 ? L[k] : (idx[k] + 1) * w[k])
    RGB_WALL_TIME(0, r->x);
    RGB_WALL_TIME(1, r->y);
    RGB_WALL_TIME(2, r->z);
#undef RGB_WALL_TIME
    int k = tk[1] < tk[0];
    int z = tk[2] < tk[k];
    k += z * (2 - k);
    *dir = 2 * k + (vk[k] > 0.0);
    return tk[k];
}

/* Time until a particle at dr from a centre, moving with v, is sqrt(exit2)
 * from it: the larger root of |dr + v t|^2 = exit2, without cancellation;
 * 0 when it is already out, inf when it stands still. */
static inline double rgb_exit_time(rg_vec3 dr, rg_vec3 v, double exit2)
{
    double b = rgv_dot(dr, v), aa = rgv_norm2(v);
    double c = rgv_norm2(dr) - exit2;
    if (!(aa > 0.0)) return (double)INFINITY;
    if (!(c < 0.0)) return 0.0;
    double root = sqrt(b * b - aa * c);
    return b <= 0.0 ? (root - b) / aa : -c / (b + root);
}

/* ---------------- walls and gravity ---------------- */

/* Time until a sphere c above its contact height with the floor (c >= 0,
 * the centre's height minus the radius), moving up at u and falling with
 * g >= 0, touches the floor: the positive root of c + u t - g t^2 / 2 = 0,
 * each branch in the form without cancellation; 0 when it already touches
 * (c <= 0) moving down, inf when it never comes back (g 0, u >= 0). */
static inline double rgb_floor_time(double c, double u, double g)
{
    if (c < 0.0) c = 0.0;
    if (u < 0.0 && c == 0.0) return 0.0;
    if (g == 0.0) return u < 0.0 ? c / -u : (double)INFINITY;
    double D = sqrt(u * u + 2.0 * g * c);
    return u >= 0.0 ? (u + D) / g : 2.0 * c / (D - u);
}

/* Time until a sphere c below its contact height with the ceiling (c >= 0),
 * moving up at u and falling with g >= 0, touches it: the smaller positive
 * root of c - u t + g t^2 / 2 = 0, inf when it never reaches it. */
static inline double rgb_ceiling_time(double c, double u, double g)
{
    if (c < 0.0) c = 0.0;
    if (!(u > 0.0)) return (double)INFINITY;
    if (c == 0.0) return 0.0;
    double disc = u * u - 2.0 * g * c;
    if (disc < 0.0) return (double)INFINITY;
    return 2.0 * c / (u + sqrt(disc));
}

/* The height above the floor's rest position of a coordinate y - G of
 * the falling frame, brought into [lo, lo + L) of the period L (lo below
 * the lowest the floor goes, lo + L above the ceiling). */
static inline double rgb_wall_height(double yg, double L, double lo)
{
    return yg - L * floor((yg - lo) / L);
}

/* ---------------- wraps and images ---------------- */

/* The tables of rgb_wrap_cell for nc cells a side: an unwrapped cell
 * index cu in [-nc - 2, 2 nc + 1] at [cu + nc + 2] of idx (the cell) and
 * img (the image it means, in multiples of L); each of 3 nc + 4 entries. */
void rgb_wrap_tables(int nc, int *idx, signed char *img);

/* Cell cu (unwrapped, in [-nc - 2, 2 nc + 1]) in the box, and its image in
 * *wraps: a table look-up, no division. */
static inline int rgb_wrap_cell(const int *idx, const signed char *img,
                                int nc, int cu, int *wraps)
{
    int k = cu + nc + 2;
    *wraps = img[k];
    return idx[k];
}

/* A coordinate less than L outside [0, L) brought into it. */
static inline double rgb_wrap1(double x, double L)
{
    if (x < 0.0) x += L;
    else if (x >= L) x -= L;
    return x;
}

/* A position less than a side outside the box [0, L[0]) x [0, L[1]) x
 * [0, L[2]) in the box; -tiny + L[k], which rounds to L[k], goes to 0. */
static inline rg_vec3 rgb_wrap_pos(rg_vec3 p, const double L[3])
{
    double x[3] = {p.x, p.y, p.z};
    for (int k = 0; k < 3; k++) {
        x[k] = rgb_wrap1(x[k], L[k]);
        if (x[k] >= L[k]) x[k] = 0.0;
    }
    return rgv_make(x[0], x[1], x[2]);
}

/* ---------------- Lees-Edwards: the sliding rows ---------------- */

/* S(t) = k w + vrow (t - t_ref) for the window counter k (S mod 2L with
 * the engine's kwin; the slide s between adjacent rows with
 * rgb_kslide's k). */
static inline double rgb_slide(int k, double w, double vrow, double t,
                               double t_ref)
{
    return k * w + vrow * (t - t_ref);
}

/* The window counter kwin in [0, 2 nc) reduced to the slide's [0, nc). */
static inline int rgb_kslide(int kwin, int nc)
{
    return kwin < nc ? kwin : kwin - nc;
}

/* Offset of row cy's frame when S is the rows' slide: off_cy = (cy -
 * (nc-1)/2) S mod L, in [0, L), so that adjacent rows differ by s and row
 * cy moves with the flow at its centre. */
double rgb_row_offset(int cy, int nc, double S, double L);

/* The mean flow at the centre of row cy of nc rows of height w. */
double rgb_row_flow(double shear, int cy, double w, double L);

/* A lab x coordinate in [0, L) into the frame of a row offset by off, in
 * [0, L); and back. */
double rgb_to_row_frame(double x, double off, double L);
double rgb_from_row_frame(double x, double off, double L);

/* The image offset delta = shear L t = nc S (mod L), in [0, L). */
double rgb_shear_offset(int nc, double S, double L);

/* The image offset dt after one of delta (public time; dt may be 0). */
double rgb_offset_after(double delta, double shear, double L, double dt);

/* The x cells x0..x1 (unwrapped) that a scan lists in the row at offset
 * dy from cell cx, with that row's x shift sx and x velocity shift svx:
 * the own row and rows at rest give cx + lo..hi; a sliding row (vrow not
 * 0) its window of four cells for the slide sl = s(t) with k =
 * rgb_kslide, or the window's end cell on that side for an x slab (lo ==
 * hi = +-1), or the one cell xcell (> -1000000). */
static inline void rgb_row_window(int cx, int dy, int lo, int hi, int xcell,
                                  double sl, int k, double vrow, int *x0,
                                  int *x1, double *sx, double *svx)
{
    *x0 = cx + lo;
    *x1 = cx + hi;
    *sx = *svx = 0.0;
    if (dy == 0 || vrow == 0.0) return;
    int w0 = dy > 0 ? cx - 2 - k : cx - 1 + k;
    *x0 = w0;
    *x1 = w0 + 3;
    if (lo == hi) *x0 = *x1 = lo > 0 ? w0 + 3 : w0;
    if (xcell > -1000000) *x0 = *x1 = xcell;
    *sx = dy * sl;
    *svx = dy * vrow;
}

/* A particle crossing a row boundary under shear (sign +1 going up, -1
 * down) into the frame of its new row: x slides back by sign sl (the slide
 * s), v_x slows by sign vrow; x is brought back into [0, L). Returns the
 * wraps (+1 for each L taken off x). */
static inline int rgb_row_change(double *x, double *vx, double sign,
                                 double sl, double vrow, double L)
{
    double xu = *x - sign * sl;
    *vx -= sign * vrow;
    int mw = 0;
    while (xu >= L) xu -= L, mw++;
    while (xu < 0.0) xu += L, mw--;
    *x = xu;
    return mw;
}

#endif
