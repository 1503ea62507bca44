/*
 * cellobs_cells.c - the cell-wise series and distributions (a row of the
 * observer's table, cellobs_impl.h): Lambda = <cos^2 Psi>, T_cell and
 * theta_cell per configuration, the distributions of cos^2 Psi and cos Psi,
 * and over cells those of the local volume fraction, T and theta.
 *
 * Invariant: the histograms of T and theta exist from the first
 * configuration on, whose means fix their ranges.
 */
#include <math.h>
#include <stdio.h>

#include "cellobs.h"
#include "cellobs_impl.h"
#include "durable.h"
#include "lambda.h"

typedef struct {
    const rgco_ctx *x;
    double *t, *lam, *Tc, *thc;  /* [cap] the per-configuration series */
    rga_hist *cos2, *cosp, *hphi, *hT, *htheta;
    double T1, th1;              /* first cell-wise T and theta (ranges) */
} cells_obs;

static void cells_destroy(void *self)
{
    cells_obs *o = self;
    if (!o) return;
    free(o->t);
    free(o->lam);
    free(o->Tc);
    free(o->thc);
    rga_hist_destroy(o->cos2);
    rga_hist_destroy(o->cosp);
    rga_hist_destroy(o->hphi);
    rga_hist_destroy(o->hT);
    rga_hist_destroy(o->htheta);
    free(o);
}

static rg_status cells_create(const rgco_ctx *x, void **self, char *err,
                              size_t len)
{
    cells_obs *o = calloc(1, sizeof *o);
    if (!o) goto nomem;
    o->x = x;
    o->t = malloc(x->cap * sizeof *o->t);
    o->lam = malloc(x->cap * sizeof *o->lam);
    o->Tc = malloc(x->cap * sizeof *o->Tc);
    o->thc = malloc(x->cap * sizeof *o->thc);
    if (!o->t || !o->lam || !o->Tc || !o->thc) goto nomem;
    if (rga_hist_create(0.0, 1.0, 50, &o->cos2) != RG_OK ||
        rga_hist_create(-1.0, 1.0, 100, &o->cosp) != RG_OK)
        goto nomem;
    /* local volume fraction: a cell of k particles has phi = k dphi, dphi =
     * (pi/6) / V_cell (V_cell = LX LY LZ / n^3), so the bins are whole
     * multiples of dphi centred on the values that occur (finer bins would
     * be a comb of empty ones):
     * one occupancy a bin up to 20 particles a cell on average, and 120
     * bins, at least 6 times the mean */
    int n = x->c.cells;
    double nmean = (double)x->N / ((double)n * n * n);
    double dphi = (M_PI / 6.0) * n * n * n /
                  (x->box[0] * x->box[1] * x->box[2]);
    double wbin = dphi * ceil(nmean / 20.0);
    if (rga_hist_create(-0.5 * wbin, 119.5 * wbin, 120, &o->hphi) != RG_OK)
        goto nomem;
    *self = o;
    return RG_OK;
nomem:
    cells_destroy(o);
    snprintf(err, len, "cell observer: out of memory");
    return RG_ERR_NOMEM;
}

/* cell temperatures spread widely with ten particles a cell: 8x the first */
static rg_status make_cell_hists(cells_obs *o, char *err, size_t len)
{
    if (rga_hist_create(0.0, 8.0 * o->T1, 160, &o->hT) != RG_OK ||
        rga_hist_create(0.0, 8.0 * o->th1, 160, &o->htheta) != RG_OK) {
        snprintf(err, len, "cell observer: out of memory");
        return RG_ERR_NOMEM;
    }
    return RG_OK;
}

static rg_status cells_feed(void *self, const rgco_frame *f, char *err,
                            size_t len)
{
    cells_obs *o = self;
    size_t k = o->x->n;
    if (k == 0) {
        o->T1 = f->cells->T_mean;
        o->th1 = f->cells->theta_mean;
        if (!(o->T1 > 0)) o->T1 = 1.0;
        if (!(o->th1 > 0)) o->th1 = 1.0;
        rg_status st = make_cell_hists(o, err, len);
        if (st != RG_OK) return st;
    }
    double lam = rga_lambda(o->x->N, f->C, f->Om, o->cos2, o->cosp, NULL);
    rga_cells_hist(f->cells, o->hphi, o->hT, o->htheta);
    if (k < o->x->cap) {
        o->t[k] = f->t;
        o->lam[k] = lam;
        o->Tc[k] = f->cells->T_mean;
        o->thc[k] = f->cells->theta_mean;
    }
    return RG_OK;
}

/* The record: the series (t, Lambda, T, theta per configuration), the
 * histograms of cos^2 Psi, cos Psi and phi, and after a first
 * configuration T1, theta1 and the histograms of T and theta. */
static void cells_save(const void *self, rgw_out *w)
{
    const cells_obs *o = self;
    size_t n = o->x->n < o->x->cap ? o->x->n : o->x->cap;
    for (size_t k = 0; k < n; k++) {
        rgw_f64(w, o->t[k]);
        rgw_f64(w, o->lam[k]);
        rgw_f64(w, o->Tc[k]);
        rgw_f64(w, o->thc[k]);
    }
    RGCO_PUT(w, o->cos2, rga_hist_state_len, rga_hist_state_get);
    RGCO_PUT(w, o->cosp, rga_hist_state_len, rga_hist_state_get);
    RGCO_PUT(w, o->hphi, rga_hist_state_len, rga_hist_state_get);
    if (o->x->n == 0) return;
    rgw_f64(w, o->T1);
    rgw_f64(w, o->th1);
    RGCO_PUT(w, o->hT, rga_hist_state_len, rga_hist_state_get);
    RGCO_PUT(w, o->htheta, rga_hist_state_len, rga_hist_state_get);
}

static rg_status cells_restore(void *self, rgw_in *in, char *err, size_t len)
{
    cells_obs *o = self;
    size_t n = o->x->n < o->x->cap ? o->x->n : o->x->cap;
    for (size_t k = 0; k < n; k++) {
        o->t[k] = rgw_get_f64(in);
        o->lam[k] = rgw_get_f64(in);
        o->Tc[k] = rgw_get_f64(in);
        o->thc[k] = rgw_get_f64(in);
    }
    RGCO_GET(in, o->cos2, rga_hist_state_len, rga_hist_state_set);
    RGCO_GET(in, o->cosp, rga_hist_state_len, rga_hist_state_set);
    RGCO_GET(in, o->hphi, rga_hist_state_len, rga_hist_state_set);
    if (in->bad) goto bad;
    if (o->x->n == 0) return RG_OK;
    o->T1 = rgw_get_f64(in);
    o->th1 = rgw_get_f64(in);
    if (in->bad || !(o->T1 > 0) || !(o->th1 > 0) || !isfinite(o->T1 + o->th1))
        goto bad;
    rg_status st = make_cell_hists(o, err, len);
    if (st != RG_OK) return st;
    RGCO_GET(in, o->hT, rga_hist_state_len, rga_hist_state_set);
    RGCO_GET(in, o->htheta, rga_hist_state_len, rga_hist_state_set);
    if (!in->bad) return RG_OK;
bad:
    snprintf(err, len, "corrupt cell series or histograms");
    return RG_ERR_FORMAT;
}

static void cells_results(const void *self, rgco_summary *res)
{
    const cells_obs *o = self;
    size_t n = o->x->n < o->x->cap ? o->x->n : o->x->cap;
    res->Lambda = rgst_block_mean(o->lam, n);
    res->T = rgst_block_mean(o->Tc, n);
    res->theta = rgst_block_mean(o->thc, n);
    res->theta_over_T = rgst_block_ratio(o->thc, o->Tc, n);
}

static rg_status cells_write(const void *self, const char *dir, char *err,
                             size_t len)
{
    const cells_obs *o = self;
    size_t n = o->x->n < o->x->cap ? o->x->n : o->x->cap;
    rgd_file a;
    rg_status st = rgd_open(&a, dir, "cell_series.tsv", err, len);
    if (st != RG_OK) return st;
    fprintf(a.f, "# cell-wise (%d^3 cells) series per sample\n"
                 "# t\tLambda\tT_cell\ttheta_cell\n"
                 "t\tLambda\tT_cell\ttheta_cell\n", o->x->c.cells);
    for (size_t k = 0; k < n; k++)
        fprintf(a.f, "%.10g\t%.8g\t%.10g\t%.10g\n", o->t[k], o->lam[k],
                o->Tc[k], o->thc[k]);
    if ((st = rgd_commit(&a, err, len)) != RG_OK) return st;
    static const char *const file[5] = {"hist_cos2psi.tsv",
        "hist_cospsi.tsv", "hist_phi.tsv", "hist_T.tsv", "hist_theta.tsv"};
    static const char *const what[5] = {"cos^2 Psi", "cos Psi",
        "local volume fraction of the cells",
        "T of the cells (>= 2 particles)",
        "theta of the cells (>= 2 particles)"};
    const rga_hist *h[5] = {o->cos2, o->cosp, o->hphi, o->hT, o->htheta};
    for (int i = 0; i < 5; i++)
        if ((st = rgco_write_hist(dir, file[i], what[i], h[i], err, len)) !=
            RG_OK)
            return st;
    return RG_OK;
}

const rgco_type rgco_obs_cells = {
    "cell series", RGCO_TAG_CELLS, 0, NULL, cells_create, cells_feed,
    cells_save, cells_restore, cells_results, cells_write, cells_destroy,
};
