/*
 * sim_cells.c - the neighbour cells a scan lists (prefix rgsi_): for a
 * cell and a spec (all neighbours, or the slab that enters on a crossing),
 * the cells with the images they are seen through, the Lees-Edwards
 * windows of the rows above and below included (boundary.h); and the
 * tables of offsets the kernels read them from (sim_kernels.h).
 */
#include <string.h>

#include "boundary.h"
#include "sim_impl.h"

/* The x cells of the row at offset dy from cell cx that spec sp lists
 * (rgb_row_window); sl is the current slide s(t), k = kslide(s). */
static inline void row_window(const rg_sim *s, int cx, int dy,
                              const nb_spec *sp, double sl, int k, int *x0,
                              int *x1, double *sx, double *svx)
{
    rgb_row_window(cx, dy, sp->lo[0], sp->hi[0], sp->xcell, sl, k, s->vrow,
                   x0, x1, sx, svx);
}

/* Fill out[] with the neighbour cells of (cx, cy, cz) under spec at time t;
 * returns how many. */
int rgsi_neighbour_cells(const rg_sim *s, int cx, int cy, int cz,
                         const nb_spec *sp, double t, nb_cell *out)
{
    int n = 0, k = kslide(s);
    double sl = s->vrow != 0.0 ? slide(s, t) : 0.0;
    for (int dz = sp->lo[2]; dz <= sp->hi[2]; dz++) {
        int wz, z = wrap_cell(s, 2, cz + dz, &wz);
        double sz = wz * s->L[2];
        for (int dy = sp->lo[1]; dy <= sp->hi[1]; dy++) {
            int wy, y = wrap_cell(s, 1, cy + dy, &wy), x0, x1;
            double sy = wy * s->L[1], sx, svx;
            row_window(s, cx, dy, sp, sl, k, &x0, &x1, &sx, &svx);
            const int *row = s->head + cell_of(0, y, z, s->nc);
            for (int xu = x0; xu <= x1; xu++) {
                int wx, x = wrap_cell(s, 0, xu, &wx);
                nb_cell *o = &out[n++];
                o->cell = (int)(row - s->head) + x;
                o->sr = rgv_make(sx + wx * s->L[0], sy, sz);
                o->svx = svx;
            }
        }
    }
    return n;
}

/* The x-cell tables (xt_off, xt_code) for window position kslide(s),
 * used by every scan under shear or at the box's faces: rebuilt at each
 * window event. */
void rgsi_xtab_build(rg_sim *s)
{
    int nc = s->nc[0], k = kslide(s);
    for (int t = 0; t < 7; t++) {
        const nb_spec *sp = t == 0 ? &NB_ALL : &NB_SLAB[t - 1];
        int n = 0, base = t == 0 ? 0 : NB_MAX + (t - 1) * XT_SLAB;
        for (int cx = 0; cx < nc; cx++) {
            int *off = s->xt_off + cx * XT_ROW + base;
            unsigned char *code = s->xt_code + cx * XT_ROW + base;
            n = 0;
            for (int dz = sp->lo[2]; dz <= sp->hi[2]; dz++)
                for (int dy = sp->lo[1]; dy <= sp->hi[1]; dy++) {
                    int x0, x1;
                    double sx, svx;
                    row_window(s, cx, dy, sp, 0.0, k, &x0, &x1, &sx, &svx);
                    for (int xu = x0; xu <= x1; xu++) {
                        int wx, x = wrap_cell(s, 0, xu, &wx);
                        off[n] = (dz * s->nc[1] + dy) * nc + x - cx;
                        code[n++] = (unsigned char)((dy + 1) | (wx + 2) << 2 |
                                                    (dz + 1) << 5);
                    }
                }
            /* padding (a slab, or all 27 cells without shear): the own
             * cell (no wrap), read, then ignored */
            for (int e = n; e < (t == 0 ? NB_MAX : XT_SLAB); e++)
                off[e] = 0, code[e] = XT_OWN;
        }
        s->xt_base[t] = base;
        s->xt_n[t] = n;
    }
    /* the distinct rows to the front (row cx moves to nd <= cx, over rows
     * already looked at) */
    int nd = 0;
    for (int cx = 0; cx < nc; cx++) {
        const int *off = s->xt_off + cx * XT_ROW;
        const unsigned char *code = s->xt_code + cx * XT_ROW;
        int d = 0;
        while (d < nd &&
               (memcmp(s->xt_off + d * XT_ROW, off, XT_ROW * sizeof *off) != 0 ||
                memcmp(s->xt_code + d * XT_ROW, code, XT_ROW) != 0))
            d++;
        if (d == nd) {
            if (nd != cx) {
                memcpy(s->xt_off + nd * XT_ROW, off, XT_ROW * sizeof *off);
                memcpy(s->xt_code + nd * XT_ROW, code, XT_ROW);
            }
            nd++;
        }
        s->xt_row[cx] = d;
    }
}

/* The offsets of an interior cell's 27 neighbours (off_all) and of the
 * slab of 9 that enters on a crossing of each wall (off_slab), without
 * shear. */
void rgsi_cell_tables(rg_sim *s)
{
    int nall = 0, nslab[6] = {0};
    for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                int off = (dz * s->nc[1] + dy) * s->nc[0] + dx;
                int d[3] = {dx, dy, dz};
                s->off_all[nall++] = off;
                for (int k = 0; k < 3; k++)
                    if (d[k] != 0) {
                        int wall = 2 * k + (d[k] > 0);
                        s->off_slab[wall][nslab[wall]++] = off;
                    }
            }
}
