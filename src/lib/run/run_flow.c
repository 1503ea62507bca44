/*
 * run_flow.c - the flow watch of a freely cooling run (see run.h): at each
 * sample, the share of the peculiar kinetic energy carried by the mean
 * velocities of 2 x 2 x 2 and of 4 x 4 x 4 cells (flowshare.h), each
 * against its value in a homogeneous gas, (K - 1)/(N - 1).
 *
 * A cooling gas in a box larger than the shear mode's critical size leaves
 * the homogeneous cooling state: a box-scale flow (vortices) grows, T then
 * measures that flow and theta/T falls. Vortices of half the box's size
 * hardly project on 2^3 cells, hence the two grids. The watch keeps the
 * last and the largest share of each, notes once when either passes
 * RGRUN_FLOW_WARN times its homogeneous value and RGRUN_FLOW_WARN_MIN, and
 * stops the run when either passes flow_stop (and RGRUN_FLOW_WARN times
 * its homogeneous value, so that a gas of a few particles, whose noise
 * alone is a large share, never stops). A run under the TC model (tc > 0)
 * is not stopped there: it was asked to go on where dense regions form, so
 * it notes once that it carries on into the clustering regime. The share
 * does not depend on the
 * velocities' scale: the engine's rescaled velocities serve.
 */
#include <math.h>
#include <stdio.h>

#include "flowshare.h"
#include "run.h"
#include "run_impl.h"

static const int flow_cells[2] = {2, 4}; /* per side */

void rgrun_impl_flow_reset(rg_run *r)
{
    for (int k = 0; k < 2; k++)
        r->flow_share[k] = r->flow_expected[k] = r->flow_max[k] =
            r->flow_max_cpp[k] = (double)NAN;
    r->flow_warned = 0;
    r->flow_note[0] = '\0';
    r->flow_carry[0] = '\0';
}

rg_status rgrun_impl_flow(rg_run *r, double cpp)
{
    double L[3];
    rgs_box_cells(r->sim, L);
    rga_flowshare_result fs[2];
    char why[200];
    /* 4^3 cells and, from the same pass, 2^3 */
    if (rga_flowshare(r->N, r->r, r->v, r->ns > 0 ? r->mass : NULL,
                      L, 4,
                      &fs[1], &fs[0], why, sizeof why) != RG_OK)
        return RG_OK; /* not a state the watch can read (take_sample
                         checks the values) */
    for (int k = 0; k < 2; k++) {
        const rga_flowshare_result *f = &fs[k];
        int n = flow_cells[k];
        if (!isfinite(f->share)) continue; /* a gas at rest */
        r->flow_share[k] = f->share;
        r->flow_expected[k] = f->expected;
        if (!(f->share <= r->flow_max[k])) { /* NaN at first */
            r->flow_max[k] = f->share;
            r->flow_max_cpp[k] = cpp;
        }
        int above = f->share > RGRUN_FLOW_WARN * f->expected;
        if (above && f->share > RGRUN_FLOW_WARN_MIN && !r->flow_warned) {
            r->flow_warned = 1;
            snprintf(r->flow_note, sizeof r->flow_note,
                     "at %.6g collisions per particle the flow of %dx%dx%d "
                     "cells carries %.3g of the kinetic energy, %.3g times "
                     "its value in a homogeneous gas (%.2g): a box-scale flow "
                     "(the shear mode) is growing and the gas is leaving the "
                     "homogeneous cooling state",
                     cpp, n, n, n, f->share, f->share / f->expected,
                     f->expected);
        }
        if (above && r->c.flow_stop > 0.0 && f->share > r->c.flow_stop &&
            r->c.p.tc > 0.0) {
            if (!r->flow_carry[0])
                snprintf(r->flow_carry, sizeof r->flow_carry,
                         "at %.6g collisions per particle the flow of "
                         "%dx%dx%d cells carries %.3g of the kinetic energy "
                         "(%.2g if homogeneous; --flow-stop %g): the gas has "
                         "left the homogeneous cooling state; the run carries "
                         "on under the TC model (--tc %g) into the clustering "
                         "regime, where T measures the flow",
                         cpp, n, n, n, f->share, f->expected, r->c.flow_stop,
                         r->c.p.tc);
        } else if (above && r->c.flow_stop > 0.0 &&
                   f->share > r->c.flow_stop) {
            snprintf(r->error, sizeof r->error,
                     "the gas left the homogeneous cooling state at %.6g "
                     "collisions per particle: the flow of %dx%dx%d cells "
                     "carries %.3g of the kinetic energy (%.2g if "
                     "homogeneous; --flow-stop %g), so T measures that flow; "
                     "the box (its longest side %.4g d) is past the shear "
                     "mode's critical size: use fewer N at this phi, a "
                     "larger e or a shorter run (a run under the TC model, "
                     "--tc, carries on into the clustering regime instead); "
                     "--flow-stop 0 turns this stop off",
                     cpp, n, n, n, f->share, f->expected, r->c.flow_stop,
                     fmax(L[0], fmax(L[1], L[2])));
            r->failed = 1;
            r->flow_stopped = 1;
            return RG_ERR_STATE;
        }
    }
    return RG_OK;
}

int rgrun_flow(const rg_run *r, int cells, double *share, double *expected,
               double *max, double *max_cpp)
{
    int k = cells == 4;
    if (share) *share = r->flow_share[k];
    if (expected) *expected = r->flow_expected[k];
    if (max) *max = r->flow_max[k];
    if (max_cpp) *max_cpp = r->flow_max_cpp[k];
    return (cells == 2 || cells == 4) && isfinite(r->flow_share[k]);
}

const char *rgrun_flow_warning(const rg_run *r) { return r->flow_note; }

const char *rgrun_flow_carry_note(const rg_run *r) { return r->flow_carry; }

int rgrun_flow_stopped(const rg_run *r) { return r->flow_stopped; }

void rgrun_set_flow_stop(rg_run *r, double share) { r->c.flow_stop = share; }

void rgrun_impl_flow_put(const rg_run *r, rgw_out *w)
{
    for (int k = 0; k < 2; k++) {
        rgw_f64(w, r->flow_share[k]);
        rgw_f64(w, r->flow_expected[k]);
        rgw_f64(w, r->flow_max[k]);
        rgw_f64(w, r->flow_max_cpp[k]);
    }
    rgw_i64(w, r->flow_warned);
}

/* a share: NaN (none yet) or in [0, 1] */
static int share_ok(double x) { return isnan(x) || (x >= 0.0 && x <= 1.0); }

int rgrun_impl_flow_get(rg_run *r, rgw_in *in)
{
    for (int k = 0; k < 2; k++) {
        r->flow_share[k] = rgw_get_f64(in);
        r->flow_expected[k] = rgw_get_f64(in);
        r->flow_max[k] = rgw_get_f64(in);
        r->flow_max_cpp[k] = rgw_get_f64(in);
        if (!share_ok(r->flow_share[k]) || !share_ok(r->flow_expected[k]) ||
            !share_ok(r->flow_max[k]) || isinf(r->flow_max_cpp[k]) ||
            r->flow_max_cpp[k] < 0.0 ||
            isnan(r->flow_share[k]) != isnan(r->flow_max[k]))
            return -1;
    }
    int64_t warned = rgw_get_i64(in);
    if (in->bad || !(warned == 0 || warned == 1)) return -1;
    r->flow_warned = (int)warned;
    return 0;
}
