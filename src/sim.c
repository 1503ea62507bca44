/*
 * sim.c - the event-driven engine (see sim.h for the model and invariants).
 *
 * Internal coordinates run over [0, L) in each direction (public ones are
 * these minus L/2). The box is cut into nc^3 cubic cells of width w >= d.
 * Each particle i has one scheduled event in the queue under id i, the
 * earlier of two remembered candidates: its first collision found so far
 * (partner coll_partner[i], valid while that partner's collision counter
 * still equals coll_count[i]) and its next cell crossing. Under shear, queue
 * id N is the window-shift event.
 *
 * A full prediction scans all neighbour cells. After a crossing whose
 * remembered collision is still valid, only the slab of cells that has just
 * come into range is scanned: every other neighbour was scanned before and
 * was no earlier than the remembered partner, or has since changed course
 * and then scanned i itself. Crossings in y into or out of the rows next to
 * the sheared boundary, where the neighbourhood changes by more than a slab,
 * get a full scan.
 *
 * Lees-Edwards cell windows: with delta(t) in [k w, (k+1) w), the image (above
 * the box) of row-0 cell cu lies at x in [(cu + delta/w) w, ...), so a cell
 * cx of the top row meets the image cells cu = cx-2-k .. cx+1-k, and a cell cx
 * of row 0 meets the image (below) of top-row cells cu = cx-1+k .. cx+2+k.
 * When delta passes (k+1) w one new image cell enters each top-row window;
 * the shift event scans just that cell for every top-row particle (the
 * windows are symmetric, so the bottom rows need no scan).
 */
#include "sim.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "equeue.h"
#include "init.h"
#include "predict.h"
#include "rng.h"

/* Hot per-particle data, one 64-byte record. */
typedef struct {
    rg_vec3 r;   /* internal position at time t */
    double t;    /* the particle's own time (since the last re-base) */
    rg_vec3 v;   /* lab-frame velocity */
    uint32_t cell;  /* cell coordinates packed as x | y << 10 | z << 20 */
    uint32_t count; /* collisions this particle has had (mod 2^32) */
} particle;
_Static_assert(sizeof(particle) == 64, "a particle fills one cache line");

struct rg_sim {
    rg_params p;      /* parameters as given */
    rg_material mat;  /* collision parameters, d = 1 */
    rg_material mat_tc; /* the TC model's elastic, frictionless collisions */
    int N;            /* number of particles */
    double L;         /* box side */
    int nc;           /* cells per side (>= 3) */
    int ncell;        /* nc^3 */
    double w;         /* cell width L / nc */
    double inv_w;     /* 1 / w */
    double shear;     /* gamma_dot */
    double vshear;    /* shear L: velocity of the image above */
    int off_all[27];  /* neighbour cell offsets of an interior cell */
    int *wrap_idx;    /* [3 nc + 4] unwrapped cell index cu + nc + 2 -> cell */
    signed char *wrap_img; /* [3 nc + 4] the image (multiple of L) it means */
    int off_slab[6][9]; /* the slab that enters on a crossing, by wall */

    particle *pt;     /* [N] hot state */
    rg_vec3 *spin;    /* [N] angular velocities */
    double *last_coll; /* [N] time of each particle's last collision */
    double *coll_t;   /* [N] time of the earliest collision found, or inf */
    int *coll_partner; /* [N] its partner, -1 when none */
    uint32_t *coll_count; /* [N] the partner's count when it was found */
    double *cross_t;  /* [N] time of the next cell crossing */
    signed char *cross_dir; /* [N] its wall: 2 * dim + (1 if moving up) */
    int *head;        /* [ncell] first particle of each cell, -1 if none */
    int *next, *prev; /* [N] doubly linked cell lists, -1 terminated */
    rg_equeue *q;     /* N (+1 under shear) event ids */

    double t;         /* current time since the last re-base */
    double t_base;    /* time of the last re-base since the start */
    int kshift;       /* delta in [kshift w, (kshift+1) w) */
    double t_ref;     /* time at which delta was kshift w exactly */
    double dt_shift;  /* w / (shear L): time between window shifts */

    uint64_t ncoll;   /* binary collisions processed */
    uint64_t nevent;  /* events processed, stale ones included */
    char error[320];  /* what the last RG_ERR_STATE was about */
};

/* ------------------------------------------------------------------ */
/* parameters                                                          */

void rgs_params_default(rg_params *p)
{
    p->N = 8000;
    p->phi = 0.01;
    p->e = 0.9;
    p->beta = 0.0;
    p->kappa = 0.4;
    p->shear = 1.0;
    p->T0 = 1.0;
    p->seed = 1;
    p->cell = 0.0;
    p->tc = 0.0;
}

double rgs_box_side(int N, double phi)
{
    return cbrt(N * (M_PI / 6.0) / phi);
}

rg_status rgs_params_check(const rg_params *p, char *err, size_t errlen)
{
#define BAD(...)                                                            \
    do {                                                                    \
        snprintf(err, errlen, __VA_ARGS__);                                 \
        return RG_ERR_PARAM;                                                \
    } while (0)
    if (p->N < 2 || p->N > 100000000)
        BAD("N = %d is out of range: need 2 <= N <= 100000000", p->N);
    if (!(p->phi > 0.0 && p->phi < 0.74))
        BAD("phi = %g is out of range: need 0 < phi < 0.74", p->phi);
    if (!(p->e >= 0.0 && p->e <= 1.0))
        BAD("e = %g is out of range: need 0 <= e <= 1", p->e);
    if (!(p->beta >= -1.0 && p->beta <= 1.0))
        BAD("beta = %g is out of range: need -1 <= beta <= 1", p->beta);
    if (!(p->kappa > 0.0 && p->kappa <= 2.0 / 3.0 + 1e-12))
        BAD("kappa = %g is out of range: need 0 < kappa <= 2/3", p->kappa);
    if (!(p->shear >= 0.0 && p->shear < 1e6))
        BAD("shear = %g is out of range: need 0 <= shear < 1e6", p->shear);
    if (!(p->T0 > 0.0 && p->T0 < 1e12))
        BAD("T0 = %g is out of range: need 0 < T0 < 1e12", p->T0);
    if (!(p->cell == 0.0 || (p->cell >= 1.0 && p->cell < 1e6)))
        BAD("cell = %g is out of range: need 0 (automatic) or >= 1", p->cell);
    if (!(p->tc >= 0.0 && p->tc < 1e6))
        BAD("tc = %g is out of range: need 0 (off) <= tc < 1e6", p->tc);
    double L = rgs_box_side(p->N, p->phi);
    if (L < 3.0)
        BAD("box side L = %.3g d is below 3 d: use more particles (N = %d) or "
            "a lower phi (%g)", L, p->N, p->phi);
    return RG_OK;
#undef BAD
}

/* Cell width: at least d; in dilute gases wider, so that a flight crosses
 * fewer walls (the value per density comes from the benchmark). */
static double auto_cell_width(double phi)
{
    double n = phi * 6.0 / M_PI;
    double w = 0.9 / cbrt(n);
    return w > 1.0 ? w : 1.0;
}

/* ------------------------------------------------------------------ */
/* cell lists                                                          */

#define CELL_MAX 1023 /* cells per side: coordinates packed in 10 bits */

static inline int cell_of(int x, int y, int z, int nc)
{
    return (z * nc + y) * nc + x;
}

static inline uint32_t cell_pack(int x, int y, int z)
{
    return (uint32_t)x | (uint32_t)y << 10 | (uint32_t)z << 20;
}

/* the particle's cell coordinates */
static inline void cell_coords(const particle *a, int idx[3])
{
    idx[0] = (int)(a->cell & 1023u);
    idx[1] = (int)(a->cell >> 10 & 1023u);
    idx[2] = (int)(a->cell >> 20);
}

static inline int cell_index(const rg_sim *s, const particle *a)
{
    int idx[3];
    cell_coords(a, idx);
    return cell_of(idx[0], idx[1], idx[2], s->nc);
}

static void cell_insert(rg_sim *s, int i, int x, int y, int z)
{
    int c = cell_of(x, y, z, s->nc);
    s->pt[i].cell = cell_pack(x, y, z);
    s->prev[i] = -1;
    s->next[i] = s->head[c];
    if (s->head[c] >= 0) s->prev[s->head[c]] = i;
    s->head[c] = i;
}

static void cell_remove(rg_sim *s, int i)
{
    int c = cell_index(s, &s->pt[i]);
    if (s->prev[i] >= 0)
        s->next[s->prev[i]] = s->next[i];
    else
        s->head[c] = s->next[i];
    if (s->next[i] >= 0) s->prev[s->next[i]] = s->prev[i];
}

static inline int coord_cell(const rg_sim *s, double x)
{
    int c = (int)(x * s->inv_w);
    if (c < 0) c = 0;
    if (c >= s->nc) c = s->nc - 1;
    return c;
}

/* ------------------------------------------------------------------ */
/* time and the Lees-Edwards offset                                    */

static inline double shear_offset(const rg_sim *s, double t)
{
    return s->kshift * s->w + s->vshear * (t - s->t_ref);
}

static inline rg_vec3 pos_at(const particle *a, double t)
{
    return rgv_axpy(a->r, t - a->t, a->v);
}

static inline void bring_up(particle *a, double t)
{
    a->r = pos_at(a, t);
    a->t = t;
}

/* ------------------------------------------------------------------ */
/* prediction                                                          */

typedef struct {
    double tau;  /* time until the event, from now */
    int partner; /* -1: none */
} best_event;

/* Scan the particles of one cell, from j on, seen through an image shifted
 * by (sr, svx), for the first collision with i; rs = r_i - sr. */
static inline void scan_list(const rg_sim *s, int i, int j, rg_vec3 rs,
                             rg_vec3 vi, double svx, best_event *best)
{
    double t = s->t;
    for (; j >= 0; j = s->next[j]) {
        if (j == i) continue;
        const particle *b = &s->pt[j];
        rg_vec3 dr = rgv_sub(pos_at(b, t), rs);
        rg_vec3 dv = rgv_sub(b->v, vi);
        dv.x += svx;
        double tau = rgp_pair_time(dr, dv, 1.0);
        if (tau < best->tau) {
            best->tau = tau;
            best->partner = j;
        }
    }
}

/* Wrap an unwrapped cell index cu into [0, nc) and return the shift, in
 * multiples of L, of the image it stands for. */
static inline int wrap_cell(const rg_sim *s, int cu, int *wraps)
{
    /* cu lies in [-nc - 2, 2 nc + 1]: a table look-up, no division */
    int k = cu + s->nc + 2;
    *wraps = s->wrap_img[k];
    return s->wrap_idx[k];
}

/* Scan the neighbour cells of i with offsets lo[k] <= d_k <= hi[k] from its
 * own cell (all 27: lo = -1, hi = 1; a slab: lo[k] = hi[k] = +-1). A row
 * across the sheared boundary is seen as a window of four image cells; for
 * an x slab only the window's end cell on that side is new. */
static void scan_range(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi,
                       const int lo[3], const int hi[3], best_event *best)
{
    int nc = s->nc, idx[3];
    cell_coords(&s->pt[i], idx);
    int cx = idx[0], cy = idx[1], cz = idx[2];
    if (cx > 0 && cy > 0 && cz > 0 && cx < nc - 1 && cy < nc - 1 &&
        cz < nc - 1) {
        /* an interior cell: no wrap, no image, offsets from a table */
        const int *off = s->off_all, noff = 27;
        int nslab = 0;
        for (int k = 0; k < 3; k++)
            if (lo[k] == hi[k]) {
                off = s->off_slab[2 * k + (lo[k] > 0)];
                nslab++;
            }
        assert(nslab <= 1);
        int n = nslab ? 9 : noff;
        const int *head = s->head + cell_of(cx, cy, cz, nc);
        for (int k = 0; k < n; k++) {
            int j = head[off[k]];
            if (j >= 0) scan_list(s, i, j, ri, vi, 0.0, best);
        }
        return;
    }
    double L = s->L;
    int xslab = lo[0] == hi[0];
    for (int dz = lo[2]; dz <= hi[2]; dz++) {
        int wz, z = wrap_cell(s, cz + dz, &wz);
        double sz = wz ? wz * L : 0.0;
        for (int dy = lo[1]; dy <= hi[1]; dy++) {
            int wy, y = wrap_cell(s, cy + dy, &wy);
            const int *row = s->head + (z * nc + y) * nc;
            int x0 = cx + lo[0], x1 = cx + hi[0];
            double sx = 0.0, svx = 0.0, sy = wy ? wy * L : 0.0;
            if (wy != 0 && s->vshear != 0.0) {
                int w0 = wy > 0 ? cx - 2 - s->kshift : cx - 1 + s->kshift;
                x0 = xslab && lo[0] > 0 ? w0 + 3 : w0;
                x1 = xslab && lo[0] < 0 ? w0 : w0 + 3;
                sx = wy * shear_offset(s, s->t);
                svx = wy * s->vshear;
            }
            for (int xu = x0; xu <= x1; xu++) {
                int wx, x = wrap_cell(s, xu, &wx);
                int j = row[x];
                if (j < 0) continue;
                rg_vec3 rs = rgv_make(ri.x - sx - (wx ? wx * L : 0.0),
                                      ri.y - sy, ri.z - sz);
                scan_list(s, i, j, rs, vi, svx, best);
            }
        }
    }
}

/* Time and wall of i's next cell crossing. */
static double crossing(const rg_sim *s, const particle *a, int *dir)
{
    int nc = s->nc, idx[3];
    cell_coords(a, idx);
    double r[3] = {a->r.x, a->r.y, a->r.z}, v[3] = {a->v.x, a->v.y, a->v.z};
    double best = INFINITY;
    *dir = -1;
    for (int k = 0; k < 3; k++) {
        double lo = idx[k] * s->w;
        double hi = idx[k] == nc - 1 ? s->L : (idx[k] + 1) * s->w;
        double tk = rgp_wall_time(r[k], v[k], lo, hi);
        if (tk < best) {
            best = tk;
            *dir = 2 * k + (v[k] > 0.0);
        }
    }
    return best;
}

static inline void schedule(rg_sim *s, int i)
{
    double tc = s->coll_t[i], tx = s->cross_t[i];
    rgq_set(s->q, i, tc <= tx ? tc : tx);
}

static void remember(rg_sim *s, int i, const best_event *best)
{
    if (best->partner >= 0) {
        s->coll_t[i] = s->t + best->tau;
        s->coll_partner[i] = best->partner;
        s->coll_count[i] = s->pt[best->partner].count;
    } else {
        s->coll_t[i] = INFINITY;
        s->coll_partner[i] = -1;
    }
}

static void predict_crossing(rg_sim *s, int i)
{
    int dir;
    s->cross_t[i] = s->t + crossing(s, &s->pt[i], &dir);
    s->cross_dir[i] = (signed char)dir;
}

/* Predict i's next event from scratch; i must be at the current time. */
static void predict(rg_sim *s, int i)
{
    static const int lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    particle *a = &s->pt[i];
    best_event best = {INFINITY, -1};
    scan_range(s, i, a->r, a->v, lo, hi, &best);
    remember(s, i, &best);
    predict_crossing(s, i);
    schedule(s, i);
}

/* After i crossed wall dir into its new cell: keep the remembered collision
 * when still valid and scan only the slab that came into range. */
static void predict_after_crossing(rg_sim *s, int i, int dir, int edge_row)
{
    int p = s->coll_partner[i];
    if (edge_row || (p >= 0 && s->pt[p].count != s->coll_count[i])) {
        predict(s, i);
        return;
    }
    int lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1}, k = dir >> 1;
    lo[k] = hi[k] = (dir & 1) ? 1 : -1;
    particle *a = &s->pt[i];
    best_event best = {p >= 0 ? s->coll_t[i] - s->t : (double)INFINITY, p};
    scan_range(s, i, a->r, a->v, lo, hi, &best);
    remember(s, i, &best);
    predict_crossing(s, i);
    schedule(s, i);
}

/* ------------------------------------------------------------------ */
/* events                                                              */

static void do_collision(rg_sim *s, int i, int j, rg_event *ev)
{
    particle *a = &s->pt[i], *b = &s->pt[j];
    double t = s->t, L = s->L;
    bring_up(a, t);
    bring_up(b, t);
    /* the image of j nearest to i: across y first (it carries the shift) */
    rg_vec3 rj = b->r, vj = b->v;
    int image = 0;
    double dy = rj.y - a->r.y;
    if (dy > 0.5 * L) image = -1;
    else if (dy < -0.5 * L) image = 1;
    if (image != 0) {
        double delta = s->vshear != 0.0 ? shear_offset(s, t) : 0.0;
        rj.y += image * L;
        rj.x += image * delta;
        vj.x += image * s->vshear;
    }
    double dx = rj.x - a->r.x;
    while (dx > 0.5 * L) dx -= L, rj.x -= L;
    while (dx < -0.5 * L) dx += L, rj.x += L;
    double dz = rj.z - a->r.z;
    if (dz > 0.5 * L) rj.z -= L;
    else if (dz < -0.5 * L) rj.z += L;

    rg_vec3 rij = rgv_sub(a->r, rj);
    rg_vec3 n = rgv_scale(rij, 1.0 / sqrt(rgv_norm2(rij)));
    rg_collision out;
    const rg_material *mat = &s->mat;
    if (s->p.tc > 0.0 &&
        (t - s->last_coll[i] < s->p.tc || t - s->last_coll[j] < s->p.tc))
        mat = &s->mat_tc; /* TC model: a quick repeat collision is elastic */
    s->last_coll[i] = s->last_coll[j] = t;
    rgc_collide(mat, n, &a->v, &vj, &s->spin[i], &s->spin[j], &out);
    vj.x -= image * s->vshear;
    b->v = vj;
    if (!isfinite(a->v.x + a->v.y + a->v.z + b->v.x + b->v.y + b->v.z +
                  s->spin[i].x + s->spin[i].y + s->spin[i].z + s->spin[j].x +
                  s->spin[j].y + s->spin[j].z) &&
        s->error[0] == '\0')
        snprintf(s->error, sizeof s->error,
                 "event %llu: collision of %d and %d gave a non-finite "
                 "velocity or spin",
                 (unsigned long long)s->nevent, i, j);
    a->count++;
    b->count++;
    s->ncoll++;
    if (ev) {
        ev->kind = RG_EV_COLLISION;
        ev->j = j;
        ev->image = image;
        ev->rij = rij;
        ev->impulse = out.impulse;
        ev->gn = out.gn;
        ev->dE = out.dE;
    }
    predict(s, i);
    predict(s, j);
}

static void do_crossing(rg_sim *s, int i)
{
    particle *a = &s->pt[i];
    int nc = s->nc, dir = s->cross_dir[i], idx[3];
    cell_coords(a, idx);
    int old_row = idx[1];
    int k = dir >> 1, up = dir & 1;
    bring_up(a, s->t);
    cell_remove(s, i);
    idx[k] += up ? 1 : -1;
    if (idx[k] == nc || idx[k] < 0) {
        double sign = idx[k] == nc ? 1.0 : -1.0;
        idx[k] = idx[k] == nc ? 0 : nc - 1;
        if (k == 0) a->r.x -= sign * s->L;
        if (k == 2) a->r.z -= sign * s->L;
        if (k == 1) {
            a->r.y -= sign * s->L;
            if (s->vshear != 0.0) {
                /* Lees-Edwards: re-enter shifted and slowed by the image's
                 * motion (physics.md) */
                a->r.x -= sign * shear_offset(s, s->t);
                a->v.x -= sign * s->vshear;
                while (a->r.x >= s->L) a->r.x -= s->L;
                while (a->r.x < 0.0) a->r.x += s->L;
                idx[0] = coord_cell(s, a->r.x);
            }
        }
    }
    /* a y crossing into or out of a row next to the sheared boundary
     * changes the neighbourhood by more than a slab */
    int edge_row = s->vshear != 0.0 && k == 1 &&
                   (old_row == 0 || old_row == nc - 1 || idx[1] == 0 ||
                    idx[1] == nc - 1);
    cell_insert(s, i, idx[0], idx[1], idx[2]);
    predict_after_crossing(s, i, dir, edge_row);
}

/* delta has reached (k+1) w: advance the windows and scan the image cell
 * that has just entered each top-row window. */
static void do_shift(rg_sim *s)
{
    int nc = s->nc;
    s->kshift++;
    if (s->kshift == nc) s->kshift = 0; /* delta wraps from L to 0 */
    s->t_ref = s->t;
    rgq_set(s->q, s->N, s->t + s->dt_shift);
    double delta = s->kshift * s->w, L = s->L;
    for (int cz = 0; cz < nc; cz++)
        for (int cx = 0; cx < nc; cx++) {
            int c = cell_of(cx, nc - 1, cz, nc);
            if (s->head[c] < 0) continue;
            int wx, x = wrap_cell(s, cx - 2 - s->kshift, &wx);
            for (int i = s->head[c]; i >= 0; i = s->next[i]) {
                const particle *a = &s->pt[i];
                rg_vec3 ri = pos_at(a, s->t);
                best_event best = {s->coll_t[i] - s->t, -2};
                for (int dz = -1; dz <= 1; dz++) {
                    int wz, z = wrap_cell(s, cz + dz, &wz);
                    int j = s->head[cell_of(x, 0, z, nc)];
                    if (j < 0) continue;
                    rg_vec3 rs = rgv_make(ri.x - delta - wx * L, ri.y - L,
                                          ri.z - wz * L);
                    scan_list(s, i, j, rs, a->v, s->vshear, &best);
                }
                if (best.partner >= 0) {
                    remember(s, i, &best);
                    schedule(s, i);
                }
            }
        }
}

static rg_status step(rg_sim *s, rg_event *ev);

rg_status rgs_step(rg_sim *s, rg_event *ev)
{
    if (s->error[0] != '\0') return RG_ERR_STATE;
    rg_status st = step(s, ev);
    if (st == RG_OK && s->error[0] != '\0') return RG_ERR_STATE;
#ifdef RG_CHECK_EVERY
    /* debug builds: the full checker every RG_CHECK_EVERY events */
    if (st == RG_OK && s->nevent % (RG_CHECK_EVERY) == 0) {
        char msg[256];
        if (rgs_check(s, msg, sizeof msg) != 0) {
            snprintf(s->error, sizeof s->error, "event %llu: %s",
                     (unsigned long long)s->nevent, msg);
            return RG_ERR_STATE;
        }
    }
#endif
    return st;
}

static rg_status step(rg_sim *s, rg_event *ev)
{
    int id = rgq_min(s->q);
    double t = rgq_min_time(s->q);
    if (!isfinite(t)) return RG_END;
    s->t = t;
    s->nevent++;
    if (ev) {
        ev->t = s->t_base + t;
        ev->i = id < s->N ? id : -1;
        ev->j = -1;
        ev->image = 0;
    }
    if (id == s->N) {
        do_shift(s);
        if (ev) ev->kind = RG_EV_SHIFT;
        return RG_OK;
    }
    int j = s->coll_partner[id];
    if (j < 0 || s->cross_t[id] < s->coll_t[id]) {
        do_crossing(s, id);
        if (ev) ev->kind = RG_EV_CELL;
    } else if (s->pt[j].count != s->coll_count[id]) {
        bring_up(&s->pt[id], t);
        predict(s, id);
        if (ev) ev->kind = RG_EV_STALE;
    } else {
        do_collision(s, id, j, ev);
    }
    return RG_OK;
}

/* ------------------------------------------------------------------ */
/* creation                                                            */

static rg_status alloc_sim(const rg_params *p, rg_sim **out, char *err,
                           size_t errlen)
{
    rg_status st = rgs_params_check(p, err, errlen);
    if (st != RG_OK) return st;
    rg_sim *s = calloc(1, sizeof *s);
    if (!s) goto nomem;
    s->p = *p;
    s->mat = (rg_material){p->e, p->beta, p->kappa, 1.0};
    s->mat_tc = (rg_material){1.0, -1.0, p->kappa, 1.0};
    s->N = p->N;
    s->L = rgs_box_side(p->N, p->phi);
    double wmin = p->cell > 0.0 ? p->cell : auto_cell_width(p->phi);
    s->nc = (int)floor(s->L / (wmin * (1.0 + 1e-12)));
    if (s->nc > CELL_MAX) s->nc = CELL_MAX;
    if (p->cell == 0.0 && s->nc < 3 && s->L >= 3.0) s->nc = 3; /* small box */
    if (s->nc < 3) {
        snprintf(err, errlen,
                 "box side L = %.4g d holds fewer than 3 cells of width "
                 "%.4g d: use a smaller cell width or a larger box",
                 s->L, wmin);
        free(s);
        return RG_ERR_PARAM;
    }
    s->ncell = s->nc * s->nc * s->nc;
    s->w = s->L / s->nc;
    s->inv_w = 1.0 / s->w;
    s->shear = p->shear;
    s->vshear = p->shear * s->L;
    size_t n = (size_t)s->N;
    /* one particle per 64-byte cache line */
    s->pt = aligned_alloc(64, n * sizeof *s->pt);
    if (s->pt) memset(s->pt, 0, n * sizeof *s->pt);
    s->spin = calloc(n, sizeof *s->spin);
    s->last_coll = malloc(n * sizeof *s->last_coll);
    s->coll_t = calloc(n, sizeof *s->coll_t);
    s->coll_partner = calloc(n, sizeof *s->coll_partner);
    s->coll_count = calloc(n, sizeof *s->coll_count);
    s->cross_t = calloc(n, sizeof *s->cross_t);
    s->cross_dir = calloc(n, sizeof *s->cross_dir);
    s->next = calloc(n, sizeof *s->next);
    s->prev = calloc(n, sizeof *s->prev);
    s->head = malloc((size_t)s->ncell * sizeof *s->head);
    s->wrap_idx = malloc((size_t)(3 * s->nc + 4) * sizeof *s->wrap_idx);
    s->wrap_img = malloc((size_t)(3 * s->nc + 4) * sizeof *s->wrap_img);
    s->q = rgq_create(s->N + 1);
    if (!s->pt || !s->spin || !s->last_coll || !s->coll_t || !s->coll_partner ||
        !s->coll_count || !s->cross_t || !s->cross_dir ||
        !s->next || !s->prev || !s->head || !s->wrap_idx || !s->wrap_img ||
        !s->q) {
        rgs_destroy(s);
        goto nomem;
    }
    for (int c = 0; c < s->ncell; c++) s->head[c] = -1;
    int nc = s->nc, nall = 0, nslab[6] = {0};
    for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                int off = (dz * nc + dy) * nc + dx, d[3] = {dx, dy, dz};
                s->off_all[nall++] = off;
                for (int k = 0; k < 3; k++)
                    if (d[k] != 0) {
                        int wall = 2 * k + (d[k] > 0);
                        s->off_slab[wall][nslab[wall]++] = off;
                    }
            }
    for (int cu = -nc - 2; cu < 2 * nc + 2; cu++) {
        int k = 0, c = cu;
        while (c < 0) c += nc, k--;
        while (c >= nc) c -= nc, k++;
        s->wrap_idx[cu + nc + 2] = c;
        s->wrap_img[cu + nc + 2] = (signed char)k;
    }
    s->dt_shift = s->vshear > 0.0 ? s->w / s->vshear : (double)INFINITY;
    *out = s;
    return RG_OK;
nomem:
    snprintf(err, errlen, "out of memory for N = %d", p->N);
    return RG_ERR_NOMEM;
}

/* Load public-coordinate arrays, build the cells, check the state, predict. */
static rg_status load_state(rg_sim *s, const rg_vec3 *r, const rg_vec3 *v,
                            const rg_vec3 *w, char *err, size_t errlen)
{
    double h = 0.5 * s->L;
    for (int i = 0; i < s->N; i++) {
        double x[9] = {r[i].x, r[i].y, r[i].z, v[i].x, v[i].y,
                       v[i].z, w[i].x, w[i].y, w[i].z};
        for (int k = 0; k < 9; k++)
            if (!isfinite(x[k])) {
                snprintf(err, errlen, "particle %d has a non-finite value", i);
                return RG_ERR_STATE;
            }
        for (int k = 0; k < 3; k++)
            if (x[k] < -h || x[k] >= h) {
                snprintf(err, errlen,
                         "particle %d lies outside the box [-%.6g, %.6g)", i, h,
                         h);
                return RG_ERR_STATE;
            }
        particle *a = &s->pt[i];
        a->r = rgv_make(r[i].x + h, r[i].y + h, r[i].z + h);
        /* r + h can round up to L */
        if (a->r.x >= s->L) a->r.x = 0.0;
        if (a->r.y >= s->L) a->r.y = 0.0;
        if (a->r.z >= s->L) a->r.z = 0.0;
        a->v = v[i];
        a->t = 0.0;
        a->count = 0;
        s->last_coll[i] = -HUGE_VAL;
        s->spin[i] = w[i];
        cell_insert(s, i, coord_cell(s, a->r.x), coord_cell(s, a->r.y),
                    coord_cell(s, a->r.z));
    }
    char msg[256];
    if (rgs_check(s, msg, sizeof msg) != 0) {
        snprintf(err, errlen, "inconsistent state: %s", msg);
        return RG_ERR_STATE;
    }
    for (int i = 0; i < s->N; i++) predict(s, i);
    if (s->vshear > 0.0) rgq_set(s->q, s->N, s->dt_shift);
    rgq_rebuild(s->q);
    return RG_OK;
}

rg_status rgs_create_state(const rg_params *p, const rg_vec3 *r,
                           const rg_vec3 *v, const rg_vec3 *w, rg_sim **out,
                           char *err, size_t errlen)
{
    rg_sim *s = NULL;
    rg_status st = alloc_sim(p, &s, err, errlen);
    if (st != RG_OK) return st;
    st = load_state(s, r, v, w, err, errlen);
    if (st != RG_OK) {
        rgs_destroy(s);
        return st;
    }
    *out = s;
    return RG_OK;
}

rg_status rgs_create(const rg_params *p, rg_sim **out, char *err,
                     size_t errlen)
{
    rg_status st = rgs_params_check(p, err, errlen);
    if (st != RG_OK) return st;
    double L = rgs_box_side(p->N, p->phi);
    size_t n = (size_t)p->N;
    rg_vec3 *r = malloc(n * sizeof *r), *v = malloc(n * sizeof *v),
            *w = malloc(n * sizeof *w);
    if (!r || !v || !w) {
        free(r);
        free(v);
        free(w);
        snprintf(err, errlen, "out of memory for N = %d", p->N);
        return RG_ERR_NOMEM;
    }
    rg_rng g;
    rgrng_seed(&g, p->seed);
    if (rgi_positions(p->N, L, &g, r, err, errlen) != 0) {
        st = RG_ERR_DENSITY;
    } else {
        rgi_velocities(p->N, p->T0, p->kappa, p->shear, r, &g, v, w);
        st = rgs_create_state(p, r, v, w, out, err, errlen);
    }
    free(r);
    free(v);
    free(w);
    return st;
}

void rgs_destroy(rg_sim *s)
{
    if (!s) return;
    free(s->pt);
    free(s->spin);
    free(s->last_coll);
    free(s->coll_t);
    free(s->coll_partner);
    free(s->coll_count);
    free(s->cross_t);
    free(s->cross_dir);
    free(s->head);
    free(s->wrap_idx);
    free(s->wrap_img);
    free(s->next);
    free(s->prev);
    rgq_destroy(s->q);
    free(s);
}

/* ------------------------------------------------------------------ */
/* whole-state operations                                              */

void rgs_state(const rg_sim *s, rg_vec3 *r, rg_vec3 *v, rg_vec3 *w)
{
    double h = 0.5 * s->L;
    for (int i = 0; i < s->N; i++) {
        const particle *a = &s->pt[i];
        if (r) {
            rg_vec3 p = pos_at(a, s->t);
            r[i] = rgv_make(p.x - h, p.y - h, p.z - h);
        }
        if (v) v[i] = a->v;
        if (w) w[i] = s->spin[i];
    }
}

void rgs_rebase(rg_sim *s)
{
    double t = s->t;
    for (int i = 0; i < s->N; i++) {
        bring_up(&s->pt[i], t);
        s->pt[i].t = 0.0;
        s->coll_t[i] -= t;
        s->cross_t[i] -= t;
        s->last_coll[i] -= t;
    }
    rgq_affine(s->q, -t, 1.0);
    s->t_ref -= t;
    s->t_base += t;
    s->t = 0.0;
}

rg_status rgs_rescale(rg_sim *s, double f)
{
    if (s->vshear != 0.0 || !(f > 0.0) || !isfinite(f)) return RG_ERR_PARAM;
    for (int i = 0; i < s->N; i++) {
        bring_up(&s->pt[i], s->t);
        s->pt[i].v = rgv_scale(s->pt[i].v, f);
        s->spin[i] = rgv_scale(s->spin[i], f);
    }
    for (int i = 0; i < s->N; i++) predict(s, i);
    rgq_rebuild(s->q);
    return RG_OK;
}

/* ------------------------------------------------------------------ */
/* the checker                                                         */

int rgs_check(const rg_sim *s, char *msg, size_t len)
{
    int nc = s->nc;
    double tol = 1e-9 * s->L + 1e-12;
    /* every particle listed once, in the cell that contains it */
    int listed = 0;
    for (int c = 0; c < s->ncell; c++)
        for (int i = s->head[c], prev = -1; i >= 0; prev = i, i = s->next[i]) {
            if (cell_index(s, &s->pt[i]) != c || s->prev[i] != prev) {
                snprintf(msg, len, "cell list of cell %d broken at particle %d",
                         c, i);
                return 1;
            }
            if (++listed > s->N) {
                snprintf(msg, len, "cell lists hold more than N particles");
                return 1;
            }
        }
    if (listed != s->N) {
        snprintf(msg, len, "cell lists hold %d of %d particles", listed, s->N);
        return 1;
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
            return 1;
        }
        if (a->t > s->t) {
            snprintf(msg, len, "particle %d is ahead of the clock", i);
            return 1;
        }
        for (int k = 0; k < 3; k++) {
            double lo = idx[k] * s->w;
            double hi = idx[k] == nc - 1 ? s->L : (idx[k] + 1) * s->w;
            if (x[k] < lo - tol || x[k] > hi + tol) {
                snprintf(msg, len,
                         "particle %d at %.17g (axis %d) is outside its cell "
                         "[%.17g, %.17g)",
                         i, x[k], k, lo, hi);
                return 1;
            }
        }
        if (rgq_time(s->q, i) < s->t) {
            snprintf(msg, len, "particle %d has an event in the past", i);
            return 1;
        }
    }
    /* no overlaps beyond round-off: every pair within the neighbour cells */
    for (int i = 0; i < s->N; i++) {
        const particle *a = &s->pt[i];
        rg_vec3 ri = pos_at(a, s->t);
        int idx[3];
        cell_coords(a, idx);
        int cx = idx[0], cy = idx[1], cz = idx[2];
        for (int dz = -1; dz <= 1; dz++) {
            int wz, z = wrap_cell(s, cz + dz, &wz);
            for (int dy = -1; dy <= 1; dy++) {
                int wy, y = wrap_cell(s, cy + dy, &wy);
                int x0 = cx - 1, x1 = cx + 1;
                double sx = 0.0;
                if (wy != 0 && s->vshear != 0.0) {
                    double delta = shear_offset(s, s->t);
                    x0 = wy > 0 ? cx - 2 - s->kshift : cx - 1 + s->kshift;
                    x1 = x0 + 3;
                    sx = wy * delta;
                }
                for (int xu = x0; xu <= x1; xu++) {
                    int wx, x = wrap_cell(s, xu, &wx);
                    rg_vec3 sr = rgv_make(sx + wx * s->L, wy * s->L, wz * s->L);
                    for (int j = s->head[cell_of(x, y, z, nc)]; j >= 0;
                         j = s->next[j]) {
                        if (j == i) continue;
                        rg_vec3 d =
                            rgv_sub(rgv_add(pos_at(&s->pt[j], s->t), sr), ri);
                        if (rgv_norm2(d) < 1.0 - 1e-8) {
                            snprintf(msg, len,
                                     "particles %d and %d overlap (distance "
                                     "%.12g)",
                                     i, j, sqrt(rgv_norm2(d)));
                            return 1;
                        }
                    }
                }
            }
        }
    }
    if (rgq_check(s->q, msg, len) != 0) return 1;
    if (s->vshear != 0.0) {
        double delta = shear_offset(s, s->t);
        if (!(delta >= s->kshift * s->w - tol &&
              delta <= (s->kshift + 1) * s->w + tol && delta >= -tol &&
              delta <= s->L + tol)) {
            snprintf(msg, len,
                     "shear offset %.17g outside [%d w, %d w] or [0, L)", delta,
                     s->kshift, s->kshift + 1);
            return 1;
        }
    }
    return 0;
}

/* ------------------------------------------------------------------ */
/* accessors                                                           */

const rg_params *rgs_params(const rg_sim *s) { return &s->p; }
const rg_material *rgs_material(const rg_sim *s) { return &s->mat; }
int rgs_N(const rg_sim *s) { return s->N; }
double rgs_L(const rg_sim *s) { return s->L; }
double rgs_time(const rg_sim *s) { return s->t_base + s->t; }
uint64_t rgs_collisions(const rg_sim *s) { return s->ncoll; }
uint64_t rgs_events(const rg_sim *s) { return s->nevent; }
int rgs_cells_per_side(const rg_sim *s) { return s->nc; }

const char *rgs_error(const rg_sim *s) { return s->error; }

double rgs_shear_offset(const rg_sim *s)
{
    return s->vshear != 0.0 ? shear_offset(s, s->t) : 0.0;
}

size_t rgs_bytes(const rg_sim *s)
{
    size_t n = (size_t)s->N;
    return sizeof *s +
           n * (sizeof *s->pt + sizeof *s->spin + sizeof *s->coll_t +
                sizeof *s->coll_partner + sizeof *s->coll_count +
                sizeof *s->cross_t + sizeof *s->cross_dir + 2 * sizeof(int)) +
           (size_t)s->ncell * sizeof *s->head + rgq_bytes(s->q);
}

/* ------------------------------------------------------------------ */
/* raw state, for checkpoints                                          */

/* The blob: a fixed header of scalars, then every per-particle and
 * per-cell array as it is in memory. Restoring it gives back the very same
 * future (cell-list order and event times included), so a resumed run is
 * bit-identical to one never interrupted. */
typedef struct {
    uint64_t magic;     /* RAW_MAGIC */
    uint64_t N, ncell;  /* sizes the arrays must have */
    double L, w;        /* the box and cells it was made for */
    double t, t_base, t_ref;
    int64_t kshift;
    uint64_t ncoll, nevent;
} raw_header;

#define RAW_MAGIC 0x3157415253475231ULL /* "1RGSRAW1" */

#define RAW_NARRAY 9
static size_t raw_arrays(const rg_sim *s, void *base[RAW_NARRAY],
                         size_t len[RAW_NARRAY])
{
    size_t n = (size_t)s->N;
    base[0] = s->pt, len[0] = n * sizeof *s->pt;
    base[1] = s->spin, len[1] = n * sizeof *s->spin;
    base[2] = s->coll_t, len[2] = n * sizeof *s->coll_t;
    base[3] = s->coll_partner, len[3] = n * sizeof *s->coll_partner;
    base[4] = s->coll_count, len[4] = n * sizeof *s->coll_count;
    base[5] = s->cross_t, len[5] = n * sizeof *s->cross_t;
    base[6] = s->cross_dir, len[6] = n * sizeof *s->cross_dir;
    base[7] = s->next, len[7] = n * sizeof *s->next;
    base[8] = s->last_coll, len[8] = n * sizeof *s->last_coll;
    return RAW_NARRAY;
}

size_t rgs_raw_size(const rg_sim *s)
{
    void *base[RAW_NARRAY];
    size_t len[RAW_NARRAY], total = sizeof(raw_header);
    size_t k = raw_arrays(s, base, len);
    for (size_t a = 0; a < k; a++) total += len[a];
    total += (size_t)s->N * sizeof *s->prev;
    total += (size_t)s->ncell * sizeof *s->head;
    total += (size_t)(s->N + 1) * sizeof(double); /* queue times */
    return total;
}

void rgs_raw_write(const rg_sim *s, void *buf)
{
    raw_header h = {RAW_MAGIC, (uint64_t)s->N, (uint64_t)s->ncell, s->L, s->w,
                    s->t, s->t_base, s->t_ref, s->kshift, s->ncoll, s->nevent};
    unsigned char *p = buf;
    memcpy(p, &h, sizeof h);
    p += sizeof h;
    void *base[RAW_NARRAY];
    size_t len[RAW_NARRAY], k = raw_arrays(s, base, len);
    for (size_t a = 0; a < k; a++) {
        memcpy(p, base[a], len[a]);
        p += len[a];
    }
    memcpy(p, s->prev, (size_t)s->N * sizeof *s->prev);
    p += (size_t)s->N * sizeof *s->prev;
    memcpy(p, s->head, (size_t)s->ncell * sizeof *s->head);
    p += (size_t)s->ncell * sizeof *s->head;
    for (int id = 0; id <= s->N; id++) {
        double t = rgq_time(s->q, id);
        memcpy(p, &t, sizeof t);
        p += sizeof t;
    }
}

rg_status rgs_raw_read(rg_sim *s, const void *buf, size_t len, char *err,
                       size_t errlen)
{
    raw_header h;
    if (len != rgs_raw_size(s)) {
        snprintf(err, errlen, "engine state has %zu bytes, expected %zu", len,
                 rgs_raw_size(s));
        return RG_ERR_STATE;
    }
    const unsigned char *p = buf;
    memcpy(&h, p, sizeof h);
    p += sizeof h;
    if (h.magic != RAW_MAGIC || h.N != (uint64_t)s->N ||
        h.ncell != (uint64_t)s->ncell || h.L != s->L || h.w != s->w) {
        snprintf(err, errlen, "engine state is for another system");
        return RG_ERR_STATE;
    }
    if (!(isfinite(h.t) && isfinite(h.t_base) && isfinite(h.t_ref)) ||
        h.kshift < 0 || h.kshift >= s->nc) {
        snprintf(err, errlen, "engine state has a corrupt clock");
        return RG_ERR_STATE;
    }
    void *base[RAW_NARRAY];
    size_t alen[RAW_NARRAY], k = raw_arrays(s, base, alen);
    for (size_t a = 0; a < k; a++) {
        memcpy(base[a], p, alen[a]);
        p += alen[a];
    }
    memcpy(s->prev, p, (size_t)s->N * sizeof *s->prev);
    p += (size_t)s->N * sizeof *s->prev;
    memcpy(s->head, p, (size_t)s->ncell * sizeof *s->head);
    p += (size_t)s->ncell * sizeof *s->head;
    s->t = h.t;
    s->t_base = h.t_base;
    s->t_ref = h.t_ref;
    s->kshift = (int)h.kshift;
    s->ncoll = h.ncoll;
    s->nevent = h.nevent;
    /* indices in range before anything follows a link */
    for (int i = 0; i < s->N; i++) {
        int idx[3];
        cell_coords(&s->pt[i], idx);
        int pa = s->coll_partner[i];
        if (idx[0] >= s->nc || idx[1] >= s->nc || idx[2] >= s->nc ||
            s->next[i] < -1 || s->next[i] >= s->N || s->prev[i] < -1 ||
            s->prev[i] >= s->N || pa < -1 || pa >= s->N || pa == i ||
            s->cross_dir[i] < -1 || s->cross_dir[i] > 5) {
            snprintf(err, errlen, "engine state has a corrupt particle %d", i);
            return RG_ERR_STATE;
        }
    }
    for (int c = 0; c < s->ncell; c++)
        if (s->head[c] < -1 || s->head[c] >= s->N) {
            snprintf(err, errlen, "engine state has a corrupt cell %d", c);
            return RG_ERR_STATE;
        }
    for (int id = 0; id <= s->N; id++) {
        double t;
        memcpy(&t, p, sizeof t);
        p += sizeof t;
        if (isnan(t)) {
            snprintf(err, errlen, "engine state has a corrupt event time");
            return RG_ERR_STATE;
        }
        rgq_set(s->q, id, t);
    }
    char msg[256];
    if (rgs_check(s, msg, sizeof msg) != 0) {
        snprintf(err, errlen, "engine state is inconsistent: %s", msg);
        return RG_ERR_STATE;
    }
    return RG_OK;
}
