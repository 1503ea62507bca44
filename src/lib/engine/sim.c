/*
 * sim.c - the event-driven engine's predictions, events and step loop (see
 * sim.h for the model and invariants). Its other parts: sim_impl.h (the
 * state, struct rg_sim), sim_kernels.h (pair tests and scans, inlined
 * here), boundary.h (free flight, wraps, crossings, the sliding rows),
 * sim_cells.c (neighbour cells and their tables), sim_nlist.c (neighbour
 * lists), sim_sort.c (re-sorting), sim_create.c (creation, whole-state
 * operations, accessors), sim_check.c (the checker), sim_raw.c (the raw
 * state of checkpoints), sim_params.c (parameters and species tables).
 *
 * Cells that move with the flow. The box is cut into nc^3 cubic cells of
 * width w >= d. Under shear every row of cells (fixed y index cy) slides
 * along x with the mean flow at its centre, u_cy = shear w (cy + 1/2 - nc/2)
 * (internal y runs over [0, L)), so streaming alone never makes a particle
 * cross a cell wall. Each particle is stored in the frame of its row: x is
 * xi = x_lab - off_cy(t) (mod L) and the x velocity is v_x - u_cy, so that
 * within a row everything is as in a box at rest. Adjacent rows slide past
 * each other by s(t) = shear w t (mod L) - the same for every pair of rows,
 * the Lees-Edwards boundary included (its image moves with + shear L, which
 * is exactly u_0 + shear L - u_top = shear w). Crossing a row boundary, in y,
 * the particle changes frame: xi -= s, v_x -= shear w going up (the reverse
 * going down), y wraps by L through the sheared boundary. No libm call, no
 * special boundary row.
 *
 * Cell windows: with s in [k w, (k+1) w), the row above a cell cx is seen as
 * the four cells cu = cx-2-k .. cx+1-k of its frame, shifted by s (plus L per
 * wrap); the row below as cu = cx-1+k .. cx+2+k shifted by -s. The relative
 * velocity across a row boundary is +-shear w. Each time s passes a multiple
 * of w (every 1/shear) a window event advances k and every particle scans
 * the one new cell of its upper window (windows are symmetric, so the lower
 * ones need no scan). Without shear the rows stand still and the neighbour
 * rows are the usual three cells.
 *
 * Events: each particle i has one scheduled event in the queue under id i,
 * the earlier of two remembered candidates: its first collision found so far
 * (partner ev[i].partner, valid while that partner's collision counter
 * still equals ev[i].pcount) and its next cell crossing. Under shear, queue
 * id N is the window event. A full prediction scans all neighbour cells;
 * after a crossing whose remembered collision is still valid, only the cells
 * that have just come into range are scanned: every other neighbour was
 * scanned before and was no earlier than the remembered partner, or has
 * since changed course and then scanned i itself.
 */
#include "sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "boundary.h"
#include "equeue.h"
#include "sim_impl.h"
#include "rng.h"
#include "sim_kernels.h"
#include "bump.h"
#include "wall.h"

/* ------------------------------------------------------------------ */
/* prediction                                                          */

static inline void schedule(rg_sim *s, int i)
{
    double tc = s->ev[i].coll_t, tx = s->ev[i].cross_t;
    rgq_set(s->q, i, tc <= tx ? tc : tx);
}

/* Always inlined: a call here is one per crossing. */
static inline __attribute__((always_inline)) void
remember(rg_sim *s, int i, const best_event *best)
{
    if (best->partner >= 0) {
        s->ev[i].coll_t = s->t + best->tau;
        s->ev[i].partner = best->partner;
        s->ev[i].pcount = s->pt[best->partner].count;
    } else if (best->partner < -1) { /* a wall */
        s->ev[i].coll_t = s->t + best->tau;
        s->ev[i].partner = best->partner;
        s->ev[i].pcount = 0;
    } else {
        s->ev[i].coll_t = INFINITY;
        s->ev[i].partner = -1;
    }
}

/* keep i's next crossing, tau from now through wall dir */
static inline void keep_crossing(rg_sim *s, int i, double tau, int dir)
{
    s->ev[i].cross_t = s->t + tau;
    s->ev[i].cross_dir = (signed char)dir;
}

static void predict_crossing(rg_sim *s, int i)
{
    int dir;
    double tau = crossing(s, &s->pt[i], &dir);
    keep_crossing(s, i, tau, dir);
}

/* The floor's height above its rest position at time ta since the start:
 * A sin(w ta) for a sine floor, else 0. */
static inline double floor_y(const rg_sim *s, double ta)
{
    return s->vib_kind == 0 && s->vib_A > 0.0 ? s->vib_A * sin(s->vib_w * ta)
                                              : 0.0;
}

/* The first contact of a sphere of radius a at height h, moving up at u
 * (lab), with the sine floor, no later than tmax: the gap D(tau) = h + u
 * tau - g tau^2 / 2 - a - A sin(w (ta + tau)) has |D''| <= M = g + A w^2, so
 * D stays above D + D' s - M s^2 / 2, whose first root (rgb_floor_time)
 * is a step that cannot pass the contact; the steps close on it
 * quadratically, and a sphere that only grazes the floor is stepped past
 * its nearest approach. inf when none comes before tmax. */
static double vib_floor_time(const rg_sim *s, double h, double a, double u,
                             double tmax)
{
    double g = s->grav, A = s->vib_A, w = s->vib_w, M = g + A * w * w;
    double ta0 = s->t_base + s->t, tau = 0.0;
    for (int it = 0; it < 1000000; it++) {
        double ph = w * (ta0 + tau);
        double D = h + tau * (u - 0.5 * g * tau) - a - A * sin(ph);
        double dD = u - g * tau - A * w * cos(ph);
        if (D <= 1e-12 && dD < 0.0) return tau; /* touching, approaching */
        double step = rgb_floor_time(D, dD, M);
        if (!(step > 1e-15)) step = 1e-15; /* receding from a touch */
        tau += step;
        if (tau > tmax) return (double)INFINITY;
    }
    return tau;
}

/* i's first contact with a bump (i at the current time) within tmax, when
 * it comes before best's: relative to the bumps, which move along x with
 * their wall, the flight is straight, or a parabola under gravity.
 * Searched up to i's next cell crossing (tmax), and again from each
 * crossing to the next (predict_after_crossing_as) and from a new falling
 * frame's crossing (rgsi_recross), so that every part of a flight is
 * searched while it is i's coming part. */
static __attribute__((noinline)) void bump_best(const rg_sim *s, int i,
                                                double tmax, best_event *best)
{
    const particle *a = &s->pt[i];
    double T = tmax < best->tau ? tmax : best->tau, g = s->grav;
    double sig = s->bump.r + slot_radius(s, i);
    /* the height and lab v_y (sim_impl.h: the falling frame), the lowest
     * and highest heights by T (at its ends, or the parabola's top) */
    double h = rgb_wall_height(a->r.y - floor_at(s, s->t), s->L[1], s->wlo);
    double uy = a->v.y - g * s->t;
    double h1 = h + T * (uy - 0.5 * g * T);
    double hlo = h < h1 ? h : h1, hhi = h < h1 ? h1 : h;
    if (uy > 0.0 && uy < g * T) hhi = h + 0.5 * uy * uy / g;
    for (int k = 0; k < 2; k++) {
        if (k == 0 ? !(hlo < sig) : !(hhi > s->LY - sig))
            continue; /* out of the bumps' reach */
        rg_vec3 r = rgv_make(a->r.x, k == 0 ? h : h - s->LY, a->r.z);
        rg_vec3 u = rgv_make(a->v.x - s->wall_u[k], uy, a->v.z);
        int b = 0;
        double tau = rgbm_first(&s->bump, bump_shift(s, k, s->t), r, u, g,
                                sig, T, &b);
        if (tau < best->tau) {
            best->tau = T = tau;
            best->partner = WALL_BUMPS - (2 * b + k);
        }
    }
}

static double nl_exit_time(const rg_sim *s, int i);

/* i's next wall collision (i at the current time) as the first candidate
 * of its prediction: the floor's or the ceiling's time from its height and
 * lab v_y (sim_impl.h: the falling frame). */
static __attribute__((noinline)) void wall_best(const rg_sim *s, int i,
                                                 best_event *best)
{
    const particle *a = &s->pt[i];
    double t = s->t, g = s->grav, rad = slot_radius(s, i);
    double h = rgb_wall_height(a->r.y - floor_at(s, t), s->L[1], s->wlo);
    double u = a->v.y - g * t;
    double tc = rgb_ceiling_time(s->LY - rad - h, u, g);
    double tf = s->vib_kind == 0 && s->vib_A > 0.0
                    ? vib_floor_time(s, h, rad, u, tc)
                    : rgb_floor_time(h - rad, u, g);
    best->tau = tf <= tc ? tf : tc;
    best->partner = tf <= tc ? WALL_FLOOR : WALL_CEIL;
    /* the bumps up to the next crossing, or on lists up to leaving the
     * shell, where the prediction starts again */
    if (s->walls == RG_WALLS_BUMPY) {
        int dir;
        bump_best(s, i, s->nl ? nl_exit_time(s, i) : crossing(s, a, &dir),
                  best);
    }
}

/* Predict i's next event from scratch; i must be at the current time.
 * One copy for one species, one for mixtures (mixed a constant in each). */
static inline __attribute__((always_inline)) void
predict_as(rg_sim *s, int i, int mixed)
{
    particle *a = &s->pt[i];
    best_event best = {INFINITY, -1};
    if (s->walls) wall_best(s, i, &best);
    scan_spec(s, i, a->r, a->v, &NB_ALL, mixed, &best);
    remember(s, i, &best);
    predict_crossing(s, i);
    schedule(s, i);
}

static void predict_mono(rg_sim *s, int i) { predict_as(s, i, 0); }
static __attribute__((noinline)) void predict_mix(rg_sim *s, int i)
{
    predict_as(s, i, 1);
}

static void nl_predict(rg_sim *s, int i);

static inline void predict(rg_sim *s, int i)
{
    if (s->nl)
        nl_predict(s, i);
    else if (s->mixed)
        predict_mix(s, i);
    else
        predict_mono(s, i);
}

void rgsi_predict(rg_sim *s, int i) { predict(s, i); }

void rgsi_recross(rg_sim *s, int i)
{
    if (s->nl)
        s->ev[i].cross_t = s->t + nl_exit_time(s, i);
    else
        predict_crossing(s, i);
    if (s->walls == RG_WALLS_BUMPY && s->grav > 0.0) {
        /* a new falling frame's crossing may come later than the one the
         * bumps were searched to: search up to it, keeping a remembered
         * event as it is (valid or not) unless a bump comes first */
        best_event best = {s->ev[i].coll_t - s->t, s->ev[i].partner};
        double tau0 = best.tau;
        bump_best(s, i, s->ev[i].cross_t - s->t, &best);
        if (best.tau < tau0) remember(s, i, &best);
    }
    schedule(s, i);
}

/* After i crossed wall dir into its new cell: keep the remembered collision
 * when still valid and scan only the cells that came into range: the slab
 * NB_SLAB[dir] and, after a y crossing under shear, the cells extra[] that
 * the new window adds in the row left behind. */
static inline __attribute__((always_inline)) void
predict_after_crossing_as(rg_sim *s, int i, int dir, const nb_spec *extra,
                          int nextra, int mixed)
{
    int p = s->ev[i].partner;
    if (p >= 0 && s->pt[p].count != s->ev[i].pcount) {
        if (mixed)
            predict_mix(s, i);
        else
            predict_mono(s, i);
        return;
    }
    particle *a = &s->pt[i];
    /* p < -1: a wall, valid until i's next event */
    best_event best = {p != -1 ? s->ev[i].coll_t - s->t : (double)INFINITY, p};
    int idx[3];
    cell_coords(a, idx);
    xing cx;
    if (s->vrow == 0.0 && cell_interior(s, idx)) {
        /* the slab's offsets from the table, indexed by dir: no jump on
         * it (six targets at random, mispredicted 5 times in 6) */
        if (s->simd)
            scan_table(s, i, a->r, a->v, idx, s->off_slab[dir], 9, 1, mixed,
                       &best, &cx);
        else
            scan_table(s, i, a->r, a->v, idx, s->off_slab[dir], 9, 0, mixed,
                       &best, &cx);
    } else {
        /* sheared, or at the box's faces: from the tables of the cell's x
         * and the window position */
        if (s->simd)
            scan_xtab(s, i, a->r, a->v, idx, 1 + dir, 1, mixed, &best, &cx);
        else
            scan_xtab(s, i, a->r, a->v, idx, 1 + dir, 0, mixed, &best, &cx);
    }
    if (nextra > 0) {
        if (s->simd)
            scan_extra(s, i, a->r, a->v, extra, nextra, 1, mixed, &best);
        else
            scan_extra(s, i, a->r, a->v, extra, nextra, 0, mixed, &best);
    }
    /* bumps: the new part of the flight, up to the next crossing */
    if (s->walls == RG_WALLS_BUMPY) bump_best(s, i, cx.tau, &best);
    remember(s, i, &best);
    keep_crossing(s, i, cx.tau, cx.dir); /* worked out by the scan */
    schedule(s, i);
}

static void predict_after_crossing_mono(rg_sim *s, int i, int dir,
                                        const nb_spec *extra, int nextra)
{
    predict_after_crossing_as(s, i, dir, extra, nextra, 0);
}

static __attribute__((noinline)) void
predict_after_crossing_mix(rg_sim *s, int i, int dir, const nb_spec *extra,
                           int nextra)
{
    predict_after_crossing_as(s, i, dir, extra, nextra, 1);
}

static inline void predict_after_crossing(rg_sim *s, int i, int dir,
                                          const nb_spec *extra, int nextra)
{
    if (s->mixed)
        predict_after_crossing_mix(s, i, dir, extra, nextra);
    else
        predict_after_crossing_mono(s, i, dir, extra, nextra);
}

/* ------------------------------------------------------------------ */
/* prediction from the neighbour lists                                 */

/* Time until i (at the current time) leaves its shell: nl_exit2 from its
 * centre (rgb_exit_time). */
static double nl_exit_time(const rg_sim *s, int i)
{
    const particle *a = &s->pt[i];
    rg_vec3 dr = rgv_sub(pos_at(a, s->t), s->nl_ctr[i]);
    return rgb_exit_time(dr, a->v, s->nl_exit2);
}

/* Predict i's next event from its list: its first collision, a wall's
 * contact (walls a constant in each copy), or leaving its shell. */
static inline __attribute__((always_inline)) void
nl_predict_as(rg_sim *s, int i, int mixed, int walls)
{
    particle *a = &s->pt[i];
    best_event best = {INFINITY, -1};
    if (walls) wall_best(s, i, &best);
    nl_scan_as(s, i, a->r, a->v, mixed, &best);
    remember(s, i, &best);
    s->ev[i].cross_t = s->t + nl_exit_time(s, i);
    s->ev[i].cross_dir = -1;
    schedule(s, i);
}

static void nl_predict_mono(rg_sim *s, int i) { nl_predict_as(s, i, 0, 0); }
static __attribute__((noinline)) void nl_predict_mix(rg_sim *s, int i)
{
    nl_predict_as(s, i, 1, s->walls);
}
static __attribute__((noinline)) void nl_predict_walls(rg_sim *s, int i)
{
    nl_predict_as(s, i, 0, 1);
}

static void nl_predict(rg_sim *s, int i)
{
    if (s->mixed)
        nl_predict_mix(s, i);
    else if (s->walls)
        nl_predict_walls(s, i);
    else
        nl_predict_mono(s, i);
}

/* i has left its shell: a new shell at its position (brought into the
 * box), out of its old neighbours' lists, into those of the new ones. */
static void nl_rebuild(rg_sim *s, int i)
{
    particle *a = &s->pt[i];
    bring_up(a, s->t);
    size_t cap = (size_t)s->nl_cap;
    uint32_t *li = s->nl_list + (size_t)i * cap;
    /* every neighbour's list length and row requested before the first
     * search */
    for (int k = 0; k < s->nl_n[i]; k++) {
        int j = (int)(li[k] & NL_ID);
        __builtin_prefetch(&s->nl_n[j]);
        __builtin_prefetch(s->nl_list + (size_t)j * cap);
    }
    for (int k = 0; k < s->nl_n[i]; k++) {
        int j = (int)(li[k] & NL_ID);
        uint32_t *lj = s->nl_list + (size_t)j * cap;
        int nj = s->nl_n[j];
        for (int h = 0; h < nj; h++)
            if ((lj[h] & NL_ID) == (uint32_t)i) {
                lj[h] = lj[nj - 1]; /* the last takes its place */
                s->nl_n[j] = nj - 1;
                break;
            }
    }
    s->nl_n[i] = 0;
    a->r.x = rgb_wrap1(a->r.x, s->L[0]);
    a->r.y = rgb_wrap1(a->r.y, s->L[1]);
    a->r.z = rgb_wrap1(a->r.z, s->L[2]);
    s->nl_ctr[i] = a->r;
    cell_remove(s, i);
    cell_insert(s, i, coord_cell(s, 0, a->r.x), coord_cell(s, 1, a->r.y),
                coord_cell(s, 2, a->r.z));
    int m = rgsi_nl_gather(s, i, 0);
    if (m < 0 || rgsi_nl_link(s, i, m) != 0) {
        if (s->error[0] == '\0')
            snprintf(s->error, sizeof s->error,
                     "event %llu: out of memory for the neighbour lists",
                     (unsigned long long)s->nevent);
        return;
    }
    nl_predict(s, i);
}

/* ------------------------------------------------------------------ */
/* events                                                              */

/* What a list prediction of i reads beyond its particle record: its
 * list's length, shell centre and row (a row is nl_cap entries, up to
 * three cache lines). */
static inline __attribute__((always_inline)) void nl_prefetch(const rg_sim *s,
                                                              int i)
{
    const uint32_t *li = s->nl_list + (size_t)i * (size_t)s->nl_cap;
    __builtin_prefetch(&s->nl_n[i]);
    __builtin_prefetch(&s->nl_ctr[i]);
    __builtin_prefetch(li);
    __builtin_prefetch(li + s->nl_cap / 2);
    __builtin_prefetch(li + s->nl_cap - 1);
}

/* What a contact did, into its event. */
static inline void event_contact(rg_event *ev, const rg_collision *out)
{
    ev->impulse = out->impulse;
    ev->gn = out->gn;
    ev->dE = out->dE;
    ev->dE_n = out->dE_n;
    ev->dE_t = out->dE_t;
    ev->slid = out->slid;
}

static void do_collision(rg_sim *s, int i, int j, rg_event *ev)
{
    /* with lists: what j's prediction will read, fetched ahead (i's came
     * with the hint of the last event; docs/bench.md) */
    if (s->nl) nl_prefetch(s, j);
    /* j's new time is set after i's prediction, which walks the bucket
     * list holding j: its queue record, the list's head and the head's
     * record fetched in stages, each when the one before is at hand (with
     * lists the record came an event ago, from step, so a stage earlier;
     * docs/bench.md) */
    rgq_prefetch(s->q, j);
    if (s->nl) rgq_prefetch_place(s->q, j);
    particle *a = &s->pt[i], *b = &s->pt[j];
    double t = s->t, Lx = s->L[0], Ly = s->L[1], Lz = s->L[2];
    bring_up(a, t);
    bring_up(b, t);
    int ia[3], ib[3];
    cell_coords(a, ia);
    cell_coords(b, ib);
    /* the rows of a pair in contact are at most one apart */
    int drow = ib[1] - ia[1];
    if (drow > 1) drow -= s->nc[1];
    if (drow < -1) drow += s->nc[1];
    rg_vec3 rj = b->r, vj = b->v;
    double dy = rj.y - a->r.y;
    int image = 0; /* y image of j across the box boundary */
    if (dy > 0.5 * Ly) image = -1;
    else if (dy < -0.5 * Ly) image = 1;
    rj.y += image * Ly;
    if (s->vrow != 0.0 && drow != 0) {
        rj.x += drow * slide(s, t); /* into i's frame */
        vj.x += drow * s->vrow;
    }
    double dx = rj.x - a->r.x;
    while (dx > 0.5 * Lx) dx -= Lx, rj.x -= Lx;
    while (dx < -0.5 * Lx) dx += Lx, rj.x += Lx;
    double dz = rj.z - a->r.z;
    if (dz > 0.5 * Lz) rj.z -= Lz;
    else if (dz < -0.5 * Lz) rj.z += Lz;

    rg_vec3 rij = rgv_sub(a->r, rj);
    rg_vec3 n = rgv_scale(rij, 1.0 / sqrt(rgv_norm2(rij)));
    rg_collision out;
    double Ei = 0.0; /* walled boxes: i's energy before, for dE_i */
    rg_body bi_w = {1.0, 1.0, 0.0};
    if (s->walls) {
        bi_w = slot_body(s, i);
        Ei = rgwl_energy(&bi_w, a->v, s->spin[i]);
    }
    /* TC model: a quick repeat collision is elastic and smooth */
    int tc = s->p.tc > 0.0 &&
             (t - s->last_coll[i] < s->p.tc || t - s->last_coll[j] < s->p.tc);
    s->last_coll[i] = s->last_coll[j] = t;
    if (s->mixed) { /* the general rule, with the pair's own law */
        int si = s->spc[i], sj = s->spc[j];
        const rg_body *bi = s->poly ? &s->pbody[i] : &s->body[si],
                      *bj = s->poly ? &s->pbody[j] : &s->body[sj];
        rgc_collide_pair(tc ? &s->tc_law : &s->mix.pair[si][sj], bi, bj, n,
                         &a->v, &vj, &s->spin[i], &s->spin[j], &out);
    } else {
        const rg_law *law = &s->law[tc];
        law->collide(law, n, &a->v, &vj, &s->spin[i], &s->spin[j], &out);
    }
    if (s->vrow != 0.0) vj.x -= drow * s->vrow;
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
    s->nslide += (uint64_t)out.slid;
    if (ev) {
        ev->kind = RG_EV_COLLISION;
        ev->j = s->orig[j];
        ev->image = image;
        ev->rij = rij;
        event_contact(ev, &out);
        ev->y = ev->dE_i = 0.0;
        if (s->walls) {
            double gt = s->grav * t, ay = a->r.y - floor_at(s, t);
            ev->y = rgb_wall_height(ay, Ly, s->wlo) + s->ypub;
            /* the change of i's energy in the lab frame, whose velocities
             * are the falling frame's less g t in y: that frame's change
             * less g t J_y */
            ev->dE_i =
                rgwl_energy(&bi_w, a->v, s->spin[i]) - Ei - gt * out.impulse.y;
            if (s->gside > 0.0) /* the same along x or z */
                ev->dE_i -= s->gside * t * *vec_at(&out.impulse, s->gax);
        }
    }
    if (s->nl) { /* and j's list's particles, while i's prediction runs */
        const uint32_t *lj = s->nl_list + (size_t)j * (size_t)s->nl_cap;
        for (int h = 0; h < s->nl_n[j]; h++)
            __builtin_prefetch(&s->pt[lj[h] & NL_ID]);
    }
    predict(s, i);
    if (s->nl)
        rgq_prefetch_link(s->q, j);
    else
        rgq_prefetch_place(s->q, j);
    predict(s, j);
}

/* the height of a bounce below which a sphere's contact with the floor
 * under gravity is elastic in the normal direction (do_wall), in d */
#define WALL_REST_HEIGHT 1e-6

/* i meets wall k (0 the floor, 1 the ceiling; 2 + 2 b + w: bump b of wall
 * w): the law in the lab frame, where the wall and its bumps move along x
 * at wall_u[k]; a bump is met as the flat wall is, along the line of the
 * centres; a quick repeat under the TC model is elastic and smooth, as
 * between spheres. */
static __attribute__((noinline)) void do_wall(rg_sim *s, int i, int k,
                                               rg_event *ev)
{
    particle *a = &s->pt[i];
    double t = s->t, gt = s->grav * t;
    bring_up(a, t);
    rg_vec3 v = a->v;
    v.y -= gt; /* the lab's */
    double gst = s->gside * t; /* gravity along x or z: the same there */
    if (s->gside > 0.0) *vec_at(&v, s->gax) -= gst;
    rg_vec3 n = rgv_make(0.0, k == 0 ? 1.0 : -1.0, 0.0);
    double h = 0.0; /* a bump's contact: i's height above the floor */
    int bump = k >= 2;
    if (bump) { /* bump (k - 2) / 2 of wall k % 2: along the centres */
        int kb = (k - 2) >> 1;
        k &= 1;
        h = rgb_wall_height(a->r.y - floor_at(s, t), s->L[1], s->wlo);
        rg_vec3 r = rgv_make(a->r.x, k == 0 ? h : h - s->LY, a->r.z);
        n = rgbm_offset(&s->bump, kb, bump_shift(s, k, t), r);
        n = rgv_scale(n, 1.0 / sqrt(rgv_norm2(n)));
    }
    /* the floor's own velocity: a sine floor's, or the sawtooth's strike */
    double vy = 0.0;
    if (k == 0 && s->vib_A > 0.0)
        vy = s->vib_kind == 0
                 ? s->vib_A * s->vib_w * cos(s->vib_w * (s->t_base + t))
                 : s->vib_A * s->vib_w;
    rg_vec3 V = rgv_make(s->wall_u[k], vy, 0.0);
    rg_body b = slot_body(s, i);
    rg_collision out;
    int tc = s->p.tc > 0.0 && t - s->last_coll[i] < s->p.tc;
    s->last_coll[i] = t;
    if (s->walls == RG_WALLS_THERMAL && !tc) {
        rgwl_thermal(s->wall_T[k], &b, n, V, &s->wrng, &v, &s->spin[i], &out);
    } else {
        const rg_contact elastic = {1.0, -1.0, HUGE_VAL};
        /* Under gravity a sphere that meets the floor slower than it would
         * need to rise WALL_REST_HEIGHT bounces back elastically (in the
         * normal direction): with any e < 1 the bounces of a sphere
         * coming to rest on the floor would grow without bound in number
         * within a finite time. */
        rg_contact law = s->mixed ? s->wall_law_sp[s->spc[i]] : s->wall_law;
        double gn = rgv_dot(n, rgv_sub(v, V));
        if (s->wall_visco > 0.0) law.e = rgl_visco_e(s->wall_visco, gn);
        int slow = k == 0 && s->grav > 0.0 &&
                   gn * gn < 2.0 * s->grav * WALL_REST_HEIGHT;
        if (slow) law.e = 1.0;
        /* On a bumpy floor friction would still drain such a sphere in a
         * hollow between bumps, touching several, until it came to rest
         * there in a finite time: its slow contacts with the floor's bumps
         * are elastic and smooth. */
        if (bump && slow) tc = 1;
        rgwl_flat(tc ? &elastic : &law, &b, n, V, &v, &s->spin[i], &out);
    }
    v.y += gt;
    if (s->gside > 0.0) {
        *vec_at(&v, s->gax) += gst;
        s->gjt += *vec_at(&out.impulse, s->gax) * t;
    }
    a->v = v;
    a->count++;
    s->nwall++;
    if (ev) {
        ev->kind = RG_EV_WALL;
        ev->image = k;
        event_contact(ev, &out);
        ev->y = s->ypub + (k == 0 ? floor_y(s, s->t_base + t) : s->LY);
        if (bump)
            ev->y = s->ypub + h - 0.5 * b.d * n.y; /* a bump's contact */
        ev->rij = rgv_scale(n, b.d * 0.5);
    }
    predict(s, i);
    /* under gravity every sphere comes back to the floor: there, a new
     * falling frame before its velocities run far from the lab's (which
     * would add crossings) */
    if (s->gfall * t > s->fall_vmax) rgs_rebase(s);
}

static void do_crossing(rg_sim *s, int i)
{
    particle *a = &s->pt[i];
    int dir = s->ev[i].cross_dir, idx[3];
    cell_coords(a, idx);
    int k = dir >> 1, up = dir & 1, cx_old = idx[0];
    bring_up(a, s->t);
    cell_remove(s, i);
    idx[k] += 2 * up - 1; /* up is a coin toss: no branch on it */
    const double signs[2] = {-1.0, 1.0};
    double sign = signs[up];
    int nck = s->nc[k];
    int wrapped = idx[k] == nck || idx[k] < 0;
    if (wrapped) idx[k] = up ? 0 : nck - 1;
    if (k == 0 && wrapped) a->r.x -= sign * s->L[0];
    if (k == 2 && wrapped) a->r.z -= sign * s->L[2];
    if (k == 1 && wrapped) a->r.y -= sign * s->L[1];
    nb_spec extra[4];
    int nextra = 0;
    if (s->vrow != 0.0 && k == 1) {
        /* into the frame of the new row: slide back by s, slow by shear w
         * going up (the reverse going down) */
        int mw = rgb_row_change(&a->r.x, &a->v.x, sign, slide(s, s->t),
                                s->vrow, s->L[0]);
        int nc = s->nc[0];
        idx[0] = coord_cell(s, 0, a->r.x);
        int cu = idx[0] + mw * nc; /* the new cell in the old numbering */
        /* The row left behind is now seen through a window of four cells,
         * lo .. lo+3 in the old numbering; those outside the old own row's
         * cx_old-1 .. cx_old+1 are new (one, or two after round-off). */
        int ks = kslide(s);
        int lo = up ? cu - 1 + ks : cu - 2 - ks;
        for (int xc = lo; xc <= lo + 3; xc++) {
            if (xc >= cx_old - 1 && xc <= cx_old + 1) continue;
            extra[nextra] = NB_ALL;
            extra[nextra].lo[1] = extra[nextra].hi[1] = up ? -1 : 1;
            extra[nextra].xcell = xc - mw * nc; /* relative to the new cell */
            nextra++;
        }
    }
    cell_insert(s, i, idx[0], idx[1], idx[2]);
    predict_after_crossing(s, i, dir, extra, nextra);
}

/* S has reached (kwin+1) w: advance the windows and let every particle scan
 * the cell that has just entered the window of the row above it. */
static void do_shift(rg_sim *s)
{
    int nx = s->nc[0]; /* as many as rows: LX = LY under shear */
    s->kwin++;
    if (s->kwin == 2 * nx) s->kwin = 0; /* S wraps from 2L to 0 */
    rgsi_xtab_build(s);
    s->t_ref = s->t;
    rgq_set(s->q, s->N, s->t + s->dt_shift);
    /* the loops of rgsi_neighbour_cells for the one new cell, cx - 2 - k
     * of the row above, at z offsets -1 .. 1 (the same arithmetic, so the same
     * bits), in cell order; in each row the non-empty cells are gathered
     * first, without a branch on emptiness */
    int k = kslide(s);
    double sl = slide(s, s->t), svx = 1 * s->vrow;
    for (int cz = 0; cz < s->nc[2]; cz++)
        for (int cy = 0; cy < s->nc[1]; cy++) {
            const int *row = s->head + cell_of(0, cy, cz, s->nc);
            int full[CELL_MAX], nfull = 0;
            for (int cx = 0; cx < nx; cx++) {
                full[nfull] = cx;
                nfull += row[cx] >= 0;
            }
            if (nfull == 0) continue;
            int wy, y = wrap_cell(s, 1, cy + 1, &wy);
            double sy = wy * s->L[1];
            for (int h = 0; h < nfull; h++) {
                int cx = full[h], wx, x = wrap_cell(s, 0, cx - 2 - k, &wx);
                nb_cell nb[3];
                for (int dz = -1; dz <= 1; dz++) {
                    int wz, z = wrap_cell(s, 2, cz + dz, &wz);
                    nb[dz + 1].cell = cell_of(x, y, z, s->nc);
                    nb[dz + 1].sr = rgv_make(1 * sl + wx * s->L[0], sy,
                                             wz * s->L[2]);
                    nb[dz + 1].svx = svx;
                }
                for (int i = row[cx]; i >= 0; i = s->next[i]) {
                    const particle *a = &s->pt[i];
                    best_event best = {s->ev[i].coll_t - s->t, -2};
                    scan_cells(s, i, pos_at(a, s->t), a->v, nb, 3, &best);
                    if (best.partner >= 0) {
                        remember(s, i, &best);
                        schedule(s, i);
                    }
                }
            }
        }
}

/* ---- white-noise driving ---- */

/* The mass and the moment of inertia of the sphere in slot i */
static inline void kick_body(const rg_sim *s, int i, double *m, double *I)
{
    rg_body b = slot_body(s, i);
    *m = b.m;
    *I = 0.25 * b.kappa * b.m * b.d * b.d;
}

/* The kick event (queue id N, every drive_dt): every sphere's velocity
 * gets an independent Gaussian kick of variance chi^2 drive_dt per
 * component whatever its mass, less the kicks' mass-weighted mean, sum m
 * dv / sum m (the total momentum stays), and with drive_spin its spin one
 * of variance chi^2 drive_dt / I; then every event is predicted again. */
static __attribute__((noinline)) void do_kick(rg_sim *s)
{
    int N = s->N;
    double var = s->drive * s->drive_dt, sd = sqrt(var), m, I, M = 0.0;
    rg_vec3 mean = rgv_make(0.0, 0.0, 0.0);
    for (int i = 0; i < N; i++) {
        bring_up(&s->pt[i], s->t);
        /* the draws kept in the spins' slots until the mean is known */
        double x = rgrng_normal(&s->wrng), y = rgrng_normal(&s->wrng),
               z = rgrng_normal(&s->wrng);
        s->kick[i] = rgv_make(sd * x, sd * y, sd * z);
        kick_body(s, i, &m, &I);
        mean = rgv_add(mean, rgv_scale(s->kick[i], m));
        M += m;
    }
    mean = rgv_scale(mean, 1.0 / M);
    double e0 = 0.0, e1 = 0.0;
    for (int i = 0; i < N; i++) {
        particle *a = &s->pt[i];
        kick_body(s, i, &m, &I);
        e0 += m * rgv_norm2(a->v);
        a->v = rgv_add(a->v, rgv_sub(s->kick[i], mean));
        e1 += m * rgv_norm2(a->v);
        if (s->drive_spin) {
            double x = rgrng_normal(&s->wrng), y = rgrng_normal(&s->wrng),
                   z = rgrng_normal(&s->wrng), sw = sqrt(var / I);
            double r0 = rgv_norm2(s->spin[i]);
            s->spin[i] = rgv_add(s->spin[i], rgv_make(sw * x, sw * y, sw * z));
            e1 += I * (rgv_norm2(s->spin[i]) - r0);
        }
    }
    s->drive_in += 0.5 * (e1 - e0);
    for (int i = 0; i < N; i++) rgsi_predict(s, i);
    rgq_set(s->q, N, s->t + s->drive_dt);
    rgq_rebuild(s->q);
}

static rg_status step(rg_sim *s, rg_event *ev);

rg_status rgs_step(rg_sim *s, rg_event *ev)
{
    if (s->error[0] != '\0') return RG_ERR_STATE;
    rg_status st = step(s, ev);
    if (st == RG_OK && s->error[0] != '\0') return RG_ERR_STATE;
    if (s->ncoll >= s->next_sort) {
        rgsi_sort_particles(s, 1);
        s->next_sort = s->ncoll + s->sort_every;
    }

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
    double t;
    int id = rgq_peek(s->q, &t);
    if (!isfinite(t)) return RG_END;
    /* with lists: the records of the probable next event, its list's
     * length and row included, fetched while this one runs (at large N
     * each is a cache miss: docs/bench.md) */
    if (s->nl) {
        int hint = rgq_hint_next(s->q);
        if (hint >= 0 && hint < s->N) {
            __builtin_prefetch(&s->pt[hint]);
            __builtin_prefetch(&s->ev[hint]);
            nl_prefetch(s, hint);
            /* its partner's particle and queue records (its event record
             * came as the id after the hint, an event ago) */
            int pj = s->ev[hint].partner;
            if (pj >= 0 && pj < s->N) {
                __builtin_prefetch(&s->pt[pj]);
                rgq_prefetch(s->q, pj);
            }
        }
        /* the records of the id after it, so that its partner can be
         * named at the next event */
        int h2 = rgq_hint_after(s->q);
        if (h2 >= 0 && h2 < s->N) {
            __builtin_prefetch(&s->pt[h2]);
            __builtin_prefetch(&s->ev[h2]);
        }
    } else if (s->N >= RG_LARGE_N) {
        /* the cell engine at large N: the records of the ids whose queue
         * records the calendar's last refill fetched ahead (2 to 4 events
         * on) and of the next event's id, so that they are at hand when
         * their events come; below RG_LARGE_N everything is in the
         * caches, and the fetches only cost (docs/bench.md) */
        const int *ah = rgq_ahead(s->q);
        int hs[3] = {ah[0], ah[1], rgq_hint_next(s->q)};
        for (int k = 0; k < 3; k++) {
            int h = hs[k];
            if (h >= 0 && h < s->N) {
                __builtin_prefetch(&s->pt[h]);
                __builtin_prefetch(&s->ev[h]);
            }
        }
    }
    s->t = t;
    s->nevent++;
    if (ev) {
        ev->t = s->t_base + t;
        ev->i = id < s->N ? s->orig[id] : -1;
        ev->j = -1;
        ev->image = 0;
    }
    if (id == s->N) {
        if (s->drive > 0.0) {
            do_kick(s);
            if (ev) ev->kind = RG_EV_KICK;
            return RG_OK;
        }
        do_shift(s);
        if (ev) ev->kind = RG_EV_SHIFT;
        return RG_OK;
    }
    int j = s->ev[id].partner;
    if (j < -1 && s->ev[id].coll_t <= s->ev[id].cross_t) {
        do_wall(s, id, WALL_FLOOR - j, ev);
    } else if (j < 0 || s->ev[id].cross_t < s->ev[id].coll_t) {
        if (s->nl)
            nl_rebuild(s, id);
        else
            do_crossing(s, id);
        if (ev) ev->kind = RG_EV_CELL;
    } else if (s->pt[j].count != s->ev[id].pcount) {
        bring_up(&s->pt[id], t);
        predict(s, id);
        if (ev) ev->kind = RG_EV_STALE;
    } else {
        do_collision(s, id, j, ev);
    }
    return RG_OK;
}

/* The widest pair-test kernel this build has: 1 SSE2, 0 none */
int rgsi_simd_supported(void)
{
#ifdef __SSE2__
    return 1;
#else
    return 0;
#endif
}

int rgs_set_simd(rg_sim *s, int level)
{
    int max = rgsi_simd_supported();
    s->simd = level < 0 ? 0 : level > max ? max : level;
    return s->simd;
}

int rgs_simd(const rg_sim *s) { return s->simd; }
int rgs_nlist(const rg_sim *s) { return s->nl; }
double rgs_nlist_skin(const rg_sim *s) { return s->nl ? s->nl_skin : 0.0; }

