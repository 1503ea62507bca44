/*
 * sim_raw.c - the engine's raw state, for checkpoints (rgs_raw_*): the
 * blob holds every scalar of the clock and counters and every
 * per-particle and per-cell array as it is in memory, so that restoring
 * it gives back the very same future. A read checks sizes, ranges and
 * links before anything follows them, then runs the checker.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "equeue.h"
#include "sim_impl.h"

/* The blob: a fixed header of scalars, then every per-particle and
 * per-cell array as it is in memory. Restoring it gives back the very same
 * future (cell-list order and event times included), so a resumed run is
 * bit-identical to one never interrupted. */
typedef struct {
    uint64_t magic;     /* RAW_MAGIC */
    uint64_t N, ncell;  /* sizes the arrays must have */
    double L, w;        /* the box's x side and x cells it was made for
                           (the other sides come with the run's
                           parameters, and ncell) */
    double t, t_base, t_ref;
    int64_t kwin;
    uint64_t ncoll, nevent, next_sort;
    uint64_t nslide;    /* formats 3 and N (format 2 ends before it) */
} raw_header;

#define RAW_MAGIC 0x3357415253475231ULL    /* "1RGSRAW3" */
/* Format 2: the same without nslide; it holds runs of constant beta, in
 * which nothing slides. */
#define RAW_MAGIC_V2 0x3257415253475231ULL /* "1RGSRAW2" */
#define RAW_HEADER_V2 offsetof(raw_header, nslide)
/* The neighbour lists' engine (rgs_nlist): format 3's blob with this
 * magic, then the lists' capacity (u64), centres, lengths and rows. */
#define RAW_MAGIC_NL 0x4e57415253475231ULL /* "1RGSRAWN" */

/* Walled or driven gases: after the queue's times, the wall collisions
 * (u64), the walls' and kicks' generator (four u64), the energy the kicks
 * put in (f64) and the floor's offset in the falling frame (f64); under
 * gravity along x or z then the lab origin's offset in the falling frame,
 * gravity's work of the earlier frames and this frame's sum of wall
 * impulses times time (three f64). */
#define RAW_WALLS_SIZE(s) (((s)->gside > 0.0 ? 10 : 7) * sizeof(uint64_t))
#define RAW_HAS_WALLS(s) ((s)->walls || (s)->drive > 0.0)

static unsigned char *raw_walls_put(const rg_sim *s, unsigned char *p)
{
    memcpy(p, &s->nwall, sizeof s->nwall);
    memcpy(p + sizeof s->nwall, s->wrng.s, sizeof s->wrng.s);
    memcpy(p + 5 * sizeof(uint64_t), &s->drive_in, sizeof s->drive_in);
    memcpy(p + 6 * sizeof(uint64_t), &s->yfall, sizeof s->yfall);
    if (s->gside > 0.0) {
        memcpy(p + 7 * sizeof(uint64_t), &s->sfall, sizeof s->sfall);
        memcpy(p + 8 * sizeof(uint64_t), &s->gwork, sizeof s->gwork);
        memcpy(p + 9 * sizeof(uint64_t), &s->gjt, sizeof s->gjt);
    }
    return p + RAW_WALLS_SIZE(s);
}

static const unsigned char *raw_walls_get(rg_sim *s, const unsigned char *p,
                                          char *err, size_t errlen)
{
    memcpy(&s->nwall, p, sizeof s->nwall);
    memcpy(s->wrng.s, p + sizeof s->nwall, sizeof s->wrng.s);
    memcpy(&s->drive_in, p + 5 * sizeof(uint64_t), sizeof s->drive_in);
    memcpy(&s->yfall, p + 6 * sizeof(uint64_t), sizeof s->yfall);
    if (s->gside > 0.0) {
        memcpy(&s->sfall, p + 7 * sizeof(uint64_t), sizeof s->sfall);
        memcpy(&s->gwork, p + 8 * sizeof(uint64_t), sizeof s->gwork);
        memcpy(&s->gjt, p + 9 * sizeof(uint64_t), sizeof s->gjt);
    }
    if (!(s->wrng.s[0] | s->wrng.s[1] | s->wrng.s[2] | s->wrng.s[3]) ||
        !isfinite(s->drive_in) || !(s->yfall >= 0.0 && s->yfall < s->L[1]) ||
        !(s->sfall >= 0.0 && s->sfall < s->L[s->gax]) ||
        !isfinite(s->gwork + s->gjt)) {
        snprintf(err, errlen, "engine state has a corrupt wall generator");
        return NULL;
    }
    return p + RAW_WALLS_SIZE(s);
}

/* bytes of the lists' part for capacity cap */
static size_t raw_nl_size(const rg_sim *s, size_t cap)
{
    size_t n = (size_t)s->N;
    return sizeof(uint64_t) +
           n * (sizeof *s->nl_ctr + sizeof *s->nl_n + cap * sizeof *s->nl_list);
}

/* One per-particle array of the blob: N elements of elem bytes, stride
 * bytes apart in memory. The fields of the event records are written as
 * arrays of their own, so the blob does not depend on the record layout. */
typedef struct {
    unsigned char *base; /* the first element */
    size_t elem, stride;
} raw_array;

#define RAW_NARRAY 10
static size_t raw_arrays(const rg_sim *s, raw_array a[RAW_NARRAY])
{
#define RAW_PLAIN(k, p)                                                     \
    a[k] = (raw_array){(unsigned char *)(p), sizeof *(p), sizeof *(p)}
#define RAW_FIELD(k, f)                                                     \
    a[k] = (raw_array){(unsigned char *)&s->ev[0].f, sizeof s->ev[0].f,     \
                       sizeof *s->ev}
    RAW_PLAIN(0, s->pt);
    RAW_PLAIN(1, s->spin);
    RAW_FIELD(2, coll_t);
    RAW_FIELD(3, partner);
    RAW_FIELD(4, pcount);
    RAW_FIELD(5, cross_t);
    RAW_FIELD(6, cross_dir);
    RAW_PLAIN(7, s->next);
    RAW_PLAIN(8, s->last_coll);
    RAW_PLAIN(9, s->orig);
#undef RAW_PLAIN
#undef RAW_FIELD
    return RAW_NARRAY;
}

/* copy array a (n elements) into the blob at p; returns the end */
static unsigned char *raw_put(unsigned char *p, const raw_array *a, size_t n)
{
    if (a->elem == a->stride) {
        memcpy(p, a->base, n * a->elem);
        return p + n * a->elem;
    }
    for (size_t i = 0; i < n; i++, p += a->elem)
        memcpy(p, a->base + i * a->stride, a->elem);
    return p;
}

/* copy array a (n elements) from the blob at p; returns the end */
static const unsigned char *raw_get(const unsigned char *p,
                                    const raw_array *a, size_t n)
{
    if (a->elem == a->stride) {
        memcpy(a->base, p, n * a->elem);
        return p + n * a->elem;
    }
    for (size_t i = 0; i < n; i++, p += a->elem)
        memcpy(a->base + i * a->stride, p, a->elem);
    return p;
}

size_t rgs_raw_size(const rg_sim *s)
{
    raw_array arr[RAW_NARRAY];
    size_t total = sizeof(raw_header);
    size_t k = raw_arrays(s, arr);
    for (size_t a = 0; a < k; a++) total += (size_t)s->N * arr[a].elem;
    total += (size_t)s->N * sizeof *s->prev;
    total += (size_t)s->ncell * sizeof *s->head;
    total += (size_t)(s->N + 1) * sizeof(double); /* queue times */
    if (s->nl) total += raw_nl_size(s, (size_t)s->nl_cap);
    if (RAW_HAS_WALLS(s)) total += RAW_WALLS_SIZE(s);
    return total;
}

void rgs_raw_write(const rg_sim *s, void *buf)
{
    raw_header h = {s->nl ? RAW_MAGIC_NL : RAW_MAGIC, (uint64_t)s->N, (uint64_t)s->ncell, s->L[0], s->w[0],
                    s->t, s->t_base, s->t_ref, s->kwin, s->ncoll, s->nevent,
                    s->next_sort, s->nslide};
    unsigned char *p = buf;
    memcpy(p, &h, sizeof h);
    p += sizeof h;
    raw_array arr[RAW_NARRAY];
    size_t k = raw_arrays(s, arr);
    for (size_t a = 0; a < k; a++) p = raw_put(p, &arr[a], (size_t)s->N);
    /* each particle's predecessor in its cell list (-1 first): the format
     * holds the array, the engine's singly linked lists derive it */
    for (int c = 0; c < s->ncell; c++)
        for (int i = s->head[c], pr = -1; i >= 0; pr = i, i = s->next[i])
            memcpy(p + (size_t)i * sizeof pr, &pr, sizeof pr);
    p += (size_t)s->N * sizeof *s->prev;
    memcpy(p, s->head, (size_t)s->ncell * sizeof *s->head);
    p += (size_t)s->ncell * sizeof *s->head;
    for (int id = 0; id <= s->N; id++) {
        double t = rgq_time(s->q, id);
        memcpy(p, &t, sizeof t);
        p += sizeof t;
    }
    if (RAW_HAS_WALLS(s)) p = raw_walls_put(s, p);
    if (!s->nl) return;
    size_t n = (size_t)s->N;
    uint64_t cap = (uint64_t)s->nl_cap;
    memcpy(p, &cap, sizeof cap);
    p += sizeof cap;
    memcpy(p, s->nl_ctr, n * sizeof *s->nl_ctr);
    p += n * sizeof *s->nl_ctr;
    memcpy(p, s->nl_n, n * sizeof *s->nl_n);
    p += n * sizeof *s->nl_n;
    memcpy(p, s->nl_list, n * (size_t)s->nl_cap * sizeof *s->nl_list);
}

/* the lists' part of a blob (capacity cap, at least the engine's) */
static rg_status raw_nl_read(rg_sim *s, const unsigned char *p, size_t cap,
                             char *err, size_t errlen)
{
    size_t n = (size_t)s->N;
    p += sizeof(uint64_t);
    memcpy(s->nl_ctr, p, n * sizeof *s->nl_ctr);
    p += n * sizeof *s->nl_ctr;
    memcpy(s->nl_n, p, n * sizeof *s->nl_n);
    p += n * sizeof *s->nl_n;
    s->nl_cap = (int)cap; /* rgsi_nl_grow made room for it */
    memcpy(s->nl_list, p, n * cap * sizeof *s->nl_list);
    for (size_t i = 0; i < n; i++) {
        rg_vec3 c = s->nl_ctr[i];
        if (s->nl_n[i] < 0 || (size_t)s->nl_n[i] > cap ||
            !(c.x >= 0.0 && c.x <= s->L[0] && c.y >= 0.0 && c.y <= s->L[1] &&
              c.z >= 0.0 && c.z <= s->L[2]) ||
            s->ev[i].cross_dir != -1) {
            snprintf(err, errlen, "engine state has a corrupt neighbour list "
                                  "%zu", i);
            return RG_ERR_STATE;
        }
        /* entries in range before rgs_check follows them */
        for (int k = 0; k < s->nl_n[i]; k++) {
            uint32_t e = s->nl_list[i * cap + (size_t)k];
            if ((e & NL_ID) >= (uint32_t)s->N || (e >> NL_SHIFT) > 26) {
                snprintf(err, errlen, "engine state has a corrupt neighbour "
                                      "list %zu", i);
                return RG_ERR_STATE;
            }
        }
    }
    return RG_OK;
}

int rgs_raw_nlist(const void *buf, size_t len)
{
    uint64_t magic = 0;
    if (len >= sizeof magic) memcpy(&magic, buf, sizeof magic);
    return magic == RAW_MAGIC_NL;
}

/* The blob's format (magic) against the engine, and its length: the
 * header's length in *hlen, the lists' capacity in *nlcap (the lists
 * grown to it). */
static rg_status raw_sizes(rg_sim *s, const void *buf, size_t len,
                           size_t *hlen, uint64_t *nlcap, char *err,
                           size_t errlen)
{
    uint64_t magic = 0;
    if (len >= sizeof magic) memcpy(&magic, buf, sizeof magic);
    /* format 2: a shorter header */
    *hlen = magic == RAW_MAGIC_V2 ? RAW_HEADER_V2 : sizeof(raw_header);
    if ((magic == RAW_MAGIC_NL) != (s->nl != 0)) {
        snprintf(err, errlen, "engine state is %s neighbour lists, the "
                              "engine %s",
                 magic == RAW_MAGIC_NL ? "with" : "without",
                 s->nl ? "has them" : "has none");
        return RG_ERR_STATE;
    }
    size_t want = rgs_raw_size(s) - sizeof(raw_header) + *hlen;
    *nlcap = 0;
    if (s->nl) { /* the blob's capacity may have grown */
        size_t base = want - raw_nl_size(s, (size_t)s->nl_cap);
        if (len >= base + sizeof *nlcap)
            memcpy(nlcap, (const unsigned char *)buf + base, sizeof *nlcap);
        if (*nlcap < 1 || *nlcap > 1000000 ||
            rgsi_nl_grow(s, (int)*nlcap) != 0) {
            snprintf(err, errlen, "engine state has a corrupt neighbour list "
                                  "capacity");
            return RG_ERR_STATE;
        }
        want = base + raw_nl_size(s, (size_t)*nlcap);
    }
    if (len != want) {
        snprintf(err, errlen, "engine state has %zu bytes, expected %zu", len,
                 want);
        return RG_ERR_STATE;
    }
    return RG_OK;
}

/* The header (hlen bytes at p) checked against the engine, and the clock
 * and counters set from it. */
static rg_status raw_header_read(rg_sim *s, const unsigned char *p,
                                 size_t hlen, char *err, size_t errlen)
{
    raw_header h;
    memset(&h, 0, sizeof h);
    memcpy(&h, p, hlen);
    if (h.magic == RAW_MAGIC_V2) {
        if (s->friction) {
            snprintf(err, errlen, "engine state of format 2 (before "
                                  "friction) for a run with finite mu");
            return RG_ERR_STATE;
        }
        h.magic = RAW_MAGIC, h.nslide = 0;
    }
    if (h.magic == RAW_MAGIC_NL) h.magic = RAW_MAGIC; /* raw_sizes checked */
    if (h.magic != RAW_MAGIC || h.N != (uint64_t)s->N ||
        h.ncell != (uint64_t)s->ncell || h.L != s->L[0] || h.w != s->w[0]) {
        snprintf(err, errlen, "engine state is for another system");
        return RG_ERR_STATE;
    }
    if (!(isfinite(h.t) && isfinite(h.t_base) && isfinite(h.t_ref)) ||
        h.kwin < 0 || h.kwin >= 2 * s->nc[0] || h.nslide > h.ncoll) {
        snprintf(err, errlen, "engine state has a corrupt clock");
        return RG_ERR_STATE;
    }
    s->t = h.t;
    s->t_base = h.t_base;
    s->t_ref = h.t_ref;
    s->kwin = (int)h.kwin;
    rgsi_xtab_build(s);
    s->ncoll = h.ncoll;
    s->nslide = h.nslide;
    s->nevent = h.nevent;
    s->next_sort = h.next_sort;
    return RG_OK;
}

/* Every index of the arrays read in range, the public ids a permutation
 * of 0..N-1, and the predecessors the blob holds (s->prev) in agreement
 * with the cell lists, which hold at most N particles in all. */
static rg_status raw_links_check(rg_sim *s, char *err, size_t errlen)
{
    for (int i = 0; i < s->N; i++) {
        int idx[3];
        cell_coords(&s->pt[i], idx);
        int pa = s->ev[i].partner;
        if (idx[0] >= s->nc[0] || idx[1] >= s->nc[1] || idx[2] >= s->nc[2] ||
            s->next[i] < -1 || s->next[i] >= s->N || s->prev[i] < -1 ||
            s->prev[i] >= s->N || pa < partner_min(s) ||
            pa >= s->N || pa == i ||
            s->ev[i].cross_dir < -1 || s->ev[i].cross_dir > 5 ||
            (!s->nl && s->ev[i].cross_dir < 0 &&
             s->ev[i].cross_t < HUGE_VAL) ||
            s->orig[i] < 0 || s->orig[i] >= s->N) {
            snprintf(err, errlen, "engine state has a corrupt particle %d", i);
            return RG_ERR_STATE;
        }
    }
    /* seen[] is free scratch here */
    memset(s->seen, 0, (size_t)s->N / 8 + 1);
    for (int i = 0; i < s->N; i++) {
        int o = s->orig[i];
        if (s->seen[o >> 3] & (1u << (o & 7))) {
            snprintf(err, errlen, "engine state repeats particle id %d", o);
            return RG_ERR_STATE;
        }
        s->seen[o >> 3] |= (unsigned char)(1u << (o & 7));
    }
    for (int c = 0; c < s->ncell; c++)
        if (s->head[c] < -1 || s->head[c] >= s->N) {
            snprintf(err, errlen, "engine state has a corrupt cell %d", c);
            return RG_ERR_STATE;
        }
    int listed = 0;
    for (int c = 0; c < s->ncell; c++)
        for (int i = s->head[c], pr = -1; i >= 0; pr = i, i = s->next[i])
            if (s->prev[i] != pr || ++listed > s->N) {
                snprintf(err, errlen, "engine state has a corrupt cell %d", c);
                return RG_ERR_STATE;
            }
    return RG_OK;
}

rg_status rgs_raw_read(rg_sim *s, const void *buf, size_t len, char *err,
                       size_t errlen)
{
    size_t hlen;
    uint64_t nlcap;
    if (raw_sizes(s, buf, len, &hlen, &nlcap, err, errlen) != RG_OK ||
        raw_header_read(s, buf, hlen, err, errlen) != RG_OK)
        return RG_ERR_STATE;
    const unsigned char *p = (const unsigned char *)buf + hlen;
    raw_array arr[RAW_NARRAY];
    size_t k = raw_arrays(s, arr);
    for (size_t a = 0; a < k; a++) p = raw_get(p, &arr[a], (size_t)s->N);
    memcpy(s->prev, p, (size_t)s->N * sizeof *s->prev);
    p += (size_t)s->N * sizeof *s->prev;
    memcpy(s->head, p, (size_t)s->ncell * sizeof *s->head);
    p += (size_t)s->ncell * sizeof *s->head;
    if (raw_links_check(s, err, errlen) != RG_OK) return RG_ERR_STATE;
    /* mixtures: each slot's species and radius follow from its public id
     * (the blob does not hold them; the parameters do) */
    if (s->mixed)
        for (int i = 0; i < s->N; i++) rgsi_set_slot(s, i, s->orig[i]);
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
    if (RAW_HAS_WALLS(s) && !(p = raw_walls_get(s, p, err, errlen)))
        return RG_ERR_STATE;
    if (s->nl && raw_nl_read(s, p, (size_t)nlcap, err, errlen) != RG_OK)
        return RG_ERR_STATE;
    char msg[256];
    if (rgs_check(s, msg, sizeof msg) != 0) {
        snprintf(err, errlen, "engine state is inconsistent: %s", msg);
        return RG_ERR_STATE;
    }
    return RG_OK;
}
