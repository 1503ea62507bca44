/*
 * lambda.c - the orientational correlation Lambda (see lambda.h).
 *
 * No memory is obtained: the histograms are the caller's.
 */
#include "lambda.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A sample exactly at the upper edge (cos^2 = 1, cos = 1: parallel vectors)
 * belongs to the last bin of a closed range, not to the overflow. */
static inline void add_closed(rga_hist *h, double x)
{
    if (x == h->hi) {
        h->count[h->nbin - 1] += 1.0;
        h->total += 1.0;
    } else {
        rga_hist_add_in(h, x, 1.0);
    }
}
double rga_lambda(int N, const rg_vec3 *C, const rg_vec3 *Om, rga_hist *cos2,
                  rga_hist *cosp, int *nused)
{
    assert(N == 0 || (C && Om));
    double sum = 0.0;
    int used = 0;
    for (int i = 0; i < N; i++) {
        /* a finite sum has finite terms; the full test only when it is not */
        rg_vec3 a = C[i], b = Om[i];
        if (!isfinite(a.x + a.y + a.z + b.x + b.y + b.z) &&
            (!rgv_isfinite(a) || !rgv_isfinite(b)))
            continue;
        double cc = rgv_norm2(C[i]), oo = rgv_norm2(Om[i]);
        if (!(cc > 0.0) || !(oo > 0.0)) continue;
        double co = rgv_dot(C[i], Om[i]);
        double c2 = co * co / (cc * oo);
        if (c2 > 1.0) c2 = 1.0; /* round-off */
        sum += c2;
        used++;
        if (cos2) add_closed(cos2, c2);
        if (cosp) {
            double cs = co / sqrt(cc * oo);
            if (cs > 1.0) cs = 1.0;
            if (cs < -1.0) cs = -1.0;
            add_closed(cosp, cs);
        }
    }
    if (nused) *nused = used;
    return used > 0 ? sum / used : (double)NAN;
}
