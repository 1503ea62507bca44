/*
 * run.c - warm-up and sampling (see run.h); the fields of a run and the
 * invariant of its scale are in run_impl.h, the checkpoint codec in
 * run_raw.c, the time averages in run_result.c. Nothing here writes a
 * file: a snapshot that falls due is handed back (rgrun_snapshot) for the
 * caller to write.
 */
#include "run.h"

#include <assert.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cellobs.h"
#include "init.h"
#include "rng.h"
#include "run_impl.h"


void rgrun_config_default(rg_run_config *c)
{
    memset(c, 0, sizeof *c); /* no species table, every byte defined */
    rgs_params_default(&c->p);
    c->warmup = 200;
    c->collisions = 1000;
    c->sample_every = 1;
    c->rescale = 1;
    c->rescale_below = 0.25;
    c->profile_bins = 10;
    c->collapse_factor = 1000;
    c->flow_stop = 0.5;
    c->snapshot_every = 0;
}

void rgrun_config_own(rg_run_config *c)
{
    if (c->nspecies == 0 && c->p.mix && c->p.mix != &c->mix) {
        /* a table set on p alone: the configuration's own copy of it */
        c->mix = *c->p.mix;
        c->nspecies = c->mix.n;
        for (int a = 0; a < c->nspecies && a < RG_SPECIES_MAX; a++)
            snprintf(c->species_name[a], sizeof c->species_name[a], "s%d", a);
    }
    c->p.mix = c->nspecies > 0 ? &c->mix : NULL;
}

/* The species' names: unique, non-empty, of the characters XYZ columns and
 * JSON keys take as they are. */
static rg_status names_check(const rg_run_config *c, char *err, size_t len)
{
    for (int a = 0; a < c->nspecies; a++) {
        const char *nm = c->species_name[a];
        size_t n = strnlen(nm, RGRUN_NAME_MAX);
        if (n == 0 || n == RGRUN_NAME_MAX) {
            snprintf(err, len, "species %d: a name of 1 to %d characters", a,
                     RGRUN_NAME_MAX - 1);
            return RG_ERR_PARAM;
        }
        for (size_t k = 0; k < n; k++) {
            char ch = nm[k];
            if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                  (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' ||
                  ch == '.')) {
                snprintf(err, len,
                         "species name '%s': letters, digits, '_', '-' and "
                         "'.' only",
                         nm);
                return RG_ERR_PARAM;
            }
        }
        for (int b = 0; b < a; b++)
            if (strcmp(nm, c->species_name[b]) == 0) {
                snprintf(err, len, "species '%s' is named twice", nm);
                return RG_ERR_PARAM;
            }
    }
    return RG_OK;
}

/* The free-cooling rescale: its switch, its threshold, and the laws it
 * suits. Rescaling a cooling gas rests on the dynamics being the same at
 * every speed, which a speed-dependent restitution breaks. */
static rg_status rescale_check(const rg_run_config *c, char *err, size_t len)
{
    if (!(c->rescale == 0 || c->rescale == 1)) {
        snprintf(err, len, "rescale = %d is out of range: need 0 or 1",
                 c->rescale);
        return RG_ERR_PARAM;
    }
    /* the rescale acts in free cooling only: not under shear, between
     * walls or under driving */
    if (c->rescale && c->p.visco > 0.0 && c->p.shear == 0.0 &&
        c->p.walls == RG_WALLS_NONE && !(c->p.drive_white > 0.0)) {
        snprintf(err, len, "visco = %g with rescale = 1: a viscoelastic gas "
                 "cools at its own speed-dependent rate, which rescaling "
                 "would change; add --rescale 0", c->p.visco);
        return RG_ERR_PARAM;
    }
    if (!(c->rescale_below > 0 && c->rescale_below < 1)) {
        snprintf(err, len,
                 "rescale-below = %g is out of range: need 0 < value < 1",
                 c->rescale_below);
        return RG_ERR_PARAM;
    }
    return RG_OK;
}

rg_status rgrun_config_check(const rg_run_config *c0, char *err, size_t len)
{
    rg_run_config own = *c0; /* its table bound to itself */
    rgrun_config_own(&own);
    const rg_run_config *c = &own;
    if (c->nspecies < 0 || c->nspecies > RG_SPECIES_MAX ||
        (c->nspecies > 0 && c->mix.n != c->nspecies)) {
        snprintf(err, len, "species: %d (need 0 .. %d, the table's count)",
                 c->nspecies, RG_SPECIES_MAX);
        return RG_ERR_PARAM;
    }
    if (c->nspecies > 0 && c->mix.species_of) {
        snprintf(err, len, "a run takes its particles in species order "
                           "(species_of must be NULL)");
        return RG_ERR_PARAM;
    }
    rg_status st = names_check(c, err, len);
    if (st != RG_OK) return st;
    st = rgs_params_check(&c->p, err, len);
    if (st != RG_OK) return st;
    double Lb[3];
    rgs_box_params(&c->p, Lb);
    double L = fmax(Lb[0], fmax(Lb[1], Lb[2]));
    if (!(L <= RGRUN_MAX_BOX) && rgs_box_given(&c->p)) {
        snprintf(err, len, "a box side of %.3g d: need sides <= %g d", L,
                 RGRUN_MAX_BOX);
        return RG_ERR_PARAM;
    }
    if (!(L <= RGRUN_MAX_BOX)) {
        snprintf(err, len,
                 "phi = %g gives a box side of %.3g d for N = %d: need L <= "
                 "%g d, i.e. phi >= %.3g",
                 c->p.phi, L, c->p.N, RGRUN_MAX_BOX,
                 c->p.N * (M_PI / 6.0) / (RGRUN_MAX_BOX * RGRUN_MAX_BOX *
                                          RGRUN_MAX_BOX));
        return RG_ERR_PARAM;
    }
    if (!(c->warmup >= 0 && c->warmup <= 1e9)) {
        snprintf(err, len, "warmup = %g is out of range: need 0 <= warmup <= 1e9",
                 c->warmup);
        return RG_ERR_PARAM;
    }
    if (!(c->collisions > 0 && c->collisions <= 1e9)) {
        snprintf(err, len,
                 "collisions = %g is out of range: need 0 < collisions <= 1e9",
                 c->collisions);
        return RG_ERR_PARAM;
    }
    if (!(c->sample_every > 0 && c->sample_every <= c->collisions)) {
        snprintf(err, len,
                 "sample-every = %g is out of range: need 0 < sample-every <= "
                 "collisions (%g)",
                 c->sample_every, c->collisions);
        return RG_ERR_PARAM;
    }
    if ((c->warmup + c->collisions) / c->sample_every > 1e8) {
        snprintf(err, len,
                 "sample-every = %g gives more than 1e8 samples: sample less "
                 "often",
                 c->sample_every);
        return RG_ERR_PARAM;
    }
    if (rescale_check(c, err, len) != RG_OK) return RG_ERR_PARAM;
    if (c->profile_bins < 2 || c->profile_bins > 10000) {
        snprintf(err, len,
                 "profile-bins = %d is out of range: need 2 <= bins <= 10000",
                 c->profile_bins);
        return RG_ERR_PARAM;
    }
    if (c->p.cell > 0.0) {
        /* the engine keeps a list head per cell: bound them by N */
        double ncell = 1.0;
        for (int k = 0; k < 3; k++) {
            double nc = floor(Lb[k] / c->p.cell);
            ncell *= nc > 1023 ? 1023 : nc;
        }
        double most = 64.0 * c->p.N + 1e6;
        if (ncell > most) {
            snprintf(err, len,
                     "cell = %g gives %.3g cells for N = %d: need at most 64 "
                     "per particle + 1e6, i.e. cell >= %.4g (or 0, automatic)",
                     c->p.cell, ncell, c->p.N,
                     cbrt(Lb[0] * Lb[1] * Lb[2] / most));
            return RG_ERR_PARAM;
        }
    }
    if (c->snapshot_every < 0 || c->snapshot_every > 100000000) {
        snprintf(err, len,
                 "snapshot-every = %d is out of range: need 0 (none) or 1 <= "
                 "samples <= 1e8",
                 c->snapshot_every);
        return RG_ERR_PARAM;
    }
    if (c->trajectory_every < 0 || c->trajectory_every > 100000000) {
        snprintf(err, len,
                 "trajectory-every = %d is out of range: need 0 (none) or 1 "
                 "<= samples <= 1e8",
                 c->trajectory_every);
        return RG_ERR_PARAM;
    }
    if (!(c->collapse_factor == 0 ||
          (c->collapse_factor >= 10 && c->collapse_factor <= 1e12))) {
        snprintf(err, len,
                 "collapse-factor = %g is out of range: need 0 (off) or 10 <= "
                 "factor <= 1e12",
                 c->collapse_factor);
        return RG_ERR_PARAM;
    }
    if (!(c->flow_stop == 0 || (c->flow_stop > 0 && c->flow_stop < 1))) {
        snprintf(err, len,
                 "flow-stop = %g is out of range: need 0 (off) or 0 < share "
                 "< 1",
                 c->flow_stop);
        return RG_ERR_PARAM;
    }
    if (!(c->theta0 == 0 || (c->theta0 > 0 && c->theta0 < 1e12))) {
        snprintf(err, len,
                 "theta0 = %g is out of range: need 0 (T0) or 0 < theta0 < "
                 "1e12",
                 c->theta0);
        return RG_ERR_PARAM;
    }
    if (c->theta0 > 0 && c->nspecies > 0) {
        snprintf(err, len, "theta0 is for one species (a mixture's spins "
                           "start at T0)");
        return RG_ERR_PARAM;
    }
    return RG_OK;
}

static uint64_t coll_at(double cpp, int N)
{
    return (uint64_t)ceil(cpp * N / 2.0 - 1e-9);
}

void rgrun_destroy(rg_run *r)
{
    if (!r) return;
    rgrw_destroy(r);
    rgs_destroy(r->sim);
    rgco_destroy(r->cells);
    free(r->r);
    free(r->v);
    free(r->w);
    free(r->init);
    free(r->samples);
    free(r->prof_sum);
    free(r->prof_count);
    free(r->snap_keep);
    free(r->spec);
    free(r->mass);
    free(r->inertia);
    free(r->sp_obs);
    free(r->cls);
    free(r->cl_obs);
    free(r);
}

/* Some pair of species dissipates: e < 1 or |beta| < 1, or viscoelastic
 * restitution (the test of one species, pair by pair). */
static int some_pair_inelastic(const rg_run *r)
{
    const rg_params *p = &r->c.p;
    if (r->c.nspecies == 0)
        return p->e < 1.0 || fabs(p->beta) < 1.0 || p->visco > 0.0;
    for (int a = 0; a < r->c.nspecies; a++)
        for (int b = a; b < r->c.nspecies; b++) {
            const rg_contact *ct = &r->c.mix.pair[a][b];
            if (ct->e < 1.0 || fabs(ct->beta) < 1.0) return 1;
        }
    return 0;
}

/* an inelastic gas between still flat walls under gravity, with no energy
 * input: it comes to rest on the floor */
static int at_rest(const rg_params *p)
{
    return p->walls == RG_WALLS_FLAT && p->gravity > 0.0 &&
           p->gravity_axis == 1 &&
           !(p->vibrate_A > 0.0) && p->wall_speed == 0.0 &&
           !(p->drive_white > 0.0);
}

static int free_cooling(const rg_run *r)
{
    return r->c.p.shear == 0.0 && r->c.p.walls == RG_WALLS_NONE &&
           !(r->c.p.drive_white > 0.0) && some_pair_inelastic(r);
}

rg_status rgrun_impl_room(rg_run *r, size_t n)
{
    if (n <= r->alloc) return RG_OK;
    rg_sample *s = realloc(r->samples, n * sizeof *s);
    if (!s) return RG_ERR_NOMEM;
    r->samples = s;
    if (r->ns > 0) {
        rg_obs *o = realloc(r->sp_obs, n * (size_t)r->ns * sizeof *o);
        if (!o) return RG_ERR_NOMEM; /* alloc unchanged: samples is larger */
        r->sp_obs = o;
    }
    if (r->nclass > 0) {
        rg_obs *o = realloc(r->cl_obs, n * (size_t)r->nclass * sizeof *o);
        if (!o) return RG_ERR_NOMEM;
        r->cl_obs = o;
    }
    r->alloc = n;
    return RG_OK;
}

/* the diameters' quartiles: class k holds the ids of rank k N/4 ..
 * (ranked by diameter, ties by id) */
typedef struct {
    double d;
    int id;
} ranked;
static int ranked_cmp(const void *a, const void *b)
{
    const ranked *x = a, *y = b;
    if (x->d != y->d) return x->d < y->d ? -1 : 1;
    return (x->id > y->id) - (x->id < y->id);
}
static void size_classes(const double *d, int N, int *cls)
{
    ranked *ord = malloc((size_t)N * sizeof *ord);
    if (!ord || !d) { /* out of memory: one class, still a valid array */
        for (int i = 0; i < N; i++) cls[i] = 0;
        free(ord);
        return;
    }
    for (int i = 0; i < N; i++) ord[i] = (ranked){d[i], i};
    qsort(ord, (size_t)N, sizeof *ord, ranked_cmp);
    for (int k = 0; k < N; k++)
        cls[ord[k].id] = (int)((long)k * RGRUN_CLASSES / N);
    free(ord);
}

void rgrun_impl_species(rg_run *r)
{
    /* sizes given per particle: from here on the engine's copies (the
     * caller's arrays need not outlive the run; checkpoints write them) */
    const rg_mixture *m = rgs_mixture(r->sim);
    if (m && (r->c.mix.diameter_of || r->c.mix.mass_of)) {
        r->c.mix.diameter_of = m->diameter_of;
        r->c.mix.mass_of = m->mass_of;
    }
    if (r->ns == 0) return;
    for (int i = 0; i < r->N; i++) {
        r->spec[i] = rgs_species(r->sim, i);
        r->mass[i] = rgs_mass(r->sim, i);
        r->inertia[i] = rgs_inertia(r->sim, i);
    }
    if (r->nclass > 0) size_classes(rgs_diameters(r->sim), r->N, r->cls);
}

/* Stop the run with a message; returns RG_ERR_STATE. */
static rg_status fail(rg_run *r, int collapsed, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static rg_status fail(rg_run *r, int collapsed, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->error, sizeof r->error, fmt, ap);
    va_end(ap);
    r->failed = 1;
    r->collapsed = collapsed;
    return RG_ERR_STATE;
}

/* Room for one more sample: the array grows by doubling up to cap. */
static rg_status sample_room(rg_run *r)
{
    if (r->nsample < r->alloc) return RG_OK;
    size_t n = r->alloc * 2 < r->cap ? r->alloc * 2 : r->cap;
    if (n <= r->nsample) n = r->nsample + 1;
    if (rgrun_impl_room(r, n) != RG_OK) {
        snprintf(r->error, sizeof r->error,
                 "out of memory for %zu samples", n);
        r->failed = 1;
        return RG_ERR_NOMEM;
    }
    return RG_OK;
}

/* A sample is about to overwrite r, v, w: a due snapshot they hold moves
 * to snap_keep first (only when the warm-up ends with the run's last
 * collision do two fall due in one rgrun_advance; see run_impl.h). */
static rg_status snapshot_keep(rg_run *r)
{
    if (r->snap_n == 0 || r->snap_kept == r->snap_n) return RG_OK;
    size_t n = (size_t)r->N;
    if (r->snap_kept > 0)
        return fail(r, 0, "event %" PRIu64 ": three snapshots in one step",
                    rgs_events(r->sim));
    if (!r->snap_keep) {
        r->snap_keep = malloc(3 * n * sizeof *r->snap_keep);
        if (!r->snap_keep) {
            snprintf(r->error, sizeof r->error,
                     "out of memory for a snapshot of N = %d", r->N);
            r->failed = 1;
            return RG_ERR_NOMEM;
        }
    }
    memcpy(r->snap_keep, r->r, n * sizeof *r->r);
    memcpy(r->snap_keep + n, r->v, n * sizeof *r->v);
    memcpy(r->snap_keep + 2 * n, r->w, n * sizeof *r->w);
    r->snap_kept = 1;
    return RG_OK;
}

/* n groups' observables of the engine's gas as those of the true one:
 * temperatures and energy by s2, mean velocities and spins by s1 (the
 * free-cooling rescale, --rescale). */
static void obs_rescale(rg_obs *o, int n, double s1, double s2)
{
    for (int a = 0; a < n; a++) {
        o[a].T *= s2;
        o[a].Txx *= s2;
        o[a].Tyy *= s2;
        o[a].Tzz *= s2;
        o[a].Txy *= s2;
        o[a].theta *= s2;
        o[a].energy *= s2;
        o[a].mean_spin = rgv_scale(o[a].mean_spin, s1);
        o[a].mean_C = rgv_scale(o[a].mean_C, s1);
    }
}

/* Take a sample at the current event: observables of the true gas. */
static rg_status take_sample(rg_run *r)
{
    rg_status st = sample_room(r);
    if (st == RG_OK) st = snapshot_keep(r);
    if (st != RG_OK) return st;
    rgs_state(r->sim, r->r, r->v, r->w);
    double t_sim = rgs_time(r->sim);
    r->t_true += (t_sim - r->t_sim_last) * r->scale;
    r->t_sim_last = t_sim;
    rg_sample *smp = &r->samples[r->nsample++];
    smp->t = r->t_true;
    smp->cpp = 2.0 * (double)rgs_collisions(r->sim) / r->N;
    smp->measuring = r->measuring;
    smp->dt = r->nsample > 1 ? r->t_true - r->samples[r->nsample - 2].t : 0.0;
    for (int k = 0; k < 6; k++) {
        smp->virial[k] = r->vir_int[k];
        r->vir_int[k] = 0.0;
    }
    smp->ncoll = r->coll_int;
    r->coll_int = 0.0;
    double s2 = 1.0 / (r->scale * r->scale), s1 = 1.0 / r->scale;
    if (r->ns == 0) {
        rgo_measure(r->N, r->r, r->v, r->w, r->c.p.shear, r->c.p.kappa,
                    &smp->o);
    } else {
        rgo_measure_mix(r->N, r->r, r->v, r->w, r->c.p.shear, r->mass,
                        r->inertia, &smp->o);
        rg_obs *so = &r->sp_obs[(r->nsample - 1) * (size_t)r->ns];
        rgo_measure_species(r->N, r->r, r->v, r->w, r->c.p.shear, r->mass,
                            r->inertia, r->spec, r->ns, smp->o.mean_spin, so);
        obs_rescale(so, r->ns, s1, s2);
        if (r->nclass > 0) { /* polydisperse: the size classes likewise */
            rg_obs *co = &r->cl_obs[(r->nsample - 1) * (size_t)r->nclass];
            rgo_measure_species(r->N, r->r, r->v, r->w, r->c.p.shear, r->mass,
                                r->inertia, r->cls, r->nclass,
                                smp->o.mean_spin, co);
            obs_rescale(co, r->nclass, s1, s2);
        }
    }
    rg_obs *o = &smp->o;
    obs_rescale(o, 1, s1, s2);
    if (!isfinite(o->T + o->theta + o->energy + smp->t))
        return fail(r, 0,
                    "event %" PRIu64 ": a non-finite value in the sample at %.4g "
                    "collisions per particle (T %g, theta %g, energy %g, t %g)",
                    rgs_events(r->sim), smp->cpp, o->T, o->theta, o->energy,
                    smp->t);
    if (free_cooling(r) && (st = rgrun_impl_flow(r, smp->cpp)) != RG_OK)
        return st;
    if (r->measuring) {
        double L[3];
        rgs_box_cells(r->sim, L);
        for (int i = 0; i < r->N; i++) r->v[i] = rgv_scale(r->v[i], s1);
        rgo_profile_add(r->N, r->r, r->v, L,
                        r->c.profile_bins, r->prof_sum, r->prof_count);
        rgrw_sample(r, smp->dt, r->nmeasured == 0);
        if (r->cells) {
            char why[256];
            double delta = rgs_shear_offset(r->sim);
            for (int i = 0; i < r->N; i++) r->w[i] = rgv_scale(r->w[i], s1);
            if (rgco_add(r->cells, r->r, r->v, r->w, delta, r->t_true, why,
                         sizeof why) != 0)
                return fail(r, 0, "event %" PRIu64 ": %s", rgs_events(r->sim),
                            why);
            /* the same configuration, handed back when it is due */
            if (rgrun_frame_due(&r->c, r->nmeasured)) {
                size_t k = r->snap_n++;
                r->snap_num[k] = r->nmeasured;
                r->snap_t[k] = r->t_true;
                r->snap_delta[k] = delta;
                r->snap_step[k] = rgs_collisions(r->sim);
            }
            r->nmeasured++;
        }
    }
    /* keep event times small; then rescale a cooling gas if it is due */
    rgs_rebase(r->sim);
    r->t_sim_last = rgs_time(r->sim);
    if (r->c.rescale && free_cooling(r) &&
        o->T * r->scale * r->scale < r->c.rescale_below * r->c.p.T0 &&
        o->T > 0.0) {
        double f = sqrt(r->c.p.T0 / (o->T * r->scale * r->scale));
        if (rgs_rescale(r->sim, f) == RG_OK) {
            r->scale *= f;
            r->rescales++;
            /* the detector's windows, in the new clock */
            for (int k = 0; k < r->cw_n; k++) r->cw_dt[k] /= f;
        }
    }
    return RG_OK;
}

rg_status rgrun_impl_alloc(const rg_run_config *c, rg_run **out, char *err,
                           size_t len)
{
    rg_status st = rgrun_config_check(c, err, len);
    if (st != RG_OK) return st;
    rg_run *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, len, "out of memory");
        return RG_ERR_NOMEM;
    }
    r->c = *c;
    rgrun_config_own(&r->c); /* the run's own table from here on */
    r->N = c->p.N;
    size_t n = (size_t)r->N;
    r->cap = (size_t)((c->warmup + c->collisions) / c->sample_every) + 4;
    r->alloc = r->cap < 4096 ? r->cap : 4096;
    r->ns = r->c.nspecies;
    if (r->ns > 0) {
        r->spec = malloc(n * sizeof *r->spec);
        r->mass = malloc(n * sizeof *r->mass);
        r->inertia = malloc(n * sizeof *r->inertia);
        r->sp_obs = malloc(r->alloc * (size_t)r->ns * sizeof *r->sp_obs);
        if (rgs_mixture_is_poly(&r->c.mix)) {
            r->nclass = RGRUN_CLASSES;
            r->cls = calloc(n, sizeof *r->cls);
            r->cl_obs = malloc(r->alloc * RGRUN_CLASSES * sizeof *r->cl_obs);
        }
        if (!r->spec || !r->mass || !r->inertia || !r->sp_obs ||
            (r->nclass > 0 && (!r->cls || !r->cl_obs))) {
            rgrun_destroy(r);
            snprintf(err, len, "out of memory for N = %d", c->p.N);
            return RG_ERR_NOMEM;
        }
    }
    r->r = malloc(n * sizeof *r->r);
    r->v = malloc(n * sizeof *r->v);
    r->w = malloc(n * sizeof *r->w);
    r->samples = malloc(r->alloc * sizeof *r->samples);
    r->prof_sum = calloc((size_t)c->profile_bins, sizeof *r->prof_sum);
    r->prof_count = calloc((size_t)c->profile_bins, sizeof *r->prof_count);
    if (!r->r || !r->v || !r->w || !r->samples || !r->prof_sum ||
        !r->prof_count || rgrw_create(r) != RG_OK) {
        rgrun_destroy(r);
        snprintf(err, len, "out of memory for N = %d", c->p.N);
        return RG_ERR_NOMEM;
    }
    r->scale = 1.0;
    rgrun_impl_flow_reset(r);
    r->coll_warm = coll_at(c->warmup, r->N);
    r->coll_end = coll_at(c->warmup + c->collisions, r->N);
    r->cw_size = r->N / 2 > 64 ? (uint64_t)(r->N / 2) : 64;
    r->ew_size = 16 * (uint64_t)r->N + 4096;
    /* 1000 mean free paths' worth of cell crossings per particle */
    double L[3];
    rgs_box_params(&r->c.p, L);
    double lambda = L[0] * L[1] * L[2] / (sqrt(2.0) * M_PI * c->p.N);
    double wcell = c->p.cell >= 1.0 ? c->p.cell : 1.0;
    double lim = 1000.0 * c->p.N * (lambda / wcell + 1.0) + 1e6;
    r->nocoll_limit = lim < 1e18 ? (uint64_t)lim : (uint64_t)1e18;
    *out = r;
    return RG_OK;
}

void rgrun_cells_config(int N, rgco_config *cc)
{
    rgco_config_default(cc);
    /* the paper: about ten particles a cell (10^3 cells at N = 8000) */
    int n = (int)lround(cbrt(N / 8.0));
    cc->cells = n < 1 ? 1 : n > 100 ? 100 : n;
}

/* The measured samples of a run that reaches its last collision: the
 * schedule of rgrun_advance replayed from target to target. The cell
 * observer's blocks are then equal, and an analysis of every measured
 * sample (roughgas analyse, which announces the count it has) cuts them
 * alike. */
static size_t measured_expected(const rg_run *r)
{
    uint64_t nc = 0, next = coll_at(r->c.sample_every, r->N);
    long idx = 1;
    int meas = r->coll_warm == 0;
    size_t ns = 1, m = (size_t)meas;
    for (;;) {
        /* the next collision at which something happens */
        uint64_t t = next > nc ? next : nc + 1;
        if (!meas && r->coll_warm > nc && r->coll_warm < t) t = r->coll_warm;
        if (r->coll_end < t) t = r->coll_end;
        nc = t;
        if (nc == r->coll_warm && !meas) { /* warm-up ends: one sample */
            meas = 1;
            ns++;
            m++;
        }
        if (nc >= r->coll_end) return m + (size_t)meas;
        if (nc >= next) {
            if (nc != r->coll_warm) {
                ns++;
                m += (size_t)meas;
            }
            idx++;
            next = coll_at((double)idx * r->c.sample_every, r->N);
            if (ns + 2 >= r->cap) next = r->coll_end;
        }
    }
}

rg_status rgrun_impl_cells(rg_run *r, char *err, size_t len)
{
    rgco_config cc;
    rgrun_cells_config(r->N, &cc);
    size_t expected = measured_expected(r);
    double L[3];
    rgs_box_params(&r->c.p, L); /* (a raw read calls this before the engine) */
    if (rgco_create(&cc, r->N, L, r->c.p.shear,
                    r->c.p.kappa, expected, &r->cells, err, len) != 0)
        return RG_ERR_NOMEM;
    if (r->ns == 0) return RG_OK;
    /* a mixture: ids in species order (species_of is NULL in a run) */
    const rg_mixture *m = &r->c.mix;
    int counts[RG_SPECIES_MAX];
    double mass[RG_SPECIES_MAX], diam[RG_SPECIES_MAX], kap[RG_SPECIES_MAX];
    if (rgs_mixture_counts(m, r->N, counts, err, len) != 0) return RG_ERR_PARAM;
    int *spec = malloc((size_t)r->N * sizeof *spec);
    if (!spec) {
        snprintf(err, len, "out of memory for N = %d", r->N);
        return RG_ERR_NOMEM;
    }
    for (int a = 0, i = 0; a < m->n; a++) {
        for (int k = 0; k < counts[a]; k++) spec[i++] = a;
        mass[a] = m->sp[a].mass;
        diam[a] = m->sp[a].diameter;
        kap[a] = m->sp[a].kappa;
    }
    rg_status st = rgco_set_species(r->cells, m->n, spec, mass, diam, kap, err,
                                    len);
    free(spec);
    /* polydisperse: every particle its own mass and diameter (those the
     * engine has or will have: from the table and the seed) */
    if (st == RG_OK && rgs_mixture_is_poly(m)) {
        double *dm = malloc(2 * (size_t)r->N * sizeof *dm);
        rg_params p = r->c.p;
        p.mix = m;
        if (!dm) {
            snprintf(err, len, "out of memory for N = %d", r->N);
            return RG_ERR_NOMEM;
        }
        if (rgs_mixture_sizes(&p, dm, dm + r->N, err, len) != 0)
            st = RG_ERR_PARAM;
        else
            st = rgco_set_sizes(r->cells, dm + r->N, dm, err, len);
        free(dm);
    }
    return st;
}

/* The engine is in place: the initial sample, the first targets. */
static rg_status run_start(rg_run *r, char *err, size_t len)
{
    if (rgrun_impl_cells(r, err, len) != RG_OK) return RG_ERR_NOMEM;
    rgrun_impl_species(r);
    double L[3];
    rgs_box_cells(r->sim, L); /* the walls' gap included */
    r->V = L[0] * L[1] * L[2];
    r->measuring = r->coll_warm == 0;
    rg_status st = take_sample(r); /* the initial state */
    if (st != RG_OK) {
        snprintf(err, len, "the initial state: %s", r->error);
        return st;
    }
    r->sample_index = 1;
    r->coll_next = coll_at(r->c.sample_every, r->N);
    r->cw_end = rgs_collisions(r->sim) + r->cw_size;
    r->cw_t0 = rgs_time(r->sim);
    r->ew_end = rgs_events(r->sim) + r->ew_size;
    r->ew_t0 = r->cw_t0;
    r->last_coll_ev = rgs_events(r->sim);
    return RG_OK;
}

/* theta0 > 0: the random start of the seed (the positions and velocities
 * rgs_create draws) with the spin fluctuations about the mean spin of the
 * shear rescaled to rotational temperature theta0; the run starts from
 * that state (kept in its checkpoints). */
static rg_status create_theta0(const rg_run_config *c, rg_run **out,
                               char *err, size_t len)
{
    const rg_params *p = &c->p;
    rg_status st = rgrun_config_check(c, err, len);
    if (st != RG_OK) return st;
    size_t n = (size_t)p->N;
    rg_vec3 *r = malloc(n * sizeof *r), *v = malloc(n * sizeof *v),
            *w = malloc(n * sizeof *w);
    if (!r || !v || !w) {
        snprintf(err, len, "out of memory for N = %d", p->N);
        st = RG_ERR_NOMEM;
        goto done;
    }
    rg_rng g;
    rgrng_seed(&g, p->seed);
    double L[3];
    rgs_box_params(p, L);
    st = rgi_positions(p->N, L, &g, r, err, len);
    if (st != RG_OK) goto done;
    rgi_velocities(p->N, p->T0, p->kappa, p->shear, r, &g, v, w);
    /* theta = (kappa/4) <W.W> / 3 was T0 exactly; W = w - mean spin */
    double f = sqrt(c->theta0 / p->T0);
    for (size_t i = 0; i < n; i++) {
        w[i].x *= f;
        w[i].y *= f;
        w[i].z = (w[i].z + 0.5 * p->shear) * f - 0.5 * p->shear;
    }
    st = rgrun_create_state_at(c, 0.0, r, v, w, out, err, len);
done:
    free(r);
    free(v);
    free(w);
    return st;
}

rg_status rgrun_create(const rg_run_config *c, rg_run **out, char *err,
                       size_t len)
{
    if (c->theta0 > 0.0) return create_theta0(c, out, err, len);
    rg_run *r = NULL;
    rg_status st = rgrun_impl_alloc(c, &r, err, len);
    if (st != RG_OK) return st;
    st = rgs_create(&r->c.p, &r->sim, err, len);
    if (st == RG_OK) st = run_start(r, err, len);
    if (st != RG_OK) {
        rgrun_destroy(r);
        return st;
    }
    *out = r;
    return RG_OK;
}

rg_status rgrun_create_state(const rg_run_config *c, const rg_vec3 *pos,
                             const rg_vec3 *vel, const rg_vec3 *spin,
                             rg_run **out, char *err, size_t len)
{
    return rgrun_create_state_at(c, 0.0, pos, vel, spin, out, err, len);
}

rg_status rgrun_create_state_at(const rg_run_config *c, double delta0,
                                const rg_vec3 *pos, const rg_vec3 *vel,
                                const rg_vec3 *spin, rg_run **out, char *err,
                                size_t len)
{
    rg_run *r = NULL;
    rg_status st = rgrun_impl_alloc(c, &r, err, len);
    if (st != RG_OK) return st;
    size_t n = (size_t)r->N;
    for (size_t i = 0; i < n; i++) {
        double m = fmax(fmax(fabs(vel[i].x), fabs(vel[i].y)), fabs(vel[i].z));
        double ms = fmax(fmax(fabs(spin[i].x), fabs(spin[i].y)), fabs(spin[i].z));
        if (!(m <= RGRUN_MAX_SPEED && ms <= RGRUN_MAX_SPEED)) {
            snprintf(err, len,
                     "particle %zu has a velocity or spin component of %g: "
                     "need |component| <= %g (event times would overflow)",
                     i, m > ms || isnan(m) ? m : ms, RGRUN_MAX_SPEED);
            rgrun_destroy(r);
            return RG_ERR_STATE;
        }
    }
    r->init = malloc(3 * n * sizeof *r->init);
    if (!r->init) {
        rgrun_destroy(r);
        snprintf(err, len, "out of memory for N = %d", c->p.N);
        return RG_ERR_NOMEM;
    }
    memcpy(r->init, pos, n * sizeof *pos);
    memcpy(r->init + n, vel, n * sizeof *vel);
    memcpy(r->init + 2 * n, spin, n * sizeof *spin);
    r->init_offset = delta0;
    st = rgs_create_state_at(&r->c.p, delta0, pos, vel, spin, &r->sim, err,
                             len);
    if (st == RG_OK) st = run_start(r, err, len);
    if (st != RG_OK) {
        rgrun_destroy(r);
        return st;
    }
    *out = r;
    return RG_OK;
}

static void add_collision(rg_run *r, const rg_event *ev)
{
    double s1 = 1.0 / r->scale;
    double rij[3] = {ev->rij.x, ev->rij.y, ev->rij.z};
    double J[3] = {ev->impulse.x * s1, ev->impulse.y * s1, ev->impulse.z * s1};
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) r->virial[a][b] += rij[a] * J[b];
    static const int ia[6] = {0, 1, 2, 0, 0, 1}, ib[6] = {0, 1, 2, 1, 2, 2};
    for (int k = 0; k < 6; k++)
        r->vir_int[k] += 0.5 * (rij[ia[k]] * J[ib[k]] + rij[ib[k]] * J[ia[k]]);
    r->coll_int += 1.0;
    r->dissipated -= ev->dE * s1 * s1;
    r->dissipated_n -= ev->dE_n * s1 * s1;
    r->dissipated_t -= ev->dE_t * s1 * s1;
    r->coll_measured++;
    r->slide_measured += (uint64_t)ev->slid;
    if (r->ns > 0) {
        int a = r->spec[ev->i], b = r->spec[ev->j];
        for (int x = 0; x < 3; x++)
            for (int y = 0; y < 3; y++) {
                double h = 0.5 * rij[x] * J[y];
                r->sp_virial[a][x][y] += h;
                r->sp_virial[b][x][y] += h;
            }
        r->pair_coll[a < b ? a : b][a < b ? b : a]++;
    }
}

/* The collapse detector at the close of a window of collisions: the clock
 * must have advanced by more than 1e-12 of itself, and the window must not
 * be collapse_factor times faster than the slowest of the CW_HIST before. */
static rg_status window_check(rg_run *r)
{
    double t = rgs_time(r->sim), dt = t - r->cw_t0;
    uint64_t nc = rgs_collisions(r->sim);
    double f = r->c.collapse_factor, ref = 0.0;
    for (int k = 0; k < r->cw_n; k++)
        if (r->cw_dt[k] > ref) ref = r->cw_dt[k];
    if (f > 0.0 && !(dt > 1e-12 * fabs(t)))
        return fail(r, 1,
                    "inelastic collapse at event %" PRIu64 " (collision %" PRIu64
                    ", %.4g collisions per particle, t = %.10g): the last %" PRIu64
                    " collisions advanced the clock by %.3g, less than 1e-12 of "
                    "itself; time has stopped",
                    rgs_events(r->sim), nc, 2.0 * (double)nc / r->N,
                    t * r->scale, r->cw_size, dt * r->scale);
    if (f > 0.0 && r->cw_n > 0 && dt * f < ref)
        return fail(r, 1,
                    "inelastic collapse at event %" PRIu64 " (collision %" PRIu64
                    ", %.4g collisions per particle, t = %.10g): the last %" PRIu64
                    " collisions took %.3g time units, %.3g times less than the "
                    "slowest of the %d windows before; the collision rate has "
                    "exploded",
                    rgs_events(r->sim), nc, 2.0 * (double)nc / r->N,
                    t * r->scale, r->cw_size, dt * r->scale, ref / dt, r->cw_n);
    if (r->cw_n < CW_HIST) {
        r->cw_dt[r->cw_n++] = dt;
    } else {
        memmove(r->cw_dt, r->cw_dt + 1, (CW_HIST - 1) * sizeof r->cw_dt[0]);
        r->cw_dt[CW_HIST - 1] = dt;
    }
    r->cw_t0 = t;
    r->cw_end = nc + r->cw_size;
    return RG_OK;
}

rg_status rgrun_advance(rg_run *r, uint64_t max_events)
{
    if (r->failed) return RG_ERR_STATE;
    r->snap_n = r->snap_kept = 0; /* the caller has had them */
    if (r->done) return RG_END;
    rg_event ev;
    rg_status st;
    /* stop after the event whose sample made a snapshot due */
    for (uint64_t k = 0; k < max_events && r->snap_n == 0; k++) {
        st = rgs_step(r->sim, &ev);
        if (st == RG_END) {
            st = take_sample(r);
            if (st != RG_OK) return st;
            r->done = 1;
            return RG_END;
        }
        if (st != RG_OK) {
            const char *why = rgs_error(r->sim);
            if (strncmp(why, "event ", 6) == 0) /* it names the event */
                return fail(r, 0, "%s", why);
            return fail(r, 0, "event %" PRIu64 ": %s", rgs_events(r->sim),
                        why[0] ? why : "the engine failed");
        }
        if (rgs_events(r->sim) >= r->ew_end) {
            double t = rgs_time(r->sim);
            if (r->c.collapse_factor > 0.0 && !(t - r->ew_t0 > 1e-12 * fabs(t)))
                return fail(r, 1,
                            "the clock stopped at event %" PRIu64
                            " (t = %.17g): the last %" PRIu64
                            " events advanced it by less than 1e-12 of itself",
                            rgs_events(r->sim), t * r->scale, r->ew_size);
            r->ew_t0 = t;
            r->ew_end = rgs_events(r->sim) + r->ew_size;
        }
        if (ev.kind == RG_EV_WALL && r->measuring) rgrw_event(r, &ev);
        if (ev.kind != RG_EV_COLLISION) {
            if (rgs_events(r->sim) - r->last_coll_ev > r->nocoll_limit &&
                at_rest(&r->c.p))
                return fail(r, 0,
                            "event %" PRIu64 ": no collision in the last %" PRIu64
                            " events (t = %.10g, %.6g of %g collisions per "
                            "particle): the gas has come to rest on the floor, "
                            "as nothing puts energy in; give the floor a "
                            "vibration (--vibrate-A, --vibrate-F), thermal "
                            "walls, --wall-speed or --drive-white",
                            rgs_events(r->sim), r->nocoll_limit,
                            rgs_time(r->sim) * r->scale, rgrun_cpp(r),
                            rgrun_cpp_total(r));
            if (rgs_events(r->sim) - r->last_coll_ev > r->nocoll_limit)
                return fail(r, 0,
                            "event %" PRIu64 ": no collision in the last %" PRIu64
                            " events (t = %.10g, %.6g of %g collisions per "
                            "particle): the spheres no longer meet (parallel "
                            "paths?) and the run cannot reach its end",
                            rgs_events(r->sim), r->nocoll_limit,
                            rgs_time(r->sim) * r->scale, rgrun_cpp(r),
                            rgrun_cpp_total(r));
            continue;
        }
        r->last_coll_ev = rgs_events(r->sim);
        if (r->poison_event && rgs_events(r->sim) >= r->poison_event)
            ev.dE = NAN; /* the test hook: as if the collision overflowed */
        if (!isfinite(ev.dE + ev.impulse.x + ev.impulse.y + ev.impulse.z))
            return fail(r, 0,
                        "event %" PRIu64 ": the collision of %d and %d gave a "
                        "non-finite impulse or energy change (dE = %g)",
                        rgs_events(r->sim), ev.i, ev.j, ev.dE);
        uint64_t nc = rgs_collisions(r->sim);
        if (r->measuring) {
            add_collision(r, &ev);
            if (r->wl && r->c.p.walls) rgrw_event(r, &ev);
        }
        if (nc >= r->cw_end && (st = window_check(r)) != RG_OK) return st;
        if (nc == r->coll_warm && !r->measuring) {
            /* the warm-up ends here: the measurement starts now */
            if ((st = take_sample(r)) != RG_OK) return st;
            r->measuring = 1;
            r->t_start = r->t_true;
            r->nsample--; /* re-taken below as the first measured sample */
            if ((st = take_sample(r)) != RG_OK) return st;
        }
        if (nc >= r->coll_end) {
            if ((st = take_sample(r)) != RG_OK) return st;
            r->done = 1;
            return RG_END;
        }
        if (nc >= r->coll_next) {
            if (nc != r->coll_warm && (st = take_sample(r)) != RG_OK)
                return st;
            r->sample_index++;
            r->coll_next =
                coll_at((double)r->sample_index * r->c.sample_every, r->N);
            if (r->nsample + 2 >= r->cap) r->coll_next = r->coll_end;
        }
    }
    return RG_OK;
}

const char *rgrun_error(const rg_run *r) { return r->error; }
int rgrun_collapsed(const rg_run *r) { return r->collapsed; }
int rgrun_done(const rg_run *r) { return r->done; }
int rgrun_ended_early(const rg_run *r)
{
    return r->done && rgs_collisions(r->sim) < r->coll_end;
}

void rgrun_set_collapse_factor(rg_run *r, double f)
{
    r->c.collapse_factor = f;
}

void rgrun_debug_nan_at(rg_run *r, uint64_t event) { r->poison_event = event; }

const rg_sim *rgrun_sim(const rg_run *r) { return r->sim; }
const rg_run_config *rgrun_config(const rg_run *r) { return &r->c; }

const rg_sample *rgrun_samples(const rg_run *r, size_t *n)
{
    *n = r->nsample;
    return r->samples;
}

void rgrun_state(const rg_run *r, rg_vec3 *pos, rg_vec3 *v, rg_vec3 *w,
                 double *t)
{
    rgs_state(r->sim, pos, v, w);
    double s1 = 1.0 / r->scale;
    for (int i = 0; v && i < r->N; i++) v[i] = rgv_scale(v[i], s1);
    for (int i = 0; w && i < r->N; i++) w[i] = rgv_scale(w[i], s1);
    if (t) *t = r->t_true + (rgs_time(r->sim) - r->t_sim_last) * r->scale;
}

double rgrun_cpp(const rg_run *r)
{
    return 2.0 * (double)rgs_collisions(r->sim) / r->N;
}

double rgrun_cpp_total(const rg_run *r)
{
    return r->c.warmup + r->c.collisions;
}

int rgrun_profile(const rg_run *r, double *y, double *vx)
{
    int nb = r->c.profile_bins;
    double L[3];
    rgs_box_cells(r->sim, L);
    for (int b = 0; b < nb; b++) {
        if (y) y[b] = ((b + 0.5) / nb - 0.5) * L[1];
        if (vx)
            vx[b] = r->prof_count[b] > 0 ? r->prof_sum[b] / r->prof_count[b]
                                         : (double)NAN;
    }
    return nb;
}

const rgco *rgrun_cells(const rg_run *r) { return r->cells; }

size_t rgrun_snapshots_due(const rg_run *r) { return r->snap_n; }

void rgrun_snapshot(const rg_run *r, size_t k, rgxw_frame *f, size_t *number)
{
    assert(k < r->snap_n);
    const rg_params *p = &r->c.p;
    size_t n = (size_t)r->N;
    /* the older of two was kept aside; the newest is in the scratch */
    int kept = k == 0 && r->snap_kept; /* only the first is ever kept */
    const rg_vec3 *a = kept ? r->snap_keep : NULL;
    f->N = r->N;
    rgs_box_cells(r->sim, f->box);
    f->r = kept ? a : r->r;
    f->v = kept ? a + n : r->v;
    f->w = kept ? a + 2 * n : r->w;
    f->time = r->snap_t[k];
    f->shear = p->shear;
    f->walled = p->walls != RG_WALLS_NONE;
    f->shear_offset = r->snap_delta[k];
    f->e = p->e;
    f->beta = p->beta;
    f->kappa = p->kappa;
    f->mu = p->mu;
    rgrun_species_frame(r, f);
    if (number)
        *number = r->c.snapshot_every > 0
                      ? r->snap_num[k] / (size_t)r->c.snapshot_every
                      : 0;
}

int rgrun_frame_due(const rg_run_config *c, size_t sample)
{
    return (c->snapshot_every > 0 &&
            sample % (size_t)c->snapshot_every == 0) ||
           (c->trajectory_every > 0 &&
            sample % (size_t)c->trajectory_every == 0);
}

void rgrun_snapshot_when(const rg_run *r, size_t k, size_t *sample,
                         uint64_t *collisions)
{
    assert(k < r->snap_n);
    if (sample) *sample = r->snap_num[k];
    if (collisions) *collisions = r->snap_step[k];
}

size_t rgrun_measured(const rg_run *r) { return r->nmeasured; }

void rgrun_species_frame(const rg_run *r, rgxw_frame *f)
{
    f->nspecies = r->ns;
    f->species = r->spec;
    f->diameter_of = r->sim ? rgs_diameters(r->sim) : NULL; /* polydisperse */
    f->mass_of = r->sim ? rgs_masses(r->sim) : NULL;
    for (int k = 0; k < r->ns && k < RGXW_SPECIES_MAX; k++) {
        f->name[k] = r->c.species_name[k];
        f->diameter[k] = r->c.mix.sp[k].diameter;
        f->mass[k] = r->c.mix.sp[k].mass;
    }
}

