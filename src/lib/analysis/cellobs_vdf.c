/*
 * cellobs_vdf.c - the whole gas's cell-wise VDFs of C and Omega in blocks
 * and their tail fits (a row of the observer's table, cellobs_impl.h):
 * of C and Omega for one species, of sqrt(m) C and sqrt(I) Omega for a
 * mixture, so that a mixture in equipartition with Maxwellian species is
 * Gaussian.
 *
 * Invariant: every configuration is counted in exactly one block (the
 * frame's), and the first one fixes the scales of all blocks.
 */
#include <math.h>
#include <stdio.h>

#include "cellobs.h"
#include "cellobs_impl.h"
#include "combine.h"
#include "durable.h"
#include "tailfit.h"

typedef struct {
    const rgco_ctx *x;
    rgco_vdfset C, O;   /* the blocks of C and of Omega */
    rg_vec3 *X, *Y, *Z; /* [N] work: standardised, weighted C and Omega */
} vdf_obs;

static void vdf_destroy(void *self)
{
    vdf_obs *o = self;
    if (!o) return;
    rgco_vdfset_free(&o->C, o->x->c.blocks);
    rgco_vdfset_free(&o->O, o->x->c.blocks);
    free(o->X);
    free(o->Y);
    free(o->Z);
    free(o);
}

static rg_status vdf_create(const rgco_ctx *x, void **self, char *err,
                            size_t len)
{
    vdf_obs *o = calloc(1, sizeof *o);
    if (o) {
        o->x = x;
        o->X = malloc((size_t)x->N * sizeof *o->X);
        o->Y = malloc((size_t)x->N * sizeof *o->Y);
        o->Z = malloc((size_t)x->N * sizeof *o->Z);
    }
    if (!o || !o->X || !o->Y || !o->Z) {
        if (o) vdf_destroy(o);
        snprintf(err, len, "cell observer: out of memory");
        return RG_ERR_NOMEM;
    }
    *self = o;
    return RG_OK;
}

/* Y = sqrt(f[i]) X[i] (NaN stays NaN). */
static void weighted(int N, const rg_vec3 *X, const double *f, rg_vec3 *Y)
{
    for (int i = 0; i < N; i++) Y[i] = rgv_scale(X[i], sqrt(f[i]));
}

static rg_status vdf_feed(void *self, const rgco_frame *f, char *err,
                          size_t len)
{
    vdf_obs *o = self;
    const rgco_ctx *x = o->x;
    const rg_vec3 *VC = f->C, *VO = f->Om;
    if (x->ns > 0) {
        weighted(x->N, f->C, x->pm, o->Y);
        weighted(x->N, f->Om, x->pI, o->Z);
        VC = o->Y;
        VO = o->Z;
    }
    if (x->n == 0) {
        rg_status st = rgco_vdfset_make(&o->C, &x->c, rgco_sigma(x->N, VC),
                                        err, len);
        if (st == RG_OK)
            st = rgco_vdfset_make(&o->O, &x->c, rgco_sigma(x->N, VO), err,
                                  len);
        if (st != RG_OK) return st;
    }
    rgco_standardise(x->N, VC, o->C.scale, o->X);
    rga_vdf3_add(o->C.blk[f->block], x->N, o->X);
    rgco_standardise(x->N, VO, o->O.scale, o->X);
    rga_vdf3_add(o->O.blk[f->block], x->N, o->X);
    return RG_OK;
}

/* The record: after a first configuration, the scales and blocks. */
static void vdf_save(const void *self, rgw_out *w)
{
    const vdf_obs *o = self;
    if (o->x->n > 0) rgco_vdfpair_save(&o->C, &o->O, o->x->c.blocks, w);
}

static rg_status vdf_restore(void *self, rgw_in *in, char *err, size_t len)
{
    vdf_obs *o = self;
    if (o->x->n == 0) return RG_OK;
    return rgco_vdfpair_restore(&o->C, &o->O, &o->x->c, in, err, len);
}

static void vdf_results(const void *self, rgco_summary *res)
{
    const vdf_obs *o = self;
    rgco_tail t;
    rgco_vdfset_tail(&o->C, &o->x->c, &t);
    res->alpha_C = t.alpha;
    res->alpha_C_err = t.alpha_err;
    res->gamma_C = t.gamma;
    res->gamma_C_err = t.gamma_err;
    res->alpha_blocks_C = t.nblk;
    memcpy(res->flatness_C, t.flat, sizeof t.flat);
    rgco_vdfset_tail(&o->O, &o->x->c, &t);
    res->alpha_Omega = t.alpha;
    res->alpha_Omega_err = t.alpha_err;
    res->gamma_Omega = t.gamma;
    res->gamma_Omega_err = t.gamma_err;
    res->alpha_blocks_Omega = t.nblk;
    memcpy(res->flatness_Omega, t.flat, sizeof t.flat);
}

/* The windows of tailfit.tsv: lower edges x_min and the upper cuts of the
 * range rule (the last bin before one with fewer than min_count counts in
 * the merged data). */
static const double WIN_XMIN[] = {1.5, 2.0, 2.5, 3.0, 3.5};
static const double WIN_CUT[] = {20.0, 100.0};
#define NWIN_XMIN (sizeof WIN_XMIN / sizeof *WIN_XMIN)
#define NWIN_CUT (sizeof WIN_CUT / sizeof *WIN_CUT)

/* One window's lines: the merged data m ("all", with errors from the
 * scatter of the blocks) and then every block of s fitted over the merged
 * fit's very range (rga_tail_fit_range), so that the blocks' scatter is
 * that of the window itself. */
static void tail_window(FILE *f, const char *what, const char *comp, int a,
                        const rga_vdf3 *m, const rgco_vdfset *s, int blocks,
                        double xmin, double mincount, rga_vdf_bin *bins)
{
    rga_vdf_info info;
    int nbin = rga_vdf3_nbin(m);
    if (rga_vdf3_result(m, a, 0.0, bins, &info) != RG_OK) return;
    double cut = rga_tail_cut(bins, nbin, xmin, mincount);
    rga_tail t, tb[RGCO_MAXBLOCK];
    if (!isfinite(cut) ||
        rga_tail_fit_range(bins, nbin, xmin, cut, &t) != RG_OK)
        return;
    double al[RGCO_MAXBLOCK], ga[RGCO_MAXBLOCK];
    int ok[RGCO_MAXBLOCK], n = 0;
    for (int b = 0; b < blocks; b++) {
        ok[b] = rga_vdf3_result(s->blk[b], a, 0.0, bins, &info) == RG_OK &&
                rga_tail_fit_range(bins, nbin, xmin, cut, &tb[b]) == RG_OK;
        if (ok[b]) {
            al[n] = tb[b].alpha;
            ga[n++] = tb[b].gamma;
        }
    }
    double ae = NAN, ge = NAN;
    if (n >= 2) {
        ae = rga_combine(n, al, NULL).err;
        ge = rga_combine(n, ga, NULL).err;
    }
    fprintf(f, "%s\t%s\t%g\t%g\tall\t%.6g\t%.3g\t%.3g\t%.6g\t%.3g\t%.4g\t"
               "%.4g\t%.0f\n",
            what, comp, xmin, mincount, t.alpha, ae, t.alpha_err, t.gamma, ge,
            t.x_lo, t.x_hi, t.counts);
    for (int b = 0; b < blocks; b++)
        if (ok[b])
            fprintf(f, "%s\t%s\t%g\t%g\t%d\t%.6g\tnan\t%.3g\t%.6g\tnan\t%.4g\t"
                       "%.4g\t%.0f\n",
                    what, comp, xmin, mincount, b, tb[b].alpha,
                    tb[b].alpha_err, tb[b].gamma, tb[b].x_lo, tb[b].x_hi,
                    tb[b].counts);
}

/* Every window's fits into f: for C and Omega, each component and the
 * pooled one, each (x_min, cut). */
static rg_status write_tail_windows(const vdf_obs *o, FILE *f)
{
    static const char *const comp[4] = {"x", "y", "z", "pooled"};
    fprintf(f, "# stretched-exponential tail fits P = exp(-gamma |x|^alpha) "
               "(P(0) = 1), Poisson likelihood on |x| >= x_min up to the last "
               "bin before one with fewer than min_count counts (merged data); "
               "every block over the merged fit's range; alpha_err, gamma_err: "
               "the scatter of the blocks over sqrt(blocks); the default "
               "window: pooled, x_min 2, min_count 20 (summary.json)\n"
               "what\tcomponent\tx_min\tmin_count\tblock\talpha\t"
               "alpha_err\talpha_fit_err\tgamma\tgamma_err\tx_lo\tx_hi\t"
               "counts\n");
    if (!o->C.blk[0]) return RG_OK;
    int nbin = rga_vdf3_nbin(o->C.blk[0]);
    rga_vdf_bin *bins = malloc((size_t)nbin * sizeof *bins);
    if (!bins) return RG_ERR_NOMEM;
    for (int w = 0; w < 2; w++) {
        const rgco_vdfset *s = w == 0 ? &o->C : &o->O;
        rga_vdf3 *m = rgco_vdfset_merged(s, &o->x->c);
        if (!m) {
            free(bins);
            return RG_ERR_NOMEM;
        }
        for (int c = 0; c < 4; c++)
            for (size_t ix = 0; ix < NWIN_XMIN; ix++)
                for (size_t ic = 0; ic < NWIN_CUT; ic++)
                    tail_window(f, w == 0 ? "C" : "Omega", comp[c],
                                c < 3 ? c : RGA_POOLED, m, s, o->x->c.blocks,
                                WIN_XMIN[ix], WIN_CUT[ic], bins);
        rga_vdf3_destroy(m);
    }
    free(bins);
    return RG_OK;
}

/* The VDFs of one vector: gnuplot index 0..3 = x, y, z, pooled. */
static rg_status write_vdf(const vdf_obs *o, const char *dir, const char *name,
                           const char *what, const rgco_vdfset *s, char *err,
                           size_t len)
{
    rga_vdf3 *m = rgco_vdfset_merged(s, &o->x->c);
    rgd_file a;
    rg_status st = rgd_open(&a, dir, name, err, len);
    if (st != RG_OK) {
        rga_vdf3_destroy(m);
        return st;
    }
    fprintf(a.f,
            "# %s, cell-wise; x = value / sigma, P normalised to P(0) = 1, "
            "dP = P - exp(-x^2/2)\n"
            "# each configuration standardised by its own sigma(t) per "
            "component; the sigma column is in units of the first "
            "configuration's\n"
            "# blocks (gnuplot index): 0 x, 1 y, 2 z, 3 pooled\n"
            "x\tP\terr\tdP\tcount\tsigma\tflatness\n",
            what);
    if (m) {
        int nbin = rga_vdf3_nbin(m);
        rga_vdf_bin *bins = malloc((size_t)nbin * sizeof *bins);
        for (int c = 0; bins && c < 4; c++) {
            rga_vdf_info info;
            if (rga_vdf3_result(m, c, 0.0, bins, &info) != RG_OK) {
                fprintf(a.f, "# component %d: too few samples\n\n\n", c);
                continue;
            }
            for (int k = 0; k < info.nbin; k++)
                if (bins[k].count > 0)
                    fprintf(a.f, "%.6g\t%.8g\t%.4g\t%.6g\t%.8g\t%.8g\t%.6g\n",
                            bins[k].x, bins[k].P, bins[k].err, bins[k].dP,
                            bins[k].count, info.sigma, info.flatness);
            fprintf(a.f, "\n\n");
        }
        free(bins);
    }
    rga_vdf3_destroy(m);
    return rgd_commit(&a, err, len);
}

static rg_status vdf_write(const void *self, const char *dir, char *err,
                           size_t len)
{
    const vdf_obs *o = self;
    rg_status st;
    if ((st = write_vdf(o, dir, "vdf_C.tsv", "translational VDF (C)", &o->C,
                        err, len)) != RG_OK ||
        (st = write_vdf(o, dir, "vdf_Omega.tsv", "rotational VDF (Omega)",
                        &o->O, err, len)) != RG_OK)
        return st;
    rgd_file a;
    if ((st = rgd_open(&a, dir, "tailfit.tsv", err, len)) != RG_OK) return st;
    if ((st = write_tail_windows(o, a.f)) != RG_OK) {
        rgd_abort(&a);
        snprintf(err, len, "cell observer: out of memory");
        return st;
    }
    return rgd_commit(&a, err, len);
}

const rgco_type rgco_obs_vdf = {
    "VDF blocks", RGCO_TAG_VDF, 0, NULL, vdf_create, vdf_feed, vdf_save,
    vdf_restore, vdf_results, vdf_write, vdf_destroy,
};
