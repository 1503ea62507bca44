/*
 * vec.h - plain 3-vectors for roughgas (prefix rgv_).
 *
 * Data, not an abstraction: a struct of three doubles passed by value, and
 * small static inline helpers that the compiler folds into the hot loops.
 */
#ifndef RG_VEC_H
#define RG_VEC_H

#include <math.h>
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef struct {
    double x; /* flow direction */
    double y; /* gradient direction */
    double z; /* vorticity direction */
} rg_vec3;

static inline rg_vec3 rgv_make(double x, double y, double z)
{
    rg_vec3 a = {x, y, z};
    return a;
}
/* 1 when every component is finite */
static inline int rgv_isfinite(rg_vec3 a)
{
    return isfinite(a.x) && isfinite(a.y) && isfinite(a.z);
}

/* (NaN, NaN, NaN): "no value" */
static inline rg_vec3 rgv_nan(void)
{
    return rgv_make((double)NAN, (double)NAN, (double)NAN);
}

static inline rg_vec3 rgv_add(rg_vec3 a, rg_vec3 b)
{
    return rgv_make(a.x + b.x, a.y + b.y, a.z + b.z);
}
static inline rg_vec3 rgv_sub(rg_vec3 a, rg_vec3 b)
{
    return rgv_make(a.x - b.x, a.y - b.y, a.z - b.z);
}
static inline rg_vec3 rgv_scale(rg_vec3 a, double s)
{
    return rgv_make(a.x * s, a.y * s, a.z * s);
}
/* a + s b */
static inline rg_vec3 rgv_axpy(rg_vec3 a, double s, rg_vec3 b)
{
    return rgv_make(a.x + s * b.x, a.y + s * b.y, a.z + s * b.z);
}
static inline double rgv_dot(rg_vec3 a, rg_vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
static inline double rgv_norm2(rg_vec3 a)
{
    return rgv_dot(a, a);
}
static inline rg_vec3 rgv_cross(rg_vec3 a, rg_vec3 b)
{
    return rgv_make(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z,
                    a.x * b.y - a.y * b.x);
}

RG_END_DECLS

#endif
