/*
 * corr.c - pair and velocity correlations (see corr.h).
 *
 * Memory is obtained only in the _create functions; every other function
 * works in what they set up, so it can be called from inside a run at any
 * rate without allocating.
 */
#include "corr.h"

#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cells.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#define PI 3.14159265358979323846

#define CORR_MAX_CELLS 64 /* cells per side at most (memory m^3 ints) */

struct rga_corr {
    double box[3];  /* box sides LX, LY, LZ */
    double inv[3];  /* 1 / box[a] */
    double r_max;   /* pairs with |r| < r_max are binned */
    double dr;      /* bin width r_max / nbin */
    int nbin;       /* bins */
    int nmax;       /* particle capacity */
    int m;          /* cells per side (>= 4) of a cubic box, 0: all pairs */
    double h;       /* cell side LX / m (> r_max) */
    int *start;     /* [m^3 + 1] cell k holds sorted slots start[k] ..
                       start[k+1] - 1 */
    int *id;        /* [nmax] particle in each sorted slot */
    int *cell;      /* [nmax] cell of each particle */
    double *px, *py, *pz; /* [nmax] positions in sorted order (contiguous
                             cells), by component: two at a time in SSE2 */
    rg_vec3 *vel;   /* [nmax] this accumulator's velocities in sorted order */
    unsigned char *ok; /* [nmax] per slot: 1 when this accumulator's velocity
                          is finite, | 2 when the partner accumulator's of a
                          paired pass is */
    /* the bin of a squared distance without a square root or a division
     * (bin_of): thr[k] the least r2 whose bin (int)(sqrt(r2) / dr) is k or
     * more, exactly (thr[0] 0, thr[nbin] inf), and a first guess of the
     * bin by r2 * gscale */
    double *thr;    /* [nbin + 1] */
    unsigned short *guess; /* [nguess] */
    int nguess;
    double gscale;
    long long *cnt; /* [nbin] pairs of the pass under way */
    long long *vcnt; /* [nbin] pairs with both velocities finite, the same */
    double nconf;   /* configurations added */
    double ideal;   /* sum over configurations of N (N - 1) / (2 V), V the
                       box's volume LX LY LZ */
    double *pairs;  /* [nbin] pair counts */
    double *vpairs; /* [nbin] pairs with both C finite */
    double *sum;    /* [3 nbin] sum of C_a(i) C_a(j), a-major */
    double *sum2;   /* [3 nbin] sum of (C_a(i) C_a(j))^2 */
    double c2[3];   /* sum of C_a^2 over particles with finite C */
    double nc;      /* particles with finite C */
};

/* x - L round(x / L), branch-free for |x| < 3 L (the values met here: the
 * conversion to int truncates, which is floor for the positive argument);
 * floor beyond. Branch-free matters: this runs once per candidate pair, on
 * random signs, and floor is a library call on plain x86-64. */
static inline double min_image(double x, double L, double invL)
{
    if (fabs(x) > 3.0 * L) return x - L * floor(x * invL + 0.5);
    int k = (int)(x * invL + 4.5) - 4;
    return x - k * L;
}

/* box[] the sides, inv[] their inverses: each axis by its own side. */
static inline rg_vec3 le_sep(rg_vec3 ri, rg_vec3 rj, const double *box,
                             const double *inv, double delta)
{
    rg_vec3 d = rgv_sub(rj, ri);
    /* s = +1: the partner's image below (y - LY, x - delta); -1: above */
    int s = (d.y > 0.5 * box[1]) - (d.y < -0.5 * box[1]);
    d.y -= s * box[1];
    d.x = min_image(d.x - s * delta, box[0], inv[0]);
    d.z = min_image(d.z, box[2], inv[2]);
    return d;
}

rg_vec3 rga_le_separation(rg_vec3 ri, rg_vec3 rj, const double box[3],
                          double delta)
{
    double inv[3] = {1.0 / box[0], 1.0 / box[1], 1.0 / box[2]};
    return le_sep(ri, rj, box, inv, delta);
}

/* The bin of a pair at squared distance r2, as the pair tests have always
 * found it: (int)(sqrt(r2) / dr), the last bin for round-off beyond. */
static int bin_formula(double r2, double dr, int nbin)
{
    int k = (int)(sqrt(r2) / dr);
    return k >= nbin ? nbin - 1 : k;
}

static double from_bits(uint64_t b)
{
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

/* The least r2 >= 0 whose bin_formula is k (1 <= k < nbin) or more. The
 * formula does not decrease with r2 (a square root and a division by dr >
 * 0, each correctly rounded, then truncation), so a bisection over the
 * bit patterns of the non-negative doubles (ordered as the values) finds
 * it exactly. */
static double bin_threshold(double dr, int k, int nbin)
{
    double top = 4.0 * (k + 1) * (k + 1) * dr * dr; /* bin 2 k + 1 or more */
    uint64_t lo, hi;
    memcpy(&hi, &top, sizeof hi);
    lo = 0; /* r2 = 0: bin 0 */
    while (hi - lo > 1) {
        uint64_t mid = lo + (hi - lo) / 2;
        if (bin_formula(from_bits(mid), dr, nbin) >= k)
            hi = mid;
        else
            lo = mid;
    }
    return from_bits(hi);
}

/* bin_formula(r2) from the thresholds: a guess, then the thresholds on
 * either side (at most a step or two), so the same bin to the bit. */
static inline int bin_of(const rga_corr *c, double r2)
{
    int g = (int)(r2 * c->gscale);
    int k = c->guess[g < c->nguess ? g : c->nguess - 1];
    while (r2 >= c->thr[k + 1]) k++;
    while (r2 < c->thr[k]) k--;
    return k;
}

int rga_corr_bin_index(const rga_corr *c, double r2)
{
    assert(c && r2 >= 0.0 && isfinite(r2));
    return bin_of(c, r2);
}

/* The thresholds and the guesses: nbin^2 guesses (at most 2^17) over [0,
 * r_max^2), so that a guess is mostly the bin or one below it. */
static int bin_tables(rga_corr *c)
{
    int nbin = c->nbin;
    double n2 = (double)nbin * nbin;
    c->nguess = n2 > 131072.0 ? 131072 : (int)n2;
    c->thr = malloc((size_t)(nbin + 1) * sizeof *c->thr);
    c->guess = malloc((size_t)c->nguess * sizeof *c->guess);
    if (!c->thr || !c->guess) return -1; /* nbin <= 65535: checked */
    c->thr[0] = 0.0;
    for (int k = 1; k < nbin; k++) c->thr[k] = bin_threshold(c->dr, k, nbin);
    c->thr[nbin] = (double)INFINITY;
    c->gscale = c->nguess / (c->r_max * c->r_max);
    for (int g = 0; g < c->nguess; g++)
        c->guess[g] = (unsigned short)bin_formula(g / c->gscale, c->dr, nbin);
    return 0;
}

rg_status rga_corr_create(const double box[3], double r_max, int nbin,
                          int nmax, int all_pairs, rga_corr **out)
{
    assert(out && box);
    *out = NULL;
    for (int a = 0; a < 3; a++)
        if (!(box[a] > 0.0) || !isfinite(box[a]) || !(r_max < 0.5 * box[a]))
            return RG_ERR_PARAM;
    if (!(r_max > 0.0) || nbin < 1 || nbin > 65535 || nmax < 0)
        return RG_ERR_PARAM;
    rga_corr *c = calloc(1, sizeof *c);
    if (!c) return RG_ERR_NOMEM;
    for (int a = 0; a < 3; a++) {
        c->box[a] = box[a];
        c->inv[a] = 1.0 / box[a];
    }
    double L = box[0];
    int cubic = box[1] == L && box[2] == L;
    c->r_max = r_max;
    c->nbin = nbin;
    c->dr = r_max / nbin;
    c->nmax = nmax;
    /* cell side h slightly above r_max, so that a window widened against
     * round-off (reach = r_max (1 + 1e-7)) still meets at most 3 columns, or
     * 4 when shifted across the y boundary (width h + 2 reach < 3 h). With
     * 3 cells per side every cell neighbours every other (nothing saved over
     * the plain loop) and 4 shifted columns would not be distinct: the cell
     * list starts at 4. The cells are cubes of a cubic box; a box of
     * unequal sides takes the plain loop. */
    double mf = floor(L / (r_max * (1.0 + 1e-6)));
    int m = mf > CORR_MAX_CELLS ? CORR_MAX_CELLS : (int)mf;
    c->m = (all_pairs || !cubic || m < 4) ? 0 : m;
    c->h = c->m ? L / c->m : 0.0;
    size_t np = nmax > 0 ? (size_t)nmax : 1, nb = (size_t)nbin;
    size_t ncell = c->m ? (size_t)c->m * (size_t)c->m * (size_t)c->m : 1;
    c->start = malloc((ncell + 1) * sizeof *c->start);
    c->id = malloc(np * sizeof *c->id);
    c->cell = malloc(np * sizeof *c->cell);
    c->px = malloc(np * sizeof *c->px);
    c->py = malloc(np * sizeof *c->py);
    c->pz = malloc(np * sizeof *c->pz);
    c->vel = malloc(np * sizeof *c->vel);
    c->ok = malloc(np * sizeof *c->ok);
    c->cnt = malloc(nb * sizeof *c->cnt);
    c->vcnt = malloc(nb * sizeof *c->vcnt);
    c->pairs = malloc(nb * sizeof *c->pairs);
    c->vpairs = malloc(nb * sizeof *c->vpairs);
    c->sum = malloc(3 * nb * sizeof *c->sum);
    c->sum2 = malloc(3 * nb * sizeof *c->sum2);
    if (!c->start || !c->id || !c->cell || !c->px || !c->py || !c->pz || !c->vel || !c->ok ||
        !c->cnt || !c->vcnt ||
        !c->pairs ||
        !c->vpairs || !c->sum || !c->sum2 || bin_tables(c) != 0) {
        rga_corr_destroy(c);
        return RG_ERR_NOMEM;
    }
    rga_corr_reset(c);
    *out = c;
    return RG_OK;
}

void rga_corr_destroy(rga_corr *c)
{
    if (!c) return;
    free(c->start);
    free(c->id);
    free(c->cell);
    free(c->px);
    free(c->py);
    free(c->pz);
    free(c->vel);
    free(c->ok);
    free(c->cnt);
    free(c->vcnt);
    free(c->pairs);
    free(c->vpairs);
    free(c->sum);
    free(c->sum2);
    free(c->thr);
    free(c->guess);
    free(c);
}

void rga_corr_reset(rga_corr *c)
{
    assert(c);
    c->nconf = c->ideal = c->nc = 0.0;
    c->c2[0] = c->c2[1] = c->c2[2] = 0.0;
    for (int k = 0; k < c->nbin; k++) c->pairs[k] = c->vpairs[k] = 0.0;
    for (int k = 0; k < 3 * c->nbin; k++) c->sum[k] = c->sum2[k] = 0.0;
}

int rga_corr_nbin(const rga_corr *c)
{
    return c->nbin;
}

int rga_corr_cells(const rga_corr *c)
{
    return c->m;
}

/* Pair (i, j) at squared distance r2 < r_max^2 into c. */
static inline void pair_in(rga_corr *c, const rg_vec3 *C, int i, int j,
                           double r2)
{
    int k = (int)(sqrt(r2) / c->dr);
    if (k >= c->nbin) k = c->nbin - 1;
    c->pairs[k] += 1.0;
    if (!C || !rgv_isfinite(C[i]) || !rgv_isfinite(C[j])) return;
    c->vpairs[k] += 1.0;
    double p[3] = {C[i].x * C[j].x, C[i].y * C[j].y, C[i].z * C[j].z};
    for (int a = 0; a < 3; a++) {
        c->sum[a * c->nbin + k] += p[a];
        c->sum2[a * c->nbin + k] += p[a] * p[a];
    }
}

static inline void pair_add(rga_corr *c, const rg_vec3 *C, int i, int j, rg_vec3 d)
{
    double r2 = rgv_norm2(d);
    if (r2 < c->r_max * c->r_max) pair_in(c, C, i, j, r2);
}

static int wrap(int i, int m)
{
    i %= m;
    return i < 0 ? i + m : i;
}

/* The cells that can hold a partner within r_max of some point of cell
 * (ax, ay, az): layers az - 1 .. az + 1, rows ay - 1 .. ay + 1 and, in a row
 * inside the box, columns ax - 1 .. ax + 1. Across the y boundary the
 * partner is seen through its shifted image (above: x + delta, below:
 * x - delta), so there the columns are those meeting the cell's x range
 * moved by -delta (top row looking up) or +delta (bottom row looking down),
 * widened by r_max + eps: up to 4 columns, distinct since m >= 4. The
 * relation is symmetric (B is listed for A iff A is listed for B, up to
 * cells further apart than r_max + eps), so visiting each listed pair of
 * cells once, from the lower index, visits every close pair once. Returns
 * the number of cells written to nb (at most 3 x 3 x 4). */
static int corr_neighbours(const rga_corr *c, int ax, int ay, int az,
                           double delta, int *nb)
{
    int m = c->m, n = 0;
    double h = c->h, reach = c->r_max * (1.0 + 1e-7);
    for (int dz = -1; dz <= 1; dz++) {
        int jz = wrap(az + dz, m);
        for (int dy = -1; dy <= 1; dy++) {
            int jy = ay + dy, x0 = ax - 1, x1 = ax + 1;
            double shift = 0.0;
            if (jy == m) {
                jy = 0;
                shift = -delta;
            } else if (jy < 0) {
                jy = m - 1;
                shift = delta;
            }
            if (shift != 0.0) {
                x0 = (int)floor((ax * h + shift - reach) / h);
                x1 = (int)floor(((ax + 1) * h + shift + reach) / h);
            }
            for (int jx = x0; jx <= x1; jx++)
                nb[n++] = wrap(jx, m) + m * (jy + m * jz);
        }
    }
    return n;
}

/* The velocity sums of one configuration into c (g's normalisation too). */
static void corr_conf(rga_corr *c, int N, const rg_vec3 *C)
{
    const double *b = c->box;
    c->nconf += 1.0;
    c->ideal += (double)N * (N - 1) / (2.0 * b[0] * b[1] * b[2]);
    if (C)
        for (int i = 0; i < N; i++) {
            if (!rgv_isfinite(C[i])) continue;
            c->c2[0] += C[i].x * C[i].x;
            c->c2[1] += C[i].y * C[i].y;
            c->c2[2] += C[i].z * C[i].z;
            c->nc += 1.0;
        }
}

/* The velocities V[N] (NULL: none) in the slot order id[N] into c->vel,
 * and bit `bit` of ok[] set where they are finite. */
static void gather(rga_corr *c, const int *id, const rg_vec3 *V, int N,
                   unsigned char *ok, unsigned char bit)
{
    if (!V) return;
    for (int s = 0; s < N; s++) {
        rg_vec3 x = V[id[s]];
        c->vel[s] = x;
        if (rgv_isfinite(x)) ok[s] |= bit;
    }
}

/* The G sums of slots (sa, sb) in bin k into c: the same sums in the same
 * order as pair_in. */
static inline void slots_in(rga_corr *c, int sa, int sb, int k)
{
    c->vcnt[k]++;
    rg_vec3 a = c->vel[sa], b = c->vel[sb];
    double px = a.x * b.x, py = a.y * b.y, pz = a.z * b.z;
    double *s = c->sum + k, *s2 = c->sum2 + k;
    size_t nb = (size_t)c->nbin;
    s[0] += px;
    s2[0] += px * px;
    s[nb] += py;
    s2[nb] += py * py;
    s[2 * nb] += pz;
    s2[2 * nb] += pz * pz;
}

/* Pair of slots at squared distance r2 < r_max^2 into c and d (d, with
 * c's bins, may be NULL): the bin found once for both; the pair counted in
 * c->cnt and, with finite velocities, in vcnt (whole numbers: added to
 * pairs[] and vpairs[] at the end of the pass, the same sums as adding 1
 * per pair). */
static inline __attribute__((always_inline)) void
pair_slots(rga_corr *c, rga_corr *d, int sa, int sb,
           double r2)
{
    int k = bin_of(c, r2);
    c->cnt[k]++;
    unsigned f = (unsigned)(c->ok[sa] & c->ok[sb]);
    if (f & 1u) slots_in(c, sa, sb, k);
    if (f & 2u) slots_in(d, sa, sb, k);
}

/* Squared distance from x to the box [lo, hi] (0 inside). */
static inline double box_gap2(rg_vec3 x, rg_vec3 lo, rg_vec3 hi)
{
    double gx = x.x < lo.x ? lo.x - x.x : x.x > hi.x ? x.x - hi.x : 0.0;
    double gy = x.y < lo.y ? lo.y - x.y : x.y > hi.y ? x.y - hi.y : 0.0;
    double gz = x.z < lo.z ? lo.z - x.z : x.z > hi.z ? x.z - hi.z : 0.0;
    return gx * gx + gy * gy + gz * gz;
}

/* Slot sa against slots sb0 .. b1 - 1: the separation pb - ra, and with
 * shifted ((x - sdel) - kxL, y - sL, z - kzL) (cell_image), squared as
 * rgv_norm2 does, and the pairs closer than r_max in slot order. SSE2 takes
 * two candidates at a time with the same IEEE operations, so the values
 * and the order of the pairs are those of the plain loop. The close pairs
 * are first listed without a branch (about one candidate in eight is one,
 * at random: a branch on it would be mispredicted), then added in their
 * order. */
#define ROW_HITS 64

/* The listed close pairs of slot sa into c and d, in their order. */
static inline __attribute__((always_inline)) void
add_hits(rga_corr *c, rga_corr *d, int sa, const int *hit, const double *hr2,
         int nh)
{
    for (int h = 0; h < nh; h++) pair_slots(c, d, sa, hit[h], hr2[h]);
}

static inline __attribute__((always_inline)) void
row_scan(rga_corr *c, rga_corr *d, int sa, rg_vec3 ra, int sb0, int b1,
         double r2max, int shifted, double sdel, double kxL, double sL,
         double kzL)
{
    int sb = sb0, hit[ROW_HITS + 2], nh = 0;
    double hr2[ROW_HITS + 2];
#ifdef __SSE2__
    __m128d rx = _mm_set1_pd(ra.x), ry = _mm_set1_pd(ra.y),
            rz = _mm_set1_pd(ra.z), cut = _mm_set1_pd(r2max);
    __m128d vsdel = _mm_set1_pd(sdel), vkxL = _mm_set1_pd(kxL),
            vsL = _mm_set1_pd(sL), vkzL = _mm_set1_pd(kzL);
    for (; sb + 1 < b1; sb += 2) {
        __m128d dx = _mm_sub_pd(_mm_loadu_pd(c->px + sb), rx);
        __m128d dy = _mm_sub_pd(_mm_loadu_pd(c->py + sb), ry);
        __m128d dz = _mm_sub_pd(_mm_loadu_pd(c->pz + sb), rz);
        if (shifted) {
            dx = _mm_sub_pd(_mm_sub_pd(dx, vsdel), vkxL);
            dy = _mm_sub_pd(dy, vsL);
            dz = _mm_sub_pd(dz, vkzL);
        }
        __m128d r2 = _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)),
                                _mm_mul_pd(dz, dz));
        int mk = _mm_movemask_pd(_mm_cmplt_pd(r2, cut));
        _mm_storel_pd(&hr2[nh], r2);
        hit[nh] = sb;
        nh += mk & 1;
        _mm_storeh_pd(&hr2[nh], r2);
        hit[nh] = sb + 1;
        nh += mk >> 1;
        if (nh >= ROW_HITS) {
            add_hits(c, d, sa, hit, hr2, nh);
            nh = 0;
        }
    }
#endif
    for (; sb < b1; sb++) {
        rg_vec3 sep = rgv_make(c->px[sb] - ra.x, c->py[sb] - ra.y,
                               c->pz[sb] - ra.z);
        if (shifted)
            sep = rgv_make((sep.x - sdel) - kxL, sep.y - sL, sep.z - kzL);
        double r2 = rgv_norm2(sep);
        hr2[nh] = r2;
        hit[nh] = sb;
        nh += r2 < r2max;
        if (nh >= ROW_HITS) { /* without SSE2 this loop takes the row */
            add_hits(c, d, sa, hit, hr2, nh);
            nh = 0;
        }
    }
    add_hits(c, d, sa, hit, hr2, nh);
}

/* The Lees-Edwards image of cell pair (A, B) that le_sep chooses for any
 * pair of their particles closer than r_max: le_sep's integers s (y image)
 * and kx, kz (x and z images) taken at the cells' centres. A close pair's
 * separation is within r_max of an image, the centres' within r_max + h
 * < L/2 (h < L/4) of the same one, so the rounding agrees; the products
 * are those le_sep forms. */
static void cell_image(const rga_corr *c, int A, int B, double delta,
                       double *sL, double *sdel, double *kxL, double *kzL)
{
    int m = c->m;
    double L = c->box[0], h = c->h, invL = c->inv[0];
    double dx = ((B % m) - (A % m)) * h, dy = ((B / m) % m - (A / m) % m) * h;
    double dz = (B / (m * m) - A / (m * m)) * h;
    int s = (dy > 0.5 * L) - (dy < -0.5 * L);
    double x1 = dx - s * delta;
    int kx = (int)(x1 * invL + 4.5) - 4, kz = (int)(dz * invL + 4.5) - 4;
    *sL = s * L;
    *sdel = s * delta;
    *kxL = kx * L;
    *kzL = kz * L;
}

static int same_box(const rga_corr *a, const rga_corr *b)
{
    return a->box[0] == b->box[0] && a->box[1] == b->box[1] &&
           a->box[2] == b->box[2];
}

/* One pass over the pairs of a configuration for c and, when d is not
 * NULL, for d too (velocities D): d has c's geometry, so the pairs and
 * separations are found once. */
static rg_status corr_add2(rga_corr *c, const rg_vec3 *C, rga_corr *d,
                            const rg_vec3 *D, int N, const rg_vec3 *r,
                            double delta)
{
    assert(c && (N == 0 || r));
    if (N < 0 || N > c->nmax || !isfinite(delta)) return RG_ERR_PARAM;
    if (d && (!same_box(d, c) || d->r_max != c->r_max || d->nbin != c->nbin ||
              d->m != c->m || N > d->nmax))
        return RG_ERR_PARAM;
    for (int i = 0; i < N; i++)
        if (!rgv_isfinite(r[i])) return RG_ERR_PARAM;
    /* the offset of the image above, in x: modulo LX */
    double L = c->box[0];
    delta -= L * floor(delta / L);
    if (delta >= L) delta = 0.0; /* round-off of a tiny negative delta */
    corr_conf(c, N, C);
    if (d) corr_conf(d, N, D);
    if (c->m == 0) {
        /* local copies: the sums written per pair cannot alias them */
        const double box[3] = {c->box[0], c->box[1], c->box[2]};
        const double inv[3] = {c->inv[0], c->inv[1], c->inv[2]};
        for (int i = 0; i < N; i++)
            for (int j = i + 1; j < N; j++) {
                rg_vec3 sep = le_sep(r[i], r[j], box, inv, delta);
                pair_add(c, C, i, j, sep);
                if (d) pair_add(d, D, i, j, sep);
            }
        return RG_OK;
    }
    /* counting sort of the particles by cell: contiguous cells (a cubic
     * box of side L) */
    int m = c->m, ncell = m * m * m;
    for (int k = 0; k <= ncell; k++) c->start[k] = 0;
    for (int i = 0; i < N; i++) {
        int k = rga_cell_coord(r[i].x, L, m) +
                m * (rga_cell_coord(r[i].y, L, m) + m * rga_cell_coord(r[i].z, L, m));
        c->cell[i] = k;
        c->start[k + 1]++;
    }
    for (int k = 0; k < ncell; k++) c->start[k + 1] += c->start[k];
    for (int i = N - 1; i >= 0; i--) {
        int slot = --c->start[c->cell[i] + 1];
        c->id[slot] = i;
        c->px[slot] = r[i].x;
        c->py[slot] = r[i].y;
        c->pz[slot] = r[i].z;
    }
    /* start[k + 1] went down once per member of cell k, to the first slot
     * of k: shift down by one */
    for (int k = 0; k < ncell; k++) c->start[k] = c->start[k + 1];
    c->start[ncell] = N;
    /* the velocities in slot order beside the positions, with their
     * finiteness decided once per particle instead of once per pair */
    memset(c->ok, 0, (size_t)N * sizeof *c->ok);
    gather(c, c->id, C, N, c->ok, 1);
    if (d) gather(d, c->id, D, N, c->ok, 2);
    for (int k = 0; k < c->nbin; k++) {
        c->cnt[k] = c->vcnt[k] = 0;
        if (d) d->vcnt[k] = 0;
    }
    int nb[36];
    double r2max = c->r_max * c->r_max, h = c->h;
    for (int A = 0; A < ncell; A++) {
        int a0 = c->start[A], a1 = c->start[A + 1];
        if (a0 == a1) continue;
        int ax = A % m, ay = (A / m) % m, az = A / (m * m);
        int nn = corr_neighbours(c, ax, ay, az, delta, nb);
        for (int q = 0; q < nn; q++) {
            int B = nb[q];
            if (B < A) continue;
            int b1 = c->start[B + 1];
            /* neighbours inside the box (no periodic or Lees-Edwards wrap,
             * m >= 4): the separation is the plain difference, the value
             * le_sep gives there to the bit; across a boundary, le_sep's
             * operations with the image of the cell pair (cell_image) */
            int bx = B % m, by = (B / m) % m, bz = B / (m * m);
            int plain = abs(ax - bx) <= 1 && abs(ay - by) <= 1 &&
                        abs(az - bz) <= 1;
            double sL = 0.0, sdel = 0.0, kxL = 0.0, kzL = 0.0;
            if (!plain) cell_image(c, A, B, delta, &sL, &sdel, &kxL, &kzL);
            /* cell B's box as seen from A (its image), widened by eps for
             * the round-off of cell membership and of the separations: a
             * particle of A further than r_max from it has no partner in B
             * (most of a corner cell's rows are skipped so; the pairs that
             * remain are visited in the same order) */
            double eps = 1e-9 * L;
            rg_vec3 lo = rgv_make(bx * h - 0.5 * L - (sdel + kxL) - eps,
                                  by * h - 0.5 * L - sL - eps,
                                  bz * h - 0.5 * L - kzL - eps);
            rg_vec3 hi = rgv_make(lo.x + h + 2 * eps, lo.y + h + 2 * eps,
                                  lo.z + h + 2 * eps);
            for (int sa = a0; sa < a1; sa++) {
                rg_vec3 ra = rgv_make(c->px[sa], c->py[sa], c->pz[sa]);
                int sb0 = B == A ? sa + 1 : c->start[B];
                if (B != A && box_gap2(ra, lo, hi) >= r2max) continue;
                if (plain) row_scan(c, d, sa, ra, sb0, b1, r2max, 0, 0, 0, 0, 0);
                else row_scan(c, d, sa, ra, sb0, b1, r2max, 1, sdel, kxL, sL, kzL);
            }
        }
    }
    for (int k = 0; k < c->nbin; k++) {
        c->pairs[k] += (double)c->cnt[k];
        c->vpairs[k] += (double)c->vcnt[k];
        if (d) d->pairs[k] += (double)c->cnt[k];
        if (d) d->vpairs[k] += (double)d->vcnt[k];
    }
    return RG_OK;
}

rg_status rga_corr_add(rga_corr *c, int N, const rg_vec3 *r,
                        const rg_vec3 *C, double delta)
{
    return corr_add2(c, C, NULL, NULL, N, r, delta);
}

rg_status rga_corr_add2(rga_corr *c, const rg_vec3 *C, rga_corr *d,
                         const rg_vec3 *D, int N, const rg_vec3 *r,
                         double delta)
{
    assert(d);
    return corr_add2(c, C, d, D, N, r, delta);
}

rg_status rga_corr_merge(rga_corr *dst, const rga_corr *src)
{
    assert(dst && src);
    if (!same_box(dst, src) || dst->r_max != src->r_max ||
        dst->nbin != src->nbin)
        return RG_ERR_PARAM;
    dst->nconf += src->nconf;
    dst->ideal += src->ideal;
    dst->nc += src->nc;
    for (int a = 0; a < 3; a++) dst->c2[a] += src->c2[a];
    for (int k = 0; k < dst->nbin; k++) {
        dst->pairs[k] += src->pairs[k];
        dst->vpairs[k] += src->vpairs[k];
    }
    for (int k = 0; k < 3 * dst->nbin; k++) {
        dst->sum[k] += src->sum[k];
        dst->sum2[k] += src->sum2[k];
    }
    return RG_OK;
}

rg_status rga_corr_result(const rga_corr *c, rga_corr_bin *out, double C2[3])
{
    assert(c && out);
    double c2[3];
    for (int a = 0; a < 3; a++) c2[a] = c->nc > 0.0 ? c->c2[a] / c->nc : (double)NAN;
    if (C2)
        for (int a = 0; a < 3; a++) C2[a] = c2[a];
    if (!(c->nconf > 0.0)) return RG_ERR_DATA;
    for (int k = 0; k < c->nbin; k++) {
        rga_corr_bin *b = &out[k];
        b->r_lo = k * c->dr;
        b->r_hi = (k + 1) * c->dr;
        b->r = 0.5 * (b->r_lo + b->r_hi);
        b->pairs = c->pairs[k];
        double shell = (4.0 * PI / 3.0) *
                       (b->r_hi * b->r_hi * b->r_hi - b->r_lo * b->r_lo * b->r_lo);
        b->ideal = c->ideal * shell;
        b->g = b->ideal > 0.0 ? b->pairs / b->ideal : (double)NAN;
        b->g_err = b->ideal > 0.0 ? sqrt(b->pairs) / b->ideal : (double)NAN;
        b->vpairs = c->vpairs[k];
        for (int a = 0; a < 3; a++) {
            double vp = b->vpairs, s = c->sum[a * c->nbin + k];
            double s2 = c->sum2[a * c->nbin + k];
            b->G[a] = vp > 0.0 ? s / vp : (double)NAN;
            double var = vp > 1.0 ? s2 / vp - b->G[a] * b->G[a] : (double)NAN;
            b->G_err[a] = vp > 1.0 ? sqrt(fmax(var, 0.0) / vp) : (double)NAN;
            b->Gn[a] = b->G[a] / c2[a];
        }
    }
    return RG_OK;
}

/* Accumulator state as doubles, for checkpoints. */
size_t rga_corr_state_len(const rga_corr *c) { return 6 + 8 * (size_t)c->nbin; }

void rga_corr_state_get(const rga_corr *c, double *p)
{
    size_t nb = (size_t)c->nbin;
    *p++ = c->nconf;
    *p++ = c->ideal;
    *p++ = c->nc;
    for (int a = 0; a < 3; a++) *p++ = c->c2[a];
    memcpy(p, c->pairs, nb * sizeof *p);
    memcpy(p + nb, c->vpairs, nb * sizeof *p);
    memcpy(p + 2 * nb, c->sum, 3 * nb * sizeof *p);
    memcpy(p + 5 * nb, c->sum2, 3 * nb * sizeof *p);
}

void rga_corr_state_set(rga_corr *c, const double *p)
{
    size_t nb = (size_t)c->nbin;
    c->nconf = *p++;
    c->ideal = *p++;
    c->nc = *p++;
    for (int a = 0; a < 3; a++) c->c2[a] = *p++;
    memcpy(c->pairs, p, nb * sizeof *p);
    memcpy(c->vpairs, p + nb, nb * sizeof *p);
    memcpy(c->sum, p + 2 * nb, 3 * nb * sizeof *p);
    memcpy(c->sum2, p + 5 * nb, 3 * nb * sizeof *p);
}
