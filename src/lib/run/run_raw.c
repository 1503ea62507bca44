/*
 * run_raw.c - the complete state of a run as one blob, for checkpoints
 * (rgrun_raw_size, rgrun_raw_write, rgrun_raw_read; see run.h).
 *
 * Invariant: rgrun_raw_read(rgrun_raw_write(r)) is a run whose future is
 * bit-identical to r's, and it refuses, with one line, any blob that does
 * not describe a run rgrun_advance could have reached: every size is checked
 * against the bytes there are before anything is allocated.
 */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "params.h"
#include "run.h"
#include "run_impl.h"
#include "wire.h"

/* The blob: magic; the configuration; the initial state (if given); every
 * driver field; the profile sums; the samples; the engine's own blob. All
 * in native byte order (wire.h), each field on its own.
 *
 * The configuration (format 6) is a count of records, each a key (u64
 * length, its bytes) and a value (u64 length, its bytes): one per row of
 * the parameter registry (params.h) under its name, 8 bytes (f64, or i64,
 * or u64 for the seed); "rescale-below" (f64); "species", the species
 * table as format 5 stores it. A record a reader does not know is refused;
 * one it misses takes rgrun_config_default's value, so a new parameter is
 * a new row and its record, with no new format. Format 7 adds the flow
 * watch (run_flow.c) after the profile sums. */
#define RUN_MAGIC 0x374e555253475231ULL    /* "1RGSRUN7" */
/* "1RGSRUN6": no flow watch (a resumed run watches afresh) */
#define RUN_MAGIC_V6 0x364e555253475231ULL
/* "1RGSRUN5": the configuration as 20 positional fields and the table */
#define RUN_MAGIC_V5 0x354e555253475231ULL
/* "1RGSRUN4": before polydispersity (no distributions, no sizes per
 * particle); read as discrete species */
#define RUN_MAGIC_V4 0x344e555253475231ULL
/* "1RGSRUN3": before mixtures (no species table); read as one species */
#define RUN_MAGIC_V3 0x334e555253475231ULL
/* "1RGSRUN2": before friction (no mu, no sliding count, no split
 * dissipation); read as mu = inf */
#define RUN_MAGIC_V2 0x324e555253475231ULL
#define RUN_MAGIC_V1 0x314e555253475231ULL /* "1RGSRUN1": no snapshot_every */
#define SAMPLE_DOUBLES 27

static void sample_doubles(const rg_sample *s, double x[SAMPLE_DOUBLES])
{
    const rg_obs *o = &s->o;
    double y[SAMPLE_DOUBLES] = {
        s->t,          s->cpp,         o->T,           o->Txx,
        o->Tyy,        o->Tzz,         o->Txy,         o->theta,
        o->Lambda,     o->mean_spin.x, o->mean_spin.y, o->mean_spin.z,
        o->mean_C.x,   o->mean_C.y,    o->mean_C.z,    o->energy,
        s->dt,         s->virial[0],   s->virial[1],   s->virial[2],
        s->virial[3],  s->virial[4],   s->virial[5],   s->ncoll,
        0.0,           0.0,            0.0};
    memcpy(x, y, sizeof y);
}

static void sample_from(rg_sample *s, const double x[SAMPLE_DOUBLES])
{
    rg_obs *o = &s->o;
    s->t = x[0], s->cpp = x[1];
    o->T = x[2], o->Txx = x[3], o->Tyy = x[4], o->Tzz = x[5], o->Txy = x[6];
    o->theta = x[7], o->Lambda = x[8];
    o->mean_spin = rgv_make(x[9], x[10], x[11]);
    o->mean_C = rgv_make(x[12], x[13], x[14]);
    o->energy = x[15];
    s->dt = x[16];
    for (int k = 0; k < 6; k++) s->virial[k] = x[17 + k];
    s->ncoll = x[23];
}

/* A species' observables of one sample (the fields the averages use). */
#define SPECIES_DOUBLES 7
static void species_doubles(const rg_obs *o, double y[SPECIES_DOUBLES])
{
    y[0] = o->T, y[1] = o->theta, y[2] = o->Lambda, y[3] = o->Txx;
    y[4] = o->Tyy, y[5] = o->Tzz, y[6] = o->Txy;
}

static void species_from(rg_obs *o, const double y[SPECIES_DOUBLES])
{
    memset(o, 0, sizeof *o);
    o->T = y[0], o->theta = y[1], o->Lambda = y[2], o->Txx = y[3];
    o->Tyy = y[4], o->Tzz = y[5], o->Txy = y[6];
}

/* The species table: their count; per species its name, count, fraction,
 * diameter, mass, kappa and (format 5 on) distribution, width, cut and
 * mass law; the pairs a <= b. */
static void species_write(rgw_out *w, const rg_run_config *c)
{
    rgw_i64(w, c->nspecies);
    for (int a = 0; a < c->nspecies; a++) {
        char name[RGRUN_NAME_MAX] = {0};
        snprintf(name, sizeof name, "%s", c->species_name[a]);
        rgw_put(w, name, sizeof name);
        const rg_species *sp = &c->mix.sp[a];
        rgw_i64(w, sp->count);
        rgw_f64(w, sp->fraction);
        rgw_f64(w, sp->diameter);
        rgw_f64(w, sp->mass);
        rgw_f64(w, sp->kappa);
        rgw_i64(w, sp->dist);
        rgw_f64(w, sp->width);
        rgw_f64(w, sp->dmin);
        rgw_f64(w, sp->dmax);
        rgw_i64(w, sp->mass_law);
    }
    for (int a = 0; a < c->nspecies; a++)
        for (int b = a; b < c->nspecies; b++) {
            rgw_f64(w, c->mix.pair[a][b].e);
            rgw_f64(w, c->mix.pair[a][b].beta);
            rgw_f64(w, c->mix.pair[a][b].mu);
        }
}

/* The same back (v4: without the distribution fields); 0 or -1. */
static int species_read(rgw_in *in, rg_run_config *c, int v4)
{
    int64_t ns = rgw_get_i64(in);
    if (ns < 0 || ns > RG_SPECIES_MAX) return -1;
    c->nspecies = (int)ns;
    c->mix.n = (int)ns;
    for (int a = 0; a < c->nspecies; a++) {
        const char *name = rgw_take(in, RGRUN_NAME_MAX);
        if (!name) return -1;
        memcpy(c->species_name[a], name, RGRUN_NAME_MAX);
        c->species_name[a][RGRUN_NAME_MAX - 1] = '\0'; /* checked later */
        rg_species *sp = &c->mix.sp[a];
        int64_t count = rgw_get_i64(in);
        if (count < 0 || count > INT32_MAX) return -1;
        sp->count = (int)count;
        sp->fraction = rgw_get_f64(in);
        sp->diameter = rgw_get_f64(in);
        sp->mass = rgw_get_f64(in);
        sp->kappa = rgw_get_f64(in);
        if (v4) continue; /* format 4: discrete species */
        int64_t dist = rgw_get_i64(in);
        sp->width = rgw_get_f64(in);
        sp->dmin = rgw_get_f64(in);
        sp->dmax = rgw_get_f64(in);
        int64_t law = rgw_get_i64(in);
        if (dist < 0 || dist > 2 || law < 0 || law > 1) return -1;
        sp->dist = (int)dist;
        sp->mass_law = (int)law;
    }
    for (int a = 0; a < c->nspecies; a++)
        for (int b = a; b < c->nspecies; b++) {
            rg_contact *q = &c->mix.pair[a][b];
            q->e = rgw_get_f64(in);
            q->beta = rgw_get_f64(in);
            q->mu = rgw_get_f64(in);
            c->mix.pair[b][a] = *q;
        }
    return in->bad ? -1 : 0;
}

static void record_key(rgw_out *w, const char *key, uint64_t vlen)
{
    rgw_u64(w, strlen(key));
    rgw_put(w, key, strlen(key));
    rgw_u64(w, vlen);
}

static void config_write(rgw_out *w, const rg_run_config *c)
{
    size_t n = rg_param_count();
    rgw_u64(w, n + 2);
    for (size_t k = 0; k < n; k++) {
        const rg_param *p = rg_param_at(k);
        const char *at = (const char *)c + p->offset;
        record_key(w, p->name, 8);
        if (p->type == RG_PARAM_DOUBLE) rgw_f64(w, *(const double *)at);
        else if (p->type == RG_PARAM_U64) rgw_u64(w, *(const uint64_t *)at);
        else rgw_i64(w, *(const int *)at);
    }
    record_key(w, "rescale-below", 8);
    rgw_f64(w, c->rescale_below);
    rgw_out m = {NULL, 0};
    species_write(&m, c);
    record_key(w, "species", m.pos);
    species_write(w, c);
}

/* One record's value into c: 0, -1 corrupt, -2 an unknown key. */
static int record_read(rgw_in *v, const char *key, rg_run_config *c)
{
    if (strcmp(key, "species") == 0)
        return species_read(v, c, 0) == 0 && v->pos == v->len ? 0 : -1;
    if (v->len != 8) return -1;
    if (strcmp(key, "rescale-below") == 0) {
        c->rescale_below = rgw_get_f64(v);
        return 0;
    }
    const rg_param *p = rg_param_find(key);
    if (!p) return -2;
    char *at = (char *)c + p->offset;
    if (p->type == RG_PARAM_DOUBLE) {
        *(double *)at = rgw_get_f64(v);
    } else if (p->type == RG_PARAM_U64) {
        *(uint64_t *)at = rgw_get_u64(v);
    } else {
        int64_t x = rgw_get_i64(v);
        if (x < INT32_MIN || x > INT32_MAX) return -1;
        *(int *)at = (int)x;
    }
    return 0;
}

/* Format 6: the records over rgrun_config_default; 0, or -1 with a
 * message. */
static int config_read_records(rgw_in *in, rg_run_config *c, char *why,
                               size_t len)
{
    rgrun_config_default(c);
    uint64_t n = rgw_get_u64(in);
    char seen[64][64];
    if (in->bad || n > 64) {
        snprintf(why, len, "corrupt run configuration (%llu records)",
                 (unsigned long long)n);
        return -1;
    }
    for (uint64_t k = 0; k < n; k++) {
        uint64_t kl = rgw_get_u64(in);
        const char *kp = kl > 0 && kl < 64 ? rgw_take(in, (size_t)kl) : NULL;
        uint64_t vl = kp ? rgw_get_u64(in) : 0;
        const void *vp = kp && vl <= in->len - in->pos
                             ? rgw_take(in, (size_t)vl) : NULL;
        if (!vp) {
            snprintf(why, len, "corrupt run configuration (record %llu)",
                     (unsigned long long)k);
            return -1;
        }
        memcpy(seen[k], kp, (size_t)kl);
        seen[k][kl] = '\0';
        for (uint64_t j = 0; j < k; j++)
            if (strcmp(seen[j], seen[k]) == 0) {
                snprintf(why, len, "corrupt run configuration ('%.63s' twice)",
                         seen[k]);
                return -1;
            }
        rgw_in v = {vp, (size_t)vl, 0, 0};
        int rc = record_read(&v, seen[k], c);
        if (rc == -2)
            snprintf(why, len, "run configuration: unknown parameter '%.63s' "
                     "(written by a newer roughgas?)", seen[k]);
        else if (rc != 0 || v.bad)
            snprintf(why, len, "corrupt run configuration ('%.63s')", seen[k]);
        if (rc != 0 || v.bad) return -1;
    }
    rgrun_config_own(c);
    return 0;
}

/* Formats 2 to 5: 20 positional fields (mu from format 3 on, the table
 * from format 4); 0, or -1 when an integer field does not fit (the check
 * names ranges) */
static int config_read(rgw_in *in, rg_run_config *c, int v2, int v3, int v4)
{
    rg_params *p = &c->p;
    memset(c, 0, sizeof *c); /* formats 2 and 3: one species */
    int64_t N = rgw_get_i64(in);
    p->phi = rgw_get_f64(in);
    p->e = rgw_get_f64(in);
    p->beta = rgw_get_f64(in);
    p->kappa = rgw_get_f64(in);
    p->shear = rgw_get_f64(in);
    p->T0 = rgw_get_f64(in);
    p->seed = rgw_get_u64(in);
    p->cell = rgw_get_f64(in);
    p->tc = rgw_get_f64(in);
    c->warmup = rgw_get_f64(in);
    c->collisions = rgw_get_f64(in);
    c->sample_every = rgw_get_f64(in);
    int64_t rescale = rgw_get_i64(in);
    c->rescale_below = rgw_get_f64(in);
    int64_t bins = rgw_get_i64(in);
    c->collapse_factor = rgw_get_f64(in);
    int64_t snap = rgw_get_i64(in);
    p->mu = v2 ? HUGE_VAL : rgw_get_f64(in);
    if (!(v2 || v3) && species_read(in, c, v4) != 0) return -1;
    rgrun_config_own(c);
    if (N < INT32_MIN || N > INT32_MAX || rescale < INT32_MIN ||
        rescale > INT32_MAX || bins < INT32_MIN || bins > INT32_MAX ||
        snap < INT32_MIN || snap > INT32_MAX)
        return -1;
    p->N = (int)N;
    c->rescale = (int)rescale;
    c->profile_bins = (int)bins;
    c->snapshot_every = (int)snap;
    return 0;
}

static void raw_put(const rg_run *r, rgw_out *w)
{
    rgw_u64(w, RUN_MAGIC);
    config_write(w, &r->c);
    size_t n = (size_t)r->N;
    /* format 5: sizes given per particle (an XYZ file's), the engine's
     * copies; drawn sizes follow from the table and the seed */
    int given = r->c.mix.diameter_of || r->c.mix.mass_of;
    rgw_u64(w, (uint64_t)given);
    if (given) {
        rgw_put(w, rgs_diameters(r->sim), n * sizeof(double));
        rgw_put(w, rgs_masses(r->sim), n * sizeof(double));
    }
    /* 0: from the seed; 1: a given state; 2: one with a shear offset */
    rgw_u64(w, r->init ? (r->init_offset != 0.0 ? 2 : 1) : 0);
    if (r->init) rgw_put(w, r->init, 3 * n * sizeof *r->init);
    if (r->init && r->init_offset != 0.0) rgw_f64(w, r->init_offset);
    rgw_f64(w, r->scale);
    rgw_f64(w, r->t_true);
    rgw_f64(w, r->t_sim_last);
    rgw_f64(w, r->t_start);
    rgw_i64(w, r->measuring);
    rgw_i64(w, r->done);
    rgw_i64(w, r->rescales);
    rgw_u64(w, r->coll_warm);
    rgw_u64(w, r->coll_end);
    rgw_u64(w, r->coll_next);
    rgw_i64(w, r->sample_index);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) rgw_f64(w, r->virial[a][b]);
    for (int k = 0; k < 6; k++) rgw_f64(w, r->vir_int[k]);
    rgw_f64(w, r->coll_int);
    rgw_f64(w, r->dissipated);
    rgw_u64(w, r->coll_measured);
    rgw_f64(w, r->dissipated_n); /* format 3 */
    rgw_f64(w, r->dissipated_t);
    rgw_u64(w, r->slide_measured);
    rgw_u64(w, r->cw_end);
    rgw_f64(w, r->cw_t0);
    rgw_i64(w, r->cw_n);
    for (int k = 0; k < CW_HIST; k++) rgw_f64(w, r->cw_dt[k]);
    rgw_u64(w, r->ew_end);
    rgw_f64(w, r->ew_t0);
    rgw_u64(w, r->last_coll_ev);
    for (int b = 0; b < r->c.profile_bins; b++) {
        rgw_f64(w, r->prof_sum[b]);
        rgw_f64(w, r->prof_count[b]);
    }
    rgrun_impl_flow_put(r, w); /* format 7 */
    rgw_u64(w, r->nsample);
    for (size_t k = 0; k < r->nsample; k++) {
        double x[SAMPLE_DOUBLES];
        sample_doubles(&r->samples[k], x);
        rgw_i64(w, r->samples[k].measuring);
        for (int j = 0; j < SAMPLE_DOUBLES; j++) rgw_f64(w, x[j]);
        for (int a = 0; a < r->ns; a++) { /* a mixture's species */
            double y[SPECIES_DOUBLES];
            species_doubles(&r->sp_obs[k * (size_t)r->ns + (size_t)a], y);
            for (int j = 0; j < SPECIES_DOUBLES; j++) rgw_f64(w, y[j]);
        }
        for (int a = 0; a < r->nclass; a++) { /* format 5: size classes */
            double y[SPECIES_DOUBLES];
            species_doubles(&r->cl_obs[k * (size_t)r->nclass + (size_t)a], y);
            for (int j = 0; j < SPECIES_DOUBLES; j++) rgw_f64(w, y[j]);
        }
    }
    for (int a = 0; a < r->ns; a++) {
        for (int x = 0; x < 3; x++)
            for (int y = 0; y < 3; y++) rgw_f64(w, r->sp_virial[a][x][y]);
        for (int b = a; b < r->ns; b++) rgw_u64(w, r->pair_coll[a][b]);
    }
    rgco_state_put(r->cells, w);
    rgrw_state_put(r, w); /* walled gases */
    size_t elen = rgs_raw_size(r->sim);
    rgw_u64(w, elen);
    if (w->buf) rgs_raw_write(r->sim, w->buf + w->pos);
    w->pos += elen;
}

size_t rgrun_raw_size(const rg_run *r)
{
    rgw_out w = {NULL, 0};
    raw_put(r, &w);
    return w.pos;
}

void rgrun_raw_write(const rg_run *r, void *buf)
{
    rgw_out w = {buf, 0};
    raw_put(r, &w);
}

static int finite_nonneg(double x) { return isfinite(x) && x >= 0.0; }

#define REFUSE(...)                                                         \
    do {                                                                    \
        snprintf(err, errlen, __VA_ARGS__);                                 \
        return RG_ERR_STATE;                                                \
    } while (0)

/* What comes before the driver: the magic, the configuration, the sizes
 * given per particle (into *sizes, the caller frees them) and the initial
 * state (a view into the blob). */
typedef struct {
    int v2;                /* format 2: no friction fields */
    int v6;                /* format 6 or older: no flow watch */
    rg_run_config c;
    double *sizes;         /* given sizes until the engine has copied them */
    const void *init;      /* the given initial state, or NULL */
    double init_offset;
} raw_head;

static rg_status read_head(rgw_in *in, raw_head *h, char *err, size_t errlen)
{
    char why[320];
    size_t len = in->len;
    uint64_t magic = rgw_get_u64(in);
    if (magic == RUN_MAGIC_V1)
        REFUSE("a run state of an older roughgas (format 1, before "
               "--snapshot-every): finish that run with the roughgas that "
               "started it");
    int v2 = magic == RUN_MAGIC_V2, v3 = magic == RUN_MAGIC_V3;
    int v4 = v2 || v3 || magic == RUN_MAGIC_V4;
    h->v2 = v2;
    h->v6 = magic != RUN_MAGIC;
    if (magic == RUN_MAGIC || magic == RUN_MAGIC_V6) {
        if (config_read_records(in, &h->c, why, sizeof why) != 0)
            REFUSE("%s", why);
    } else if (magic != RUN_MAGIC_V5 && !v4) {
        REFUSE("not a roughgas run state");
    } else if (config_read(in, &h->c, v2, v3, v4) != 0 || in->bad) {
        REFUSE("corrupt run configuration");
    }
    rg_run_config *c = &h->c;
    uint64_t given = v4 ? 0 : rgw_get_u64(in);
    if (in->bad || given > 1 || (given && c->nspecies == 0))
        REFUSE("corrupt run configuration (sizes per particle)");
    if (given) {
        size_t ng = (size_t)(c->p.N > 0 ? c->p.N : 0);
        if (ng == 0 || ng > (len - in->pos) / (2 * sizeof(double)))
            REFUSE("truncated run state (sizes of %d particles)", c->p.N);
        h->sizes = malloc(2 * ng * sizeof *h->sizes);
        if (!h->sizes) {
            snprintf(err, errlen, "out of memory for N = %d", c->p.N);
            return RG_ERR_NOMEM;
        }
        memcpy(h->sizes, rgw_take(in, 2 * ng * sizeof *h->sizes),
               2 * ng * sizeof *h->sizes);
        c->mix.diameter_of = h->sizes;
        c->mix.mass_of = h->sizes + ng;
    }
    if (rgrun_config_check(c, why, sizeof why) != RG_OK)
        REFUSE("invalid run configuration: %s", why);
    size_t n = (size_t)c->p.N;
    /* every particle takes more than 64 bytes of the engine's part: N must
       fit the blob before anything of size N is allocated */
    if (n > len / 64)
        REFUSE("run state too short for N = %d (%zu bytes)", c->p.N, len);
    uint64_t kind = rgw_get_u64(in);
    if (kind > 2) REFUSE("corrupt run state: initial state kind %" PRIu64, kind);
    /* sizes first, against the bytes there are, before any allocation */
    if (kind >= 1 && n > (len - in->pos) / (9 * sizeof(double)))
        REFUSE("truncated run state (initial state of %zu particles)", n);
    if (kind >= 1) h->init = rgw_take(in, 9 * n * sizeof(double));
    h->init_offset = kind == 2 ? rgw_get_f64(in) : 0.0;
    if (in->bad) REFUSE("truncated run state");
    return RG_OK;
}

/* The driver's own fields, each checked. */
static rg_status read_driver(rgw_in *in, rg_run *r, int v2, char *err,
                             size_t errlen)
{
    r->scale = rgw_get_f64(in);
    r->t_true = rgw_get_f64(in);
    r->t_sim_last = rgw_get_f64(in);
    r->t_start = rgw_get_f64(in);
    int64_t measuring = rgw_get_i64(in), done = rgw_get_i64(in);
    int64_t rescales = rgw_get_i64(in);
    uint64_t cwarm = rgw_get_u64(in), cend = rgw_get_u64(in);
    r->coll_next = rgw_get_u64(in);
    int64_t sidx = rgw_get_i64(in);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) r->virial[a][b] = rgw_get_f64(in);
    for (int k = 0; k < 6; k++) r->vir_int[k] = rgw_get_f64(in);
    r->coll_int = rgw_get_f64(in);
    r->dissipated = rgw_get_f64(in);
    r->coll_measured = rgw_get_u64(in);
    if (v2) {
        /* constant beta: nothing slid; the split of what was dissipated
         * before the checkpoint is not known unless nothing was */
        r->dissipated_n = r->dissipated_t =
            r->coll_measured == 0 ? 0.0 : (double)NAN;
        r->slide_measured = 0;
    } else {
        r->dissipated_n = rgw_get_f64(in);
        r->dissipated_t = rgw_get_f64(in);
        r->slide_measured = rgw_get_u64(in);
    }
    r->cw_end = rgw_get_u64(in);
    r->cw_t0 = rgw_get_f64(in);
    int64_t cwn = rgw_get_i64(in);
    for (int k = 0; k < CW_HIST; k++) r->cw_dt[k] = rgw_get_f64(in);
    r->ew_end = rgw_get_u64(in);
    r->ew_t0 = rgw_get_f64(in);
    r->last_coll_ev = rgw_get_u64(in);
    if (in->bad) REFUSE("truncated run state");
    if (!(isfinite(r->scale) && r->scale > 0.0) || !isfinite(r->t_true) ||
        !isfinite(r->t_sim_last) || !isfinite(r->t_start) ||
        !(measuring == 0 || measuring == 1) || !(done == 0 || done == 1) ||
        rescales < 0 || rescales > INT32_MAX || cwarm != r->coll_warm ||
        cend != r->coll_end || r->coll_next > r->coll_end || sidx < 1 ||
        (double)sidx > (double)r->cap * 2.0 + 2.0 || cwn < 0 ||
        cwn > CW_HIST || !isfinite(r->cw_t0) || !isfinite(r->ew_t0) ||
        !finite_nonneg(r->coll_int) || !isfinite(r->dissipated) ||
        isinf(r->dissipated_n) || isinf(r->dissipated_t) ||
        r->slide_measured > r->coll_measured)
        REFUSE("corrupt run state: a driver field is out of range");
    r->measuring = (int)measuring;
    r->done = (int)done;
    r->rescales = (int)rescales;
    r->sample_index = (long)sidx;
    r->cw_n = (int)cwn;
    for (int a = 0; a < 9; a++)
        if (!isfinite(r->virial[a / 3][a % 3]))
            REFUSE("corrupt run state: a non-finite virial");
    for (int k = 0; k < 6; k++)
        if (!isfinite(r->vir_int[k]))
            REFUSE("corrupt run state: a non-finite virial");
    for (int k = 0; k < CW_HIST; k++)
        if (!finite_nonneg(r->cw_dt[k]))
            REFUSE("corrupt run state: a bad collapse window");
    for (int b = 0; b < r->c.profile_bins; b++) {
        r->prof_sum[b] = rgw_get_f64(in);
        r->prof_count[b] = rgw_get_f64(in);
        if (!in->bad && (!isfinite(r->prof_sum[b]) ||
                         !finite_nonneg(r->prof_count[b])))
            REFUSE("corrupt run state: profile bin %d", b);
    }
    return RG_OK;
}

/* The samples (with each species' and size class's observables), then the
 * species' virials and the pairs' collision counts. */
static rg_status read_samples(rgw_in *in, rg_run *r, char *err,
                              size_t errlen)
{
    uint64_t ns = rgw_get_u64(in);
    if (in->bad) REFUSE("truncated run state");
    size_t per = 8 + SAMPLE_DOUBLES * 8 +
                 (size_t)(r->ns + r->nclass) * SPECIES_DOUBLES * 8;
    if (ns < 1 || ns > r->cap || ns > (in->len - in->pos) / per)
        REFUSE("corrupt run state: %" PRIu64 " samples (at most %zu)", ns,
               r->cap);
    if (rgrun_impl_room(r, (size_t)ns) != RG_OK) {
        snprintf(err, errlen, "out of memory for %" PRIu64 " samples", ns);
        return RG_ERR_NOMEM;
    }
    for (uint64_t k = 0; k < ns; k++) {
        rg_sample *s = &r->samples[k];
        int64_t m = rgw_get_i64(in);
        double x[SAMPLE_DOUBLES], y[SPECIES_DOUBLES];
        for (int j = 0; j < SAMPLE_DOUBLES; j++) x[j] = rgw_get_f64(in);
        s->measuring = (int)m;
        sample_from(s, x);
        for (int a = 0; a < r->ns + r->nclass; a++) {
            for (int j = 0; j < SPECIES_DOUBLES; j++) y[j] = rgw_get_f64(in);
            species_from(a < r->ns
                             ? &r->sp_obs[k * (size_t)r->ns + (size_t)a]
                             : &r->cl_obs[k * (size_t)r->nclass +
                                          (size_t)(a - r->ns)],
                         y);
        }
        /* what take_sample guarantees: finite values, in order */
        const rg_sample *q = k ? &r->samples[k - 1] : NULL;
        if ((m != 0 && m != 1) || !isfinite(s->o.T + s->o.theta + s->o.energy) ||
            !(s->t >= (q ? q->t : -HUGE_VAL)) ||
            !(s->cpp >= (q ? q->cpp : 0.0)) || (q && q->measuring > m) ||
            !finite_nonneg(s->dt) || !finite_nonneg(s->ncoll))
            REFUSE("corrupt run state: sample %" PRIu64, k);
        r->nmeasured += (size_t)m;
    }
    r->nsample = (size_t)ns;
    for (int a = 0; a < r->ns; a++) {
        for (int x = 0; x < 3; x++)
            for (int y = 0; y < 3; y++) {
                r->sp_virial[a][x][y] = rgw_get_f64(in);
                if (!in->bad && !isfinite(r->sp_virial[a][x][y]))
                    REFUSE("corrupt run state: a non-finite species virial");
            }
        for (int b = a; b < r->ns; b++) r->pair_coll[a][b] = rgw_get_u64(in);
    }
    if (in->bad) REFUSE("truncated run state");
    uint64_t sum = 0;
    for (int a = 0; a < r->ns; a++)
        for (int b = a; b < r->ns; b++) sum += r->pair_coll[a][b];
    if (r->ns > 0 && sum != r->coll_measured)
        REFUSE("corrupt run state: the pairs' collisions add up to %" PRIu64
               ", not %" PRIu64,
               sum, r->coll_measured);
    return RG_OK;
}

/* The cell observer and the engine, rebuilt and checked against the
 * driver. */
static rg_status read_engine(rgw_in *in, rg_run *r, const raw_head *h,
                             char *err, size_t errlen)
{
    char why[320];
    size_t n = (size_t)h->c.p.N;
    if (rgrun_impl_cells(r, why, sizeof why) != RG_OK) {
        snprintf(err, errlen, "%s", why);
        return RG_ERR_NOMEM;
    }
    if (rgco_state_get(r->cells, in, why, sizeof why) != 0)
        REFUSE("corrupt run state: %s", why);
    rg_status wst = rgrw_state_get(r, in, why, sizeof why);
    if (wst != RG_OK) {
        snprintf(err, errlen, "%s", why);
        return wst;
    }
    uint64_t elen = rgw_get_u64(in);
    if (in->bad) REFUSE("truncated run state");
    if (elen != in->len - in->pos)
        REFUSE("run state: the engine's part has %" PRIu64 " bytes, %zu are "
               "left",
               elen, in->len - in->pos);
    /* every engine particle takes more than 64 bytes: N fits the blob */
    if (n > elen / 64)
        REFUSE("run state: the engine's part is too short for N = %d",
               h->c.p.N);
    const void *engine = rgw_take(in, (size_t)elen);
    /* the engine as it was: a state without neighbour lists (one written
     * before them) goes on with cells, bit for bit */
    if (engine) r->c.p.nlist = rgs_raw_nlist(engine, (size_t)elen) ? 1 : -1;
    rg_status st;
    if (h->init) {
        rg_vec3 *a = malloc(3 * n * sizeof *a);
        if (!a) {
            snprintf(err, errlen, "out of memory for N = %d", h->c.p.N);
            return RG_ERR_NOMEM;
        }
        memcpy(a, h->init, 3 * n * sizeof *a);
        r->init = a;
        r->init_offset = h->init_offset;
        st = rgs_create_state_at(&r->c.p, h->init_offset, a, a + n, a + 2 * n,
                                 &r->sim, why, sizeof why);
    } else {
        st = rgs_create(&r->c.p, &r->sim, why, sizeof why);
    }
    if (st != RG_OK) {
        snprintf(err, errlen, "cannot rebuild the system: %s", why);
        return st;
    }
    st = rgs_raw_read(r->sim, engine, (size_t)elen, why, sizeof why);
    if (st != RG_OK) REFUSE("%s", why);
    rgrun_impl_species(r);
    double L[3];
    rgs_box_cells(r->sim, L); /* the walls' gap included */
    r->V = L[0] * L[1] * L[2];
    /* the driver against the engine */
    uint64_t nc = rgs_collisions(r->sim);
    if (r->coll_measured > nc || nc > r->coll_end ||
        r->last_coll_ev > rgs_events(r->sim) ||
        (r->done == 0 && nc == r->coll_end) ||
        !(r->samples[r->nsample - 1].cpp <= 2.0 * (double)nc / r->N) ||
        !(r->t_sim_last <= rgs_time(r->sim)))
        REFUSE("run state does not match the engine's (collisions %" PRIu64
               ")",
               nc);
    return RG_OK;
}
#undef REFUSE

rg_status rgrun_raw_read(const void *buf, size_t len, rg_run **out, char *err,
                         size_t errlen)
{
    rgw_in in = {buf, len, 0, 0};
    rg_run *r = NULL;
    raw_head h;
    memset(&h, 0, sizeof h);
    rg_status st = read_head(&in, &h, err, errlen);
    if (st == RG_OK) st = rgrun_impl_alloc(&h.c, &r, err, errlen);
    if (st == RG_OK) st = read_driver(&in, r, h.v2, err, errlen);
    if (st == RG_OK && !h.v6 && rgrun_impl_flow_get(r, &in) != 0) {
        snprintf(err, errlen, "corrupt run state: the flow watch");
        st = RG_ERR_STATE;
    }
    if (st == RG_OK) st = read_samples(&in, r, err, errlen);
    if (st == RG_OK) st = read_engine(&in, r, &h, err, errlen);
    free(h.sizes); /* the run's own configuration points at the engine's */
    if (st != RG_OK) {
        rgrun_destroy(r);
        return st;
    }
    *out = r;
    return RG_OK;
}
