/*
 * analysis.h - the estimators of Gayen & Alam, PRL 100 (2008) (prefix rga_):
 * one header that includes them all. Each estimator is its own module
 * (hist, cells, lambda, vdf, flatness, flowshare, hcsstat, tmode, tailfit,
 * combine, abfit, corr), with lsq.c the least squares its fits share.
 *
 * Analysis takes arrays (positions r, velocities v, spins w, or peculiar
 * velocities C and Omega, each N rg_vec3), never the simulation, so every
 * estimator is tested and reused alone. Public conventions of docs/physics.md:
 * origin at the box centre, a box of sides box[3] = {LX, LY, LZ} (const
 * double box[3]; {L, L, L} for a cube), [-LX/2, LX/2) x [-LY/2, LY/2) x
 * [-LZ/2, LZ/2), d = m = 1, flow x, gradient y, vorticity z, I = kappa/4;
 * Lees-Edwards: the image above (y + LY) is shifted by +delta in x (delta
 * in [0, LX)), the image below by -delta.
 *
 * Typical use in a run driver (one configuration = the state at one time):
 *   first configuration: rga_cells_compute, then scales sigma_a from C and
 *     Omega for rga_vdf3_create (one accumulator each, per block);
 *   every configuration: rga_cells_compute(cells, N, r, v, w, box, shear,
 *     kappa, C, Om); rga_cells_hist(...); rga_lambda(N, C, Om, ...);
 *     rga_vdf3_add(vC, N, C); rga_vdf3_add(vOm, N, Om);
 *   now and then (correlated configurations add little):
 *     rga_corr_add(corr, N, r, C, delta);
 *   end of each block: rga_vdf3_result and rga_tail_fit per component and
 *     pooled; at the end rga_combine over blocks, and rga_ab_fit across runs.
 *
 * Invariant: the library allocates only in the _create functions (and frees
 * in _destroy); every per-configuration call (rga_cells_compute, rga_lambda,
 * rga_vdf3_add, rga_corr_add, the histogram adds) works in the memory set up
 * there. Nothing here prints, exits or keeps global state. Arguments that
 * are NULL where an object is required are programmer mistakes (assert);
 * out-of-range values are reported as RG_ERR_PARAM (status.h).
 *
 * Contents and cost (measured at N = 8000, phi = 0.01, -O2, one core of a
 * loaded machine; N = 16000 costs twice as much except where noted), with
 * the file of each:
 *   rga_hist   fixed-range histogram, plain data            O(1) per sample
 *   rga_cells  the paper's cell-wise means and peculiar C, Omega, local
 *              phi, T, theta (10^3 cells)          O(N + n^3), 0.08 ms
 *   rga_lambda orientational correlation <cos^2 Psi>          O(N), 0.03 ms
 *   rga_vdf    one-component VDF: raw histogram + exact moments, scaled
 *              at the end to P(x/sigma) with P(0) = 1   O(1), ~4 ns/sample
 *   rga_vdf3   the x, y, z components of a vector and their pooled VDF
 *              (adding C and Omega of one configuration: 0.17 ms)
 *   rga_tail_fit  stretched-exponential tail fit (Poisson likelihood);
 *              result + fit of a pooled VDF 0.07 ms
 *   rga_combine   mean and error of a quantity over blocks or seeds
 *   rga_ab_fit    alpha(e) = 2 - A (1 - e^2)^B
 *   rga_corr   g(r) and G_CC^aa(r) through periodic and Lees-Edwards images.
 *              Cell list of side h >= r_max, each pair of neighbouring
 *              cells visited once: O(N (1 + 14 n h^3)), n = N / L^3, when
 *              the box is a cube of side L >= 4 r_max; otherwise all
 *              pairs, O(N^2 / 2) (~190 ms at N = 8000, ~1.2 s at
 *              16000). Per configuration: r_max = 5: 4 ms (16000: 8 ms);
 *              r_max = 10: 26 ms (16000: 50 ms).
 *   rga_flatness3  flatness <x^4>/<x^2>^2 of one configuration   O(N)
 *   rga_flowshare  share of the kinetic energy in the mean velocities of
 *              n^3 cells, and its homogeneous value       O(N + n^3)
 *   rga_tmode  the velocity and density modes at the box's longest
 *              wavelength, and the shear mode's linear theory   O(N)
 */
#ifndef RG_ANALYSIS_H
#define RG_ANALYSIS_H

#include "abfit.h"
#include "cells.h"
#include "combine.h"
#include "corr.h"
#include "flatness.h"
#include "flowshare.h"
#include "hcsstat.h"
#include "hist.h"
#include "lambda.h"
#include "status.h"
#include "tailfit.h"
#include "tmode.h"
#include "vdf.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

RG_END_DECLS

#endif
