/*
 * cellobs.c - the paper's cell-wise observables over a run (see cellobs.h)
 * as a list of observables (cellobs_impl.h), one per row of TYPES.
 *
 * Per configuration the cell means (rga_cells_compute) give each particle's
 * C and Omega once; every observable of the list then reads the same frame.
 * The saved state is framed: a header (magic, configurations, records) and
 * one record per observable (its tag, its length in bytes, its bytes), so
 * that a reader finds each observable's part without knowing the others'.
 */
#include "cellobs.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cellobs_impl.h"
#include "wire.h"

/* The observables, in the order they are fed, saved and written (each
 * defined in its file, cellobs_NAME.c). Adding one: its file, and its
 * declaration and row here (docs/design.md). */
extern const rgco_type rgco_obs_cells, rgco_obs_vdf, rgco_obs_corr,
    rgco_obs_species, rgco_obs_hcs;
static const rgco_type *const TYPES[] = {
    &rgco_obs_cells,
    &rgco_obs_vdf,
    &rgco_obs_corr,
    &rgco_obs_species,
    &rgco_obs_hcs,
};
#define NTYPES ((int)(sizeof TYPES / sizeof *TYPES))

struct rgco {
    rgco_ctx x;          /* what the observables share */
    rga_cells *cells;    /* the analysis grid */
    rg_vec3 *C, *Om;     /* [N] cell-wise peculiar velocities and spins */
    void *obs[NTYPES];   /* each row's state; NULL: not in this set-up */
};

void rgco_config_default(rgco_config *c)
{
    c->cells = 10;
    c->blocks = 8;
    c->corr_every = 10;
    c->corr_rmax = 10.0;
    c->corr_bins = 100;
    c->vdf_bins = 480;
    c->vdf_range = 12.0;
}

void rgco_destroy(rgco *o)
{
    if (!o) return;
    for (int i = 0; i < NTYPES; i++)
        if (o->obs[i]) TYPES[i]->destroy(o->obs[i]);
    rga_cells_destroy(o->cells);
    free(o->C);
    free(o->Om);
    free(o->x.spec);
    free(o->x.pm);
    free(o->x.pI);
    free(o->x.pd3);
    free(o);
}

/* Create every observable this set-up wants that is not there yet. */
static rg_status attach(rgco *o, char *err, size_t len)
{
    for (int i = 0; i < NTYPES; i++) {
        if (o->obs[i] || (TYPES[i]->wants && !TYPES[i]->wants(&o->x)))
            continue;
        rg_status st = TYPES[i]->create(&o->x, &o->obs[i], err, len);
        if (st != RG_OK) return st;
    }
    return RG_OK;
}

rg_status rgco_create(const rgco_config *c, int N, const double box[3],
                      double shear, double kappa, size_t expected, rgco **out,
                      char *err, size_t len)
{
    if (c->cells < 1 || c->cells > 100 || c->blocks < 2 ||
        c->blocks > RGCO_MAXBLOCK || c->corr_every < 0 || c->corr_bins < 1 ||
        c->corr_bins > 65535 ||
        c->vdf_bins < 20 || c->vdf_bins % 2 || !(c->vdf_range > 2) ||
        !(c->corr_rmax > 0)) {
        snprintf(err, len, "cell observer: a setting is out of range");
        return RG_ERR_PARAM;
    }
    for (int a = 0; a < 3; a++)
        if (!(box[a] > 0.0) || !isfinite(box[a])) {
            snprintf(err, len, "cell observer: box side %c is %g: need a "
                     "finite side > 0", "XYZ"[a], box[a]);
            return RG_ERR_PARAM;
        }
    rgco *o = calloc(1, sizeof *o);
    if (!o) goto nomem;
    o->x.c = *c;
    o->x.N = N;
    for (int a = 0; a < 3; a++) o->x.box[a] = box[a];
    o->x.shear = shear;
    o->x.kappa = kappa;
    o->x.expected = expected > 0 ? expected : 1;
    o->x.cap = o->x.expected + 16;
    o->C = malloc((size_t)N * sizeof *o->C);
    o->Om = malloc((size_t)N * sizeof *o->Om);
    if (!o->C || !o->Om || rga_cells_create(c->cells, N, 0, &o->cells) != RG_OK)
        goto nomem;
    rg_status st = attach(o, err, len);
    if (st != RG_OK) {
        rgco_destroy(o);
        return st;
    }
    *out = o;
    return RG_OK;
nomem:
    rgco_destroy(o);
    snprintf(err, len, "cell observer: out of memory");
    return RG_ERR_NOMEM;
}

rg_status rgco_set_species(rgco *o, int ns, const int *species,
                           const double *mass, const double *diameter,
                           const double *kappa, char *err, size_t len)
{
    if (o->x.n > 0 || o->x.ns > 0 || ns < 1 || ns > RGCO_SPECIES_MAX) {
        snprintf(err, len, "cell observer: %d species (need 1..%d, before "
                 "the first configuration)", ns, RGCO_SPECIES_MAX);
        return RG_ERR_PARAM;
    }
    for (int a = 0; a < ns; a++)
        if (!(mass[a] > 0) || !(diameter[a] > 0) || !(kappa[a] > 0) ||
            !isfinite(mass[a] + diameter[a] + kappa[a])) {
            snprintf(err, len, "cell observer: species %d has mass %g, "
                     "diameter %g, kappa %g (each must be > 0)", a, mass[a],
                     diameter[a], kappa[a]);
            return RG_ERR_PARAM;
        }
    for (int i = 0; i < o->x.N; i++)
        if (species[i] < 0 || species[i] >= ns) {
            snprintf(err, len, "cell observer: particle %d of species %d "
                     "(of %d)", i, species[i], ns);
            return RG_ERR_PARAM;
        }
    size_t N = (size_t)o->x.N;
    o->x.spec = malloc(N * sizeof *o->x.spec);
    o->x.pm = malloc(N * sizeof *o->x.pm);
    o->x.pI = malloc(N * sizeof *o->x.pI);
    o->x.pd3 = malloc(N * sizeof *o->x.pd3);
    if (!o->x.spec || !o->x.pm || !o->x.pI || !o->x.pd3) {
        snprintf(err, len, "cell observer: out of memory");
        return RG_ERR_NOMEM;
    }
    for (int a = 0; a < ns; a++) {
        o->x.sm[a] = mass[a];
        o->x.sI[a] = 0.25 * kappa[a] * mass[a] * diameter[a] * diameter[a];
        o->x.skap[a] = kappa[a];
    }
    for (int i = 0; i < o->x.N; i++) {
        int a = species[i];
        o->x.spec[i] = a;
        o->x.pm[i] = o->x.sm[a];
        o->x.pI[i] = o->x.sI[a];
        o->x.pd3[i] = diameter[a] * diameter[a] * diameter[a];
    }
    o->x.ns = ns;
    return attach(o, err, len);
}

rg_status rgco_set_sizes(rgco *o, const double *mass_of,
                         const double *diameter_of, char *err, size_t len)
{
    if (o->x.ns < 1 || o->x.n > 0) {
        snprintf(err, len, "cell observer: sizes need the species first and "
                           "no configuration yet");
        return RG_ERR_PARAM;
    }
    for (int i = 0; i < o->x.N; i++)
        if (!(mass_of[i] > 0) || !(diameter_of[i] > 0) ||
            !isfinite(mass_of[i] + diameter_of[i])) {
            snprintf(err, len, "cell observer: particle %d has mass %g, "
                     "diameter %g (each must be > 0)", i, mass_of[i],
                     diameter_of[i]);
            return RG_ERR_PARAM;
        }
    for (int i = 0; i < o->x.N; i++) {
        double m = mass_of[i], d = diameter_of[i];
        o->x.pm[i] = m;
        o->x.pI[i] = 0.25 * o->x.skap[o->x.spec[i]] * m * d * d;
        o->x.pd3[i] = d * d * d;
    }
    o->x.sized = 1;
    return RG_OK;
}


rg_status rgco_add(rgco *o, const rg_vec3 *r, const rg_vec3 *v, const rg_vec3 *w,
             double delta, double t, char *err, size_t len)
{
    const rgco_ctx *x = &o->x;
    rg_status cs =
        x->ns > 0 ? rga_cells_compute_mix(o->cells, x->N, r, v, w, x->box,
                                          x->shear, x->pm, x->pI, x->pd3,
                                          o->C, o->Om)
                  : rga_cells_compute(o->cells, x->N, r, v, w, x->box, x->shear,
                                      x->kappa, o->C, o->Om);
    if (cs != RG_OK) {
        snprintf(err, len, "cell observer: cell averages failed");
        return RG_ERR_STATE;
    }
    size_t b = x->n * (size_t)x->c.blocks / x->expected;
    if (b >= (size_t)x->c.blocks) b = (size_t)x->c.blocks - 1;
    rgco_frame f = {r, v, w, delta, t, o->C, o->Om, o->cells, b};
    for (int i = 0; i < NTYPES; i++) {
        if (!o->obs[i]) continue;
        rg_status st = TYPES[i]->feed(o->obs[i], &f, err, len);
        if (st != RG_OK) return st;
    }
    o->x.n++;
    return RG_OK;
}

void rgco_result(const rgco *o, rgco_summary *res)
{
    memset(res, 0, sizeof *res);
    res->samples = o->x.n;
    for (int i = 0; i < NTYPES; i++)
        if (o->obs[i] && TYPES[i]->results)
            TYPES[i]->results(o->obs[i], res);
}

rg_status rgco_write(const rgco *o, const char *dir, char *err, size_t len)
{
    for (int i = 0; i < NTYPES; i++) {
        if (!o->obs[i] || !TYPES[i]->write) continue;
        rg_status st = TYPES[i]->write(o->obs[i], dir, err, len);
        if (st != RG_OK) return st;
    }
    return RG_OK;
}

/* ---------------- the saved state ---------------- */

void rgco_state_put(const rgco *o, rgw_out *w)
{
    uint64_t nrec = 0;
    for (int i = 0; i < NTYPES; i++) nrec += o->obs[i] != NULL;
    rgw_u64(w, RGCO_STATE_MAGIC);
    rgw_u64(w, o->x.n);
    rgw_u64(w, nrec);
    for (int i = 0; i < NTYPES; i++) {
        if (!o->obs[i]) continue;
        rgw_u64(w, TYPES[i]->tag);
        size_t at = w->pos;
        rgw_u64(w, 0); /* the length, set below */
        TYPES[i]->save(o->obs[i], w);
        uint64_t n = (uint64_t)(w->pos - at - sizeof n);
        if (w->buf) memcpy(w->buf + at, &n, sizeof n);
    }
}

static int type_of(uint64_t tag)
{
    for (int i = 0; i < NTYPES; i++)
        if (TYPES[i]->tag == tag) return i;
    return -1;
}

/* One record: the observable of its tag restores exactly its bytes. */
static rg_status get_record(rgco *o, rgw_in *in, int *seen, char *err,
                            size_t len)
{
    uint64_t tag = rgw_get_u64(in), n = rgw_get_u64(in);
    const void *p = in->bad || n > in->len - in->pos ? NULL
                                                     : rgw_take(in, (size_t)n);
    if (!p) {
        snprintf(err, len, "truncated cell-observer state");
        return RG_ERR_FORMAT;
    }
    int i = type_of(tag);
    if (i < 0 || !o->obs[i] || seen[i]) {
        snprintf(err, len, "cell-observer state: %s record (tag %016llx)",
                 i < 0 ? "an unknown" : seen[i] ? "a repeated" : "an unwanted",
                 (unsigned long long)tag);
        return RG_ERR_FORMAT;
    }
    seen[i] = 1;
    rgw_in sub = {p, (size_t)n, 0, 0};
    char why[200];
    rg_status st = TYPES[i]->restore(o->obs[i], &sub, why, sizeof why);
    if (st == RG_OK && (sub.bad || sub.pos != sub.len)) {
        snprintf(why, sizeof why, "%zu of its %zu bytes read", sub.pos,
                 sub.len);
        st = RG_ERR_FORMAT;
    }
    if (st != RG_OK)
        snprintf(err, len, "corrupt cell-observer state (%s): %s",
                 TYPES[i]->name, why);
    return st;
}

/* The framed state: header, records; an optional observable without a
 * record is dropped (no results from it). */
static rg_status get_framed(rgco *o, rgw_in *in, char *err, size_t len)
{
    uint64_t n = rgw_get_u64(in), nrec = rgw_get_u64(in);
    if (in->bad || n > (uint64_t)1e12 || nrec > (uint64_t)NTYPES) {
        snprintf(err, len, "corrupt cell-observer state");
        return RG_ERR_FORMAT;
    }
    o->x.n = (size_t)n;
    int seen[NTYPES] = {0};
    for (uint64_t k = 0; k < nrec; k++) {
        rg_status st = get_record(o, in, seen, err, len);
        if (st != RG_OK) return st;
    }
    for (int i = 0; i < NTYPES; i++) {
        if (!o->obs[i] || seen[i]) continue;
        if (!TYPES[i]->optional) {
            snprintf(err, len, "cell-observer state without its %s",
                     TYPES[i]->name);
            return RG_ERR_FORMAT;
        }
        TYPES[i]->destroy(o->obs[i]);
        o->obs[i] = NULL;
    }
    return RG_OK;
}

rg_status rgco_state_get(rgco *o, rgw_in *in, char *err, size_t len)
{
    size_t at = in->pos;
    if (rgw_get_u64(in) == RGCO_STATE_MAGIC && !in->bad)
        return get_framed(o, in, err, len);
    in->pos = at; /* the untagged state: rewrite it as a framed one */
    in->bad = 0;
    unsigned char *buf;
    size_t n;
    int corr = o->x.c.corr_every > 0;
    rg_status st = rgco_untagged_frame(in, corr, o->x.ns, o->x.c.blocks,
                                       o->x.cap, &buf, &n, err, len);
    if (st != RG_OK) return st;
    rgw_in f = {buf, n, sizeof(uint64_t), 0};
    st = get_framed(o, &f, err, len);
    free(buf);
    return st;
}
