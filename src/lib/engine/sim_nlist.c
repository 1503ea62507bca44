/*
 * sim_nlist.c - the neighbour lists' storage (prefix rgsi_nl_): each
 * particle's shell centre and the list of the particles whose shells
 * overlap its own, built from the cells of the centres, kept symmetric
 * (j in i's list with image c exactly when i is in j's with 26 - c), grown
 * when a list would overflow, and re-ordered with the particles. The
 * lists' pair tests are in sim_kernels.h, their events in sim.c.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_impl.h"

static int nl_tmp_room(rg_sim *s, int m);

/* Give every list room for cap entries (rows moved in place, the last
 * first); 0, or -1 out of memory (the lists are then unchanged). */
int rgsi_nl_grow(rg_sim *s, int cap)
{
    if (cap <= s->nl_cap) return 0;
    /* rgsi_nl_permute moves a row through the scratch list */
    if (nl_tmp_room(s, cap) != 0) return -1;
    size_t n = (size_t)s->N, old = (size_t)s->nl_cap, c = (size_t)cap;
    uint32_t *l = realloc(s->nl_list, n * c * sizeof *l);
    if (!l) return -1;
    for (size_t i = n; i-- > 0;)
        memmove(l + i * c, l + i * old, (size_t)s->nl_n[i] * sizeof *l);
    s->nl_list = l;
    s->nl_cap = cap;
    return 0;
}

/* room for m entries in the scratch list */
static int nl_tmp_room(rg_sim *s, int m)
{
    if (m <= s->nl_tmpcap) return 0;
    int cap = 2 * m;
    uint32_t *t = realloc(s->nl_tmp, (size_t)cap * sizeof *t);
    if (!t) return -1;
    s->nl_tmp = t;
    s->nl_tmpcap = cap;
    return 0;
}

/* The shells of i (centre ci) and j (seen through the image of shift im)
 * overlap: their centres are closer than rad_i + rad_j + 2 skin (r2: the
 * square of that for one species). */
static inline int nl_overlap(const rg_sim *s, rg_vec3 ci, double radi, int j,
                             const double *im, double r2)
{
    rg_vec3 cj = s->nl_ctr[j];
    rg_vec3 d = rgv_make(cj.x + im[0] - ci.x, cj.y + im[1] - ci.y,
                         cj.z + im[2] - ci.z);
    if (s->mixed) {
        double r = radi + s->rad[j] + 2.0 * s->nl_skin;
        r2 = r * r;
    }
    return rgv_norm2(d) < r2;
}

/* Gather into nl_tmp the particles (other than i, and with only_above
 * those above i) whose shells overlap i's, from the 27 cells around i's
 * centre cell; returns how many, or -1 out of memory. */
int rgsi_nl_gather(rg_sim *s, int i, int only_above)
{
    int idx[3], m = 0;
    cell_coords(&s->pt[i], idx);
    rg_vec3 ci = s->nl_ctr[i];
    double radi = s->mixed ? s->rad[i] : 0.0, r = 1.0 + 2.0 * s->nl_skin;
    int first[27], imgs[27], n = 0;
    for (int dz = -1; dz <= 1; dz++) {
        int wz, z = wrap_cell(s, 2, idx[2] + dz, &wz);
        for (int dy = -1; dy <= 1; dy++) {
            int wy, y = wrap_cell(s, 1, idx[1] + dy, &wy);
            for (int dx = -1; dx <= 1; dx++) {
                int wx, x = wrap_cell(s, 0, idx[0] + dx, &wx);
                first[n] = s->head[cell_of(x, y, z, s->nc)];
                imgs[n++] = (wx + 1) + 3 * (wy + 1) + 9 * (wz + 1);
            }
        }
    }
    /* the cells' first particles and then their second ones fetched all
     * at once, before the walk: walking list after list would wait on
     * each load in turn, a cache miss each at large N (docs/bench.md); an
     * empty cell fetches i's own, at hand */
    for (int k = 0; k < 27; k++) {
        int j = first[k] >= 0 ? first[k] : i;
        __builtin_prefetch(&s->nl_ctr[j]);
        __builtin_prefetch(&s->next[j]);
    }
    for (int k = 0; k < 27; k++) {
        int j = first[k] >= 0 ? s->next[first[k]] : -1;
        j = j >= 0 ? j : i;
        __builtin_prefetch(&s->nl_ctr[j]);
        __builtin_prefetch(&s->next[j]);
    }
    for (int k = 0; k < 27; k++) {
        int img = imgs[k];
        const double *im = s->nl_img[img];
        for (int j = first[k]; j >= 0; j = s->next[j]) {
            if (m == s->nl_tmpcap && nl_tmp_room(s, m + 1) != 0)
                return -1;
            /* without a branch on the outcome (a coin toss) */
            s->nl_tmp[m] = (uint32_t)j | (uint32_t)img << NL_SHIFT;
            m += (j != i) & (!only_above | (j > i)) &
                 nl_overlap(s, ci, radi, j, im, r * r);
        }
    }
    return m;
}

/* Add the m entries of nl_tmp to i's list and i to each of theirs, growing
 * the lists when one would overflow; 0, or -1 out of memory. */
int rgsi_nl_link(rg_sim *s, int i, int m)
{
    int need = s->nl_n[i] + m;
    for (int k = 0; k < m; k++) {
        int j = (int)(s->nl_tmp[k] & NL_ID);
        if (s->nl_n[j] + 1 > need) need = s->nl_n[j] + 1;
    }
    if (need > s->nl_cap && rgsi_nl_grow(s, need + need / 8 + 2) != 0) return -1;
    size_t cap = (size_t)s->nl_cap;
    uint32_t *li = s->nl_list + (size_t)i * cap;
    for (int k = 0; k < m; k++) {
        uint32_t e = s->nl_tmp[k];
        int j = (int)(e & NL_ID);
        uint32_t back = (uint32_t)i | (26u - (e >> NL_SHIFT)) << NL_SHIFT;
        li[s->nl_n[i]++] = e;
        s->nl_list[(size_t)j * cap + (size_t)s->nl_n[j]++] = back;
    }
    return 0;
}

/* Every list from scratch (the centres and cells set): each pair once. */
int rgsi_nl_build_all(rg_sim *s)
{
    for (int i = 0; i < s->N; i++) s->nl_n[i] = 0;
    for (int i = 0; i < s->N; i++) {
        int m = rgsi_nl_gather(s, i, 1);
        if (m < 0 || rgsi_nl_link(s, i, m) != 0) return -1;
    }
    return 0;
}

/* the neighbour lists in the new order: their rows and centres moved as
 * the particles, their entries renamed (inv: old slot -> new); rows 0:
 * the lists are empty (not yet built), and only the centres move */
void rgsi_nl_permute(rg_sim *s, const int *perm, const int *inv, int rows)
{
    int N = s->N;
    size_t cap = (size_t)s->nl_cap;
    for (int i = 0; i < N; i++) {
        uint32_t *li = s->nl_list + (size_t)i * cap;
        for (int k = 0; k < s->nl_n[i]; k++)
            li[k] = (li[k] & ~NL_ID) | (uint32_t)inv[li[k] & NL_ID];
    }
    unsigned char tmp[sizeof(rg_vec3)];
    permute(s->nl_ctr, sizeof *s->nl_ctr, perm, N, s->seen, tmp);
    permute(s->nl_n, sizeof *s->nl_n, perm, N, s->seen, tmp);
    if (!rows) return;
    /* rows: through the scratch list, which holds one row */
    /* it has room (rgsi_nl_grow) */
    if (nl_tmp_room(s, (int)cap) != 0) return;
    memset(s->seen, 0, (size_t)N / 8 + 1);
    unsigned char *b = (unsigned char *)s->nl_list, *t = (unsigned char *)s->nl_tmp;
    size_t row = cap * sizeof *s->nl_list;
    for (int k = 0; k < N; k++) {
        if (s->seen[k >> 3] & (1u << (k & 7))) continue;
        memcpy(t, b + (size_t)k * row, row);
        int j = k;
        for (;;) {
            s->seen[j >> 3] |= (unsigned char)(1u << (j & 7));
            int src = perm[j];
            if (src == k) {
                memcpy(b + (size_t)j * row, t, row);
                break;
            }
            memcpy(b + (size_t)j * row, b + (size_t)src * row, row);
            j = src;
        }
    }
}

#ifndef RG_NL_SKIN
#define RG_NL_SKIN 0.3 /* the shell beyond the radius, in d (docs/bench.md) */
#endif

/* Neighbour lists or not (rg_params.nlist; never under shear): if so, the
 * cells hold shell centres and must be as wide as the largest shell pair,
 * dmax + 2 skin (wmin raised to that), at least 3 to a side. */
void rgsi_nl_choose(rg_sim *s, const rg_params *p, double *wmin)
{
    int want = p->nlist > 0 || (p->nlist == 0 && p->phi >= RG_NLIST_PHI);
    double wn = (s->mixed ? s->dmax : 1.0) + 2.0 * RG_NL_SKIN;
    s->nl = want && p->shear == 0.0 &&
            floor(fmin(s->L[0], fmin(s->L[1], s->L[2])) /
                  (wn * (1.0 + 1e-12))) >= 3.0;
    if (!s->nl) return;
    s->nl_skin = RG_NL_SKIN;
    double ex = RG_NL_SKIN * (1.0 - 1e-6); /* round-off margin */
    s->nl_exit2 = ex * ex;
    if (p->cell == 0.0 || *wmin < wn) *wmin = wn;
}

/* the neighbour lists' arrays and image shifts; 0, or -1 out of memory */
int rgsi_nl_alloc(rg_sim *s)
{
    size_t n = (size_t)s->N;
    double dens = s->N / (s->L[0] * s->L[1] * s->L[2]), r = 1.0 + 2.0 * s->nl_skin;
    if (s->mixed) r = s->dmax + 2.0 * s->nl_skin;
    /* room for twice the mean number of shells around one: grows if not */
    double mean = dens * (4.0 * M_PI / 3.0) * r * r * r;
    s->nl_cap = (int)(1.0 * mean) + 4;
    s->nl_ctr = malloc(n * sizeof *s->nl_ctr);
    s->nl_n = calloc(n, sizeof *s->nl_n);
    s->nl_list = malloc(n * (size_t)s->nl_cap * sizeof *s->nl_list);
    if (!s->nl_ctr || !s->nl_n || !s->nl_list ||
        nl_tmp_room(s, s->nl_cap) != 0)
        return -1;
    for (int c = 0; c < 27; c++) {
        s->nl_img[c][0] = (c % 3 - 1) * s->L[0];
        s->nl_img[c][1] = (c / 3 % 3 - 1) * s->L[1];
        s->nl_img[c][2] = (c / 9 - 1) * s->L[2];
        s->nl_img[c][3] = 0.0;
    }
    return 0;
}

