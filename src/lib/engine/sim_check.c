/*
 * sim_check.c - the engine's invariant checker (rgs_check): every
 * particle listed once in the cell that holds it, finite, not ahead of the
 * clock, with no event in the past; no overlaps beyond round-off; the
 * neighbour lists symmetric and complete; the calendar in order; the row
 * slide within its window. Tests call it, debug builds run it every so
 * many events (RG_CHECK_EVERY), creation and raw reads run it once.
 */
#include <math.h>
#include <stdio.h>

#include "equeue.h"
#include "sim_impl.h"

/* The lists: entries in range, each pair in both lists with opposite
 * images and only once, every pair of overlapping shells listed (beyond
 * round-off), no pair listed whose shells are apart. */
static rg_status nl_check(const rg_sim *s, char *msg, size_t len)
{
    size_t cap = (size_t)s->nl_cap;
    for (int i = 0; i < s->N; i++) {
        const uint32_t *li = s->nl_list + (size_t)i * cap;
        if (s->nl_n[i] < 0 || (size_t)s->nl_n[i] > cap) {
            snprintf(msg, len, "neighbour list of %d has %d entries", i,
                     s->nl_n[i]);
            return RG_ERR_STATE;
        }
        for (int k = 0; k < s->nl_n[i]; k++) {
            uint32_t e = li[k], j = e & NL_ID, img = e >> NL_SHIFT;
            if (j >= (uint32_t)s->N || j == (uint32_t)i || img > 26) {
                snprintf(msg, len, "neighbour list of %d: bad entry %u", i,
                         (unsigned)e);
                return RG_ERR_STATE;
            }
            int back = 0, twice = 0;
            const uint32_t *lj = s->nl_list + (size_t)j * cap;
            for (int h = 0; h < s->nl_n[j]; h++)
                back += lj[h] == ((uint32_t)i | (26u - img) << NL_SHIFT);
            for (int h = 0; h < s->nl_n[i]; h++) twice += (li[h] & NL_ID) == j;
            if (back != 1 || twice != 1) {
                snprintf(msg, len, "neighbour lists of %d and %u disagree", i,
                         (unsigned)j);
                return RG_ERR_STATE;
            }
            /* listed: the shells overlap, to round-off */
            const double *im = s->nl_img[img];
            rg_vec3 ci = s->nl_ctr[i], cj = s->nl_ctr[j];
            rg_vec3 d = rgv_make(cj.x + im[0] - ci.x, cj.y + im[1] - ci.y,
                                 cj.z + im[2] - ci.z);
            double r = (s->mixed ? s->rad[i] + s->rad[j] : 1.0) +
                       2.0 * s->nl_skin;
            if (!(sqrt(rgv_norm2(d)) < r * (1.0 + 1e-9))) {
                snprintf(msg, len, "neighbour lists hold %d and %u, whose "
                         "shells are apart", i, (unsigned)j);
                return RG_ERR_STATE;
            }
        }
    }
    /* every overlapping pair listed (each list's length already bounds
     * the search) */
    for (int i = 0; i < s->N; i++) {
        int idx[3];
        cell_coords(&s->pt[i], idx);
        const uint32_t *li = s->nl_list + (size_t)i * cap;
        for (int dz = -1; dz <= 1; dz++)
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    int wx, wy, wz, x = wrap_cell(s, 0, idx[0] + dx, &wx),
                                    y = wrap_cell(s, 1, idx[1] + dy, &wy),
                                    z = wrap_cell(s, 2, idx[2] + dz, &wz);
                    int img = (wx + 1) + 3 * (wy + 1) + 9 * (wz + 1);
                    for (int j = s->head[cell_of(x, y, z, s->nc)]; j >= 0;
                         j = s->next[j]) {
                        if (j == i) continue;
                        const double *im = s->nl_img[img];
                        rg_vec3 ci = s->nl_ctr[i], cj = s->nl_ctr[j];
                        rg_vec3 d = rgv_make(cj.x + im[0] - ci.x,
                                             cj.y + im[1] - ci.y,
                                             cj.z + im[2] - ci.z);
                        double r = (s->mixed ? s->rad[i] + s->rad[j] : 1.0) +
                                   2.0 * s->nl_skin;
                        if (!(sqrt(rgv_norm2(d)) < r * (1.0 - 1e-9))) continue;
                        int found = 0;
                        for (int h = 0; h < s->nl_n[i]; h++)
                            found |= li[h] == ((uint32_t)j |
                                               (uint32_t)img << NL_SHIFT);
                        if (!found) {
                            snprintf(msg, len, "the shells of %d and %d "
                                     "overlap, but neither lists the other",
                                     i, j);
                            return RG_ERR_STATE;
                        }
                    }
                }
    }
    return RG_OK;
}

rg_status rgs_check(const rg_sim *s, char *msg, size_t len)
{
    double Lmax = fmax(s->L[0], fmax(s->L[1], s->L[2]));
    double tol = 1e-9 * Lmax + 1e-12;
    /* every particle listed once, in the cell that contains it */
    int listed = 0;
    for (int c = 0; c < s->ncell; c++)
        for (int i = s->head[c]; i >= 0; i = s->next[i]) {
            if (cell_index(s, &s->pt[i]) != c) {
                snprintf(msg, len, "cell list of cell %d broken at particle %d",
                         c, i);
                return RG_ERR_STATE;
            }
            if (++listed > s->N) {
                snprintf(msg, len, "cell lists hold more than N particles");
                return RG_ERR_STATE;
            }
        }
    if (listed != s->N) {
        snprintf(msg, len, "cell lists hold %d of %d particles", listed, s->N);
        return RG_ERR_STATE;
    }
    for (int i = 0; i < s->N; i++) {
        const particle *a = &s->pt[i];
        rg_vec3 p = pos_at(a, s->t);
        double x[3] = {p.x, p.y, p.z};
        int idx[3];
        cell_coords(a, idx);
        if (!isfinite(p.x + p.y + p.z + a->v.x + a->v.y + a->v.z +
                      s->spin[i].x + s->spin[i].y + s->spin[i].z)) {
            snprintf(msg, len, "particle %d has a non-finite value", i);
            return RG_ERR_STATE;
        }
        if (s->walls) { /* between the walls, to round-off */
            double h = rgb_wall_height(p.y - floor_at(s, s->t),
                                       s->L[1], s->wlo);
            double fl = s->vib_kind == 0 && s->vib_A > 0.0
                            ? s->vib_A * sin(s->vib_w * (s->t_base + s->t))
                            : 0.0;
            double rad = slot_radius(s, i);
            if (!(h >= fl + rad - tol && h <= s->LY - rad + tol)) {
                snprintf(msg, len,
                         "particle %d is %.17g above the floor: not between "
                         "the walls (%.17g apart)",
                         i, h, s->LY);
                return RG_ERR_STATE;
            }
            if (s->walls == RG_WALLS_BUMPY &&
                !(rgsi_bump_gap(s, i, p.x, h, p.z, s->t) >= -tol)) {
                snprintf(msg, len, "particle %d overlaps a bump by %.3g", i,
                         -rgsi_bump_gap(s, i, p.x, h, p.z, s->t));
                return RG_ERR_STATE;
            }
        }
        if (a->t > s->t) {
            snprintf(msg, len, "particle %d is ahead of the clock", i);
            return RG_ERR_STATE;
        }
        if (s->nl) { /* the centre in the cell, the particle in its shell */
            rg_vec3 c = s->nl_ctr[i];
            x[0] = c.x, x[1] = c.y, x[2] = c.z;
            double d = sqrt(rgv_norm2(rgv_sub(p, c)));
            if (!(d <= s->nl_skin + tol)) {
                snprintf(msg, len, "particle %d is %.17g from its shell's "
                         "centre, beyond the skin %.17g", i, d, s->nl_skin);
                return RG_ERR_STATE;
            }
        }
        for (int k = 0; k < 3; k++) {
            double lo = idx[k] * s->w[k];
            double hi = idx[k] == s->nc[k] - 1 ? s->L[k]
                                               : (idx[k] + 1) * s->w[k];
            if (x[k] < lo - tol || x[k] > hi + tol) {
                snprintf(msg, len,
                         "particle %d at %.17g (axis %d) is outside its cell "
                         "[%.17g, %.17g)",
                         i, x[k], k, lo, hi);
                return RG_ERR_STATE;
            }
        }
        if (rgq_time(s->q, i) < s->t) {
            snprintf(msg, len, "particle %d has an event in the past", i);
            return RG_ERR_STATE;
        }
    }
    /* no overlaps beyond round-off: every pair within the neighbour cells */
    for (int i = 0; i < s->N; i++) {
        const particle *a = &s->pt[i];
        rg_vec3 ri = pos_at(a, s->t);
        int idx[3];
        cell_coords(a, idx);
        nb_cell nb[NB_MAX];
        int n = rgsi_neighbour_cells(s, idx[0], idx[1], idx[2], &NB_ALL, s->t, nb);
        for (int k = 0; k < n; k++)
            for (int j = s->head[nb[k].cell]; j >= 0; j = s->next[j]) {
                if (j == i) continue;
                rg_vec3 d = rgv_sub(rgv_add(pos_at(&s->pt[j], s->t), nb[k].sr),
                                    ri);
                /* contact distance squared: 1, or (r_i + r_j)^2 */
                double s2 = 1.0;
                if (s->mixed) {
                    double sg = s->rad[i] + s->rad[j];
                    s2 = sg * sg;
                }
                if (rgv_norm2(d) < s2 - 1e-8 * s2) {
                    snprintf(msg, len,
                             "particles %d and %d overlap (distance %.12g)", i,
                             j, sqrt(rgv_norm2(d)));
                    return RG_ERR_STATE;
                }
            }
    }
    if (s->nl && nl_check(s, msg, len) != RG_OK) return RG_ERR_STATE;
    if (rgq_check(s->q, msg, len) != RG_OK) return RG_ERR_STATE;
    if (s->shear != 0.0) {
        double S = slide2(s, s->t);
        double w = s->w[0]; /* the window's steps along x */
        if (!(S >= s->kwin * w - tol && S <= (s->kwin + 1) * w + tol &&
              s->kwin >= 0 && s->kwin < 2 * s->nc[0])) {
            snprintf(msg, len,
                     "row slide %.17g outside [%d w, %d w] or [0, 2L)", S,
                     s->kwin, s->kwin + 1);
            return RG_ERR_STATE;
        }
    }
    return RG_OK;
}

