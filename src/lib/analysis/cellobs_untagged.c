/*
 * cellobs_untagged.c - the untagged saved state of the cell-wise observer, read
 * by rewriting it as the framed one (cellobs_impl.h, rgco_untagged_frame).
 *
 * The untagged state is one stream: the count n of configurations, the
 * correlation passes, the series (t, Lambda, T, theta each), the
 * histograms of cos^2 Psi, cos Psi and phi, the cell-wise correlation
 * accumulator (with the pass), and after a first configuration the VDF
 * scales of C and Omega, T1 and theta1, the histograms of T and theta, the
 * VDF blocks and the profile's correlation accumulator. A mixture's part
 * may follow behind the tag 1SPECIES; a state without it is read without
 * per-species results, so the reader probes for the tag and rewinds when
 * it is not there. Each piece is copied as it is into its observable's
 * record, whose layout is the same; the observables check the counts.
 */
#include <stdio.h>

#include "cellobs.h"
#include "cellobs_impl.h"

typedef struct {
    size_t at, len; /* a piece of the input */
} piece;

/* Skip a counted block of doubles; 0 when it does not fit. */
static int skip_block(rgw_in *in)
{
    uint64_t n = rgw_get_u64(in);
    if (in->bad || n > (in->len - in->pos) / sizeof(double)) {
        in->bad = 1;
        return 0;
    }
    in->pos += (size_t)n * sizeof(double);
    return 1;
}

static piece span(size_t from, const rgw_in *in)
{
    piece p = {from, in->pos - from};
    return p;
}

/* One record of pieces of src into w: tag, byte length, the pieces. */
static void record(rgw_out *w, uint64_t tag, const unsigned char *src,
                   const piece *p, int np)
{
    size_t len = 0;
    for (int i = 0; i < np; i++) len += p[i].len;
    rgw_u64(w, tag);
    rgw_u64(w, len);
    for (int i = 0; i < np; i++) rgw_put(w, src + p[i].at, p[i].len);
}

/* The pieces of the untagged state: cells (series to phi, T1 to theta),
 * vdf (scales, blocks), corr (passes, cell-wise, profile), species. */
typedef struct {
    uint64_t n;
    piece cells[2], vdf[2], corr[3], species;
    int ncells, nvdf, ncorr, has_species;
} layout;

static int parse(rgw_in *in, int corr, int ns, int blocks, size_t cap,
                 layout *l)
{
    memset(l, 0, sizeof *l);
    l->n = rgw_get_u64(in);
    size_t at = in->pos;
    uint64_t cn = rgw_get_u64(in);
    if (in->bad || l->n > (uint64_t)1e12 || cn > l->n) return 0;
    l->corr[0] = span(at, in);
    size_t m = l->n < cap ? (size_t)l->n : cap;
    at = in->pos;
    if (m > (in->len - in->pos) / 32 || !rgw_take(in, m * 32)) return 0;
    if (!skip_block(in) || !skip_block(in) || !skip_block(in)) return 0;
    l->cells[0] = span(at, in);
    l->ncells = 1;
    l->ncorr = 1;
    if (corr) {
        at = in->pos;
        if (!skip_block(in)) return 0;
        l->corr[l->ncorr++] = span(at, in);
    }
    if (l->n > 0) {
        at = in->pos;
        if (!rgw_take(in, 48)) return 0;
        l->vdf[0] = span(at, in);
        at = in->pos;
        if (!rgw_take(in, 16) || !skip_block(in) || !skip_block(in)) return 0;
        l->cells[l->ncells++] = span(at, in);
        at = in->pos;
        for (int b = 0; b < 2 * blocks; b++)
            if (!skip_block(in)) return 0;
        l->vdf[1] = span(at, in);
        l->nvdf = 2;
        if (corr) {
            at = in->pos;
            if (!skip_block(in)) return 0;
            l->corr[l->ncorr++] = span(at, in);
        }
    }
    if (ns == 0) return 1;
    at = in->pos;
    if (rgw_get_u64(in) != RGCO_TAG_SPECIES || in->bad) {
        in->pos = at; /* no species' part: the rest is someone else's */
        in->bad = 0;
        return 1;
    }
    size_t from = in->pos;
    if (rgw_get_u64(in) != (uint64_t)ns) return 0;
    if (m > (in->len - in->pos) / (24 * (size_t)ns) ||
        !rgw_take(in, 24 * (size_t)ns * m))
        return 0;
    if (l->n > 0)
        for (int a = 0; a < ns; a++) {
            if (!rgw_take(in, 48)) return 0;
            for (int b = 0; b < 2 * blocks; b++)
                if (!skip_block(in)) return 0;
        }
    l->species = span(from, in);
    l->has_species = 1;
    return !in->bad;
}

static void emit(rgw_out *w, const unsigned char *src, const layout *l,
                 int corr)
{
    rgw_u64(w, RGCO_STATE_MAGIC);
    rgw_u64(w, l->n);
    rgw_u64(w, (uint64_t)(2 + (corr != 0) + l->has_species));
    record(w, RGCO_TAG_CELLS, src, l->cells, l->ncells);
    record(w, RGCO_TAG_VDF, src, l->vdf, l->nvdf);
    if (corr) record(w, RGCO_TAG_CORR, src, l->corr, l->ncorr);
    if (l->has_species) record(w, RGCO_TAG_SPECIES, src, &l->species, 1);
}

rg_status rgco_untagged_frame(rgw_in *in, int corr, int ns, int blocks,
                              size_t cap, unsigned char **out,
                              size_t *outlen, char *err, size_t len)
{
    layout l;
    *out = NULL;
    if (!parse(in, corr, ns, blocks, cap, &l)) {
        snprintf(err, len, "corrupt cell-observer state");
        return RG_ERR_FORMAT;
    }
    rgw_out w = {NULL, 0};
    emit(&w, in->buf, &l, corr);
    w.buf = malloc(w.pos);
    if (!w.buf) {
        snprintf(err, len, "cell observer: out of memory");
        return RG_ERR_NOMEM;
    }
    *outlen = w.pos;
    w.pos = 0;
    emit(&w, in->buf, &l, corr);
    *out = w.buf;
    return RG_OK;
}
