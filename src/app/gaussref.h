/*
 * gaussref.h - the null hypothesis of "Gaussian VDFs" as the paper measures
 * them (prefix rggr_): an ideal gas of the run's N, volume fraction and
 * shear rate (uniform positions, Gaussian velocities of widths sv around
 * the shear profile, Gaussian spins of width sw around the mean spin
 * -shear/2), nconf configurations through the same cell-wise observer.
 *
 * Why: cell means over about ten particles make C a mixture of Gaussians of
 * widths sigma (1 - 1/n)^(1/2) over the occupancies n, and the shear
 * profile inside a cell adds to C_x; so a Gaussian gas does not give
 * exactly alpha = 2 and flatness 3 here, and measured values are compared
 * with this reference instead.
 */
#ifndef RG_GAUSSREF_H
#define RG_GAUSSREF_H

#include <stddef.h>

#include "cellobs.h"
#include "status.h"
#include "vec.h"

typedef struct {
    int N;           /* particles, as in the run */
    double phi;      /* volume fraction, as in the run */
    double shear;    /* shear rate, as in the run */
    double kappa;    /* moment of inertia factor, as in the run */
    rg_vec3 sv;      /* widths of the peculiar velocity components */
    double sw;       /* width of each spin component */
    size_t nconf;    /* configurations drawn */
    unsigned long long seed; /* of the draw (the report: 20080101) */
} rggr_params;

/* Draw the gas and measure it: RG_OK and *out, or a status with why. */
rg_status rggr_measure(const rggr_params *p, rgco_summary *out, char *err,
                       size_t len);

#endif
