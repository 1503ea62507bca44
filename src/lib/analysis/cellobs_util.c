/*
 * cellobs_util.c - what more than one cell-wise observable uses
 * (cellobs_impl.h): per-component scales, VDFs in blocks with their tail
 * fits, counted blocks of doubles in the saved state, histogram files.
 */
#include <math.h>
#include <stdio.h>

#include "cellobs.h"
#include "cellobs_impl.h"
#include "combine.h"
#include "durable.h"
#include "tailfit.h"

rg_vec3 rgco_sigma(int N, const rg_vec3 *X)
{
    double s[3] = {0, 0, 0}, q[3] = {0, 0, 0};
    int n = 0;
    /* the sums in locals, written out per component: the same additions
     * in the same order */
    double s0 = 0, s1 = 0, s2 = 0, q0 = 0, q1 = 0, q2 = 0;
    for (int i = 0; i < N; i++) {
        double x = X[i].x, y = X[i].y, z = X[i].z;
        if (!isfinite(x + y + z)) continue;
        s0 += x;
        q0 += x * x;
        s1 += y;
        q1 += y * y;
        s2 += z;
        q2 += z * z;
        n++;
    }
    s[0] = s0, s[1] = s1, s[2] = s2, q[0] = q0, q[1] = q1, q[2] = q2;
    double sd[3];
    for (int a = 0; a < 3; a++) {
        double m = n ? s[a] / n : 0.0, v = n ? q[a] / n - m * m : 0.0;
        sd[a] = v > 0.0 ? sqrt(v) : 1.0;
    }
    return rgv_make(sd[0], sd[1], sd[2]);
}

/* In a steady state sigma(t) hardly varies and this changes nothing. */
void rgco_standardise(int N, const rg_vec3 *Y, rg_vec3 ref, rg_vec3 *X)
{
    rg_vec3 s = rgco_sigma(N, Y);
    double fx = ref.x / s.x, fy = ref.y / s.y, fz = ref.z / s.z;
    for (int i = 0; i < N; i++)
        X[i] = rgv_make(Y[i].x * fx, Y[i].y * fy, Y[i].z * fz);
}

rg_status rgco_vdfset_make(rgco_vdfset *s, const rgco_config *c, rg_vec3 sc,
                           char *err, size_t len)
{
    s->scale = sc;
    for (int b = 0; b < c->blocks; b++)
        if (rga_vdf3_create(sc, c->vdf_range, c->vdf_bins, &s->blk[b]) !=
            RG_OK) {
            snprintf(err, len, "cell observer: out of memory");
            return RG_ERR_NOMEM;
        }
    return RG_OK;
}

void rgco_vdfset_free(rgco_vdfset *s, int blocks)
{
    for (int b = 0; b < blocks; b++) {
        rga_vdf3_destroy(s->blk[b]);
        s->blk[b] = NULL;
    }
}

rga_vdf3 *rgco_vdfset_merged(const rgco_vdfset *s, const rgco_config *c)
{
    rga_vdf3 *m = NULL;
    if (!s->blk[0] ||
        rga_vdf3_create(s->scale, c->vdf_range, c->vdf_bins, &m) != RG_OK)
        return NULL;
    for (int b = 0; b < c->blocks; b++) rga_vdf3_merge(m, s->blk[b]);
    return m;
}

void rgco_vdfpair_save(const rgco_vdfset *C, const rgco_vdfset *O, int blocks,
                       rgw_out *w)
{
    rgco_put_vec(w, C->scale);
    rgco_put_vec(w, O->scale);
    for (int b = 0; b < blocks; b++) {
        RGCO_PUT(w, C->blk[b], rga_vdf3_state_len, rga_vdf3_state_get);
        RGCO_PUT(w, O->blk[b], rga_vdf3_state_len, rga_vdf3_state_get);
    }
}

rg_status rgco_vdfpair_restore(rgco_vdfset *C, rgco_vdfset *O,
                               const rgco_config *c, rgw_in *in, char *err,
                               size_t len)
{
    rg_vec3 sc = rgco_get_vec(in), so = rgco_get_vec(in);
    if (in->bad || !rgco_positive_vec(sc) || !rgco_positive_vec(so))
        goto bad;
    rg_status st = rgco_vdfset_make(C, c, sc, err, len);
    if (st == RG_OK) st = rgco_vdfset_make(O, c, so, err, len);
    if (st != RG_OK) return st;
    for (int b = 0; b < c->blocks; b++) {
        RGCO_GET(in, C->blk[b], rga_vdf3_state_len, rga_vdf3_state_set);
        RGCO_GET(in, O->blk[b], rga_vdf3_state_len, rga_vdf3_state_set);
    }
    if (!in->bad) return RG_OK;
bad:
    snprintf(err, len, "corrupt VDF blocks");
    return RG_ERR_FORMAT;
}

/* Tail fit of the pooled VDF of v; 0 on success. */
static int pooled_fit(const rga_vdf3 *v, rga_vdf_bin *bins, rga_tail *t)
{
    rga_vdf_info info;
    if (rga_vdf3_result(v, RGA_POOLED, 0.0, bins, &info) != RG_OK) return -1;
    return rga_tail_fit(bins, rga_vdf3_nbin(v), NULL, t) == RG_OK ? 0 : -1;
}

void rgco_vdfset_tail(const rgco_vdfset *s, const rgco_config *c,
                      rgco_tail *tl)
{
    tl->alpha = tl->alpha_err = tl->gamma = tl->gamma_err = NAN;
    tl->nblk = 0;
    for (int a = 0; a < 4; a++) tl->flat[a] = NAN;
    rga_vdf3 *m = rgco_vdfset_merged(s, c);
    if (!m) return;
    int nbin = rga_vdf3_nbin(m);
    rga_vdf_bin *bins = malloc((size_t)nbin * sizeof *bins);
    if (!bins) {
        rga_vdf3_destroy(m);
        return;
    }
    rga_tail t;
    if (pooled_fit(m, bins, &t) == 0) {
        tl->alpha = t.alpha;
        tl->gamma = t.gamma;
    }
    for (int a = 0; a < 3; a++) {
        rga_vdf_info info;
        rga_vdf_moments(rga_vdf3_component(m, a), &info);
        tl->flat[a] = info.flatness;
    }
    tl->flat[3] = (tl->flat[0] + tl->flat[1] + tl->flat[2]) / 3.0;
    double al[RGCO_MAXBLOCK], ga[RGCO_MAXBLOCK];
    int n = 0;
    for (int b = 0; b < c->blocks; b++)
        if (pooled_fit(s->blk[b], bins, &t) == 0) {
            al[n] = t.alpha;
            ga[n] = t.gamma;
            n++;
        }
    if (n >= 2) {
        /* the merged fit has the blocks' scatter over sqrt(n) as its error */
        tl->alpha_err = rga_combine(n, al, NULL).err;
        tl->gamma_err = rga_combine(n, ga, NULL).err;
    }
    tl->nblk = n;
    free(bins);
    rga_vdf3_destroy(m);
}

void rgco_put_doubles(rgw_out *w, const double *x, size_t n)
{
    rgw_u64(w, n);
    if (w->buf && !x) {
        memset(w->buf + w->pos, 0xff, n * sizeof(double));
        w->pos += n * sizeof(double);
        return;
    }
    rgw_put(w, x, n * sizeof(double));
}

double *rgco_take_doubles(rgw_in *in, size_t want)
{
    uint64_t n = rgw_get_u64(in);
    if (in->bad || n != want) {
        in->bad = 1;
        return NULL;
    }
    const void *p = rgw_take(in, want * sizeof(double));
    double *x = p ? malloc(want * sizeof *x + 1) : NULL;
    if (!x) {
        in->bad = 1;
        return NULL;
    }
    memcpy(x, p, want * sizeof *x); /* an aligned copy */
    return x;
}

void rgco_put_vec(rgw_out *w, rg_vec3 a)
{
    rgw_f64(w, a.x);
    rgw_f64(w, a.y);
    rgw_f64(w, a.z);
}

rg_vec3 rgco_get_vec(rgw_in *in)
{
    double x = rgw_get_f64(in), y = rgw_get_f64(in), z = rgw_get_f64(in);
    return rgv_make(x, y, z);
}

int rgco_positive_vec(rg_vec3 a)
{
    return a.x > 0 && a.y > 0 && a.z > 0 && isfinite(a.x + a.y + a.z);
}

void rgco_put_value(rgco_summary *res, const char *key, double value)
{
    if (res->nvalues >= RGCO_VALUES_MAX) return;
    res->values[res->nvalues].key = key;
    res->values[res->nvalues].value = value;
    res->nvalues++;
}

rg_status rgco_write_hist(const char *dir, const char *name, const char *what,
                          const rga_hist *h, char *err, size_t len)
{
    rgd_file a;
    rg_status st = rgd_open(&a, dir, name, err, len);
    if (st != RG_OK) return st;
    fprintf(a.f, "# %s: bin centre, probability density, count\n"
                 "centre\tdensity\tcount\n",
            what);
    for (int k = 0; h && k < h->nbin; k++)
        fprintf(a.f, "%.8g\t%.8g\t%.8g\n", rga_hist_center(h, k),
                rga_hist_density(h, k), h->count[k]);
    return rgd_commit(&a, err, len);
}
