/*
 * run_walls.c - what a run measures of a walled or driven gas (rgrw_;
 * run_impl.h): the walls' forces and heat, the energy that walls, gravity
 * and white-noise driving put in,
 * and the profiles across the gas (yprofile.h, profile_y.tsv), over the
 * measurement, in batches of samples for the error bars; their part of
 * the checkpoint.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "durable.h"
#include "run.h"
#include "run_impl.h"
#include "run_walls.h"

rg_status rgrw_create(rg_run *r)
{
    if (r->c.p.walls == RG_WALLS_NONE && !(r->c.p.drive_white > 0.0))
        return RG_OK;
    r->wl = calloc(1, sizeof *r->wl);
    if (!r->wl) return RG_ERR_NOMEM;
    double L[3];
    rgs_box_params(&r->c.p, L); /* the engine's box, the gap included */
    double LY = L[1] - rgs_wall_gap_params(&r->c.p);
    long nexp = (long)floor(r->c.collisions / r->c.sample_every) + 1;
    /* a driven periodic gas: no profile, one batch of the same sizes */
    if (r->c.p.walls == RG_WALLS_NONE) LY = L[1];
    double y0 =
        -0.5 * L[1] + (r->c.p.vibrate_kind == 0 ? r->c.p.vibrate_A : 0.0);
    r->wl->prof = rgyp_create(r->c.p.walls ? r->c.profile_bins : 1, y0, LY,
                              L[0], L[2], 0.25 * r->c.p.kappa, nexp);
    if (r->ns > 0) r->wl->diam = malloc((size_t)r->N * sizeof *r->wl->diam);
    if (!r->wl->prof || (r->ns > 0 && !r->wl->diam)) {
        rgyp_destroy(r->wl->prof);
        free(r->wl);
        r->wl = NULL;
        return RG_ERR_NOMEM;
    }
    return RG_OK;
}

void rgrw_destroy(rg_run *r)
{
    if (!r->wl) return;
    rgyp_destroy(r->wl->prof);
    free(r->wl->diam);
    free(r->wl);
    r->wl = NULL;
}

/* each particle's diameter by id, NULL for one species of unit spheres */
static const double *diameters(rg_run *r)
{
    const double *d = rgs_diameters(r->sim);
    if (d || !r->wl->diam) return d;
    const rg_mixture *m = rgs_mixture(r->sim);
    for (int i = 0; i < r->N; i++) r->wl->diam[i] = m->sp[r->spec[i]].diameter;
    return r->wl->diam;
}

/* the batch the coming sample falls in (the profile's) */
static int batch_now(const rgrw *w)
{
    long b = w->prof->nsample * RGYP_NBATCH / w->prof->nexpect;
    return b >= RGYP_NBATCH ? RGYP_NBATCH - 1 : (int)b;
}

void rgrw_event(rg_run *r, const rg_event *ev)
{
    rgrw *w = r->wl;
    if (!w) return;
    if (ev->kind == RG_EV_COLLISION) {
        double dEj = ev->dE - ev->dE_i;
        rgyp_add_transfer(w->prof, ev->y, ev->rij, ev->impulse,
                          0.5 * (ev->dE_i - dEj));
        return;
    }
    if (ev->kind != RG_EV_WALL) return;
    int k = ev->image, b = batch_now(w);
    double J[3] = {ev->impulse.x, ev->impulse.y, ev->impulse.z};
    for (int a = 0; a < 3; a++) w->J[b][k][a] += J[a];
    w->heat[b][k] += ev->dE;
    w->diss[b][k] -= ev->dE_n + ev->dE_t;
    w->n[k]++;
    /* rij: from the contact point to the centre */
    rgyp_add_transfer(w->prof, ev->y + ev->rij.y, ev->rij, ev->impulse,
                      ev->dE);
}

/* the gas's potential energy, the sum of m g h (h above the floor); along
 * x or z, where the wrapped positions do not say how far the gas fell,
 * less the work gravity has done since the start */
static double potential(const rg_run *r)
{
    if (r->c.p.gravity_axis != 1) return -rgs_gravity_work(r->sim);
    double g = r->c.p.gravity, E = 0.0, y0 = rgs_floor_y(r->sim);
    for (int i = 0; i < r->N; i++)
        E += (r->mass ? r->mass[i] : 1.0) * g * (r->r[i].y - y0);
    return E;
}

void rgrw_sample(rg_run *r, double dt, int first)
{
    rgrw *w = r->wl;
    if (!w) return;
    if (first) {
        w->pe_start = potential(r);
        w->drive_start = rgs_drive_energy(r->sim);
        return; /* the measurement starts here: nothing before it counts */
    }
    w->pe_end = potential(r);
    w->drive_end = rgs_drive_energy(r->sim);
    rgyp_add_sample(w->prof, r->N, r->r, r->v, r->w, r->mass, r->inertia,
                    diameters(r), dt);
}

/* time covered by batch b */
static double batch_time(const rgrw *w, int b) { return w->prof->tb[b]; }

/* The wall k's value q (0..2: force components, 3: heat, 4: dissipation)
 * per unit area and time over batches (all when b < 0). */
static double wall_rate(const rgrw *w, double A, int k, int q, int b)
{
    double s = 0.0, t = 0.0;
    for (int x = 0; x < RGYP_NBATCH; x++) {
        if (b >= 0 && x != b) continue;
        s += q < 3 ? w->J[x][k][q] : q == 3 ? w->heat[x][k] : w->diss[x][k];
        t += batch_time(w, x);
    }
    return t > 0.0 ? s / (A * t) : (double)NAN;
}

static double wall_err(const rgrw *w, double A, int k, int q)
{
    double m1 = 0.0, m2 = 0.0;
    int n = 0;
    for (int b = 0; b < RGYP_NBATCH; b++) {
        if (!(batch_time(w, b) > 0.0)) continue;
        double x = wall_rate(w, A, k, q, b);
        m1 += x;
        m2 += x * x;
        n++;
    }
    if (n < 2) return NAN;
    double mean = m1 / n, var = m2 / n - mean * mean;
    return sqrt((var > 0.0 ? var : 0.0) / (n - 1.0));
}

static void json_num(FILE *f, double x)
{
    if (isfinite(x)) fprintf(f, "%.10g", x);
    else fprintf(f, "null");
}

/* a vector as {"x": .., "y": .., "z": ..} (the readers of summary.json
 * take objects of numbers, not arrays) */
static void json_vec(FILE *f, const rgrw *w, double A, int k, int err)
{
    static const char *const axis[] = {"x", "y", "z"};
    fputc('{', f);
    for (int a = 0; a < 3; a++) {
        fprintf(f, "%s\"%s\": ", a ? ", " : "", axis[a]);
        json_num(f, err ? wall_err(w, A, k, a) : wall_rate(w, A, k, a, -1));
    }
    fputc('}', f);
}

void rgrw_summary(FILE *f, const rg_run *r)
{
    const rgrw *w = r->wl;
    if (!w) return;
    static const char *const kinds[] = {"none", "flat", "thermal", "bumpy"};
    double L[3], t = 0.0;
    rgs_box(r->sim, L);
    double A = L[0] * L[2];
    for (int b = 0; b < RGYP_NBATCH; b++) t += batch_time(w, b);
    double drive = t > 0.0 ? (w->drive_end - w->drive_start) / t : (double)NAN;
    if (r->c.p.walls == RG_WALLS_NONE) { /* driven alone */
        fprintf(f, ",\n  \"energy_input\": ");
        json_num(f, drive / r->N);
        fprintf(f, ",\n  \"energy_input_drive\": ");
        json_num(f, drive / r->N);
        return;
    }
    fprintf(f, ",\n  \"walls\": {\"kind\": \"%s\", \"height\": %.10g, "
               "\"gravity\": %.10g, \"gravity_axis\": \"%c\"",
            kinds[r->c.p.walls], rgs_LY(r->sim), r->c.p.gravity,
            "xyz"[r->c.p.gravity_axis]);
    static const char *const names[] = {"bottom", "top"};
    for (int k = 0; k < 2; k++) {
        fprintf(f, ",\n    \"%s\": {\"collisions\": %llu, \"force_per_area\": ",
                names[k], (unsigned long long)w->n[k]);
        json_vec(f, w, A, k, 0);
        fprintf(f, ", \"force_per_area_err\": ");
        json_vec(f, w, A, k, 1);
        fprintf(f, ", \"heat_per_area\": ");
        json_num(f, wall_rate(w, A, k, 3, -1));
        fprintf(f, ", \"heat_per_area_err\": ");
        json_num(f, wall_err(w, A, k, 3));
        fprintf(f, ", \"dissipation_per_area\": ");
        json_num(f, wall_rate(w, A, k, 4, -1));
        fputc('}', f);
    }
    /* walls' heat and gravity's work (the fall of the potential energy),
     * per particle and unit time */
    double heat = 0.0;
    for (int k = 0; k < 2; k++) heat += wall_rate(w, A, k, 3, -1) * A;
    double grav = t > 0.0 ? -(w->pe_end - w->pe_start) / t : (double)NAN;
    fprintf(f, "\n  },\n  \"energy_input\": ");
    json_num(f, (heat + grav + drive) / r->N);
    fprintf(f, ",\n  \"energy_input_drive\": ");
    json_num(f, drive / r->N);
    fprintf(f, ",\n  \"energy_input_walls\": ");
    json_num(f, heat / r->N);
    fprintf(f, ",\n  \"energy_input_gravity\": ");
    json_num(f, grav / r->N);
}

rg_status rgrw_profile(const char *dir, const rg_run *r, char *err, size_t len)
{
    if (!r->wl || r->c.p.walls == RG_WALLS_NONE) return RG_OK;
    rgd_file a;
    rg_status st = rgd_open(&a, dir, "profile_y.tsv", err, len);
    if (st != RG_OK) return st;
    if (rgyp_write(r->wl->prof, a.f) != 0) {
        rgd_abort(&a);
        snprintf(err, len, "profile_y.tsv: write failed");
        return RG_ERR_IO;
    }
    return rgd_commit(&a, err, len);
}

double rgrw_profile_drift(const rg_run *r, const char **which)
{
    static const char *const names[] = {"n", "T"};
    double worst = 0.0;
    *which = "n";
    if (!r->wl || r->c.p.walls == RG_WALLS_NONE) return 0.0;
    const rgyp *p = r->wl->prof;
    for (int c = 0; c < 2; c++)
        for (int b = 0; b < p->nb; b++) {
            double x0, e0, x1, e1;
            rgyp_value_half(p, 0, b, names[c], &x0, &e0);
            rgyp_value_half(p, 1, b, names[c], &x1, &e1);
            if (!isfinite(x0 + x1)) continue; /* an empty bin */
            double sig = isfinite(e0 + e1) ? sqrt(e0 * e0 + e1 * e1) : 0.0;
            double d = fabs(x1 - x0) /
                       (RGRUN_STEADY_TOL_T * 0.5 * fabs(x0 + x1) + 3.0 * sig);
            if (d > worst) {
                worst = d;
                *which = names[c];
            }
        }
    return worst;
}

const rgyp *rgrw_profiles(const rg_run *r)
{
    return r->wl && r->c.p.walls != RG_WALLS_NONE ? r->wl->prof : NULL;
}

void rgrw_state_put(const rg_run *r, rgw_out *o)
{
    const rgrw *w = r->wl;
    if (!w) return;
    for (int b = 0; b < RGYP_NBATCH; b++)
        for (int k = 0; k < 2; k++) {
            for (int a = 0; a < 3; a++) rgw_f64(o, w->J[b][k][a]);
            rgw_f64(o, w->heat[b][k]);
            rgw_f64(o, w->diss[b][k]);
        }
    rgw_u64(o, w->n[0]);
    rgw_u64(o, w->n[1]);
    rgw_f64(o, w->pe_start);
    rgw_f64(o, w->pe_end);
    rgw_f64(o, w->drive_start);
    rgw_f64(o, w->drive_end);
    size_t n = rgyp_state_len(w->prof);
    rgw_u64(o, n);
    if (o->buf) rgyp_state_get(w->prof, (double *)(void *)(o->buf + o->pos));
    o->pos += n * sizeof(double);
}

rg_status rgrw_state_get(rg_run *r, rgw_in *in, char *err, size_t len)
{
    rgrw *w = r->wl;
    if (!w) return RG_OK;
    int bad = 0;
    for (int b = 0; b < RGYP_NBATCH; b++)
        for (int k = 0; k < 2; k++) {
            for (int a = 0; a < 3; a++) w->J[b][k][a] = rgw_get_f64(in);
            w->heat[b][k] = rgw_get_f64(in);
            w->diss[b][k] = rgw_get_f64(in);
            bad |= !isfinite(w->J[b][k][0] + w->J[b][k][1] + w->J[b][k][2] +
                             w->heat[b][k] + w->diss[b][k]);
        }
    w->n[0] = rgw_get_u64(in);
    w->n[1] = rgw_get_u64(in);
    w->pe_start = rgw_get_f64(in);
    w->pe_end = rgw_get_f64(in);
    w->drive_start = rgw_get_f64(in);
    w->drive_end = rgw_get_f64(in);
    uint64_t n = rgw_get_u64(in);
    if (in->bad || bad ||
        !isfinite(w->pe_start + w->pe_end + w->drive_start + w->drive_end) ||
        (n != rgyp_state_len(w->prof) && n != rgyp_state_len_unit(w->prof))) {
        snprintf(err, len, "corrupt run state: the walls' part");
        return RG_ERR_STATE;
    }
    const void *p = rgw_take(in, (size_t)n * sizeof(double));
    double *x = p ? malloc((size_t)n * sizeof *x) : NULL;
    if (p && !x) {
        snprintf(err, len, "out of memory for the walls' profiles");
        return RG_ERR_NOMEM;
    }
    if (!p || (memcpy(x, p, (size_t)n * sizeof *x),
               rgyp_state_set(w->prof, x, (size_t)n) != 0)) {
        free(x);
        snprintf(err, len, "corrupt run state: the walls' profiles");
        return RG_ERR_STATE;
    }
    free(x);
    return RG_OK;
}
