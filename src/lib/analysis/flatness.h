/*
 * flatness.h - the flatness of one configuration
 * (prefix rga_; analysis.h includes every estimator).
 *
 * Flatness of the components of a vector field.
 */
#ifndef RG_FLATNESS_H
#define RG_FLATNESS_H

#include "vec.h"

/* C++ callers link the C symbols; the declarations below are the
 * exported interface of the shared library (the rest is hidden). */
#ifdef __cplusplus
extern "C" {
#endif
#ifdef __GNUC__
#pragma GCC visibility push(default)
#endif

/* Flatness <(x-<x>)^4> / <(x-<x>)^2>^2 of the x, y, z components of one
 * configuration, F[0..2], and pooled F[3] (their mean); vectors with a
 * non-finite component are skipped; NaN with fewer than 2 vectors. */
void rga_flatness3(int N, const rg_vec3 *X, double F[4]);

#ifdef __GNUC__
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif

#endif
