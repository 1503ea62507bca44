/*
 * cellobs_species.c - each species' cell-wise results in a mixture (a row
 * of the observer's table, cellobs_impl.h): the means over its particles
 * of the mixture's cell-wise C and Omega, Lambda, T and theta per
 * configuration, and its own VDFs in blocks with their tail fits.
 *
 * Invariant: a species' VDF scales are fixed at the first configuration,
 * in units of the species' m and I.
 */
#include <math.h>
#include <stdio.h>

#include "cellobs.h"
#include "cellobs_impl.h"
#include "lambda.h"

typedef struct {
    const rgco_ctx *x;
    double *T[RGCO_SPECIES_MAX], *th[RGCO_SPECIES_MAX],
        *lam[RGCO_SPECIES_MAX];            /* [cap] each species' series */
    rgco_vdfset C[RGCO_SPECIES_MAX], O[RGCO_SPECIES_MAX]; /* its VDFs */
    rg_vec3 *X, *Y, *Z;                    /* [N] work */
} species_obs;

static int species_wants(const rgco_ctx *x) { return x->ns > 0; }

static void species_destroy(void *self)
{
    species_obs *o = self;
    if (!o) return;
    for (int a = 0; a < RGCO_SPECIES_MAX; a++) {
        free(o->T[a]);
        free(o->th[a]);
        free(o->lam[a]);
        rgco_vdfset_free(&o->C[a], o->x->c.blocks);
        rgco_vdfset_free(&o->O[a], o->x->c.blocks);
    }
    free(o->X);
    free(o->Y);
    free(o->Z);
    free(o);
}

static rg_status species_create(const rgco_ctx *x, void **self, char *err,
                                size_t len)
{
    species_obs *o = calloc(1, sizeof *o);
    int ok = o != NULL;
    if (ok) {
        o->x = x;
        o->X = malloc((size_t)x->N * sizeof *o->X);
        o->Y = malloc((size_t)x->N * sizeof *o->Y);
        o->Z = malloc((size_t)x->N * sizeof *o->Z);
        ok = o->X && o->Y && o->Z;
    }
    for (int a = 0; ok && a < x->ns; a++) {
        o->T[a] = malloc(x->cap * sizeof *o->T[a]);
        o->th[a] = malloc(x->cap * sizeof *o->th[a]);
        o->lam[a] = malloc(x->cap * sizeof *o->lam[a]);
        ok = o->T[a] && o->th[a] && o->lam[a];
    }
    if (!ok) {
        species_destroy(o);
        snprintf(err, len, "cell observer: out of memory");
        return RG_ERR_NOMEM;
    }
    *self = o;
    return RG_OK;
}

/* The particles of species a: their C into Y and Omega into Z, packed
 * (with sizes of their own: sqrt(m/m_a) C and sqrt(I/I_a) Omega, m_a and
 * I_a the species'); returns how many. */
static int gather(const rgco_ctx *x, const rgco_frame *f, int a, rg_vec3 *Y,
                  rg_vec3 *Z)
{
    int n = 0;
    for (int i = 0; i < x->N; i++)
        if (x->spec[i] == a && x->sized) {
            Y[n] = rgv_scale(f->C[i], sqrt(x->pm[i] / x->sm[a]));
            Z[n] = rgv_scale(f->Om[i], sqrt(x->pI[i] / x->sI[a]));
            n++;
        } else if (x->spec[i] == a) {
            Y[n] = f->C[i];
            Z[n] = f->Om[i];
            n++;
        }
    return n;
}

static rg_status species_feed(void *self, const rgco_frame *f, char *err,
                              size_t len)
{
    species_obs *o = self;
    const rgco_ctx *x = o->x;
    size_t k = x->n;
    for (int a = 0; a < x->ns; a++) {
        int n = gather(x, f, a, o->Y, o->Z), nv = 0;
        double sc = 0.0, so = 0.0;
        for (int i = 0; i < n; i++) {
            if (!rgv_isfinite(o->Y[i]) || !rgv_isfinite(o->Z[i])) continue;
            sc += rgv_norm2(o->Y[i]);
            so += rgv_norm2(o->Z[i]);
            nv++;
        }
        if (k == 0) {
            rg_status st = rgco_vdfset_make(&o->C[a], &x->c,
                                            rgco_sigma(n, o->Y), err, len);
            if (st == RG_OK)
                st = rgco_vdfset_make(&o->O[a], &x->c, rgco_sigma(n, o->Z),
                                      err, len);
            if (st != RG_OK) return st;
        }
        if (k < x->cap) {
            o->T[a][k] = nv ? x->sm[a] * sc / (3.0 * nv) : (double)NAN;
            o->th[a][k] = nv ? x->sI[a] * so / (3.0 * nv) : (double)NAN;
            o->lam[a][k] = rga_lambda(n, o->Y, o->Z, NULL, NULL, NULL);
        }
        rgco_standardise(n, o->Y, o->C[a].scale, o->X);
        rga_vdf3_add(o->C[a].blk[f->block], n, o->X);
        rgco_standardise(n, o->Z, o->O[a].scale, o->X);
        rga_vdf3_add(o->O[a].blk[f->block], n, o->X);
    }
    return RG_OK;
}

/* The record: the species count, each species' series (T, theta, Lambda
 * per configuration) and, after a first configuration, each species'
 * scales and VDF blocks. */
static void species_save(const void *self, rgw_out *w)
{
    const species_obs *o = self;
    const rgco_ctx *x = o->x;
    rgw_u64(w, (uint64_t)x->ns);
    size_t n = x->n < x->cap ? x->n : x->cap;
    for (int a = 0; a < x->ns; a++)
        for (size_t k = 0; k < n; k++) {
            rgw_f64(w, o->T[a][k]);
            rgw_f64(w, o->th[a][k]);
            rgw_f64(w, o->lam[a][k]);
        }
    if (x->n == 0) return;
    for (int a = 0; a < x->ns; a++)
        rgco_vdfpair_save(&o->C[a], &o->O[a], x->c.blocks, w);
}

static rg_status species_restore(void *self, rgw_in *in, char *err,
                                 size_t len)
{
    species_obs *o = self;
    const rgco_ctx *x = o->x;
    if (rgw_get_u64(in) != (uint64_t)x->ns) goto bad;
    size_t n = x->n < x->cap ? x->n : x->cap;
    for (int a = 0; a < x->ns; a++)
        for (size_t k = 0; k < n; k++) {
            o->T[a][k] = rgw_get_f64(in);
            o->th[a][k] = rgw_get_f64(in);
            o->lam[a][k] = rgw_get_f64(in);
        }
    if (in->bad) goto bad;
    if (x->n == 0) return RG_OK;
    for (int a = 0; a < x->ns; a++) {
        rg_status st =
            rgco_vdfpair_restore(&o->C[a], &o->O[a], &x->c, in, err, len);
        if (st != RG_OK) return st;
    }
    return RG_OK;
bad:
    snprintf(err, len, "corrupt species series");
    return RG_ERR_FORMAT;
}

static void tail_into(const rgco_tail *t, double *alpha, double *alpha_err,
                      double *gamma, double *gamma_err, int *nblk,
                      double flat[4])
{
    *alpha = t->alpha;
    *alpha_err = t->alpha_err;
    *gamma = t->gamma;
    *gamma_err = t->gamma_err;
    *nblk = t->nblk;
    memcpy(flat, t->flat, sizeof t->flat);
}

static void species_results(const void *self, rgco_summary *res)
{
    const species_obs *o = self;
    const rgco_ctx *x = o->x;
    size_t n = x->n < x->cap ? x->n : x->cap;
    res->nspecies = x->ns;
    for (int a = 0; a < x->ns; a++) {
        rgco_species_summary *q = &res->species[a];
        q->Lambda = rgst_block_mean(o->lam[a], n);
        q->T = rgst_block_mean(o->T[a], n);
        q->theta = rgst_block_mean(o->th[a], n);
        q->theta_over_T = rgst_block_ratio(o->th[a], o->T[a], n);
        q->T_ratio = rgst_block_ratio(o->T[a], o->T[0], n);
        rgco_tail t;
        rgco_vdfset_tail(&o->C[a], &x->c, &t);
        tail_into(&t, &q->alpha_C, &q->alpha_C_err, &q->gamma_C,
                  &q->gamma_C_err, &q->alpha_blocks_C, q->flatness_C);
        rgco_vdfset_tail(&o->O[a], &x->c, &t);
        tail_into(&t, &q->alpha_Omega, &q->alpha_Omega_err, &q->gamma_Omega,
                  &q->gamma_Omega_err, &q->alpha_blocks_Omega,
                  q->flatness_Omega);
    }
}

const rgco_type rgco_obs_species = {
    "species", RGCO_TAG_SPECIES, 1, species_wants, species_create,
    species_feed, species_save, species_restore, species_results, NULL,
    species_destroy,
};
