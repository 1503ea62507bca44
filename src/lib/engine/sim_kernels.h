/*
 * sim_kernels.h - the engine's pair tests and neighbour scans: one by one
 * (scalar) and two at a time (SSE2, the same IEEE operations in the same
 * order, so the same bits), over the cells (with the Lees-Edwards windows
 * and images of boundary.h) or over the neighbour lists.
 *
 * Static inline, forced where a caller passes constants (batched, mixed,
 * a spec) so that each copy keeps only its own loops: the event loop
 * (sim.c) includes this header, and the hot path stays one translation
 * unit. Every kernel reads a particle's position through the free flight
 * of boundary.h (pos_at, rgb_flight_pos2) and tests no mode of the
 * boundary in its inner loop.
 */
#ifndef RG_SIM_KERNELS_H
#define RG_SIM_KERNELS_H

#include <assert.h>
#include <math.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "predict.h"
#include "sim_impl.h"

/* ------------------------------------------------------------------ */
/* the cells' scans                                                    */

typedef struct {
    double tau;  /* time until the event, from now */
    int partner; /* -1: none */
} best_event;

/* Test j, seen through an image shifted by (sr, svx), against i for a first
 * collision; rs = r_i - sr. Mixtures (mixed, a constant in every copy):
 * contact at radi + rad_j; one species: at d = 1. */
static inline __attribute__((always_inline)) void
test_pair(const rg_sim *s, int j, rg_vec3 rs, rg_vec3 vi, double svx,
          int mixed, double radi, best_event *best)
{
    const particle *b = &s->pt[j];
    rg_vec3 dr = rgv_sub(pos_at(b, s->t), rs);
    rg_vec3 dv = rgv_sub(b->v, vi);
    dv.x += svx;
    double d2 = 1.0;
    if (mixed) {
        double sg = radi + s->rad[j];
        d2 = sg * sg;
    }
    double tau = rgp_pair_time_nobranch(dr, dv, d2);
    if (tau < best->tau) {
        best->tau = tau;
        best->partner = j;
    }
}

/* Scan the particles of one cell, from j on, seen through an image shifted
 * by (sr, svx), for the first collision with i; rs = r_i - sr. */
static inline __attribute__((always_inline)) void
scan_list(const rg_sim *s, int i, int j, rg_vec3 rs, rg_vec3 vi, double svx,
          int mixed, double radi, best_event *best)
{
    for (; j >= 0; j = s->next[j])
        if (j != i) test_pair(s, j, rs, vi, svx, mixed, radi, best);
}

static inline __attribute__((always_inline)) void
scan_cells_as(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi,
              const nb_cell *nb, int n, int mixed, best_event *best)
{
    double radi = mixed ? s->rad[i] : 0.0;
    for (int k = 0; k < n; k++) {
        int j = s->head[nb[k].cell];
        if (j < 0) continue;
        scan_list(s, i, j, rgv_sub(ri, nb[k].sr), vi, nb[k].svx, mixed, radi,
                  best);
    }
}

static void scan_cells(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi,
                       const nb_cell *nb, int n, best_event *best)
{
    if (s->mixed)
        scan_cells_as(s, i, ri, vi, nb, n, 1, best);
    else
        scan_cells_as(s, i, ri, vi, nb, n, 0, best);
}

/* Candidate partners gathered from the cell lists, then tested in a batch:
 * two pairs at a time with SSE2 (x86-64's baseline) on the same IEEE
 * operations, in the same order, as rgp_pair_time_nobranch, so that the
 * result is the very same bits as testing them one by one. Each candidate
 * refers to the image it is seen through (img: r_i minus the image's shift,
 * and the x velocity shift of its row), or all use (ri, 0) when uniform. */
#define CAND_MAX 128

typedef struct {
    int n;                     /* candidates gathered */
    int j[CAND_MAX];           /* their particles */
    unsigned char im[CAND_MAX]; /* their images */
    _Alignas(16) double img[NB_MAX][4]; /* rs.x, rs.y, rs.z, svx */
} cand_buf;

/* the scalar test of candidate k of cb against i (velocity vi) */
static inline __attribute__((always_inline)) void
test_one(const rg_sim *s, const cand_buf *cb, int k, int uniform, rg_vec3 ri,
         rg_vec3 vi, int mixed, double radi, best_event *best)
{
    rg_vec3 rs = ri;
    double svx = 0.0;
    if (!uniform) { /* cb->im is written only for batches with images */
        const double *im = cb->img[cb->im[k]];
        rs = rgv_make(im[0], im[1], im[2]);
        svx = im[3];
    }
    test_pair(s, cb->j[k], rs, vi, svx, mixed, radi, best);
}

/* Each SIMD lane keeps its own earliest time and the first candidate that
 * had it; apply_lanes merges them into best: the earliest wins, of equal
 * times the first gathered, exactly as one-by-one testing would choose. */
static inline void apply_lanes(const cand_buf *cb, const double *tv,
                               const double *kv, int lanes, best_event *best)
{
    int l = 0;
    for (int m = 1; m < lanes; m++)
        if (tv[m] < tv[l] || (tv[m] == tv[l] && kv[m] < kv[l])) l = m;
    if (tv[l] < best->tau) {
        best->tau = tv[l];
        best->partner = cb->j[(int)kv[l]];
    }
}

#ifdef __SSE2__
/* rgp_pair_time_nobranch on two lanes, operation for operation: the time
 * to contact of separations dr and velocities dv at the squared contact
 * distance d2, +inf for none (a NaN disc counts as none). */
static inline __attribute__((always_inline)) __m128d
pair_time2(__m128d drx, __m128d dry, __m128d drz, __m128d dvx, __m128d dvy,
           __m128d dvz, __m128d d2)
{
    const __m128d zero = _mm_setzero_pd(),
                  inf = _mm_set1_pd((double)INFINITY);
    __m128d b = _mm_add_pd(
        _mm_add_pd(_mm_mul_pd(drx, dvx), _mm_mul_pd(dry, dvy)),
        _mm_mul_pd(drz, dvz));
    __m128d c = _mm_sub_pd(
        _mm_add_pd(_mm_add_pd(_mm_mul_pd(drx, drx), _mm_mul_pd(dry, dry)),
                   _mm_mul_pd(drz, drz)),
        d2);
    __m128d a = _mm_add_pd(
        _mm_add_pd(_mm_mul_pd(dvx, dvx), _mm_mul_pd(dvy, dvy)),
        _mm_mul_pd(dvz, dvz));
    __m128d disc = _mm_sub_pd(_mm_mul_pd(b, b), _mm_mul_pd(a, c));
    /* max(disc, 0) returns 0 for NaN, as disc > 0 ? disc : 0 */
    __m128d root = _mm_sqrt_pd(_mm_max_pd(disc, zero));
    __m128d tau = _mm_div_pd(c, _mm_sub_pd(root, b));
    __m128d cle = _mm_cmple_pd(c, zero);
    tau = _mm_andnot_pd(cle, tau); /* c <= 0: +0 */
    __m128d hit = _mm_and_pd(_mm_cmplt_pd(b, zero),
                             _mm_or_pd(_mm_cmpgt_pd(disc, zero), cle));
    return _mm_or_pd(_mm_and_pd(hit, tau), _mm_andnot_pd(hit, inf));
}

/* Per lane: the earlier of tau and *bt, with its candidate index (kk or
 * *bk); a tie keeps the earlier candidate. */
static inline __attribute__((always_inline)) void
lane_min(__m128d tau, __m128d kk, __m128d *bt, __m128d *bk)
{
    __m128d lt = _mm_cmplt_pd(tau, *bt);
    *bt = _mm_or_pd(_mm_and_pd(lt, tau), _mm_andnot_pd(lt, *bt));
    *bk = _mm_or_pd(_mm_and_pd(lt, kk), _mm_andnot_pd(lt, *bk));
}

/* Candidates 0 .. 2 m - 1 of cb two at a time; returns 2 m. */
static inline __attribute__((always_inline)) int
batch_sse2(const rg_sim *s, const cand_buf *cb, int uniform, rg_vec3 ri,
           rg_vec3 vi, int mixed, double radi, best_event *best)
{
    int k = 0, n = cb->n;
    const particle *pt = s->pt;
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0),
                  inf = _mm_set1_pd((double)INFINITY), two = _mm_set1_pd(2.0),
                  t = _mm_set1_pd(s->t), vix = _mm_set1_pd(vi.x),
                  viy = _mm_set1_pd(vi.y), viz = _mm_set1_pd(vi.z);
    __m128d rsx = _mm_set1_pd(ri.x), rsy = _mm_set1_pd(ri.y),
            rsz = _mm_set1_pd(ri.z), svx = zero;
    __m128d bt = inf, bk = _mm_set1_pd(-1.0), kk = _mm_set_pd(1.0, 0.0);
    const __m128d radv = _mm_set1_pd(radi);
    (void)radv;
    for (; k + 1 < n; k += 2) {
        const particle *p0 = &pt[cb->j[k]], *p1 = &pt[cb->j[k + 1]];
        __m128d a0 = _mm_load_pd(&p0->r.x), b0 = _mm_load_pd(&p1->r.x);
        __m128d a1 = _mm_load_pd(&p0->r.z), b1 = _mm_load_pd(&p1->r.z);
        __m128d a2 = _mm_load_pd(&p0->v.x), b2 = _mm_load_pd(&p1->v.x);
        __m128d rx = _mm_unpacklo_pd(a0, b0), ry = _mm_unpackhi_pd(a0, b0);
        __m128d rz = _mm_unpacklo_pd(a1, b1), tj = _mm_unpackhi_pd(a1, b1);
        __m128d vx = _mm_unpacklo_pd(a2, b2), vy = _mm_unpackhi_pd(a2, b2);
        __m128d vz = _mm_loadh_pd(_mm_load_sd(&p0->v.z), &p1->v.z);
        if (!uniform) {
            const double *i0 = cb->img[cb->im[k]], *i1 = cb->img[cb->im[k + 1]];
            __m128d c0 = _mm_load_pd(i0), d0 = _mm_load_pd(i1);
            __m128d c1 = _mm_load_pd(i0 + 2), d1 = _mm_load_pd(i1 + 2);
            rsx = _mm_unpacklo_pd(c0, d0);
            rsy = _mm_unpackhi_pd(c0, d0);
            rsz = _mm_unpacklo_pd(c1, d1);
            svx = _mm_unpackhi_pd(c1, d1);
        }
        /* pos_at: r + (t - t_j) v; dr = pos - rs; dv = v - vi (+ svx) */
        __m128d dt = _mm_sub_pd(t, tj);
        __m128d drx = _mm_sub_pd(rgb_flight_pos2(rx, dt, vx), rsx);
        __m128d dry = _mm_sub_pd(rgb_flight_pos2(ry, dt, vy), rsy);
        __m128d drz = _mm_sub_pd(rgb_flight_pos2(rz, dt, vz), rsz);
        __m128d dvx = _mm_add_pd(_mm_sub_pd(vx, vix), svx);
        __m128d dvy = _mm_sub_pd(vy, viy), dvz = _mm_sub_pd(vz, viz);
        __m128d d2 = one;
        if (mixed) { /* (radi + rad_j)^2, as test_pair */
            __m128d rj = _mm_loadh_pd(_mm_load_sd(&s->rad[cb->j[k]]),
                                      &s->rad[cb->j[k + 1]]);
            __m128d sg = _mm_add_pd(radv, rj);
            d2 = _mm_mul_pd(sg, sg);
        }
        lane_min(pair_time2(drx, dry, drz, dvx, dvy, dvz, d2), kk, &bt, &bk);
        kk = _mm_add_pd(kk, two);
    }
    double tv[2], kv[2];
    _mm_storeu_pd(tv, bt);
    _mm_storeu_pd(kv, bk);
    apply_lanes(cb, tv, kv, 2, best);
    return k;
}

#endif

/* Test the candidates of cb against i and empty the batch: pairs of them
 * with SSE2 unless s->simd is 0, the rest one by one (gathering the
 * candidates costs more than testing them, so wider vectors do not pay:
 * docs/bench.md). */
static inline __attribute__((always_inline)) void
test_batch(const rg_sim *s, cand_buf *cb, int uniform, rg_vec3 ri, rg_vec3 vi,
           int mixed, double radi, best_event *best)
{
    int k = 0, n = cb->n;
#ifdef __SSE2__
    if (s->simd >= 1 && n >= 2)
        k = batch_sse2(s, cb, uniform, ri, vi, mixed, radi, best);
#endif
    for (; k < n; k++) test_one(s, cb, k, uniform, ri, vi, mixed, radi, best);
    cb->n = 0;
}

/* the copies of test_batch the scans call (not inlined: one copy each
 * keeps the many specialised scans small); the mixtures' copies apart */
static __attribute__((noinline)) void
test_uniform(const rg_sim *s, cand_buf *cb, rg_vec3 ri, rg_vec3 vi,
             best_event *best)
{
    test_batch(s, cb, 1, ri, vi, 0, 0.0, best);
}

static __attribute__((noinline)) void
test_images(const rg_sim *s, cand_buf *cb, rg_vec3 ri, rg_vec3 vi,
            best_event *best)
{
    test_batch(s, cb, 0, ri, vi, 0, 0.0, best);
}

static __attribute__((noinline)) void
test_uniform_mix(const rg_sim *s, cand_buf *cb, rg_vec3 ri, rg_vec3 vi,
                 double radi, best_event *best)
{
    test_batch(s, cb, 1, ri, vi, 1, radi, best);
}

static __attribute__((noinline)) void
test_images_mix(const rg_sim *s, cand_buf *cb, rg_vec3 ri, rg_vec3 vi,
                double radi, best_event *best)
{
    test_batch(s, cb, 0, ri, vi, 1, radi, best);
}

static inline __attribute__((always_inline)) void
test_any(const rg_sim *s, cand_buf *cb, int uniform, rg_vec3 ri, rg_vec3 vi,
         int mixed, double radi, best_event *best)
{
    /* a dilute gas mostly has none or one: no call */
    if (cb->n <= 1) {
        if (cb->n == 1) test_one(s, cb, 0, uniform, ri, vi, mixed, radi, best);
        cb->n = 0;
    } else if (mixed) {
        if (uniform)
            test_uniform_mix(s, cb, ri, vi, radi, best);
        else
            test_images_mix(s, cb, ri, vi, radi, best);
    } else if (uniform)
        test_uniform(s, cb, ri, vi, best);
    else
        test_images(s, cb, ri, vi, best);
}

/* Add the particles of the list starting at j (other than i) through image
 * im to the n candidates of cb; a full batch is tested first. Returns the
 * new count (kept in a register: cb->n would be reloaded after each store
 * to cb->j, which may alias it). */
static inline __attribute__((always_inline)) int
gather_list(const rg_sim *s, cand_buf *cb, int n, int i, int j, int im,
            int uniform, rg_vec3 ri, rg_vec3 vi, int mixed, double radi,
            best_event *best)
{
    const int *next = s->next;
    for (; j >= 0; j = next[j]) {
        if (n == CAND_MAX) {
            cb->n = n;
            test_any(s, cb, uniform, ri, vi, mixed, radi, best);
            n = 0;
        }
        cb->j[n] = j;
        if (!uniform) cb->im[n] = (unsigned char)im;
        n += j != i;
    }
    return n;
}

/* The particles of the cell list from j, seen through the image (rsx, ry,
 * rz) = r_i minus its shift, with x velocity shift svx: tested now
 * (batched 0), or added to cb as image *nimg (batched 1). Returns the new
 * candidate count. */
static inline __attribute__((always_inline)) int
scan_image(const rg_sim *s, cand_buf *cb, int ncand, int *nimg, int i, int j,
           double rsx, double ry, double rz, double svx, rg_vec3 ri,
           rg_vec3 vi, int batched, int mixed, double radi, best_event *best)
{
    if (!batched) {
        scan_list(s, i, j, rgv_make(rsx, ry, rz), vi, svx, mixed, radi, best);
        return ncand;
    }
    double *im = cb->img[*nimg];
    im[0] = rsx;
    im[1] = ry;
    im[2] = rz;
    im[3] = svx;
    return gather_list(s, cb, ncand, i, j, (*nimg)++, 0, ri, vi, mixed, radi,
                       best);
}

/* i's next crossing (time from now, wall), worked out by a slab scan after
 * a crossing between the loads of its cells' heads and candidates and the
 * tests (crossing() needs none of them): its three divisions then overlap
 * the scan's loads and tests (docs/bench.md; the full scans after a
 * collision work it out apart). NULL: no crossing wanted. */
typedef struct {
    double tau;
    int dir;
} xing;

/* Time and wall of i's next cell crossing (rgb_crossing) */
static double crossing(const rg_sim *s, const particle *a, int *dir)
{
    int idx[3];
    cell_coords(a, idx);
    return rgb_crossing(idx, &a->r, &a->v, s->w, s->nc, s->L, dir);
}

/* Scan the n neighbour cells at offsets off[] of interior cell idx, without
 * shear, in two passes: the non-empty cells first, without a branch on
 * emptiness (at phi 0.01, where 4 cells in 5 are empty, that branch would
 * be mispredicted about once a scan), prefetching their first particles,
 * then the scan; the fetches overlap when the state does not fit in the
 * caches (large N: docs/bench.md). */
static inline __attribute__((always_inline)) void
scan_table(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi, const int idx[3],
           const int *off, int n, int batched, int mixed, best_event *best,
           xing *cx)
{
    double radi = mixed ? s->rad[i] : 0.0;
    const int *head = s->head + cell_of(idx[0], idx[1], idx[2], s->nc);
    int first[27], nfirst = 0;
    for (int k = 0; k < n; k++) {
        int j = head[off[k]];
        first[nfirst] = j;
        nfirst += j >= 0;
    }
    for (int h = 0; h < nfirst; h++) __builtin_prefetch(&s->pt[first[h]]);
    if (cx) cx->tau = crossing(s, &s->pt[i], &cx->dir);
    if (!batched) {
        for (int h = 0; h < nfirst; h++)
            scan_list(s, i, first[h], ri, vi, 0.0, mixed, radi, best);
        return;
    }
    cand_buf cb;
    int ncand = 0;
    for (int h = 0; h < nfirst; h++)
        ncand = gather_list(s, &cb, ncand, i, first[h], 0, 1, ri, vi, mixed,
                            radi, best);
    cb.n = ncand;
    test_any(s, &cb, 1, ri, vi, mixed, radi, best);
}

/* Scan the cells of spec tab of cell idx (under shear, or at the box's
 * faces): as scan_table, the non-empty cells first, each with its image,
 * then the scan, with the arithmetic of the walk over the rows of
 * rgsi_neighbour_cells (the same bits: the x shift of the row at dy is dy
 * sl plus the x image, the y and z shifts the images of the rows and
 * planes). A cell
 * at the y or z faces adds to each offset the wrap of its row and plane. */
static inline __attribute__((always_inline)) void
scan_xtab(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi, const int idx[3],
             int tab, int batched, int mixed, best_event *best, xing *cx)
{
    /* a fixed count, the slabs' padding included: the count of a slab
     * depends on its wall, a coin toss */
    int nmax = tab == 0 ? NB_MAX : XT_SLAB;
    double radi = mixed ? s->rad[i] : 0.0;
    const int *head = s->head + cell_of(idx[0], idx[1], idx[2], s->nc);
    int row = s->xt_row[idx[0]] * XT_ROW + s->xt_base[tab];
    const int *off = s->xt_off + row;
    const unsigned char *codeof = s->xt_code + row;
    int first[NB_MAX], nfirst = 0, n = s->xt_n[tab];
    unsigned char code[NB_MAX];
    double L = s->L[0], ry[3] = {ri.y, ri.y, ri.y}, rz[3] = {ri.z, ri.z, ri.z};
    if (cell_interior_yz(s, idx)) {
        for (int e = 0; e < nmax; e++) {
            int j = head[off[e]];
            j = e < n ? j : -1;
            first[nfirst] = j;
            code[nfirst] = codeof[e];
            nfirst += j >= 0;
        }
    } else {
        /* corr[4 (dz + 1) + dy + 1]: the wraps' change of the offset */
        int corr[12], nxy = s->nc[0] * s->nc[1];
        for (int dz = -1; dz <= 1; dz++) {
            int wz;
            wrap_cell(s, 2, idx[2] + dz, &wz);
            rz[dz + 1] = ri.z - wz * s->L[2];
            for (int dy = -1; dy <= 1; dy++) {
                int wy;
                wrap_cell(s, 1, idx[1] + dy, &wy);
                ry[dy + 1] = ri.y - wy * s->L[1];
                corr[4 * (dz + 1) + dy + 1] = -(wz * s->nc[2] + wy) * nxy;
            }
        }
        for (int e = 0; e < nmax; e++) {
            int c = codeof[e];
            int j = head[off[e] + corr[4 * (c >> 5) + (c & 3)]];
            j = e < n ? j : -1;
            first[nfirst] = j;
            code[nfirst] = (unsigned char)c;
            nfirst += j >= 0;
        }
    }
    /* the prefetch pass only when batched: in a dilute gas its loop, whose
     * count is a coin toss, costs more than it saves (docs/bench.md) */
    if (batched)
        for (int h = 0; h < nfirst; h++) __builtin_prefetch(&s->pt[first[h]]);
    if (cx) cx->tau = crossing(s, &s->pt[i], &cx->dir);
    double sl = slide(s, s->t);
    /* without shear every row's shifts are 0.0, as in
     * rgsi_neighbour_cells */
    int sh = s->vrow != 0.0;
    double sx[3] = {sh ? -1 * sl : 0.0, 0.0, sh ? 1 * sl : 0.0};
    double svx[3] = {sh ? -1 * s->vrow : 0.0, 0.0, sh ? 1 * s->vrow : 0.0};
    cand_buf cb;
    int ncand = 0, nimg = 0;
    /* batched (dense: most cells full), the x shifts of all fifteen images
     * (wx -2 .. 2) first; else each non-empty cell's own */
    double rsx[20];
    if (batched)
        for (int c = 0; c < 20; c++) {
            int iy = c & 3, wx = (c >> 2) - 2;
            rsx[c] = iy < 3 ? ri.x - sx[iy] - wx * L : 0.0;
        }
    for (int h = 0; h < nfirst; h++) {
        int c = code[h], iy = c & 3, wx = (c >> 2 & 7) - 2, iz = c >> 5;
        ncand = scan_image(s, &cb, ncand, &nimg, i, first[h],
                           batched ? rsx[c & 31]
                                   : ri.x - sx[iy] - wx * L,
                           ry[iy], rz[iz], svx[iy], ri, vi, batched, mixed,
                           radi, best);
    }
    if (!batched) return;
    cb.n = ncand;
    test_any(s, &cb, 0, ri, vi, mixed, radi, best);
}

/* Scan the neighbour cells of i given by sp (NB_ALL or a slab of NB_SLAB):
 * testing each particle as its list is walked (batched 0: dilute gases), or
 * gathering the candidates and testing them in batches (batched 1: dense
 * gases). Forced inline: the hot call sites pass a constant spec and a
 * constant batched, so that each copy keeps only its own loops. Without
 * shear an interior cell takes its offsets from off_all or off_slab; every
 * other cell (under shear, or at the box's faces) from the tables of its x
 * cell (scan_xtab). */
static inline __attribute__((always_inline)) void
scan_nb_as(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi, const nb_spec *sp,
           int batched, int mixed, best_event *best)
{
    int idx[3];
    cell_coords(&s->pt[i], idx);
    assert(sp->xcell <= -1000000);
    if (s->vrow == 0.0 && cell_interior(s, idx)) {
        const int *off = s->off_all;
        int n = 27;
        for (int k = 0; k < 3; k++)
            if (sp->lo[k] == sp->hi[k]) {
                off = s->off_slab[2 * k + (sp->lo[k] > 0)];
                n = 9;
            }
        scan_table(s, i, ri, vi, idx, off, n, batched, mixed, best, NULL);
        return;
    }
    int tab = 0;
    for (int k = 0; k < 3; k++)
        if (sp->lo[k] == sp->hi[k]) tab = 1 + 2 * k + (sp->lo[k] > 0);
    scan_xtab(s, i, ri, vi, idx, tab, batched, mixed, best, NULL);
}

/* Scan the neighbour cells of i given by sp, one copy of scan_cells_as for
 * each way (one copy deciding at run time costs the direct scan more
 * instructions: docs/bench.md). */
static inline __attribute__((always_inline)) void
scan_spec(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi, const nb_spec *sp,
          int mixed, best_event *best)
{
    if (s->simd)
        scan_nb_as(s, i, ri, vi, sp, 1, mixed, best);
    else
        scan_nb_as(s, i, ri, vi, sp, 0, mixed, best);
}

/* The cells extra[0 .. n-1] that a y crossing under shear adds: each the
 * one x cell extra[e].xcell of the row at offset dy = extra[e].lo[1], at z
 * offsets -1 .. 1. The same arithmetic and order as scan_nb_as on each
 * spec in turn (so the same bits), with the set-up done once. */
static inline __attribute__((always_inline)) void
scan_extra(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi,
           const nb_spec *extra, int n, int batched, int mixed,
           best_event *best)
{
    double radi = mixed ? s->rad[i] : 0.0;
    int idx[3];
    cell_coords(&s->pt[i], idx);
    double sl = slide(s, s->t);
    for (int e = 0; e < n; e++) {
        int dy = extra[e].lo[1];
        int wy, y = wrap_cell(s, 1, idx[1] + dy, &wy);
        int wx, x = wrap_cell(s, 0, extra[e].xcell, &wx);
        double ry = ri.y - wy * s->L[1], svx = dy * s->vrow;
        double rsx = ri.x - dy * sl - wx * s->L[0];
        cand_buf cb;
        int ncand = 0, nimg = 0;
        for (int dz = -1; dz <= 1; dz++) {
            int wz, z = wrap_cell(s, 2, idx[2] + dz, &wz);
            double rz = ri.z - wz * s->L[2];
            int j = s->head[cell_of(x, y, z, s->nc)];
            if (j < 0) continue;
            ncand = scan_image(s, &cb, ncand, &nimg, i, j, rsx, ry, rz, svx,
                               ri, vi, batched, mixed, radi, best);
        }
        if (!batched) continue;
        cb.n = ncand;
        test_any(s, &cb, 0, ri, vi, mixed, radi, best);
    }
}

/* ------------------------------------------------------------------ */
/* the neighbour lists' scans                                          */

/* Test the entries e[0 .. n-1] of a list against i (at ri with vi) for a
 * first collision: each as test_pair with rs = ri minus its image's shift
 * (and the same + 0.0 on the x velocity as the cell scans), so that the
 * SSE2 pairs below give the same bits as one by one. */
static inline __attribute__((always_inline)) void
nl_test_one(const rg_sim *s, uint32_t e, rg_vec3 ri, rg_vec3 vi, int mixed,
            double radi, best_event *best)
{
    const double *im = s->nl_img[e >> NL_SHIFT];
    rg_vec3 rs = rgv_make(ri.x - im[0], ri.y - im[1], ri.z - im[2]);
    test_pair(s, (int)(e & NL_ID), rs, vi, 0.0, mixed, radi, best);
}

#ifdef __SSE2__
/* All n >= 1 entries two at a time (batch_sse2's arithmetic, with the
 * image shifts from nl_img); an odd last entry fills both lanes (the two
 * lanes then give the same time, and the first lane wins the tie, as one
 * by one). Returns n. */
static inline __attribute__((always_inline)) int
nl_batch_sse2(const rg_sim *s, const uint32_t *e, int n, rg_vec3 ri,
              rg_vec3 vi, int mixed, double radi, best_event *best)
{
    int k = 0;
    const particle *pt = s->pt;
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0),
                  inf = _mm_set1_pd((double)INFINITY), two = _mm_set1_pd(2.0),
                  t = _mm_set1_pd(s->t), vix = _mm_set1_pd(vi.x),
                  viy = _mm_set1_pd(vi.y), viz = _mm_set1_pd(vi.z),
                  rix = _mm_set1_pd(ri.x), riy = _mm_set1_pd(ri.y),
                  riz = _mm_set1_pd(ri.z);
    __m128d bt = inf, bk = _mm_set1_pd(-1.0), kk = _mm_set_pd(1.0, 0.0);
    const __m128d radv = _mm_set1_pd(radi);
    (void)radv;
    for (; k < n; k += 2) {
        uint32_t e0 = e[k], e1 = k + 1 < n ? e[k + 1] : e0;
        const particle *p0 = &pt[e0 & NL_ID], *p1 = &pt[e1 & NL_ID];
        const double *i0 = s->nl_img[e0 >> NL_SHIFT],
                     *i1 = s->nl_img[e1 >> NL_SHIFT];
        __m128d a0 = _mm_load_pd(&p0->r.x), b0 = _mm_load_pd(&p1->r.x);
        __m128d a1 = _mm_load_pd(&p0->r.z), b1 = _mm_load_pd(&p1->r.z);
        __m128d a2 = _mm_load_pd(&p0->v.x), b2 = _mm_load_pd(&p1->v.x);
        __m128d rx = _mm_unpacklo_pd(a0, b0), ry = _mm_unpackhi_pd(a0, b0);
        __m128d rz = _mm_unpacklo_pd(a1, b1), tj = _mm_unpackhi_pd(a1, b1);
        __m128d vx = _mm_unpacklo_pd(a2, b2), vy = _mm_unpackhi_pd(a2, b2);
        __m128d vz = _mm_loadh_pd(_mm_load_sd(&p0->v.z), &p1->v.z);
        __m128d c0 = _mm_load_pd(i0), d0 = _mm_load_pd(i1);
        __m128d c1 = _mm_load_sd(i0 + 2), d1 = _mm_load_sd(i1 + 2);
        __m128d rsx = _mm_sub_pd(rix, _mm_unpacklo_pd(c0, d0));
        __m128d rsy = _mm_sub_pd(riy, _mm_unpackhi_pd(c0, d0));
        __m128d rsz = _mm_sub_pd(riz, _mm_unpacklo_pd(c1, d1));
        __m128d dt = _mm_sub_pd(t, tj);
        __m128d drx = _mm_sub_pd(rgb_flight_pos2(rx, dt, vx), rsx);
        __m128d dry = _mm_sub_pd(rgb_flight_pos2(ry, dt, vy), rsy);
        __m128d drz = _mm_sub_pd(rgb_flight_pos2(rz, dt, vz), rsz);
        __m128d dvx = _mm_add_pd(_mm_sub_pd(vx, vix), zero);
        __m128d dvy = _mm_sub_pd(vy, viy), dvz = _mm_sub_pd(vz, viz);
        __m128d d2 = one;
        if (mixed) {
            __m128d rj = _mm_loadh_pd(_mm_load_sd(&s->rad[e0 & NL_ID]),
                                      &s->rad[e1 & NL_ID]);
            __m128d sg = _mm_add_pd(radv, rj);
            d2 = _mm_mul_pd(sg, sg);
        }
        lane_min(pair_time2(drx, dry, drz, dvx, dvy, dvz, d2), kk, &bt, &bk);
        kk = _mm_add_pd(kk, two);
    }
    double tv[2], kv[2];
    _mm_storeu_pd(tv, bt);
    _mm_storeu_pd(kv, bk);
    int l = tv[1] < tv[0] || (tv[1] == tv[0] && kv[1] < kv[0]);
    if (tv[l] < best->tau) {
        int at = (int)kv[l];
        best->tau = tv[l];
        best->partner = (int)(e[at < n ? at : n - 1] & NL_ID);
    }
    return n;
}
#endif

/* the first collision of i with any particle of its list */
static inline __attribute__((always_inline)) void
nl_scan_as(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi, int mixed,
           best_event *best)
{
    double radi = mixed ? s->rad[i] : 0.0;
    const uint32_t *e = s->nl_list + (size_t)i * (size_t)s->nl_cap;
    int n = s->nl_n[i], k = 0;
    /* every partner's line requested before the first test
     * (docs/bench.md) */
    for (int h = 0; h < n; h++) __builtin_prefetch(&s->pt[e[h] & NL_ID]);
#ifdef __SSE2__
    if (s->simd >= 1 && n >= 1)
        k = nl_batch_sse2(s, e, n, ri, vi, mixed, radi, best);
#endif
    for (; k < n; k++) nl_test_one(s, e[k], ri, vi, mixed, radi, best);
}

#endif
