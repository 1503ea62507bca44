/*
 * cellobs_corr.c - g(r) and G_CC(r) through the Lees-Edwards images every
 * corr_every configurations (a row of the observer's table,
 * cellobs_impl.h), of the cell-wise C and of C = c - shear y x against the
 * imposed profile, which keeps correlations longer than a cell.
 *
 * Invariant: passes counts the configurations k with k % corr_every = 0
 * added so far, each summed into both accumulators.
 */
#include <math.h>
#include <stdio.h>

#include "cellobs.h"
#include "boundary.h"
#include "cellobs_impl.h"
#include "corr.h"
#include "durable.h"

typedef struct {
    const rgco_ctx *x;
    rga_corr *cell;    /* C cell-wise */
    rga_corr *prof;    /* C against the imposed profile */
    int passes;        /* configurations in them */
    rg_vec3 *X;        /* [N] work: C against the profile */
} corr_obs;

static int corr_wants(const rgco_ctx *x) { return x->c.corr_every > 0; }

static void corr_destroy(void *self)
{
    corr_obs *o = self;
    if (!o) return;
    rga_corr_destroy(o->cell);
    rga_corr_destroy(o->prof);
    free(o->X);
    free(o);
}

static rg_status corr_create(const rgco_ctx *x, void **self, char *err,
                             size_t len)
{
    corr_obs *o = calloc(1, sizeof *o);
    /* below half the shortest side: one image of each close pair */
    double side = fmin(x->box[0], fmin(x->box[1], x->box[2]));
    double rmax = fmin(x->c.corr_rmax, 0.49 * side);
    if (!o || !(o->X = malloc((size_t)x->N * sizeof *o->X)) ||
        rga_corr_create(x->box, rmax, x->c.corr_bins, x->N, 0, &o->cell) !=
            RG_OK ||
        rga_corr_create(x->box, rmax, x->c.corr_bins, x->N, 0, &o->prof) !=
            RG_OK) {
        corr_destroy(o);
        snprintf(err, len, "cell observer: out of memory");
        return RG_ERR_NOMEM;
    }
    o->x = x;
    *self = o;
    return RG_OK;
}

/* X = v - shear y x - its mean: the peculiar velocity against the imposed
 * profile, the same in every Lees-Edwards image (an image at y + LY moves
 * with + shear LY). */
static void profile_peculiar(int N, const rg_vec3 *r, const rg_vec3 *v,
                             double shear, rg_vec3 *X)
{
    rg_vec3 m = rgv_make(0, 0, 0);
    for (int i = 0; i < N; i++) {
        X[i] = rgv_make(v[i].x - rgb_flow(shear, r[i].y), v[i].y, v[i].z);
        m = rgv_add(m, X[i]);
    }
    m = rgv_scale(m, 1.0 / N);
    for (int i = 0; i < N; i++) X[i] = rgv_sub(X[i], m);
}

static rg_status corr_feed(void *self, const rgco_frame *f, char *err,
                           size_t len)
{
    corr_obs *o = self;
    const rgco_ctx *x = o->x;
    if (x->n % (size_t)x->c.corr_every != 0) return RG_OK;
    profile_peculiar(x->N, f->r, f->v, x->shear, o->X);
    if (rga_corr_add2(o->cell, f->C, o->prof, o->X, x->N, f->r, f->delta) !=
        RG_OK) {
        snprintf(err, len, "cell observer: correlation pass failed");
        return RG_ERR_STATE;
    }
    o->passes++;
    return RG_OK;
}

/* The record: the passes, the cell-wise accumulator and, after a first
 * configuration, the profile's. */
static void corr_save(const void *self, rgw_out *w)
{
    const corr_obs *o = self;
    rgw_u64(w, (uint64_t)o->passes);
    RGCO_PUT(w, o->cell, rga_corr_state_len, rga_corr_state_get);
    if (o->x->n > 0)
        RGCO_PUT(w, o->prof, rga_corr_state_len, rga_corr_state_get);
}

static rg_status corr_restore(void *self, rgw_in *in, char *err, size_t len)
{
    corr_obs *o = self;
    uint64_t p = rgw_get_u64(in);
    if (in->bad || p > o->x->n) goto bad;
    o->passes = (int)p;
    RGCO_GET(in, o->cell, rga_corr_state_len, rga_corr_state_set);
    if (o->x->n > 0)
        RGCO_GET(in, o->prof, rga_corr_state_len, rga_corr_state_set);
    if (!in->bad) return RG_OK;
bad:
    snprintf(err, len, "corrupt correlation state");
    return RG_ERR_FORMAT;
}

static rg_status corr_write(const void *self, const char *dir, char *err,
                            size_t len)
{
    const corr_obs *o = self;
    if (o->passes == 0) return RG_OK;
    int nb = rga_corr_nbin(o->cell);
    rga_corr_bin *cb = malloc((size_t)nb * sizeof *cb),
                 *cg = malloc((size_t)nb * sizeof *cg);
    double C2[3], G2[3];
    rgd_file a;
    rg_status st = RG_OK;
    if (!cb || !cg || rga_corr_result(o->cell, cb, C2) != RG_OK ||
        rga_corr_result(o->prof, cg, G2) != RG_OK) {
        snprintf(err, len, "cell observer: correlation result failed");
        st = cb && cg ? RG_ERR_STATE : RG_ERR_NOMEM;
    } else if ((st = rgd_open(&a, dir, "corr.tsv", err, len)) == RG_OK) {
        fprintf(a.f,
                "# pair correlation g(r) and G_CC^aa(r) = <C_a(R) C_a(R+r)> "
                "(Lees-Edwards images), %d configurations; G, Gn: cell-wise "
                "C (negative within a cell, whose C sum to zero); Gp, Gpn: "
                "C = c - shear y x, against the imposed profile\n"
                "# <C_a^2> = %.8g %.8g %.8g (cell-wise), %.8g %.8g %.8g "
                "(profile)\n"
                "r\tg\tg_err\tG_xx\tG_yy\tG_zz\tGn_xx\tGn_yy\tGn_zz"
                "\tGp_xx\tGp_yy\tGp_zz\tGpn_xx\tGpn_yy\tGpn_zz\n",
                o->passes, C2[0], C2[1], C2[2], G2[0], G2[1], G2[2]);
        for (int k = 0; k < nb; k++)
            fprintf(a.f,
                    "%.6g\t%.8g\t%.4g\t%.8g\t%.8g\t%.8g\t%.6g\t%.6g\t%.6g"
                    "\t%.8g\t%.8g\t%.8g\t%.6g\t%.6g\t%.6g\n",
                    cb[k].r, cb[k].g, cb[k].g_err, cb[k].G[0], cb[k].G[1],
                    cb[k].G[2], cb[k].Gn[0], cb[k].Gn[1], cb[k].Gn[2],
                    cg[k].G[0], cg[k].G[1], cg[k].G[2], cg[k].Gn[0],
                    cg[k].Gn[1], cg[k].Gn[2]);
        st = rgd_commit(&a, err, len);
    }
    free(cg);
    free(cb);
    return st;
}

const rgco_type rgco_obs_corr = {
    "correlations", RGCO_TAG_CORR, 0, corr_wants, corr_create, corr_feed,
    corr_save, corr_restore, NULL, corr_write, corr_destroy,
};
