/*
 * cellobs_hcs.c - the homogeneous cooling state's series (a row of the
 * observer's table, cellobs_impl.h), in a gas without shear of one
 * species (free cooling, or white-noise driving): per configuration T,
 * theta, theta/T, <cos^2 Psi>, <P_2>, <P_4> and the cumulants a20, a02,
 * a11 of the global peculiar velocities and spins (hcsstat.h), and over
 * the second half of the configurations the distribution of cos Psi.
 *
 * Its results (summary.json, table.tsv) are the means over the second half
 * of the configurations announced, with blocking errors: a run that starts
 * from a Maxwellian spends its first part relaxing to the cooling state
 * (roughgas paper --study hcs measures how long, from hcs_series.tsv).
 *
 * Invariant: the histogram holds exactly the configurations k >= half,
 * half = expected / 2.
 */
#include <math.h>
#include <stdio.h>

#include "cellobs.h"
#include "cellobs_impl.h"
#include "durable.h"
#include "hcsstat.h"

#define RGCO_TAG_HCS UINT64_C(0x2020534843424f31) /* "1OBHCS  " */

#define NSER 9 /* values per configuration besides t */

/* the series, in the order of hcs_series.tsv after t */
enum { S_T, S_TH, S_R, S_L, S_P2, S_P4, S_A20, S_A02, S_A11 };

typedef struct {
    const rgco_ctx *x;
    double *t;          /* [cap] */
    double *s[NSER];    /* [cap] each */
    rga_hist *cosp;     /* cos Psi over the second half */
} hcs_obs;

static int hcs_wants(const rgco_ctx *x) { return x->shear == 0 && x->ns == 0; }

static size_t hcs_half(const rgco_ctx *x) { return x->expected / 2; }

static size_t hcs_n(const hcs_obs *o)
{
    return o->x->n < o->x->cap ? o->x->n : o->x->cap;
}

static void hcs_destroy(void *self)
{
    hcs_obs *o = self;
    if (!o) return;
    free(o->t);
    for (int k = 0; k < NSER; k++) free(o->s[k]);
    rga_hist_destroy(o->cosp);
    free(o);
}

static rg_status hcs_create(const rgco_ctx *x, void **self, char *err,
                            size_t len)
{
    hcs_obs *o = calloc(1, sizeof *o);
    int bad = !o;
    if (o) {
        o->x = x;
        o->t = malloc(x->cap * sizeof *o->t);
        bad = !o->t;
        for (int k = 0; k < NSER; k++) {
            o->s[k] = malloc(x->cap * sizeof *o->s[k]);
            bad |= !o->s[k];
        }
        bad |= rga_hist_create(-1.0, 1.0, 100, &o->cosp) != RG_OK;
    }
    if (bad) {
        hcs_destroy(o);
        snprintf(err, len, "cooling-state observer: out of memory");
        return RG_ERR_NOMEM;
    }
    *self = o;
    return RG_OK;
}

static rg_status hcs_feed(void *self, const rgco_frame *f, char *err,
                          size_t len)
{
    (void)err;
    (void)len;
    hcs_obs *o = self;
    size_t k = o->x->n;
    rga_hcs_snap s;
    rga_hcs_snapshot(o->x->N, f->v, f->w, o->x->kappa,
                     k >= hcs_half(o->x) ? o->cosp : NULL, &s);
    if (k < o->x->cap) {
        double row[NSER] = {s.T,    s.theta, s.theta / s.T, s.cos2, s.P2,
                            s.P4,   s.a20,   s.a02,         s.a11};
        o->t[k] = f->t;
        for (int j = 0; j < NSER; j++) o->s[j][k] = row[j];
    }
    return RG_OK;
}

/* The record: the series (t and the NSER values per configuration), then
 * the histogram of cos Psi. */
static void hcs_save(const void *self, rgw_out *w)
{
    const hcs_obs *o = self;
    for (size_t k = 0; k < hcs_n(o); k++) {
        rgw_f64(w, o->t[k]);
        for (int j = 0; j < NSER; j++) rgw_f64(w, o->s[j][k]);
    }
    RGCO_PUT(w, o->cosp, rga_hist_state_len, rga_hist_state_get);
}

static rg_status hcs_restore(void *self, rgw_in *in, char *err, size_t len)
{
    hcs_obs *o = self;
    for (size_t k = 0; k < hcs_n(o); k++) {
        o->t[k] = rgw_get_f64(in);
        for (int j = 0; j < NSER; j++) o->s[j][k] = rgw_get_f64(in);
    }
    RGCO_GET(in, o->cosp, rga_hist_state_len, rga_hist_state_set);
    if (!in->bad) return RG_OK;
bad:
    snprintf(err, len, "corrupt cooling-state series");
    return RG_ERR_FORMAT;
}

static void hcs_results(const void *self, rgco_summary *res)
{
    static const char *const key[NSER][2] = {
        {NULL, NULL},
        {NULL, NULL},
        {"hcs_theta_over_T", "hcs_theta_over_T_err"},
        {"hcs_Lambda", "hcs_Lambda_err"},
        {"hcs_P2", "hcs_P2_err"},
        {"hcs_P4", "hcs_P4_err"},
        {"hcs_a20", "hcs_a20_err"},
        {"hcs_a02", "hcs_a02_err"},
        {"hcs_a11", "hcs_a11_err"}};
    const hcs_obs *o = self;
    size_t n = hcs_n(o), h = hcs_half(o->x);
    if (h >= n) h = n / 2;
    for (int j = 0; j < NSER; j++) {
        if (!key[j][0]) continue;
        rg_estimate e = rgst_block_mean(o->s[j] + h, n - h);
        rgco_put_value(res, key[j][0], e.mean);
        rgco_put_value(res, key[j][1], e.err);
    }
}

static rg_status hcs_write(const void *self, const char *dir, char *err,
                           size_t len)
{
    const hcs_obs *o = self;
    rgd_file a;
    rg_status st = rgd_open(&a, dir, "hcs_series.tsv", err, len);
    if (st != RG_OK) return st;
    fprintf(a.f, "# the cooling state's series per measured configuration k "
                 "(global C = v - <v>, Omega = w - <w>; docs/hcs.md)\n"
                 "# k\tt\tT\ttheta\ttheta_over_T\tLambda\tP2\tP4\ta20\ta02"
                 "\ta11\n"
                 "k\tt\tT\ttheta\ttheta_over_T\tLambda\tP2\tP4\ta20\ta02"
                 "\ta11\n");
    for (size_t k = 0; k < hcs_n(o); k++) {
        fprintf(a.f, "%zu\t%.10g", k, o->t[k]);
        for (int j = 0; j < NSER; j++) fprintf(a.f, "\t%.8g", o->s[j][k]);
        fputc('\n', a.f);
    }
    if ((st = rgd_commit(&a, err, len)) != RG_OK) return st;
    return rgco_write_hist(dir, "hist_hcs_cospsi.tsv",
                           "cos Psi (global C and Omega, second half of the "
                           "configurations)",
                           o->cosp, err, len);
}

const rgco_type rgco_obs_hcs = {
    "cooling state", RGCO_TAG_HCS, 1, hcs_wants, hcs_create, hcs_feed,
    hcs_save, hcs_restore, hcs_results, hcs_write, hcs_destroy};
