/*
 * predict.h - event-time prediction for free flight (prefix rgp_).
 *
 * Header-only: both functions sit in the engine's innermost loops.
 *
 * Pure functions of relative position and velocity. Between events particles
 * move in straight lines, so a pair collides at the smaller root of
 * |dr + dv t|^2 = d^2, computed in the cancellation-free form
 * t = c / (-b + sqrt(b^2 - dv^2 c)) with b = dr.dv, c = dr^2 - d^2.
 * Round-off overlaps never stall a run (Bannerman et al., Comp. Part. Mech. 1,
 * 191 (2014)): an overlapping pair that approaches collides at once (t = 0);
 * one that recedes is ignored until it has separated.
 */
#ifndef RG_PREDICT_H
#define RG_PREDICT_H

#include <math.h>

#include "vec.h"

/* Time until contact of j relative to i. dr = r_j - r_i, dv = v_j - v_i,
 * d2 = contact distance squared (1, or (r_i + r_j)^2 in a mixture).
 * Returns INFINITY when the pair never meets.
 * Inline: it is the innermost call of the engine. */
static inline double rgp_pair_time(rg_vec3 dr, rg_vec3 dv, double d2)
{
    double b = rgv_dot(dr, dv);
    if (b >= 0.0) return (double)INFINITY; /* receding or at rest */
    double c = rgv_norm2(dr) - d2;
    if (c <= 0.0) return 0.0; /* touching or overlapping and approaching */
    double a = rgv_norm2(dv);
    double disc = b * b - a * c;
    if (disc <= 0.0) return (double)INFINITY; /* misses */
    /* smaller root (-b - sqrt(disc)) / a, written without cancellation */
    return c / (-b + sqrt(disc));
}

/* The same as rgp_pair_time, written without data-dependent branches (in a
 * dilute gas most pairs miss, and a mispredicted branch costs more than the
 * square root); gcc 12 at -O2 still compiles some of the selects into
 * branches. Equal results for every input (tested). */
static inline double rgp_pair_time_nobranch(rg_vec3 dr, rg_vec3 dv, double d2)
{
    double b = rgv_dot(dr, dv);
    double c = rgv_norm2(dr) - d2;
    double a = rgv_norm2(dv);
    double disc = b * b - a * c;
    double root = sqrt(disc > 0.0 ? disc : 0.0);
    double tau = c / (-b + root);
    tau = c <= 0.0 ? 0.0 : tau;
    int hit = (b < 0.0) & ((disc > 0.0) | (c <= 0.0));
    return hit ? tau : (double)INFINITY;
}

/* Time until a coordinate moving with velocity vel leaves [lo, hi) through
 * the wall it moves towards; INFINITY when vel is 0 (or NaN), and 0 (never
 * negative) when it is already past that wall by round-off. */
static inline double rgp_wall_time(double pos, double vel, double lo,
                                   double hi)
{
    /* The same results as choosing with if/else, but selected by table
     * index: gcc 12 turns ?: on doubles here into branches, and the sign
     * of vel is a coin toss at each of the three walls of every crossing
     * (docs/bench.md). */
    const double wall[2] = {lo, hi}, one[2] = {1.0, vel};
    int moving = (vel > 0.0) | (vel < 0.0); /* not for 0, -0 or NaN */
    double t = (wall[vel > 0.0] - pos) / one[moving];
    const double t0[2] = {0.0, t};
    const double tm[2] = {(double)INFINITY, t0[t > 0.0]};
    return tm[moving];
}

#endif
