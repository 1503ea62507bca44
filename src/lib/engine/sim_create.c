/*
 * sim_create.c - a simulation's life (rgs_create*, rgs_destroy), its
 * whole-state operations (rgs_state, rgs_rebase, rgs_rescale) and
 * accessors. A new simulation is checked (rgs_check) and fully predicted
 * before it is handed out.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boundary.h"
#include "equeue.h"
#include "init.h"
#include "rng.h"
#include "sim_impl.h"

/* internal slot i holds particle id (mixtures): its species, radius and,
 * polydisperse, its own body */
void rgsi_set_slot(rg_sim *s, int i, int id)
{
    int a = s->species_pub[id];
    s->spc[i] = (unsigned char)a;
    if (!s->poly) {
        s->rad[i] = 0.5 * s->mix.sp[a].diameter;
        return;
    }
    s->rad[i] = 0.5 * s->diam_pub[id];
    s->pbody[i] = (rg_body){s->mass_pub[id], s->diam_pub[id],
                            s->mix.sp[a].kappa};
}

double rgsi_bump_gap(const rg_sim *s, int i, double x, double h, double z,
                     double t)
{
    double sig = s->bump.r + slot_radius(s, i), gap = (double)INFINITY;
    for (int k = 0; k < 2; k++) {
        rg_vec3 d;
        rg_vec3 r = rgv_make(x, k ? h - s->LY : h, z);
        rgbm_nearest(&s->bump, bump_shift(s, k, t), r, &d);
        double g = sqrt(rgv_norm2(d)) - sig;
        if (g < gap) gap = g;
    }
    return gap;
}


/* ------------------------------------------------------------------ */
/* creation                                                            */

/* Walls: the box, the walls' motion, temperatures and law (a law field
 * left NaN takes the particles' value). */
static void walls_setup(rg_sim *s, const rg_params *p)
{
    s->walls = p->walls;
    rgs_box_params(p, s->L);
    s->LY = s->L[1] - rgs_wall_gap_params(p);
    s->wlo = -0.5 - (p->vibrate_kind == 0 ? p->vibrate_A : 0.0);
    s->ypub = -0.5 * s->L[1] - s->wlo - 0.5;
    s->gax = p->gravity_axis;
    s->gfall = p->gravity;
    s->grav = s->gax == 1 ? p->gravity : 0.0;
    s->gside = s->gax == 1 ? 0.0 : p->gravity;
    s->wall_u[0] = -0.5 * p->wall_speed;
    s->wall_u[1] = 0.5 * p->wall_speed;
    s->wall_T[0] = p->wall_T;
    s->wall_T[1] = p->wall_T_top > 0.0 ? p->wall_T_top : p->wall_T;
    /* a new falling frame once g t passes a quarter of the thermal speed
     * at T0 (or at the walls' temperatures) */
    double Tref = p->T0;
    if (p->walls == RG_WALLS_THERMAL)
        Tref = fmin(Tref, fmin(s->wall_T[0], s->wall_T[1]));
    s->fall_vmax = 0.25 * sqrt(Tref);
    s->vib_A = p->vibrate_A;
    s->vib_w = 2.0 * M_PI * p->vibrate_F;
    s->vib_kind = p->vibrate_kind;
    s->wall_law = (rg_contact){isnan(p->wall_e) ? p->e : p->wall_e,
                               isnan(p->wall_beta) ? p->beta : p->wall_beta,
                               isnan(p->wall_mu) ? p->mu : p->wall_mu};
    /* each species of a mixture meets the walls with its own pair law
     * where a field is "same" */
    for (int a = 0; s->mixed && a < s->mix.n; a++) {
        const rg_contact *q = &s->mix.pair[a][a];
        s->wall_law_sp[a] =
            (rg_contact){isnan(p->wall_e) ? q->e : p->wall_e,
                         isnan(p->wall_beta) ? q->beta : p->wall_beta,
                         isnan(p->wall_mu) ? q->mu : p->wall_mu};
    }
    /* viscoelastic spheres meet a wall of their own material, unless
     * --wall-e gives the wall a constant e */
    s->wall_visco =
        p->visco > 0.0 && isnan(p->wall_e) ? RGL_VISCO_WALL_B(p->visco) : 0.0;
    if (p->walls == RG_WALLS_BUMPY) { /* checked: it fits */
        rgbm_setup(&s->bump, s->L[0], s->L[2], p->wall_bump_d,
                   p->wall_bump_lattice);
        s->bump_x0 = p->wall_bump_shift;
    }
}

/* How far above the floor (and below the ceiling) a new state's spheres
 * start: clear of the bumps. */
static double start_lift(const rg_params *p)
{
    return p->walls == RG_WALLS_BUMPY ? 0.5 * p->wall_bump_d : 0.0;
}

/* The box and its cells for p (s->p set): L, the species (mixtures) and
 * the cell width; RG_ERR_PARAM when fewer than 3 cells fit. */
static rg_status alloc_geometry(rg_sim *s, int counts[RG_SPECIES_MAX],
                                char *err, size_t errlen)
{
    const rg_params *p = &s->p;
    s->mat = (rg_material){p->e, p->beta, p->kappa, 1.0};
    rgl_choose(p, &s->law[0]);
    rgl_elastic(p->kappa, &s->law[1]);
    s->friction = p->mu < HUGE_VAL;
    s->N = p->N;
    rgs_box_params(p, s->L);
    double wmin = p->cell > 0.0
                      ? p->cell
                      : rgsi_auto_cell_width(p->phi * 6.0 / M_PI, p->N);
    const rg_mixture *umix = p->mix; /* the caller's table */
    if (umix) {
        s->mixed = 1;
        s->mix = *umix;
        s->p.mix = &s->mix;
        s->tc_law = (rg_contact){1.0, -1.0, HUGE_VAL};
        for (int a = 0; a < s->mix.n; a++)
            s->body[a] = (rg_body){s->mix.sp[a].mass, s->mix.sp[a].diameter,
                                   s->mix.sp[a].kappa};
        rgs_mixture_counts(umix, p->N, counts, err, errlen); /* checked */
        s->dmax = rgsi_mixture_dmax(umix, counts);
        s->poly = rgs_mixture_is_poly(umix);
        if (s->poly) rgsi_poly_volume(p, &s->dmax); /* cells for the largest */
        rgs_box_params(p, s->L); /* s->mix still has species_of */
        s->mix.species_of = NULL; /* until species_pub exists */
        /* cells at least as wide as the largest pair's contact distance;
         * automatic widths from the number density as for one species */
        double n = p->N / (s->L[0] * s->L[1] * s->L[2]);
        wmin = p->cell > 0.0 ? p->cell : rgsi_auto_cell_width(n, p->N);
        if (wmin < s->dmax) wmin = s->dmax;
    }
    if (p->walls != RG_WALLS_NONE) walls_setup(s, p);
    s->drive = p->drive_white;
    s->drive_dt = s->drive > 0.0 ? rgs_drive_dt_params(p) : 0.0;
    s->drive_spin = p->drive_spin;
    /* the walls' and kicks' stream, apart from the initial state's */
    rgrng_seed(&s->wrng, p->seed ^ 0x5741554c4c530a01ULL);
    rgsi_nl_choose(s, p, &wmin);
    for (int k = 0; k < 3; k++) {
        int nc = (int)floor(s->L[k] / (wmin * (1.0 + 1e-12)));
        if (nc > CELL_MAX) nc = CELL_MAX;
        if (p->cell == 0.0 && nc < 3 &&
            s->L[k] >= 3.0 * (s->mixed ? s->dmax : 1.0))
            nc = 3; /* small box */
        if (nc < 3) {
            snprintf(err, errlen,
                     "box side %c = %.4g d holds fewer than 3 cells of width "
                     "%.4g d: use a smaller cell width or a larger box",
                     "xyz"[k], s->L[k], wmin);
            return RG_ERR_PARAM;
        }
        s->nc[k] = nc;
        s->nin[k] = (unsigned)(nc - 2);
        s->w[k] = s->L[k] / nc;
        s->inv_w[k] = 1.0 / s->w[k];
    }
    s->ncell = s->nc[0] * s->nc[1] * s->nc[2];
    s->shear = p->shear;
    s->vrow = rgb_flow(p->shear, s->w[1]); /* the flow one row higher */
    return RG_OK;
}

/* The species of each id, and with a polydisperse table each particle's
 * diameter and mass (umix: the caller's table); 0, or -1 out of memory
 * (or a failed draw, reported as out of memory below). */
static int alloc_species(rg_sim *s, const rg_mixture *umix,
                         const int *counts, char *err, size_t errlen)
{
    size_t n = (size_t)s->N;
    const rg_params *p = &s->p;
    s->species_pub = malloc(n * sizeof *s->species_pub);
    s->spc = malloc(n);
    s->rad = malloc(n * sizeof *s->rad);
    if (!s->species_pub || !s->spc || !s->rad) return -1;
    rgsi_species_by_id(umix, p->N, counts, s->species_pub);
    s->mix.species_of = s->species_pub;
    if (!s->poly) return 0;
    s->diam_pub = malloc(n * sizeof *s->diam_pub);
    s->mass_pub = malloc(n * sizeof *s->mass_pub);
    s->pbody = malloc(n * sizeof *s->pbody);
    rg_params up = *p;
    up.mix = umix; /* the caller's table: its species_of, diameter_of */
    if (!s->diam_pub || !s->mass_pub || !s->pbody ||
        rgs_mixture_sizes(&up, s->diam_pub, s->mass_pub, err, errlen) != 0)
        return -1;
    s->mix.diameter_of = s->diam_pub;
    s->mix.mass_of = s->mass_pub;
    return 0;
}

/* Every array of s (nc and N set); 0, or -1 out of memory. */
static int alloc_arrays(rg_sim *s, const rg_mixture *umix, const int *counts,
                        char *err, size_t errlen)
{
    size_t n = (size_t)s->N;
    int ncx = s->nc[0];
    /* one particle per 64-byte cache line */
    s->pt = aligned_alloc(64, n * sizeof *s->pt);
    if (s->pt) memset(s->pt, 0, n * sizeof *s->pt);
    s->spin = calloc(n, sizeof *s->spin);
    s->last_coll = malloc(n * sizeof *s->last_coll);
    s->orig = malloc(n * sizeof *s->orig);
    s->seen = malloc(n / 8 + 1);
    s->ev = aligned_alloc(64, ((n * sizeof *s->ev + 63) / 64) * 64);
    if (s->ev) memset(s->ev, 0, n * sizeof *s->ev);
    /* one slot more: [N] takes the list updates meant for "no particle",
     * so that cell_insert and cell_remove need no branch on it */
    s->next = calloc(n + 1, sizeof *s->next);
    s->prev = calloc(n + 1, sizeof *s->prev);
    s->head = malloc((size_t)s->ncell * sizeof *s->head);
    s->u_row = malloc((size_t)s->nc[1] * sizeof *s->u_row);
    int wraps_ok = 1;
    for (int k = 0; k < 3; k++) {
        size_t nw = (size_t)(3 * s->nc[k] + 4);
        s->wrap_idx[k] = malloc(nw * sizeof *s->wrap_idx[k]);
        s->wrap_img[k] = malloc(nw * sizeof *s->wrap_img[k]);
        wraps_ok &= s->wrap_idx[k] && s->wrap_img[k];
    }
    s->q = rgq_create(s->N + 1);
    s->xt_off = malloc((size_t)ncx * XT_ROW * sizeof *s->xt_off);
    s->xt_code = malloc((size_t)ncx * XT_ROW);
    s->xt_row = malloc((size_t)ncx * sizeof *s->xt_row);
    if (s->drive > 0.0 && !(s->kick = malloc(n * sizeof *s->kick))) return -1;
    if (s->mixed && alloc_species(s, umix, counts, err, errlen) != 0)
        return -1;
    if ((s->nl && rgsi_nl_alloc(s) != 0) || !s->pt || !s->spin ||
        !s->last_coll || !s->orig || !s->seen || !s->ev || !s->next ||
        !s->prev || !s->head || !s->u_row || !wraps_ok ||
        !s->q || !s->xt_off || !s->xt_code || !s->xt_row)
        return -1;
    return 0;
}

/* The tables that follow from the geometry: empty cells, the rows' flows,
 * the neighbour offsets and wraps, the windows, the re-sorting interval
 * and the pair-test kernel. */
static void init_tables(rg_sim *s)
{
    const rg_params *p = &s->p;
    for (int c = 0; c < s->ncell; c++) s->head[c] = -1;
    for (int cy = 0; cy < s->nc[1]; cy++)
        s->u_row[cy] = rgb_row_flow(p->shear, cy, s->w[1], s->L[1]);
    rgsi_cell_tables(s);
    for (int k = 0; k < 3; k++)
        rgb_wrap_tables(s->nc[k], s->wrap_idx[k], s->wrap_img[k]);
    s->dt_shift = p->shear > 0.0 ? 1.0 / p->shear : (double)INFINITY;
    rgsi_xtab_build(s);
    s->sort_every = rgsi_sort_interval(s);
    /* SIMD batches pay off once a full scan meets about 8 candidates (phi
     * above about 0.15; below, gathering them costs more than it saves:
     * docs/bench.md) */
    double vcell = s->w[0] * s->w[1] * s->w[2];
    double cand = 27.0 * p->phi * (6.0 / M_PI) * vcell;
    if (s->mixed)
        cand = 27.0 * (p->N / (s->L[0] * s->L[1] * s->L[2])) * vcell;
    s->simd = cand >= 8.0 || s->nl ? rgsi_simd_supported() : 0;
}

static rg_status alloc_sim(const rg_params *p, rg_sim **out, char *err,
                           size_t errlen)
{
    rg_status st = rgs_params_check(p, err, errlen);
    if (st != RG_OK) return st;
    rg_sim *s = calloc(1, sizeof *s);
    if (!s) goto nomem;
    rgsi_mono_params(p, &s->p);
    const rg_mixture *umix = s->p.mix; /* the caller's table */
    int counts[RG_SPECIES_MAX];
    st = alloc_geometry(s, counts, err, errlen);
    if (st != RG_OK) {
        free(s);
        return st;
    }
    if (alloc_arrays(s, umix, counts, err, errlen) != 0) {
        rgs_destroy(s);
        goto nomem;
    }
    init_tables(s);
    *out = s;
    return RG_OK;
nomem:
    snprintf(err, errlen, "out of memory for N = %d", p->N);
    return RG_ERR_NOMEM;
}

/* Load public-coordinate arrays at time 0, when the image above is shifted
 * by delta0: the rows slide by S0 = delta0 / nc from one to the next (S =
 * kwin w + vrow (t - t_ref) with kwin 0, t_ref = -S0 / vrow), so row cy's
 * frame is offset by row_offset(cy, 0); build the cells, check the state,
 * predict. */
static rg_status load_state(rg_sim *s, double delta0, const rg_vec3 *r,
                            const rg_vec3 *v, const rg_vec3 *w, char *err,
                            size_t errlen)
{
    double hb[3] = {0.5 * s->L[0], 0.5 * s->L[1], 0.5 * s->L[2]};
    if (!(delta0 >= 0.0 && delta0 < s->L[0]) ||
        (s->shear == 0.0 && delta0 != 0.0)) {
        snprintf(err, errlen,
                 "shear offset %.17g is out of range: need 0 <= offset < L = "
                 "%.17g, and 0 without shear",
                 delta0, s->L[0]);
        return RG_ERR_PARAM;
    }
    if (delta0 != 0.0) s->t_ref = -(delta0 / s->nc[1]) / s->vrow;
    for (int i = 0; i < s->N; i++) {
        double x[9] = {r[i].x, r[i].y, r[i].z, v[i].x, v[i].y,
                       v[i].z, w[i].x, w[i].y, w[i].z};
        for (int k = 0; k < 9; k++)
            if (!isfinite(x[k])) {
                snprintf(err, errlen, "particle %d has a non-finite value", i);
                return RG_ERR_STATE;
            }
        for (int k = 0; k < 3; k++)
            if (x[k] < -hb[k] || x[k] >= hb[k]) {
                snprintf(err, errlen,
                         "particle %d lies outside the box: %c = %.6g not in "
                         "[-%.6g, %.6g)", i, "xyz"[k], x[k], hb[k], hb[k]);
                return RG_ERR_STATE;
            }
        double tol = 1e-9;
        double hy = x[1] - s->ypub; /* height above the floor at rest */
        if (s->mixed) rgsi_set_slot(s, i, i);
        double rad = slot_radius(s, i);
        if (s->walls && !(hy >= rad - tol && hy <= s->LY - rad + tol)) {
            snprintf(err, errlen,
                     "particle %d (y = %.6g) is not between the walls: its "
                     "centre must lie in [%.6g, %.6g]",
                     i, x[1], s->ypub + rad, s->ypub + s->LY - rad);
            return RG_ERR_STATE;
        }
        if (s->walls == RG_WALLS_BUMPY &&
            !(rgsi_bump_gap(s, i, r[i].x + hb[0], hy, r[i].z + hb[2], 0.0) >=
              -tol)) {
            snprintf(err, errlen,
                     "particle %d (%.6g, %.6g, %.6g) overlaps a bump of the "
                     "walls", i, r[i].x, r[i].y, r[i].z);
            return RG_ERR_STATE;
        }
        particle *a = &s->pt[i];
        a->r = rgv_make(r[i].x + hb[0], s->walls ? hy : r[i].y + hb[1],
                        r[i].z + hb[2]);
        /* r + h can round up to L */
        if (a->r.x >= s->L[0]) a->r.x = 0.0;
        if (a->r.y >= s->L[1]) a->r.y = 0.0;
        if (a->r.z >= s->L[2]) a->r.z = 0.0;
        int cy = coord_cell(s, 1, a->r.y);
        if (s->shear > 0.0 && delta0 != 0.0) /* into the row's frame */
            a->r.x = rgb_to_row_frame(a->r.x, row_offset(s, cy, 0.0), s->L[0]);
        a->v = v[i];
        a->v.x -= s->u_row[cy];
        a->t = 0.0;
        a->count = 0;
        s->last_coll[i] = -HUGE_VAL;
        s->ev[i] = (evrec){INFINITY, INFINITY, -1, 0, -1}; /* none yet */
        s->orig[i] = i;
        s->spin[i] = w[i];
        cell_insert(s, i, coord_cell(s, 0, a->r.x), cy,
                    coord_cell(s, 2, a->r.z));
        if (s->nl) s->nl_ctr[i] = a->r;
    }
    /* at large N sorted from the start: the first re-sort may be far off
     * (50 collisions a particle in dense gases), and in the order of
     * creation (random lattice sites) neighbours lie anywhere in memory
     * (docs/bench.md) */
    if (s->N >= RG_LARGE_N) {
        rgsi_sort_particles(s, 0);
        if (s->error[0] != '\0') {
            snprintf(err, errlen, "%s", s->error);
            return RG_ERR_STATE;
        }
    }
    if (s->nl && rgsi_nl_build_all(s) != 0) {
        snprintf(err, errlen, "out of memory for the neighbour lists of N = %d",
                 s->N);
        return RG_ERR_NOMEM;
    }
    char msg[256];
    if (rgs_check(s, msg, sizeof msg) != 0) {
        snprintf(err, errlen, "inconsistent state: %s", msg);
        return RG_ERR_STATE;
    }
    for (int i = 0; i < s->N; i++) rgsi_predict(s, i);
    if (s->shear > 0.0) rgq_set(s->q, s->N, s->t_ref + s->dt_shift);
    if (s->drive > 0.0) rgq_set(s->q, s->N, s->drive_dt);
    rgq_rebuild(s->q);
    s->next_sort = s->sort_every;
    return RG_OK;
}

rg_status rgs_create_state(const rg_params *p, const rg_vec3 *r,
                           const rg_vec3 *v, const rg_vec3 *w, rg_sim **out,
                           char *err, size_t errlen)
{
    return rgs_create_state_at(p, 0.0, r, v, w, out, err, errlen);
}

rg_status rgs_create_state_at(const rg_params *p, double delta0,
                              const rg_vec3 *r, const rg_vec3 *v,
                              const rg_vec3 *w, rg_sim **out, char *err,
                              size_t errlen)
{
    rg_sim *s = NULL;
    rg_status st = alloc_sim(p, &s, err, errlen);
    if (st != RG_OK) return st;
    st = load_state(s, delta0, r, v, w, err, errlen);
    if (st != RG_OK) {
        rgs_destroy(s);
        return st;
    }
    *out = s;
    return RG_OK;
}

/* rgs_create for a mixture: positions for each particle's diameter,
 * velocities and spins for its mass and moment of inertia */
static rg_status create_mixture(const rg_params *p, rg_sim **out, char *err,
                                size_t errlen)
{
    const rg_mixture *m = p->mix;
    int counts[RG_SPECIES_MAX];
    rgs_mixture_counts(m, p->N, counts, err, errlen); /* checked */
    double L[3];
    rgs_box_params(p, L);
    size_t n = (size_t)p->N;
    rg_vec3 *r = malloc(n * sizeof *r), *v = malloc(n * sizeof *v),
            *w = malloc(n * sizeof *w);
    int *sp = malloc(n * sizeof *sp);
    double *diam = malloc(n * sizeof *diam), *mass = malloc(n * sizeof *mass),
           *inert = malloc(n * sizeof *inert);
    rg_status st = RG_OK;
    if (!r || !v || !w || !sp || !diam || !mass || !inert) {
        snprintf(err, errlen, "out of memory for N = %d", p->N);
        st = RG_ERR_NOMEM;
        goto done;
    }
    rgsi_species_by_id(m, p->N, counts, sp);
    if (rgs_mixture_is_poly(m)) { /* each particle's own size and mass */
        if (rgs_mixture_sizes(p, diam, mass, err, errlen) != 0) {
            st = RG_ERR_NOMEM;
            goto done;
        }
        for (int i = 0; i < p->N; i++)
            inert[i] = 0.25 * m->sp[sp[i]].kappa * mass[i] * diam[i] * diam[i];
    } else
        for (int i = 0; i < p->N; i++) {
            const rg_species *q = &m->sp[sp[i]];
            diam[i] = q->diameter;
            mass[i] = q->mass;
            inert[i] = 0.25 * q->kappa * q->mass * q->diameter * q->diameter;
        }
    rg_rng g;
    rgrng_seed(&g, p->seed);
    int placed =
        p->walls != RG_WALLS_NONE
            ? rgi_positions_mix_walls(p->N, L,
                                      L[1] - rgs_wall_gap_params(p) -
                                          2.0 * start_lift(p),
                                      -0.5 * L[1] + start_lift(p) +
                                          (p->vibrate_kind == 0
                                               ? p->vibrate_A
                                               : 0.0),
                                      diam, &g, r, err, errlen)
            : rgi_positions_mix(p->N, L, diam, &g, r, err, errlen);
    if (placed != 0) {
        st = RG_ERR_DENSITY;
        goto done;
    }
    rgi_velocities_mix(p->N, p->T0, mass, inert, p->shear, r, &g, v, w);
    st = rgs_create_state(p, r, v, w, out, err, errlen);
done:
    free(r);
    free(v);
    free(w);
    free(sp);
    free(diam);
    free(mass);
    free(inert);
    return st;
}

rg_status rgs_create(const rg_params *p, rg_sim **out, char *err,
                     size_t errlen)
{
    rg_status st = rgs_params_check(p, err, errlen);
    if (st != RG_OK) return st;
    if (p->mix && !rgsi_mixture_is_mono(p->mix))
        return create_mixture(p, out, err, errlen);
    rg_params q;
    rgsi_mono_params(p, &q);
    p = &q;
    double L[3];
    rgs_box_params(p, L);
    size_t n = (size_t)p->N;
    rg_vec3 *r = malloc(n * sizeof *r), *v = malloc(n * sizeof *v),
            *w = malloc(n * sizeof *w);
    if (!r || !v || !w) {
        free(r);
        free(v);
        free(w);
        snprintf(err, errlen, "out of memory for N = %d", p->N);
        return RG_ERR_NOMEM;
    }
    rg_rng g;
    rgrng_seed(&g, p->seed);
    if ((p->walls != RG_WALLS_NONE
             ? rgi_positions_walls(p->N, L,
                                   L[1] - rgs_wall_gap_params(p) -
                                       2.0 * start_lift(p),
                                   -0.5 * L[1] + start_lift(p) +
                                       (p->vibrate_kind == 0 ? p->vibrate_A
                                                             : 0.0),
                                   &g, r, err,
                                   errlen)
             : rgi_positions(p->N, L, &g, r, err, errlen)) != 0) {
        st = RG_ERR_DENSITY;
    } else {
        rgi_velocities(p->N, p->T0, p->kappa, p->shear, r, &g, v, w);
        st = rgs_create_state(p, r, v, w, out, err, errlen);
    }
    free(r);
    free(v);
    free(w);
    return st;
}

void rgs_destroy(rg_sim *s)
{
    if (!s) return;
    free(s->pt);
    free(s->spin);
    free(s->last_coll);
    free(s->orig);
    free(s->seen);
    free(s->ev);
    free(s->head);
    free(s->u_row);
    for (int k = 0; k < 3; k++) {
        free(s->wrap_idx[k]);
        free(s->wrap_img[k]);
    }
    free(s->xt_off);
    free(s->xt_code);
    free(s->xt_row);
    free(s->next);
    free(s->prev);
    free(s->species_pub);
    free(s->spc);
    free(s->rad);
    free(s->diam_pub);
    free(s->mass_pub);
    free(s->pbody);
    free(s->nl_ctr);
    free(s->nl_n);
    free(s->nl_list);
    free(s->nl_tmp);
    free(s->kick);
    rgq_destroy(s->q);
    free(s);
}

/* ------------------------------------------------------------------ */
/* whole-state operations                                              */

/* x brought into [0, L) of the period L */
static double fold(double x, double L)
{
    double y = x - L * floor(x / L);
    return y < L ? y : 0.0;
}

void rgs_state(const rg_sim *s, rg_vec3 *r, rg_vec3 *v, rg_vec3 *w)
{
    double hx = 0.5 * s->L[0], hy = 0.5 * s->L[1], hz = 0.5 * s->L[2];
    for (int k = 0; k < s->N; k++) {
        const particle *a = &s->pt[k];
        int i = s->orig[k]; /* the public id */
        int idx[3];
        cell_coords(a, idx);
        if (r) {
            rg_vec3 p = pos_at(a, s->t);
            if (s->nl) p = rgb_wrap_pos(p, s->L);
            if (s->walls) /* the height above the floor (lab frame) */
                p.y = rgb_wall_height(p.y - floor_at(s, s->t), s->L[1],
                                      s->wlo);
            if (s->vrow != 0.0)
                p.x = rgb_from_row_frame(p.x, row_offset(s, idx[1], s->t),
                                         s->L[0]);
            if (s->gside > 0.0) /* the frame has fallen along gax */
                *vec_at(&p, s->gax) = fold(
                    *vec_at(&p, s->gax) - fall_at(s, s->t), s->L[s->gax]);
            r[i] = rgv_make(p.x - hx, s->walls ? p.y + s->ypub : p.y - hy,
                            p.z - hz);
        }
        if (v) {
            v[i] = rgb_flight_vel(a->v, s->t - a->t);
            v[i].x += s->u_row[idx[1]];
            v[i].y -= s->grav * s->t;
            if (s->gside > 0.0) *vec_at(&v[i], s->gax) -= s->gside * s->t;
        }
        if (w) w[i] = s->spin[k];
    }
}

/* Under gravity, after a re-base t after the falling frame's origin: a
 * new frame that falls from rest in the lab now. Every v_y less g t; the
 * positions, cells and remembered collisions stay (relative motion is
 * the same in every falling frame), the floor's offset g t^2 / 2 goes
 * into yfall, and only the crossings are predicted again. */
static void fall_frame_reset(rg_sim *s, double t)
{
    double gt = s->grav * t, y = floor_at(s, t);
    s->yfall = y - s->L[1] * floor(y / s->L[1]);
    if (!(s->yfall < s->L[1])) s->yfall = 0.0;
    for (int i = 0; i < s->N; i++) {
        s->pt[i].v.y -= gt;
        rgsi_recross(s, i);
    }
    rgq_rebuild(s->q);
}

/* Gravity along x or z: the work of this frame's t, -g (integral of the
 * lab's momentum P_f - M g t along gax), with the frame's momentum P_f
 * constant between wall contacts: its integral is P_f(t) t - gjt. */
static double side_work(const rg_sim *s, double t)
{
    double P = 0.0, M = 0.0, g = s->gside;
    for (int i = 0; i < s->N; i++) {
        double m = slot_body(s, i).m;
        rg_vec3 v = s->pt[i].v;
        P += m * *vec_at(&v, s->gax);
        M += m;
    }
    return -g * (P * t - s->gjt - 0.5 * M * g * t * t);
}

/* The same for gravity along x or z: gravity's work so far goes into
 * gwork, the lab origin's offset into sfall, and every velocity's
 * component along gax changes by -g t. */
static void side_frame_reset(rg_sim *s, double t)
{
    double gt = s->gside * t;
    s->gwork += side_work(s, t);
    s->gjt = 0.0;
    s->sfall = fold(fall_at(s, t), s->L[s->gax]);
    for (int i = 0; i < s->N; i++) {
        *vec_at(&s->pt[i].v, s->gax) -= gt;
        rgsi_recross(s, i);
    }
    rgq_rebuild(s->q);
}

double rgs_gravity_work(const rg_sim *s)
{
    return s->gside > 0.0 ? s->gwork + side_work(s, s->t) : 0.0;
}

void rgs_rebase(rg_sim *s)
{
    double t = s->t;
    for (int i = 0; i < s->N; i++) {
        bring_up(&s->pt[i], t);
        s->pt[i].t = 0.0;
        s->ev[i].coll_t -= t;
        s->ev[i].cross_t -= t;
        s->last_coll[i] -= t;
    }
    rgq_affine(s->q, -t, 1.0);
    s->t_ref -= t;
    s->t_base += t;
    s->t = 0.0;
    if (s->grav > 0.0) fall_frame_reset(s, t);
    if (s->gside > 0.0) side_frame_reset(s, t);
}

/* mass of the particle in internal slot i */
static double slot_mass(const rg_sim *s, int i)
{
    if (s->poly) return s->pbody[i].m;
    return s->mixed ? s->body[s->spc[i]].m : 1.0;
}

rg_status rgs_rescale(rg_sim *s, double f)
{
    if (s->shear != 0.0 || s->walls || s->drive > 0.0 || !(f > 0.0) ||
        !isfinite(f))
        return RG_ERR_PARAM;
    /* The centre of mass velocity is zero but for round-off, which every
     * collision leaves as it is while the peculiar velocities cool; scaled
     * up with them, time after time, it would grow into a bulk drift that
     * holds all the energy left. It is taken out before each rescale. */
    rg_vec3 P = rgv_make(0, 0, 0);
    double M = 0.0;
    for (int i = 0; i < s->N; i++) {
        bring_up(&s->pt[i], s->t);
        double m = slot_mass(s, i);
        P = rgv_add(P, rgv_scale(s->pt[i].v, m));
        M += m;
    }
    rg_vec3 u = rgv_scale(P, 1.0 / M);
    /* Faster by f, the clock measures a time elapsed before the rescale
     * as 1/f of what it was: the TC model's times since the last
     * collisions shrink alike, so that its window tc keeps its meaning in
     * the clock that runs on. */
    double t = s->t;
    for (int i = 0; i < s->N; i++) {
        s->pt[i].v = rgv_scale(rgv_sub(s->pt[i].v, u), f);
        s->spin[i] = rgv_scale(s->spin[i], f);
        if (s->last_coll[i] > -HUGE_VAL)
            s->last_coll[i] = t - (t - s->last_coll[i]) / f;
    }
    for (int i = 0; i < s->N; i++) rgsi_predict(s, i);
    rgq_rebuild(s->q);
    return RG_OK;
}

/* ------------------------------------------------------------------ */
/* accessors                                                           */

const rg_params *rgs_params(const rg_sim *s) { return &s->p; }
const rg_mixture *rgs_mixture(const rg_sim *s)
{
    return s->mixed ? &s->mix : NULL;
}
int rgs_species(const rg_sim *s, int id)
{
    return s->mixed ? s->species_pub[id] : 0;
}
double rgs_mass(const rg_sim *s, int id)
{
    if (s->poly) return s->mass_pub[id];
    return s->mixed ? s->body[s->species_pub[id]].m : 1.0;
}
double rgs_diameter(const rg_sim *s, int id)
{
    if (s->poly) return s->diam_pub[id];
    return s->mixed ? s->body[s->species_pub[id]].d : 1.0;
}
double rgs_inertia(const rg_sim *s, int id)
{
    if (!s->mixed) return 0.25 * s->mat.kappa;
    const rg_body *b = &s->body[s->species_pub[id]];
    if (s->poly)
        return 0.25 * b->kappa * s->mass_pub[id] * s->diam_pub[id] *
               s->diam_pub[id];
    return 0.25 * b->kappa * b->m * b->d * b->d;
}
const double *rgs_diameters(const rg_sim *s)
{
    return s->poly ? s->diam_pub : NULL;
}
const double *rgs_masses(const rg_sim *s)
{
    return s->poly ? s->mass_pub : NULL;
}
const rg_material *rgs_material(const rg_sim *s) { return &s->mat; }
int rgs_N(const rg_sim *s) { return s->N; }
double rgs_L(const rg_sim *s) { return s->L[0]; }
double rgs_LY(const rg_sim *s) { return s->walls ? s->LY : s->L[1]; }
void rgs_box_cells(const rg_sim *s, double L[3])
{
    for (int k = 0; k < 3; k++) L[k] = s->L[k];
}
void rgs_box(const rg_sim *s, double L[3])
{
    L[0] = s->L[0];
    L[1] = rgs_LY(s);
    L[2] = s->L[2];
}
uint64_t rgs_wall_collisions(const rg_sim *s) { return s->nwall; }
double rgs_drive_energy(const rg_sim *s) { return s->drive_in; }
double rgs_floor_y(const rg_sim *s) { return s->walls ? s->ypub : 0.0; }
double rgs_time(const rg_sim *s) { return s->t_base + s->t; }
uint64_t rgs_collisions(const rg_sim *s) { return s->ncoll; }
uint64_t rgs_sliding(const rg_sim *s) { return s->nslide; }
uint64_t rgs_events(const rg_sim *s) { return s->nevent; }
double rgs_next_time(const rg_sim *s)
{
    /* the queue's refill only moves the next bucket into its heap, which
     * rgs_step does first anyway: logically const, so the cast is safe */
    double t = rgq_min_time(((rg_sim *)s)->q);
    return isfinite(t) ? s->t_base + t : HUGE_VAL;
}
int rgs_cells_per_side(const rg_sim *s) { return s->nc[0]; }
const char *rgs_error(const rg_sim *s) { return s->error; }

double rgs_shear_offset(const rg_sim *s)
{
    if (s->shear == 0.0) return 0.0;
    return rgb_shear_offset(s->nc[1], slide2(s, s->t), s->L[0]);
}

size_t rgs_bytes(const rg_sim *s)
{
    size_t n = (size_t)s->N;
    return sizeof *s +
           n * (sizeof *s->pt + sizeof *s->spin + sizeof *s->last_coll +
                sizeof *s->ev + 2 * sizeof(int)) +
           (size_t)s->ncell * sizeof *s->head + rgq_bytes(s->q) +
           (s->xt_off ? (size_t)s->nc[0] * (XT_ROW * (sizeof *s->xt_off + 1) +
                                         sizeof *s->xt_row)
                      : 0) +
           (s->mixed ? n * (sizeof *s->species_pub + sizeof *s->spc +
                            sizeof *s->rad)
                     : 0) +
           (s->poly ? n * (2 * sizeof(double) + sizeof *s->pbody) : 0) +
           (s->nl ? n * (sizeof *s->nl_ctr + sizeof *s->nl_n +
                         (size_t)s->nl_cap * sizeof *s->nl_list) +
                        (size_t)s->nl_tmpcap * sizeof *s->nl_tmp
                  : 0);
}

