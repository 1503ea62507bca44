/*
 * sim_params.c - the engine's parameters (rgs_params_*), the species
 * tables of mixtures and polydisperse systems (rgs_mixture_*): defaults,
 * checks with a one-line message naming the field and its range, the
 * counts and sizes of each species, the box side; and the automatic cell
 * width. Nothing here depends on a simulation.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bump.h"
#include "rng.h"
#include "sim_impl.h"

void rgs_params_default(rg_params *p)
{
    *p = (rg_params){0}; /* a field not set below nor by a law is 0 */
    p->N = 8000;
    p->phi = 0.01;
    p->e = 0.9;
    p->beta = 0.0;
    p->kappa = 0.4;
    p->shear = 1.0;
    p->T0 = 1.0;
    p->seed = 1;
    p->cell = 0.0;
    p->tc = 0.0;
    p->mu = HUGE_VAL;
    p->mix = NULL;
    p->nlist = 0;
    p->walls = RG_WALLS_NONE;
    p->wall_e = p->wall_beta = p->wall_mu = NAN; /* the particles' law */
    p->wall_T = 1.0;
    p->wall_T_top = 0.0;
    p->wall_speed = 0.0;
    p->gravity = 0.0;
    p->gravity_axis = 1;
    p->wall_bump_d = 1.0;
    p->wall_bump_lattice = 0;
    rgl_params_default(p);
}

void rgs_mixture_init(rg_mixture *m, int n, const rg_params *p)
{
    memset(m, 0, sizeof *m);
    m->n = n < 1 ? 1 : n > RG_SPECIES_MAX ? RG_SPECIES_MAX : n;
    for (int a = 0; a < m->n; a++)
        m->sp[a] = (rg_species){0, 1.0 / m->n, 1.0, 1.0, p->kappa,
                                RG_DIST_NONE, 0.0, 0.0, 0.0, RG_MASS_VOLUME};
    for (int a = 0; a < RG_SPECIES_MAX; a++)
        for (int b = 0; b < RG_SPECIES_MAX; b++)
            m->pair[a][b] = (rg_contact){p->e, p->beta, p->mu};
    m->species_of = NULL;
    m->diameter_of = NULL;
    m->mass_of = NULL;
}

int rgs_mixture_counts(const rg_mixture *m, int N, int counts[RG_SPECIES_MAX],
                       char *err, size_t errlen)
{
    for (int a = 0; a < RG_SPECIES_MAX; a++) counts[a] = 0;
    if (m->species_of) {
        for (int i = 0; i < N; i++) {
            int a = m->species_of[i];
            if (a < 0 || a >= m->n) {
                snprintf(err, errlen,
                         "particle %d has species %d: need 0 .. %d", i, a,
                         m->n - 1);
                return -1;
            }
            counts[a]++;
        }
        return 0;
    }
    int given = 0;
    for (int a = 0; a < m->n; a++) given |= m->sp[a].count != 0;
    long total = 0;
    if (given) {
        for (int a = 0; a < m->n; a++) {
            if (m->sp[a].count < 0) {
                snprintf(err, errlen, "species %d: count %d is negative", a,
                         m->sp[a].count);
                return -1;
            }
            counts[a] = m->sp[a].count;
            total += counts[a];
        }
        if (total != N) {
            snprintf(err, errlen,
                     "the species counts add up to %ld, not N = %d", total, N);
            return -1;
        }
        return 0;
    }
    double fsum = 0.0;
    for (int a = 0; a < m->n; a++) {
        double f = m->sp[a].fraction;
        if (!(f >= 0.0 && f <= 1.0)) {
            snprintf(err, errlen, "species %d: fraction %g is outside [0, 1]",
                     a, f);
            return -1;
        }
        fsum += f;
    }
    if (!(fabs(fsum - 1.0) <= 1e-9)) {
        snprintf(err, errlen, "the species fractions add up to %.12g, not 1",
                 fsum);
        return -1;
    }
    for (int a = 0; a < m->n - 1; a++) {
        counts[a] = (int)floor(m->sp[a].fraction * N + 0.5);
        total += counts[a];
    }
    if (total > N) {
        snprintf(err, errlen, "the species fractions leave no particles for "
                              "the last species");
        return -1;
    }
    counts[m->n - 1] = N - (int)total;
    return 0;
}

/* species of each particle id: the table's species_of, or ids in species
 * order (counts[0] of species 0 first) */
void rgsi_species_by_id(const rg_mixture *m, int N, const int *counts,
                        int *out)
{
    if (m->species_of) {
        memcpy(out, m->species_of, (size_t)N * sizeof *out);
        return;
    }
    int id = 0;
    for (int a = 0; a < m->n; a++)
        for (int k = 0; k < counts[a]; k++) out[id++] = a;
}

int rgs_mixture_is_poly(const rg_mixture *m)
{
    if (m->diameter_of || m->mass_of) return 1;
    for (int a = 0; a < m->n && a < RG_SPECIES_MAX; a++)
        if (m->sp[a].dist != RG_DIST_NONE) return 1;
    return 0;
}

/* a one-species table of diameter 1 and mass 1 is the monodisperse engine */
int rgsi_mixture_is_mono(const rg_mixture *m)
{
    return m->n == 1 && m->sp[0].diameter == 1.0 && m->sp[0].mass == 1.0 &&
           !rgs_mixture_is_poly(m);
}

/* One diameter of species q's distribution (q->dist set): inverse of the
 * uniform's cumulative, or exp of a Gaussian; draws outside the cut are
 * drawn again (the check keeps the cut around the mean). */
static double draw_diameter(const rg_species *q, rg_rng *g)
{
    for (;;) {
        double d;
        if (q->dist == RG_DIST_UNIFORM) {
            double h = sqrt(3.0) * q->width;
            d = q->diameter * (1.0 + h * (2.0 * rgrng_uniform(g) - 1.0));
        } else {
            double s2 = log1p(q->width * q->width);
            d = exp(log(q->diameter) - 0.5 * s2 + sqrt(s2) * rgrng_normal(g));
        }
        if ((q->dmin == 0.0 || d >= q->dmin) &&
            (q->dmax == 0.0 || d <= q->dmax) && d > 0.0 && d <= 100.0)
            return d;
    }
}

/* the stream of the drawn diameters: p->seed's, apart from the positions' */
#define POLY_STREAM 0x706f6c7964697370ULL /* "polydisp" */

int rgs_mixture_sizes(const rg_params *p, double *diam, double *mass,
                      char *err, size_t errlen)
{
    const rg_mixture *m = p->mix;
    if (!m) {
        for (int i = 0; i < p->N; i++) diam[i] = mass[i] = 1.0;
        return 0;
    }
    int counts[RG_SPECIES_MAX], *sp = malloc((size_t)p->N * sizeof *sp);
    if (!sp) {
        snprintf(err, errlen, "out of memory for N = %d", p->N);
        return -1;
    }
    if (rgs_mixture_counts(m, p->N, counts, err, errlen) != 0) {
        free(sp);
        return -1;
    }
    rgsi_species_by_id(m, p->N, counts, sp);
    rg_rng g;
    rgrng_seed(&g, p->seed ^ POLY_STREAM);
    for (int i = 0; i < p->N; i++) {
        const rg_species *q = &m->sp[sp[i]];
        double d = m->diameter_of ? m->diameter_of[i]
                   : q->dist != RG_DIST_NONE ? draw_diameter(q, &g)
                                             : q->diameter;
        diam[i] = d;
        if (m->mass_of)
            mass[i] = m->mass_of[i];
        else if (q->mass_law == RG_MASS_EQUAL || d == q->diameter)
            mass[i] = q->mass;
        else {
            double x = d / q->diameter;
            mass[i] = q->mass * x * x * x;
        }
    }
    free(sp);
    return 0;
}

/* out = in, a one-species table folded into kappa, e, beta, mu (mix NULL) */
void rgsi_mono_params(const rg_params *in, rg_params *out)
{
    *out = *in;
    if (in->mix && rgsi_mixture_is_mono(in->mix)) {
        out->kappa = in->mix->sp[0].kappa;
        out->e = in->mix->pair[0][0].e;
        out->beta = in->mix->pair[0][0].beta;
        out->mu = in->mix->pair[0][0].mu;
        out->mix = NULL;
    }
}

double rgs_box_side(int N, double phi)
{
    return cbrt(N * (M_PI / 6.0) / phi);
}

/* sum of the particles' volumes (pi/6) d^3 of a polydisperse table (NAN
 * when the counts fail), and the largest diameter in *dmax */
double rgsi_poly_volume(const rg_params *p, double *dmax)
{
    size_t n = (size_t)p->N;
    double *d = malloc(2 * n * sizeof *d), vol = 0.0;
    char err[160];
    *dmax = 0.0;
    if (!d || rgs_mixture_sizes(p, d, d + n, err, sizeof err) != 0) {
        free(d);
        return NAN;
    }
    for (size_t i = 0; i < n; i++) {
        vol += (M_PI / 6.0) * d[i] * d[i] * d[i];
        if (d[i] > *dmax) *dmax = d[i];
    }
    free(d);
    return vol;
}

double rgs_drive_dt_params(const rg_params *p)
{
    if (p->drive_dt > 0.0) return p->drive_dt;
    double phi = p->phi, n = phi * 6.0 / M_PI;
    double chi = (1.0 - 0.5 * phi) / ((1.0 - phi) * (1.0 - phi) * (1.0 - phi));
    return 0.25 / (4.0 * n * sqrt(M_PI * p->T0) * chi);
}

double rgs_wall_gap_params(const rg_params *p)
{
    if (p->walls == RG_WALLS_NONE) return 0.0;
    return RG_WALL_GAP + (p->vibrate_kind == 0 ? p->vibrate_A : 0.0);
}

/* The side L of a walled box: L^2 (L - gap) = V, the spheres' volume over
 * phi, by Newton's method from above (the cubic is convex there, so the
 * iterates fall monotonically onto the root). */
static double walled_side(double V, double gap)
{
    double L = cbrt(V) + gap;
    for (int k = 0; k < 100; k++) {
        double f = L * L * (L - gap) - V;
        double df = 3.0 * L * L - 2.0 * gap * L;
        double next = L - f / df;
        if (!(next < L)) break;
        L = next;
    }
    return L;
}

/* The volume of the spheres of p (NaN when the mixture's counts fail). */
static double spheres_volume(const rg_params *p)
{
    if (!p->mix) return p->N * (M_PI / 6.0);
    int counts[RG_SPECIES_MAX];
    char err[160];
    if (rgs_mixture_counts(p->mix, p->N, counts, err, sizeof err) != 0)
        return NAN;
    if (rgs_mixture_is_poly(p->mix)) {
        double dmax;
        return rgsi_poly_volume(p, &dmax);
    }
    double vol = 0.0;
    for (int a = 0; a < p->mix->n; a++) {
        double d = p->mix->sp[a].diameter;
        vol += counts[a] * (M_PI / 6.0) * d * d * d;
    }
    return vol;
}

int rgs_box_given(const rg_params *p)
{
    return p->box[0] != 0.0 || p->box[1] != 0.0 || p->box[2] != 0.0;
}

void rgs_box_params(const rg_params *p, double L[3])
{
    if (rgs_box_given(p)) {
        L[0] = p->box[0];
        L[1] = p->box[1] + rgs_wall_gap_params(p);
        L[2] = p->box[2];
        return;
    }
    L[0] = L[1] = L[2] = rgs_box_side_params(p);
}

double rgs_box_phi(const rg_params *p)
{
    return spheres_volume(p) / (p->box[0] * p->box[1] * p->box[2]);
}

double rgs_box_side_params(const rg_params *p)
{
    if (!p->mix && p->walls == RG_WALLS_NONE)
        return rgs_box_side(p->N, p->phi);
    double V = spheres_volume(p) / p->phi;
    if (p->walls != RG_WALLS_NONE)
        return walled_side(V, rgs_wall_gap_params(p));
    return cbrt(V);
}

/* the largest diameter among the species present */
double rgsi_mixture_dmax(const rg_mixture *m, const int *counts)
{
    double dmax = 0.0;
    for (int a = 0; a < m->n; a++)
        if (counts[a] > 0 && m->sp[a].diameter > dmax)
            dmax = m->sp[a].diameter;
    return dmax;
}

static int law_ok(const rg_contact *c)
{
    return c->e >= 0.0 && c->e <= 1.0 && c->beta >= -1.0 && c->beta <= 1.0 &&
           c->mu >= 0.0;
}

/* a species' distribution: its width and cut (draws stay in (0, 100]) */
static rg_status poly_species_check(int a, const rg_species *q, char *err,
                                    size_t errlen)
{
    if (!(q->mass_law == RG_MASS_VOLUME || q->mass_law == RG_MASS_EQUAL)) {
        snprintf(err, errlen, "species %d: mass law %d: need 0 (volume) or "
                              "1 (equal)", a, q->mass_law);
        return RG_ERR_PARAM;
    }
    if (q->dist == RG_DIST_NONE) return RG_OK;
    double wmax = q->dist == RG_DIST_UNIFORM ? 1.0 / sqrt(3.0) : 1.0;
    if (q->dist != RG_DIST_UNIFORM && q->dist != RG_DIST_LOGNORMAL) {
        snprintf(err, errlen, "species %d: distribution %d: need 0 (none), "
                              "1 (uniform) or 2 (lognormal)", a, q->dist);
        return RG_ERR_PARAM;
    }
    if (!(q->width > 0.0 && (q->dist == RG_DIST_LOGNORMAL ? q->width <= wmax
                                                           : q->width < wmax))) {
        snprintf(err, errlen, "species %d: width %g is out of range: need "
                              "0 < width %s %.6g (std / mean)",
                 a, q->width, q->dist == RG_DIST_LOGNORMAL ? "<=" : "<", wmax);
        return RG_ERR_PARAM;
    }
    if (!(q->dmin >= 0.0 && q->dmin < q->diameter &&
          (q->dmax == 0.0 || (q->dmax > q->diameter && q->dmax <= 100.0)))) {
        snprintf(err, errlen,
                 "species %d: cut [%g, %g] of the diameters: need 0 <= dmin < "
                 "mean %g < dmax <= 100 (0: no cut)",
                 a, q->dmin, q->dmax, q->diameter);
        return RG_ERR_PARAM;
    }
    return RG_OK;
}

/* each particle's own diameter and mass, when the table gives them */
static rg_status given_sizes_check(const rg_params *p, char *err,
                                   size_t errlen)
{
    const rg_mixture *m = p->mix;
    for (int i = 0; i < p->N; i++) {
        if (m->diameter_of &&
            !(m->diameter_of[i] > 0.0 && m->diameter_of[i] <= 100.0)) {
            snprintf(err, errlen, "particle %d: diameter %g is out of range: "
                                  "need 0 < d <= 100", i, m->diameter_of[i]);
            return RG_ERR_PARAM;
        }
        if (m->mass_of && !(m->mass_of[i] > 0.0 && m->mass_of[i] < 1e12)) {
            snprintf(err, errlen, "particle %d: mass %g is out of range: need "
                                  "0 < m < 1e12", i, m->mass_of[i]);
            return RG_ERR_PARAM;
        }
    }
    return RG_OK;
}

/* Room between the walls of the engine's box L (rgs_box_params) for
 * spheres up to dmax across: two diameters, and a vibrated floor that
 * stays a diameter below the ceiling. */
static rg_status walls_room_check(const rg_params *p, const double L[3],
                                  double dmax, char *err, size_t errlen)
{
    if (p->walls == RG_WALLS_NONE) return RG_OK;
    double LY = L[1] - rgs_wall_gap_params(p);
    if (LY < 2.0 * dmax) {
        if (rgs_box_given(p))
            snprintf(err, errlen, "the walls are %.3g d apart (box-y), less "
                     "than 2 diameters", LY);
        else
            snprintf(err, errlen,
                     "the walls are %.3g d apart, less than 2 diameters: use "
                     "more particles (N = %d) or a lower phi (%g)", LY, p->N,
                     p->phi);
        return RG_ERR_PARAM;
    }
    if (p->walls == RG_WALLS_BUMPY) {
        rg_bumps b;
        int fit =
            rgbm_setup(&b, L[0], L[2], p->wall_bump_d, p->wall_bump_lattice);
        if (fit != 0) {
            snprintf(err, errlen,
                     "wall-bump-d = %g does not fit: %s %d bumps along a "
                     "side of the walls (%.4g d by %.4g d)", p->wall_bump_d,
                     fit == -1 ? "fewer than" : "more than",
                     fit == -1 ? 2 : RGBM_SIDE_MAX, L[0], L[2]);
            return RG_ERR_PARAM;
        }
        if (LY < 2.0 * dmax + p->wall_bump_d) {
            snprintf(err, errlen,
                     "wall-bump-d = %g leaves the gas no room: the walls are "
                     "%.4g d apart, less than 2 diameters more than the "
                     "bumps' reach", p->wall_bump_d, LY);
            return RG_ERR_PARAM;
        }
    }
    if (p->vibrate_kind == 0 && p->vibrate_A + 2.0 * dmax > LY) {
        snprintf(err, errlen,
                 "vibrate-A = %g leaves the box: the floor would rise to "
                 "within a diameter of the ceiling (the walls are %.4g d "
                 "apart)", p->vibrate_A, LY);
        return RG_ERR_PARAM;
    }
    return RG_OK;
}

/* The box for spheres up to dmax across: a given box's sides in range,
 * LX = LY under shear, phi the spheres' share of it; every side at least 3
 * of the largest diameter and at most 1e6; room between the walls. */
static rg_status box_check(const rg_params *p, double dmax, char *err,
                           size_t errlen)
{
#define BAD(...)                                                            \
    do {                                                                    \
        snprintf(err, errlen, __VA_ARGS__);                                 \
        return RG_ERR_PARAM;                                                \
    } while (0)
    int given = rgs_box_given(p);
    const double *b = p->box;
    if (given) {
        for (int k = 0; k < 3; k++)
            if (!(b[k] > 0.0 && b[k] <= 1e6))
                BAD("box-%c = %g is out of range: need 0 < box-%c <= 1e6 "
                    "(give all three sides, or none for a cube)", "xyz"[k],
                    b[k], "xyz"[k]);
        if (p->shear > 0.0 && !(b[0] == b[1]))
            BAD("a box of %g x %g x %g under Lees-Edwards shear: its x and y "
                "sides must be equal (LZ may differ)", b[0], b[1], b[2]);
        double phi = rgs_box_phi(p);
        if (!(fabs(phi - p->phi) <= 1e-9 * phi))
            BAD("phi = %.10g does not match N = %d in the box %g x %g x %g, "
                "which they fill to %.10g", p->phi, p->N, b[0], b[1], b[2],
                phi);
    }
    double L[3];
    rgs_box_params(p, L);
    for (int k = 0; k < 3; k++) {
        if (!(L[k] <= 1e6))
            BAD("box side L = %.3g d is above 1e6 d: phi = %g is too small "
                "for N = %d", L[k], p->phi, p->N);
        if (k == 1 && p->walls != RG_WALLS_NONE)
            continue; /* the height: walls_room_check */
        if (L[k] < 3.0 * dmax && given)
            BAD("box-%c = %.3g d is below 3 of the largest diameter (%g d)",
                "xyz"[k], L[k], dmax);
        if (L[k] < 3.0 * dmax)
            BAD("box side L = %.3g d is below 3 of the largest diameter "
                "(%g d): use more particles (N = %d) or a lower phi (%g)",
                L[k], dmax, p->N, p->phi);
    }
    return walls_room_check(p, L, dmax, err, errlen);
#undef BAD
}

static rg_status mixture_check(const rg_params *p, char *err, size_t errlen)
{
    const rg_mixture *m = p->mix;
    if (m->n < 1 || m->n > RG_SPECIES_MAX) {
        snprintf(err, errlen, "mixture of %d species: need 1 .. %d", m->n,
                 RG_SPECIES_MAX);
        return RG_ERR_PARAM;
    }
    for (int a = 0; a < m->n; a++) {
        const rg_species *q = &m->sp[a];
        if (!(q->diameter > 0.0 && q->diameter <= 100.0) ||
            (a == 0 && q->diameter != 1.0 && !m->diameter_of)) {
            snprintf(err, errlen,
                     "species %d: diameter %g is out of range: need 0 < d <= "
                     "100, and 1 for the first species (the length unit)",
                     a, q->diameter);
            return RG_ERR_PARAM;
        }
        if (!(q->mass > 0.0 && q->mass < 1e12)) {
            snprintf(err, errlen, "species %d: mass %g is out of range: need "
                                  "0 < m < 1e12", a, q->mass);
            return RG_ERR_PARAM;
        }
        if (!(q->kappa > 0.0 && q->kappa <= 2.0 / 3.0 + 1e-12)) {
            snprintf(err, errlen, "species %d: kappa %g is out of range: need "
                                  "0 < kappa <= 2/3", a, q->kappa);
            return RG_ERR_PARAM;
        }
        if (poly_species_check(a, q, err, errlen) != RG_OK)
            return RG_ERR_PARAM;
        for (int b = 0; b < m->n; b++) {
            const rg_contact *c = &m->pair[a][b], *c2 = &m->pair[b][a];
            if (!law_ok(c)) {
                snprintf(err, errlen,
                         "pair %d %d: e %g, beta %g, mu %g out of range: need "
                         "0 <= e <= 1, -1 <= beta <= 1, mu >= 0",
                         a, b, c->e, c->beta, c->mu);
                return RG_ERR_PARAM;
            }
            if (c->e != c2->e || c->beta != c2->beta || c->mu != c2->mu) {
                snprintf(err, errlen, "pair %d %d and pair %d %d differ: "
                                      "the table must be symmetric",
                         a, b, b, a);
                return RG_ERR_PARAM;
            }
        }
    }
    int counts[RG_SPECIES_MAX];
    if (rgs_mixture_counts(m, p->N, counts, err, errlen) != 0)
        return RG_ERR_PARAM;
    if (given_sizes_check(p, err, errlen) != RG_OK) return RG_ERR_PARAM;
    double dmax = rgsi_mixture_dmax(m, counts);
    if (rgs_mixture_is_poly(m)) rgsi_poly_volume(p, &dmax);
    return box_check(p, dmax, err, errlen);
}

/* Do flat walls meet some species without friction (beta -1 or mu 0 of
 * the walls' law, or of the species' own where the walls' is "same")? */
static int smooth_walls(const rg_params *p)
{
    int n = p->mix ? p->mix->n : 1;
    for (int a = 0; a < n; a++) {
        double beta = p->mix ? p->mix->pair[a][a].beta : p->beta;
        double mu = p->mix ? p->mix->pair[a][a].mu : p->mu;
        if (!isnan(p->wall_beta)) beta = p->wall_beta;
        if (!isnan(p->wall_mu)) mu = p->wall_mu;
        if (beta == -1.0 || mu == 0.0) return 1;
    }
    return 0;
}

/* Bumpy walls' fields, and what they cannot go with (the side's fit is
 * walls_room_check's). */
static rg_status bumps_check(const rg_params *p, char *err, size_t errlen)
{
#define BAD(...)                                                            \
    do {                                                                    \
        snprintf(err, errlen, __VA_ARGS__);                                 \
        return RG_ERR_PARAM;                                                \
    } while (0)
    if (!(p->wall_bump_d > 0.0 && p->wall_bump_d < 1e6))
        BAD("wall-bump-d = %g is out of range: need 0 < wall-bump-d < 1e6",
            p->wall_bump_d);
    if (!(fabs(p->wall_bump_shift) < 1e12))
        BAD("wall-bump-shift = %g is out of range: need |wall-bump-shift| < "
            "1e12", p->wall_bump_shift);
    if (p->wall_bump_lattice < 0 || p->wall_bump_lattice > 1)
        BAD("wall-bump-lattice = %d is out of range: need 0 (square) or 1 "
            "(hex)", p->wall_bump_lattice);
    if (p->gravity > 0.0 && !(p->tc > 0.0))
        BAD("bumpy walls under gravity need the TC model (--tc > 0): a bed "
            "on bumps settles into lasting contacts in the hollows between "
            "them, whose events the TC model keeps finite");
    if (p->vibrate_A > 0.0)
        BAD("a vibrated bumpy floor is not supported: give --vibrate-A 0 or "
            "flat walls");
    if (p->visco > 0.0 && isnan(p->wall_e))
        BAD("viscoelastic spheres against bumpy walls are not supported: give "
            "the bumps a constant --wall-e");
    return RG_OK;
#undef BAD
}

/* The walls' and gravity's fields, and what they cannot go with. */
static rg_status walls_check(const rg_params *p, char *err, size_t errlen)
{
#define BAD(...)                                                            \
    do {                                                                    \
        snprintf(err, errlen, __VA_ARGS__);                                 \
        return RG_ERR_PARAM;                                                \
    } while (0)
    if (p->walls < RG_WALLS_NONE || p->walls > RG_WALLS_BUMPY)
        BAD("walls = %d is out of range: need 0 (none), 1 (flat), 2 "
            "(thermal) or 3 (bumpy)", p->walls);
    if (!(p->gravity >= 0.0 && p->gravity < 1e12))
        BAD("gravity = %g is out of range: need 0 <= gravity < 1e12",
            p->gravity);
    if (p->gravity_axis < 0 || p->gravity_axis > 2)
        BAD("gravity-axis = %d is out of range: need 0 (x), 1 (y) or 2 (z)",
            p->gravity_axis);
    if (!(p->drive_white >= 0.0 && p->drive_white < 1e12))
        BAD("drive-white = %g is out of range: need 0 (off) <= drive-white < "
            "1e12", p->drive_white);
    if (!(p->drive_spin == 0 || p->drive_spin == 1))
        BAD("drive-spin = %d is out of range: need 0 or 1", p->drive_spin);
    if (!(p->drive_dt >= 0.0 && p->drive_dt < 1e12))
        BAD("drive-dt = %g is out of range: need 0 (automatic) <= drive-dt < "
            "1e12", p->drive_dt);
    if (p->drive_spin && !(p->drive_white > 0.0))
        BAD("drive-spin needs --drive-white > 0: it kicks the spins as the "
            "velocities");
    if (p->drive_white > 0.0 && p->shear > 0.0)
        BAD("white-noise driving under Lees-Edwards shear (shear = %g): give "
            "--shear 0", p->shear);
    if (!(p->vibrate_A >= 0.0 && p->vibrate_A < 1e6))
        BAD("vibrate-A = %g is out of range: need 0 (off) <= vibrate-A < 1e6",
            p->vibrate_A);
    if (!(p->vibrate_F >= 0.0 && p->vibrate_F < 1e12))
        BAD("vibrate-F = %g is out of range: need 0 <= vibrate-F < 1e12",
            p->vibrate_F);
    if (p->vibrate_kind < 0 || p->vibrate_kind > 1)
        BAD("vibrate-kind = %d is out of range: need 0 (sine) or 1 "
            "(sawtooth)", p->vibrate_kind);
    if (p->vibrate_A > 0.0 && !(p->vibrate_F > 0.0))
        BAD("vibrate-A = %g needs a frequency: give --vibrate-F > 0",
            p->vibrate_A);
    if (p->vibrate_A > 0.0 && p->walls == RG_WALLS_NONE)
        BAD("a vibrated floor needs walls (--walls flat or thermal)");
    if (p->vibrate_A > 0.0 && p->gravity_axis != 1)
        BAD("a vibrated floor needs gravity along y (--gravity-axis y): along "
            "the walls it would throw the gas at nothing that holds it");
    if (p->walls == RG_WALLS_NONE) {
        if (p->gravity > 0.0)
            BAD("gravity needs walls (--walls flat or thermal): in a periodic "
                "box the gas would fall for ever");
        return RG_OK;
    }
    if (!(isnan(p->wall_e) || (p->wall_e >= 0.0 && p->wall_e <= 1.0)))
        BAD("wall-e = %g is out of range: need 0 <= wall-e <= 1", p->wall_e);
    if (!(isnan(p->wall_beta) || (p->wall_beta >= -1.0 && p->wall_beta <= 1.0)))
        BAD("wall-beta = %g is out of range: need -1 <= wall-beta <= 1",
            p->wall_beta);
    if (!(isnan(p->wall_mu) || p->wall_mu >= 0.0))
        BAD("wall-mu = %g is out of range: need wall-mu >= 0", p->wall_mu);
    if (!(p->wall_T > 0.0 && p->wall_T < 1e12))
        BAD("wall-T = %g is out of range: need 0 < wall-T < 1e12", p->wall_T);
    if (!(p->wall_T_top == 0.0 || (p->wall_T_top > 0.0 && p->wall_T_top < 1e12)))
        BAD("wall-T-top = %g is out of range: need 0 (wall-T) or 0 < "
            "wall-T-top < 1e12", p->wall_T_top);
    if (!(fabs(p->wall_speed) < 1e12))
        BAD("wall-speed = %g is out of range: need |wall-speed| < 1e12",
            p->wall_speed);
    if (p->shear > 0.0)
        BAD("walls with Lees-Edwards shear (shear = %g): give --shear 0; the "
            "walls' motion (--wall-speed) shears a walled gas", p->shear);
    if (p->gravity > 0.0 && p->gravity_axis != 1 &&
        p->walls == RG_WALLS_FLAT && smooth_walls(p))
        BAD("gravity along %c needs walls with friction: smooth flat walls "
            "(wall-beta -1 or wall-mu 0) let the gas fall for ever",
            "xyz"[p->gravity_axis]);
    if (p->walls == RG_WALLS_BUMPY) return bumps_check(p, err, errlen);
    return RG_OK;
#undef BAD
}

rg_status rgs_params_check(const rg_params *p, char *err, size_t errlen)
{
#define BAD(...)                                                            \
    do {                                                                    \
        snprintf(err, errlen, __VA_ARGS__);                                 \
        return RG_ERR_PARAM;                                                \
    } while (0)
    if (p->N < 2 || p->N > 100000000)
        BAD("N = %d is out of range: need 2 <= N <= 100000000", p->N);
    if (!(p->phi > 0.0 && p->phi < 0.74))
        BAD("phi = %g is out of range: need 0 < phi < 0.74", p->phi);
    if (!(p->e >= 0.0 && p->e <= 1.0))
        BAD("e = %g is out of range: need 0 <= e <= 1", p->e);
    if (!(p->beta >= -1.0 && p->beta <= 1.0))
        BAD("beta = %g is out of range: need -1 <= beta <= 1", p->beta);
    if (!(p->kappa > 0.0 && p->kappa <= 2.0 / 3.0 + 1e-12))
        BAD("kappa = %g is out of range: need 0 < kappa <= 2/3", p->kappa);
    if (!(p->shear >= 0.0 && p->shear < 1e6))
        BAD("shear = %g is out of range: need 0 <= shear < 1e6", p->shear);
    if (!(p->T0 > 0.0 && p->T0 < 1e12))
        BAD("T0 = %g is out of range: need 0 < T0 < 1e12", p->T0);
    if (!(p->cell == 0.0 || (p->cell >= 1.0 && p->cell < 1e6)))
        BAD("cell = %g is out of range: need 0 (automatic) or >= 1", p->cell);
    if (!(p->tc >= 0.0 && p->tc < 1e6))
        BAD("tc = %g is out of range: need 0 (off) <= tc < 1e6", p->tc);
    if (!(p->mu >= 0.0))
        BAD("mu = %g is out of range: need mu >= 0 (inf: constant beta)",
            p->mu);
    if (p->nlist < -1 || p->nlist > 1)
        BAD("nlist = %d is out of range: need -1 (off), 0 (automatic) or 1 "
            "(on)", p->nlist);
    if (rgl_params_check(p, err, errlen) != RG_OK) return RG_ERR_PARAM;
    if (walls_check(p, err, errlen) != RG_OK) return RG_ERR_PARAM;
    if (p->mix) return mixture_check(p, err, errlen);
    return box_check(p, 1.0, err, errlen);
#undef BAD
}

/* Cell width at number density n for N particles: at least d; in dilute
 * gases wider, so that a flight crosses fewer walls (the factors come from
 * the benchmark: 0.6 is 2.2 d at phi = 0.01, 0.9 is 3.4 d; docs/bench.md).
 * Dense gases (phi above 0.113) keep 1 d: wider cells there only add pair
 * tests. */
double rgsi_auto_cell_width(double n, int N)
{
    double w = 0.6 / cbrt(n);
    if (w <= 1.0) return 1.0; /* dense: wider cells only add pair tests */
    return N >= RG_WIDE_N ? 0.9 / cbrt(n) : w;
}
