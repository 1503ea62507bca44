/*
 * capi.c - the flat C interface (capi.h) over a run that measures nothing.
 *
 * Invariant: t_view >= the time of the last event and < the time of the
 * next one (or equal to the last event when nothing was asked beyond it),
 * so the gas at t_view is the engine's state moved in free flight, and no
 * particle crosses a cell wall (nor the box boundary) on the way.
 */
#include "capi.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "boundary.h"
#include "checkpoint.h"
#include "mixspec.h"
#include "observe.h"
#include "output.h"
#include "params.h"
#include "run.h"
#include "sim.h"
#include "status.h"
#include "version.h"

/* callers hand flat arrays of doubles; the engine's vectors are the same
 * memory (three doubles, no padding) */
_Static_assert(sizeof(rg_vec3) == 3 * sizeof(double),
               "rg_vec3 must be three packed doubles");

struct rgapi_sim {
    rg_run *run;     /* owns the engine */
    double t_view;   /* the time the gas is viewed at (see above) */
    rg_vec3 *r, *v, *w; /* scratch of N vectors: observe and hash */
};

const char *rgapi_version(void) { return RG_VERSION; }

const char *rgapi_status_string(int status)
{
    return rg_status_string((rg_status)status);
}

/* A run that never ends by itself and measures as little as it can: one
 * sample at the start and one after 1e9 collisions per particle. */
static void quiet_config(rg_run_config *c)
{
    rgrun_config_default(c);
    c->warmup = 0;
    c->collisions = 1e9;
    c->sample_every = 1e9;
    c->rescale = 0;
    c->snapshot_every = 0;
}

static void set_params(rg_params *p, int N, double phi, double e, double beta,
                       double kappa, double shear, double T0, uint64_t seed,
                       double cell, double tc)
{
    rgs_params_default(p);
    p->N = N;
    p->phi = phi;
    p->e = e;
    p->beta = beta;
    p->kappa = kappa;
    p->shear = shear;
    p->T0 = T0;
    p->seed = seed;
    p->cell = cell;
    p->tc = tc;
}

static int wrap(rg_run *run, rgapi_sim **out, char *err, size_t len)
{
    rgapi_sim *s = calloc(1, sizeof *s);
    int N = rgs_N(rgrun_sim(run));
    size_t n = (size_t)N;
    if (s) {
        s->r = malloc(n * sizeof *s->r);
        s->v = malloc(n * sizeof *s->v);
        s->w = malloc(n * sizeof *s->w);
    }
    if (!s || !s->r || !s->v || !s->w) {
        if (s) {
            free(s->r);
            free(s->v);
            free(s->w);
        }
        free(s);
        rgrun_destroy(run);
        snprintf(err, len, "out of memory for N = %d", N);
        return RG_ERR_NOMEM;
    }
    s->run = run;
    s->t_view = rgs_time(rgrun_sim(run));
    *out = s;
    return RG_OK;
}

int rgapi_create(int N, double phi, double e, double beta, double kappa,
                 double shear, double T0, uint64_t seed, double cell,
                 double tc, rgapi_sim **out, char *err, size_t len)
{
    *out = NULL;
    rg_run_config c;
    quiet_config(&c);
    set_params(&c.p, N, phi, e, beta, kappa, shear, T0, seed, cell, tc);
    rg_run *run = NULL;
    rg_status st = rgrun_create(&c, &run, err, len);
    if (st != RG_OK) return st;
    return wrap(run, out, err, len);
}

int rgapi_create_state(int N, double phi, double e, double beta, double kappa,
                       double shear, double T0, double cell, double tc,
                       double delta0, const double *r, const double *v,
                       const double *w, rgapi_sim **out, char *err,
                       size_t len)
{
    *out = NULL;
    if (!r || !v || !w) {
        snprintf(err, len, "positions, velocities and spins are all needed");
        return RG_ERR_PARAM;
    }
    rg_run_config c;
    quiet_config(&c);
    set_params(&c.p, N, phi, e, beta, kappa, shear, T0, 1, cell, tc);
    rg_run *run = NULL;
    rg_status st = rgrun_create_state_at(&c, delta0, (const rg_vec3 *)r,
                                         (const rg_vec3 *)v,
                                         (const rg_vec3 *)w, &run, err, len);
    if (st != RG_OK) return st;
    return wrap(run, out, err, len);
}

int rgapi_checkpoint_read(const char *path, rgapi_sim **out, char *err,
                          size_t len)
{
    *out = NULL;
    rg_run *run = NULL;
    rgck_meta meta;
    /* 0 is success in checkpoint.h's statuses as in rg_status; the kind
     * of failure is told from the file itself, so that this module does
     * not depend on how checkpoint.h names its errors */
    if ((int)rgck_read(path, &run, &meta, err, len) != 0) {
        if (access(path, F_OK) != 0) return RG_ERR_MISSING;
        if (access(path, R_OK) != 0) return RG_ERR_IO;
        return RG_ERR_FORMAT;
    }
    return wrap(run, out, err, len);
}

int rgapi_checkpoint_write(const rgapi_sim *s, const char *dir, char *err,
                           size_t len)
{
    rgck_meta meta;
    memset(&meta, 0, sizeof meta);
    meta.sessions = 1;
    snprintf(meta.version, sizeof meta.version, "%s", RG_VERSION);
    if ((int)rgck_write(dir, s->run, &meta, err, len) != 0) return RG_ERR_IO;
    return RG_OK;
}

void rgapi_destroy(rgapi_sim *s)
{
    if (!s) return;
    rgrun_destroy(s->run);
    free(s->r);
    free(s->v);
    free(s->w);
    free(s);
}

/* The status of a stopped run with its message. */
static int run_failed(rgapi_sim *s, rg_status st, char *err, size_t len)
{
    const char *why = rgrun_error(s->run);
    snprintf(err, len, "%s", why[0] ? why : rg_status_string(st));
    return st;
}

int rgapi_step(rgapi_sim *s, uint64_t n, char *err, size_t len)
{
    rg_status st = n > 0 ? rgrun_advance(s->run, n) : RG_OK;
    s->t_view = rgs_time(rgrun_sim(s->run));
    if (st == RG_OK) return RG_OK;
    if (st == RG_END) {
        snprintf(err, len, "%s", rgrun_ended_early(s->run)
                                     ? "no event is left"
                                     : "the run is complete");
        return RG_END;
    }
    return run_failed(s, st, err, len);
}

int rgapi_advance_to(rgapi_sim *s, double t, char *err, size_t len)
{
    if (!(t >= s->t_view) || !isfinite(t)) {
        snprintf(err, len,
                 "time %.17g is out of range: need a finite time >= the "
                 "current %.17g",
                 t, s->t_view);
        return RG_ERR_PARAM;
    }
    const rg_sim *sim = rgrun_sim(s->run);
    rg_status st = RG_OK;
    while (rgs_next_time(sim) <= t) {
        st = rgrun_advance(s->run, 1);
        if (st != RG_OK) break;
    }
    if (st == RG_OK || st == RG_END) s->t_view = t;
    if (st == RG_OK) return RG_OK;
    if (st == RG_END) {
        snprintf(err, len, "%s", rgrun_ended_early(s->run)
                                     ? "no event is left"
                                     : "the run is complete");
        return RG_END;
    }
    s->t_view = rgs_time(sim);
    return run_failed(s, st, err, len);
}

void rgapi_state(const rgapi_sim *s, double *r, double *v, double *w)
{
    const rg_sim *sim = rgrun_sim(s->run);
    rg_vec3 *rv = (rg_vec3 *)r;
    rgs_state(sim, rv, (rg_vec3 *)v, (rg_vec3 *)w);
    double dt = s->t_view - rgs_time(sim);
    if (!r || !(dt > 0.0)) return;
    /* free flight to the view's time: no event comes before it */
    int N = rgs_N(sim);
    rg_vec3 *vv = v ? (rg_vec3 *)v : s->v;
    if (!v) rgs_state(sim, NULL, vv, NULL);
    for (int i = 0; i < N; i++) {
        rv[i] = rgb_flight_pos(rv[i], dt, vv[i]);
        vv[i] = rgb_flight_vel(vv[i], dt);
    }
}

void rgapi_observe(rgapi_sim *s, double *out)
{
    const rg_sim *sim = rgrun_sim(s->run);
    rgapi_state(s, (double *)s->r, (double *)s->v, (double *)s->w);
    rg_obs o;
    const rg_params *p = rgs_params(sim);
    rgo_measure(p->N, s->r, s->v, s->w, p->shear, p->kappa, &o);
    out[0] = o.T;
    out[1] = o.theta;
    out[2] = o.Txx;
    out[3] = o.Tyy;
    out[4] = o.Tzz;
    out[5] = o.Txy;
    out[6] = o.Lambda;
    out[7] = o.energy / p->N;
}

uint64_t rgapi_hash(rgapi_sim *s)
{
    const rg_sim *sim = rgrun_sim(s->run);
    size_t n = (size_t)rgs_N(sim) * sizeof(rg_vec3);
    rgs_state(sim, s->r, s->v, s->w);
    double t = rgs_time(sim);
    uint64_t h = rgck_fnv1a(s->r, n, RGCK_FNV_OFFSET);
    h = rgck_fnv1a(s->v, n, h);
    h = rgck_fnv1a(s->w, n, h);
    return rgck_fnv1a(&t, sizeof t, h);
}

void rgapi_params(const rgapi_sim *s, double *out)
{
    const rg_params *p = rgs_params(rgrun_sim(s->run));
    out[0] = p->N;
    out[1] = p->phi;
    out[2] = p->e;
    out[3] = p->beta;
    out[4] = p->kappa;
    out[5] = p->shear;
    out[6] = p->T0;
    out[7] = p->cell;
    out[8] = p->tc;
}

uint64_t rgapi_seed(const rgapi_sim *s)
{
    return rgs_params(rgrun_sim(s->run))->seed;
}

int rgapi_N(const rgapi_sim *s) { return rgs_N(rgrun_sim(s->run)); }
double rgapi_L(const rgapi_sim *s) { return rgs_L(rgrun_sim(s->run)); }
double rgapi_time(const rgapi_sim *s) { return s->t_view; }
double rgapi_event_time(const rgapi_sim *s)
{
    return rgs_time(rgrun_sim(s->run));
}
double rgapi_next_time(const rgapi_sim *s)
{
    return rgs_next_time(rgrun_sim(s->run));
}

double rgapi_shear_offset(const rgapi_sim *s)
{
    const rg_sim *sim = rgrun_sim(s->run);
    return rgb_offset_after(rgs_shear_offset(sim), rgs_params(sim)->shear,
                            rgs_L(sim), s->t_view - rgs_time(sim));
}

uint64_t rgapi_events(const rgapi_sim *s)
{
    return rgs_events(rgrun_sim(s->run));
}
uint64_t rgapi_collisions(const rgapi_sim *s)
{
    return rgs_collisions(rgrun_sim(s->run));
}

int rgapi_check(const rgapi_sim *s, char *msg, size_t len)
{
    return rgs_check(rgrun_sim(s->run), msg, len);
}

int rgapi_param_count(void) { return (int)rg_param_count(); }

int rgapi_param_info(int k, const char **name, int *type, double *def,
                     double *min, double *max, unsigned *range,
                     unsigned *flags, const char **unit, const char **help)
{
    const rg_param *p = k >= 0 ? rg_param_at((size_t)k) : NULL;
    if (!p) return -1;
    if (name) *name = p->name;
    if (type) *type = (int)p->type;
    if (def) *def = p->def;
    if (min) *min = p->min;
    if (max) *max = p->max;
    if (range) *range = p->range;
    if (flags) *flags = p->flags;
    if (unit) *unit = p->unit;
    if (help) *help = p->help;
    return 0;
}

/* The species a caller states into list (*ns of them): "species" the text
 * of --species, "poly" that of --poly, "species.NAME.KEY" one key of a
 * [species NAME] section (a new species when no text names it). */
static rg_status species_from(int n, const char *const *names,
                              const char *const *values, rgms_species *list,
                              int *ns, char *err, size_t len)
{
    const char *text = NULL, *poly = NULL;
    *ns = 0;
    for (int k = 0; k < n; k++) {
        if (strcmp(names[k], "species") == 0) text = values[k];
        if (strcmp(names[k], "poly") == 0) poly = values[k];
    }
    rg_status st = RG_OK;
    if (text) st = rgms_parse_species(text, list, ns, err, len);
    if (st == RG_OK && poly) {
        if (text) {
            snprintf(err, len, "--poly is the distribution of the one "
                               "species: a mixture's species take theirs "
                               "as keys (species.NAME.distribution, width, "
                               "min, max)");
            return RG_ERR_PARAM;
        }
        st = rgms_parse_poly(poly, &list[0], err, len);
        *ns = 1;
    }
    for (int k = 0; k < n && st == RG_OK; k++) {
        const char *nm = names[k];
        if (strncmp(nm, "species.", 8) != 0) continue;
        const char *dot = strrchr(nm, '.');
        size_t l = (size_t)(dot - nm) - 8;
        if (l == 0 || l >= RGRUN_NAME_MAX || !dot[1]) {
            snprintf(err, len, "%.100s: need species.NAME.KEY", nm);
            return RG_ERR_PARAM;
        }
        char name[RGRUN_NAME_MAX];
        memcpy(name, nm + 8, l);
        name[l] = '\0';
        int a = 0;
        while (a < *ns && strcmp(list[a].name, name) != 0) a++;
        if (a == *ns) {
            if (text || poly) {
                snprintf(err, len, "%.100s: no species '%s'", nm, name);
                return RG_ERR_PARAM;
            }
            if (a == RG_SPECIES_MAX) {
                snprintf(err, len, "at most %d species", RG_SPECIES_MAX);
                return RG_ERR_PARAM;
            }
            rgms_blank(&list[(*ns)++], name);
        }
        char why[512];
        if (rgms_set(&list[a], dot + 1, values[k], why, sizeof why) != RG_OK) {
            snprintf(err, len, "species '%s': %s", name, why);
            return RG_ERR_PARAM;
        }
    }
    return st;
}

/* The pair keys "pair.A-B.KEY" (KEY e, beta or mu) over c's species table:
 * A-B cut at the one '-' that names two species, as --pair.A-B.KEY. */
static rg_status pairs_from(rg_run_config *c, int n, const char *const *names,
                            const char *const *values, char *err, size_t len)
{
    for (int k = 0; k < n; k++) {
        const char *nm = names[k];
        if (strncmp(nm, "pair.", 5) != 0) continue;
        const char *dot = strrchr(nm, '.'), *ab = nm + 5;
        size_t l = (size_t)(dot - ab);
        if (dot <= ab || l >= 2 * RGRUN_NAME_MAX || !dot[1]) {
            snprintf(err, len, "%.100s: need pair.A-B.KEY", nm);
            return RG_ERR_PARAM;
        }
        const char *key = dot + 1;
        if (strcmp(key, "e") != 0 && strcmp(key, "beta") != 0 &&
            strcmp(key, "mu") != 0) {
            snprintf(err, len, "%.100s: a pair's keys are e, beta and mu", nm);
            return RG_ERR_PARAM;
        }
        char both[2 * RGRUN_NAME_MAX];
        memcpy(both, ab, l);
        both[l] = '\0';
        int ia = -1, ib = -1, found = 0;
        for (char *d = strchr(both, '-'); d; d = strchr(d + 1, '-')) {
            *d = '\0';
            int x = -1, y = -1;
            for (int s = 0; s < c->nspecies; s++) {
                if (strcmp(c->species_name[s], both) == 0) x = s;
                if (strcmp(c->species_name[s], d + 1) == 0) y = s;
            }
            *d = '-';
            if (x >= 0 && y >= 0) found++, ia = x, ib = y;
        }
        if (found != 1) {
            snprintf(err, len, "%.100s: '%s' %s", nm, both,
                     found ? "names more than one pair"
                           : "is not a pair A-B of the species");
            return RG_ERR_PARAM;
        }
        double x;
        if (rgms_number(key, values[k], &x) != 0) {
            snprintf(err, len, "%.100s = %.60s: need a number", nm, values[k]);
            return RG_ERR_PARAM;
        }
        rg_contact *ct = &c->mix.pair[ia][ib];
        if (key[0] == 'e') ct->e = x;
        else if (key[0] == 'b') ct->beta = x;
        else ct->mu = x;
        c->mix.pair[ib][ia] = *ct;
    }
    return RG_OK;
}

/* c from registry names and values as text and the species stated
 * (species_from); the species table is made last, from the run's e, beta,
 * mu and kappa, then the pairs' own laws (pairs_from). */
static rg_status config_from(rg_run_config *c, int n,
                             const char *const *names,
                             const char *const *values, char *err, size_t len)
{
    int N_given = 0;
    for (int k = 0; k < n; k++) {
        if (strcmp(names[k], "species") == 0 || strcmp(names[k], "poly") == 0 ||
            strncmp(names[k], "species.", 8) == 0 ||
            strncmp(names[k], "pair.", 5) == 0)
            continue;
        rg_status st = rg_set_text(c, names[k], values[k], err, len);
        if (st != RG_OK) return st;
        N_given |= strcmp(names[k], "N") == 0;
    }
    rgms_species list[RG_SPECIES_MAX];
    memset(list, 0, sizeof list);
    int ns = 0;
    rg_status st = species_from(n, names, values, list, &ns, err, len);
    if (st != RG_OK) return st;
    st = rgms_apply(c, list, ns, N_given, err, len);
    if (st != RG_OK) return st;
    return pairs_from(c, n, names, values, err, len);
}

static int create_from(rg_run_config *c, int n, const char *const *names,
                       const char *const *values, rgapi_sim **out, char *err,
                       size_t len)
{
    *out = NULL;
    rg_status st = config_from(c, n, names, values, err, len);
    if (st != RG_OK) return st;
    rg_run *run = NULL;
    st = rgrun_create(c, &run, err, len);
    if (st != RG_OK) return st;
    return wrap(run, out, err, len);
}

int rgapi_create_params(int n, const char *const *names,
                        const char *const *values, rgapi_sim **out,
                        char *err, size_t len)
{
    rg_run_config c;
    quiet_config(&c);
    return create_from(&c, n, names, values, out, err, len);
}

int rgapi_create_run(int n, const char *const *names,
                     const char *const *values, rgapi_sim **out, char *err,
                     size_t len)
{
    rg_run_config c;
    rgrun_config_default(&c);
    return create_from(&c, n, names, values, out, err, len);
}

void rgapi_progress(const rgapi_sim *s, double *cpp, double *total,
                    int *done)
{
    if (cpp) *cpp = rgrun_cpp(s->run);
    if (total) *total = rgrun_cpp_total(s->run);
    if (done) *done = rgrun_done(s->run);
}

int rgapi_summary(const rgapi_sim *s, double wall, double cpu, char *buf,
                  size_t buflen, size_t *need, char *err, size_t len)
{
    rg_result *res = malloc(sizeof *res);
    char *text = NULL;
    size_t n = 0;
    FILE *f = res ? open_memstream(&text, &n) : NULL;
    if (!f || rgrun_result(s->run, res) != RG_OK) {
        if (f) fclose(f);
        free(text);
        free(res);
        snprintf(err, len, "out of memory for the summary");
        return RG_ERR_NOMEM;
    }
    rg_timing tm = {wall, cpu};
    rgout_summary_write(f, s->run, res, &tm);
    int bad = ferror(f);
    if (fclose(f) != 0) bad = 1;
    free(res);
    if (bad || !text) {
        free(text);
        snprintf(err, len, "out of memory for the summary");
        return RG_ERR_NOMEM;
    }
    if (need) *need = n + 1;
    if (buf && buflen > 0) {
        size_t m = n < buflen - 1 ? n : buflen - 1;
        memcpy(buf, text, m);
        buf[m] = '\0';
    }
    free(text);
    return RG_OK;
}

int rgapi_get_param(const rgapi_sim *s, const char *name, char *buf,
                    size_t buflen, char *err, size_t len)
{
    return rg_get_text(rgrun_config(s->run), name, buf, buflen, err, len);
}
