/*
 * hist.h - fixed-range histograms
 * (prefix rga_; analysis.h includes every estimator).
 *
 * Histogram: fixed range [lo, hi), nbin equal bins, counts as doubles (so
 * weights and merged blocks are exact). Plain data: read the fields freely.
 */
#ifndef RG_HIST_H
#define RG_HIST_H

#include <math.h>
#include <stddef.h>

#include "status.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef struct {
    double lo;      /* lower edge of bin 0 */
    double hi;      /* upper edge of bin nbin - 1 (exclusive) */
    int nbin;       /* number of bins, >= 1 */
    double width;   /* bin width (hi - lo) / nbin */
    double under;   /* total weight of samples x < lo (and -inf) */
    double over;    /* total weight of samples x >= hi (and +inf) */
    double nan;     /* total weight of NaN samples (in no other field) */
    double total;   /* weight of all non-NaN samples: sum(count)+under+over */
    double count[]; /* [nbin] weight per bin; bin k is [lo + k w, lo+(k+1) w) */
} rga_hist;

rg_status rga_hist_create(double lo, double hi, int nbin, rga_hist **out);
void rga_hist_destroy(rga_hist *h); /* NULL is a no-op */
void rga_hist_reset(rga_hist *h);   /* zero every count */
/* Add weight w at x (w = 1 for a sample). */
void rga_hist_add(rga_hist *h, double x, double w);
/* Bin of x: 0..nbin-1, -1 below lo, nbin at or above hi, -2 for NaN. */
int rga_hist_bin(const rga_hist *h, double x);

/* rga_hist_bin and rga_hist_add inline, for the estimators' loops over
 * particles (a call per sample had been a third of their cost); the
 * functions above are these. */
static inline int rga_hist_bin_in(const rga_hist *h, double x)
{
    if (isnan(x)) return -2;
    if (x < h->lo) return -1;
    if (x >= h->hi) return h->nbin;
    int k = (int)((x - h->lo) / h->width);
    return k < h->nbin ? k : h->nbin - 1;
}

static inline void rga_hist_add_in(rga_hist *h, double x, double w)
{
    int k = rga_hist_bin_in(h, x);
    if (k == -2) {
        h->nan += w;
        return;
    }
    if (k < 0) h->under += w;
    else if (k >= h->nbin) h->over += w;
    else h->count[k] += w;
    h->total += w;
}
double rga_hist_center(const rga_hist *h, int k);
/* count[k] / (total width): a probability density normalised over all
 * non-NaN samples, under- and overflow included (0 when empty). */
double rga_hist_density(const rga_hist *h, int k);
/* dst += src; both must have the same lo, hi and nbin. */
rg_status rga_hist_merge(rga_hist *dst, const rga_hist *src);


/* What a histogram has summed, as doubles, for checkpoints: *_state_len
 * doubles; *_state_set restores them into one created with the same set-up
 * (range, bins), which the caller guarantees. */
size_t rga_hist_state_len(const rga_hist *h);
void rga_hist_state_get(const rga_hist *h, double *out);
void rga_hist_state_set(rga_hist *h, const double *in);

RG_END_DECLS

#endif
