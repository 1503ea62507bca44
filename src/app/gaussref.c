/*
 * gaussref.c - an ideal Gaussian gas through the cell-wise observer (see
 * gaussref.h).
 */
#include "gaussref.h"

#include <stdio.h>
#include <stdlib.h>

#include "boundary.h"
#include "rng.h"
#include "run.h"
#include "sim.h"

rg_status rggr_measure(const rggr_params *p, rgco_summary *out, char *err,
                       size_t len)
{
    int N = p->N;
    if (N < 2 || !(p->phi > 0) || p->nconf < 1) {
        snprintf(err, len, "Gaussian reference: N %d, phi %g, %zu "
                           "configurations",
                 N, p->phi, p->nconf);
        return RG_ERR_PARAM;
    }
    double L = rgs_box_side(N, p->phi);
    rgco_config cc;
    rgrun_cells_config(N, &cc);
    cc.corr_every = 0;
    rgco *o = NULL;
    if (rgco_create(&cc, N, (double[3]){L, L, L}, p->shear, p->kappa, p->nconf,
                    &o, err, len))
        return RG_ERR_PARAM;
    rg_vec3 *x = malloc(3 * (size_t)N * sizeof *x);
    rg_status st = x ? RG_OK : RG_ERR_NOMEM;
    if (!x) snprintf(err, len, "out of memory");
    rg_rng g;
    rgrng_seed(&g, p->seed);
    rg_vec3 sv = p->sv;
    double sw = p->sw, wz = -0.5 * p->shear;
    for (size_t k = 0; k < p->nconf && st == RG_OK; k++) {
        rg_vec3 *pos = x, *v = x + N, *w = x + 2 * N;
        for (int i = 0; i < N; i++) {
            pos[i] = rgv_make((rgrng_uniform(&g) - 0.5) * L,
                              (rgrng_uniform(&g) - 0.5) * L,
                              (rgrng_uniform(&g) - 0.5) * L);
            v[i] = rgv_make(
                sv.x * rgrng_normal(&g) + rgb_flow(p->shear, pos[i].y),
                sv.y * rgrng_normal(&g), sv.z * rgrng_normal(&g));
            w[i] = rgv_make(sw * rgrng_normal(&g), sw * rgrng_normal(&g),
                            sw * rgrng_normal(&g) + wz);
        }
        if (rgco_add(o, pos, v, w, 0.0, (double)k, err, len) != 0)
            st = RG_ERR_STATE;
    }
    if (st == RG_OK) rgco_result(o, out);
    free(x);
    rgco_destroy(o);
    return st;
}
