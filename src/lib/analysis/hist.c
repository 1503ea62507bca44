/*
 * hist.c - fixed-range histograms (see hist.h).
 *
 * Memory is obtained only in the _create functions; every other function
 * works in what they set up, so it can be called from inside a run at any
 * rate without allocating.
 */
#include "hist.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

rg_status rga_hist_create(double lo, double hi, int nbin, rga_hist **out)
{
    assert(out);
    *out = NULL;
    if (nbin < 1 || !isfinite(lo) || !isfinite(hi) || !(hi > lo))
        return RG_ERR_PARAM;
    rga_hist *h = malloc(sizeof *h + (size_t)nbin * sizeof h->count[0]);
    if (!h) return RG_ERR_NOMEM;
    h->lo = lo;
    h->hi = hi;
    h->nbin = nbin;
    h->width = (hi - lo) / nbin;
    rga_hist_reset(h);
    *out = h;
    return RG_OK;
}

void rga_hist_destroy(rga_hist *h)
{
    free(h);
}

void rga_hist_reset(rga_hist *h)
{
    assert(h);
    h->under = h->over = h->nan = h->total = 0.0;
    for (int k = 0; k < h->nbin; k++) h->count[k] = 0.0;
}

int rga_hist_bin(const rga_hist *h, double x)
{
    return rga_hist_bin_in(h, x);
}

void rga_hist_add(rga_hist *h, double x, double w)
{
    rga_hist_add_in(h, x, w);
}

double rga_hist_center(const rga_hist *h, int k)
{
    return h->lo + (k + 0.5) * h->width;
}

double rga_hist_density(const rga_hist *h, int k)
{
    if (!(h->total > 0.0) || k < 0 || k >= h->nbin) return 0.0;
    return h->count[k] / (h->total * h->width);
}

rg_status rga_hist_merge(rga_hist *dst, const rga_hist *src)
{
    assert(dst && src);
    if (dst->nbin != src->nbin || dst->lo != src->lo || dst->hi != src->hi)
        return RG_ERR_PARAM;
    for (int k = 0; k < dst->nbin; k++) dst->count[k] += src->count[k];
    dst->under += src->under;
    dst->over += src->over;
    dst->nan += src->nan;
    dst->total += src->total;
    return RG_OK;
}

/* Accumulator state as doubles, for checkpoints. */
static size_t hist_state_len(const rga_hist *h) { return 4 + (size_t)h->nbin; }

static double *hist_state_get(const rga_hist *h, double *p)
{
    *p++ = h->under;
    *p++ = h->over;
    *p++ = h->nan;
    *p++ = h->total;
    memcpy(p, h->count, (size_t)h->nbin * sizeof *p);
    return p + h->nbin;
}

static const double *hist_state_set(rga_hist *h, const double *p)
{
    h->under = *p++;
    h->over = *p++;
    h->nan = *p++;
    h->total = *p++;
    memcpy(h->count, p, (size_t)h->nbin * sizeof *p);
    return p + h->nbin;
}

size_t rga_hist_state_len(const rga_hist *h) { return hist_state_len(h); }
void rga_hist_state_get(const rga_hist *h, double *out)
{
    hist_state_get(h, out);
}
void rga_hist_state_set(rga_hist *h, const double *in) { hist_state_set(h, in); }
