/*
 * flatness.h - the flatness of one configuration
 * (prefix rga_; analysis.h includes every estimator).
 *
 * Flatness of the components of a vector field.
 */
#ifndef RG_FLATNESS_H
#define RG_FLATNESS_H

#include "vec.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

/* Flatness <(x-<x>)^4> / <(x-<x>)^2>^2 of the x, y, z components of one
 * configuration, F[0..2], and pooled F[3] (their mean); vectors with a
 * non-finite component are skipped; NaN with fewer than 2 vectors. */
void rga_flatness3(int N, const rg_vec3 *X, double F[4]);

RG_END_DECLS

#endif
