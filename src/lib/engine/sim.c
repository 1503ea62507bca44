/*
 * sim.c - the event-driven engine (see sim.h for the model and invariants).
 *
 * Cells that move with the flow. The box is cut into nc^3 cubic cells of
 * width w >= d. Under shear every row of cells (fixed y index cy) slides
 * along x with the mean flow at its centre, u_cy = shear w (cy + 1/2 - nc/2)
 * (internal y runs over [0, L)), so streaming alone never makes a particle
 * cross a cell wall. Each particle is stored in the frame of its row: x is
 * xi = x_lab - off_cy(t) (mod L) and the x velocity is v_x - u_cy, so that
 * within a row everything is as in a box at rest. Adjacent rows slide past
 * each other by s(t) = shear w t (mod L) - the same for every pair of rows,
 * the Lees-Edwards boundary included (its image moves with + shear L, which
 * is exactly u_0 + shear L - u_top = shear w). Crossing a row boundary, in y,
 * the particle changes frame: xi -= s, v_x -= shear w going up (the reverse
 * going down), y wraps by L through the sheared boundary. No libm call, no
 * special boundary row.
 *
 * Cell windows: with s in [k w, (k+1) w), the row above a cell cx is seen as
 * the four cells cu = cx-2-k .. cx+1-k of its frame, shifted by s (plus L per
 * wrap); the row below as cu = cx-1+k .. cx+2+k shifted by -s. The relative
 * velocity across a row boundary is +-shear w. Each time s passes a multiple
 * of w (every 1/shear) a window event advances k and every particle scans
 * the one new cell of its upper window (windows are symmetric, so the lower
 * ones need no scan). Without shear the rows stand still and the neighbour
 * rows are the usual three cells.
 *
 * Events: each particle i has one scheduled event in the queue under id i,
 * the earlier of two remembered candidates: its first collision found so far
 * (partner ev[i].partner, valid while that partner's collision counter
 * still equals ev[i].pcount) and its next cell crossing. Under shear, queue
 * id N is the window event. A full prediction scans all neighbour cells;
 * after a crossing whose remembered collision is still valid, only the cells
 * that have just come into range are scanned: every other neighbour was
 * scanned before and was no earlier than the remembered partner, or has
 * since changed course and then scanned i itself.
 */
#include "sim.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "equeue.h"
#include "init.h"
#include "law.h"
#include "predict.h"
#include "rng.h"

/* From this N on (about 13 MB of state) the state lies beyond the caches:
 * the cell engine fetches ahead the records of coming events (step), and
 * the particles are sorted at the start and re-sorted along a Morton curve
 * (sort_particles). Below it every order costs the same, and runs keep the
 * bits of earlier versions. */
#define RG_LARGE_N 65536

/* From this N on (a cell index of 4.8 MB in a dilute gas) the automatic
 * cells of a dilute gas are half as wide again (auto_cell_width): fewer
 * crossings, each with more candidates, which the batched scans fetch
 * together, pay once the cell heads no longer stay in the caches. Measured
 * here, ns a collision of (a) and (b): at N 2e5 +6 to +21 % and -6 %, at
 * 3e5 -3 % and -8 %, at 1e6 -12 % and -19 % (docs/bench.md, Speed VII). */
#define RG_WIDE_N 262144

/* Hot per-particle data, one 64-byte record. */
typedef struct {
    rg_vec3 r;   /* position at time t in the frame of its row, [0, L) */
    double t;    /* the particle's own time (since the last re-base) */
    rg_vec3 v;   /* velocity in the frame of its row (v_x - u_row) */
    uint32_t cell;  /* cell coordinates packed as x | y << 10 | z << 20 */
    uint32_t count; /* collisions this particle has had (mod 2^32) */
} particle;
_Static_assert(sizeof(particle) == 64, "a particle fills one cache line");

/* Each particle's event data, one 32-byte record (two to a cache line), so
 * that an event reads and writes one line here rather than one in each of
 * five arrays; it matters once the state leaves the caches (large N). */
typedef struct {
    double coll_t;   /* time of the earliest collision found, or inf */
    double cross_t;  /* time of the next cell crossing */
    int partner;     /* the collision's partner, -1 when none */
    uint32_t pcount; /* the partner's count when it was found */
    signed char cross_dir; /* the crossing's wall: 2 * dim + (1 if moving up) */
} evrec;
_Static_assert(sizeof(evrec) == 32, "two event records a cache line");

struct rg_sim {
    rg_params p;      /* parameters as given */
    rg_material mat;  /* collision parameters, d = 1 */
    rg_law law[2];    /* [0] the contact law p asks for (law.h), [1] the TC
                         model's elastic smooth law; one species */
    int N;            /* number of particles */
    double L;         /* box side */
    int nc;           /* cells per side (>= 3) */
    int ncell;        /* nc^3 */
    double w;         /* cell width L / nc */
    double inv_w;     /* 1 / w */
    double shear;     /* gamma_dot */
    double vrow;      /* shear w: velocity of one row relative to the next */
    double *u_row;    /* [nc] lab mean flow velocity of each row */
    int off_all[27];  /* neighbour cell offsets of an interior cell, no shear */
    int off_slab[6][9]; /* the slab that enters on a crossing, by wall */
    /* for the scans under shear or at the box's faces, at the current
     * window position (xtab_build): for
     * each x cell cx and spec (0: all, 1 + wall: a slab), the offsets from
     * a cell (cx, cy, cz) of the cells the walk lists for it, in the walk's
     * order, as they are when cy and cz are off the box's faces (a cell at
     * the faces adds the wraps of its rows and planes: scan_xtab), and
     * their images (dy + 1) | (wx + 2) << 2 | (dz + 1) << 5; spec t at
     * [xt_row[cx] * XT_ROW + xt_base[t]]. Most x cells share their rows
     * (the same offsets where the windows do not wrap, or wrap alike), so
     * the distinct rows come first: 5 to 11 of them at N 8000 (at most
     * 5.8 kB, against 17 kB for all 33), which stay in the L1 cache. */
    int xt_base[7], xt_n[7];
    int *xt_off;             /* [nc * XT_ROW] */
    unsigned char *xt_code;  /* [nc * XT_ROW] */
    int *xt_row;             /* [nc]: x cell -> its distinct row */
    int *wrap_idx;    /* [3 nc + 4] unwrapped cell index cu + nc + 2 -> cell */
    signed char *wrap_img; /* [3 nc + 4] the image (multiple of L) it means */

    particle *pt;     /* [N] hot state */
    rg_vec3 *spin;    /* [N] angular velocities */
    double *last_coll; /* [N] time of each particle's last collision */
    int *orig;        /* [N] the public id of each internal slot */
    unsigned char *seen; /* [N / 8 + 1] scratch bits of the re-sorting */
    uint64_t next_sort; /* collisions at which particles are re-sorted */
    uint64_t sort_every; /* collisions between re-sorts (sort_interval) */
    evrec *ev;        /* [N] remembered collision and crossing */
    int *head;        /* [ncell] first particle of each cell, -1 if none */
    int *next;        /* [N] singly linked cell lists, -1 terminated */
    int *prev;        /* [N + 1] scratch: the re-sorting's permutation, the
                         predecessors read from a raw state */
    rg_equeue *q;     /* N + 1 event ids (N: the window event) */

    double t;         /* current time since the last re-base */
    double t_base;    /* time of the last re-base since the start */
    int kwin;         /* S(t) = kwin w + vrow (t - t_ref), 0 <= kwin < 2 nc */
    double t_ref;     /* time at which S was kwin w exactly */
    double dt_shift;  /* 1 / shear: time between window events */

    uint64_t ncoll;   /* binary collisions processed */
    uint64_t nslide;  /* of which slid (Walton's rule, finite mu) */
    int friction;     /* 1: Walton's rule (finite mu), 0: constant beta */
    uint64_t nevent;  /* events processed, stale ones included */
    int simd;         /* pair-test kernel: 0 one by one, 1 SSE2 pairs */
    char error[320];  /* what the last RG_ERR_STATE was about */

    /* mixtures (mixed 1); with one species none of this is allocated and
     * the monodisperse copies of the prediction run, bit for bit as ever */
    int mixed;        /* 1: species of their own sizes, masses and laws */
    rg_mixture mix;   /* the table (species_of -> species_pub) */
    rg_body body[RG_SPECIES_MAX]; /* each species as the collision sees it */
    rg_contact tc_law; /* the TC model's elastic, frictionless law */
    int *species_pub; /* [N] species of each public id */
    unsigned char *spc; /* [N] species of each internal slot */
    double *rad;      /* [N] radius of each internal slot: contact at
                         rad_i + rad_j */
    double dmax;      /* the largest diameter present (cells >= dmax) */
    /* polydisperse (poly 1, rgs_mixture_is_poly): each particle's own
     * diameter and mass by public id, and its body by slot (the species'
     * body[] is then not used by the collision rule) */
    int poly;
    double *diam_pub, *mass_pub; /* [N] by public id */
    rg_body *pbody;   /* [N] by internal slot */

    /* neighbour lists (nl 1; sim.h rgs_nlist): cells hold the shell
     * centres, positions stay within nl_skin of them (they may lie up to
     * that far outside [0, L)); list entries are j | image << NL_SHIFT */
    int nl;           /* 1: pair candidates from the lists */
    int nl_cap;       /* entries per list (grows when one overflows) */
    double nl_skin;   /* the shell's width beyond the radius */
    double nl_exit2;  /* squared distance from the centre that ends it */
    rg_vec3 *nl_ctr;  /* [N] shell centres, in [0, L) */
    int *nl_n;        /* [N] list lengths */
    uint32_t *nl_list; /* [N * nl_cap] the lists */
    uint32_t *nl_tmp; /* [nl_tmpcap] scratch: a list being built */
    int nl_tmpcap;
    _Alignas(16) double nl_img[27][4]; /* shift of each image: x, y, z, 0 */
};

/* ------------------------------------------------------------------ */
/* parameters                                                          */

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
static void species_by_id(const rg_mixture *m, int N, const int *counts,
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
static int mixture_is_mono(const rg_mixture *m)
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
    species_by_id(m, p->N, counts, sp);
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
static void mono_params(const rg_params *in, rg_params *out)
{
    *out = *in;
    if (in->mix && mixture_is_mono(in->mix)) {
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
static double poly_volume(const rg_params *p, double *dmax)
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

double rgs_box_side_params(const rg_params *p)
{
    if (!p->mix) return rgs_box_side(p->N, p->phi);
    int counts[RG_SPECIES_MAX];
    char err[160];
    if (rgs_mixture_counts(p->mix, p->N, counts, err, sizeof err) != 0)
        return NAN;
    if (rgs_mixture_is_poly(p->mix)) {
        double dmax;
        return cbrt(poly_volume(p, &dmax) / p->phi);
    }
    double vol = 0.0;
    for (int a = 0; a < p->mix->n; a++) {
        double d = p->mix->sp[a].diameter;
        vol += counts[a] * (M_PI / 6.0) * d * d * d;
    }
    return cbrt(vol / p->phi);
}

/* the largest diameter among the species present */
static double mixture_dmax(const rg_mixture *m, const int *counts)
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
    double L = rgs_box_side_params(p), dmax = mixture_dmax(m, counts);
    if (rgs_mixture_is_poly(m)) poly_volume(p, &dmax);
    if (!(L <= 1e6)) {
        snprintf(err, errlen, "box side L = %.3g d is above 1e6 d: phi = %g "
                              "is too small for N = %d", L, p->phi, p->N);
        return RG_ERR_PARAM;
    }
    if (L < 3.0 * dmax) {
        snprintf(err, errlen,
                 "box side L = %.3g d is below 3 of the largest diameter "
                 "(%g d): use more particles (N = %d) or a lower phi (%g)",
                 L, dmax, p->N, p->phi);
        return RG_ERR_PARAM;
    }
    return RG_OK;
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
    if (p->mix) return mixture_check(p, err, errlen);
    double L = rgs_box_side(p->N, p->phi);
    if (!(L <= 1e6))
        BAD("box side L = %.3g d is above 1e6 d: phi = %g is too small for "
            "N = %d", L, p->phi, p->N);
    if (L < 3.0)
        BAD("box side L = %.3g d is below 3 d: use more particles (N = %d) or "
            "a lower phi (%g)", L, p->N, p->phi);
    return RG_OK;
#undef BAD
}

/* Cell width at number density n for N particles: at least d; in dilute
 * gases wider, so that a flight crosses fewer walls (the factors come from
 * the benchmark: 0.6 is 2.2 d at phi = 0.01, 0.9 is 3.4 d; docs/bench.md).
 * Dense gases (phi above 0.113) keep 1 d: at phi 0.3 and N 1e6 cells of
 * 1.09 d cost 12-20 % more. */
static double auto_cell_width(double n, int N)
{
    double w = 0.6 / cbrt(n);
    if (w <= 1.0) return 1.0; /* dense: wider cells only add pair tests */
    return N >= RG_WIDE_N ? 0.9 / cbrt(n) : w;
}

/* ------------------------------------------------------------------ */
/* cell lists                                                          */

#define CELL_MAX 1023 /* cells per side: coordinates packed in 10 bits */

static inline int cell_of(int x, int y, int z, int nc)
{
    return (z * nc + y) * nc + x;
}

static inline uint32_t cell_pack(int x, int y, int z)
{
    return (uint32_t)x | (uint32_t)y << 10 | (uint32_t)z << 20;
}

/* the particle's cell coordinates */
static inline void cell_coords(const particle *a, int idx[3])
{
    idx[0] = (int)(a->cell & 1023u);
    idx[1] = (int)(a->cell >> 10 & 1023u);
    idx[2] = (int)(a->cell >> 20);
}

static inline int cell_index(const rg_sim *s, const particle *a)
{
    int idx[3];
    cell_coords(a, idx);
    return cell_of(idx[0], idx[1], idx[2], s->nc);
}

static void cell_insert(rg_sim *s, int i, int x, int y, int z)
{
    int c = cell_of(x, y, z, s->nc);
    s->pt[i].cell = cell_pack(x, y, z);
    s->next[i] = s->head[c];
    s->head[c] = i;
}

/* The lists are singly linked: a cell holds a particle or two (0.2 at phi
 * 0.01, 1.5 with the lists at 0.45), so finding the link to i from the
 * head costs less than the back links did, which were a cache line more
 * per crossing to read and one of a neighbour to write (docs/bench.md).
 * Always inlined: a second caller (nl_rebuild) made gcc call it out of
 * line in the crossings too (+1.6 % instructions on case b). */
static inline __attribute__((always_inline)) void cell_remove(rg_sim *s,
                                                              int i)
{
    int *link = &s->head[cell_index(s, &s->pt[i])];
    while (*link != i) link = &s->next[*link];
    *link = s->next[i];
}

static inline int coord_cell(const rg_sim *s, double x)
{
    int c = (int)(x * s->inv_w);
    if (c < 0) c = 0;
    if (c >= s->nc) c = s->nc - 1;
    return c;
}


/* internal slot i holds particle id (mixtures): its species, radius and,
 * polydisperse, its own body */
static void set_slot(rg_sim *s, int i, int id)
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

/* ------------------------------------------------------------------ */
/* time and the sliding rows                                           */

/* S(t) = shear w t mod 2L; s = S mod L is the slide between adjacent rows */
static inline double slide2(const rg_sim *s, double t)
{
    return s->kwin * s->w + s->vrow * (t - s->t_ref);
}

static inline int kslide(const rg_sim *s)
{
    return s->kwin < s->nc ? s->kwin : s->kwin - s->nc;
}

static inline double slide(const rg_sim *s, double t)
{
    return kslide(s) * s->w + s->vrow * (t - s->t_ref);
}

/* Offset of row cy's frame: off_cy = (cy - (nc-1)/2) S mod L, so that
 * adjacent rows differ by s and row cy moves with u_cy. */
static double row_offset(const rg_sim *s, int cy, double t)
{
    double o = fmod((cy - 0.5 * (s->nc - 1)) * slide2(s, t), s->L);
    return o < 0.0 ? o + s->L : o;
}

static inline rg_vec3 pos_at(const particle *a, double t)
{
    return rgv_axpy(a->r, t - a->t, a->v);
}

static inline void bring_up(particle *a, double t)
{
    a->r = pos_at(a, t);
    a->t = t;
}

static inline int wrap_cell(const rg_sim *s, int cu, int *wraps)
{
    /* cu lies in [-nc - 2, 2 nc + 1]: a table look-up, no division */
    int k = cu + s->nc + 2;
    *wraps = s->wrap_img[k];
    return s->wrap_idx[k];
}

/* ------------------------------------------------------------------ */
/* neighbour cells                                                     */

typedef struct {
    int cell;    /* linear cell index */
    rg_vec3 sr;  /* add to the cell's positions to get the image near i */
    double svx;  /* add to their x velocities (frames of other rows) */
} nb_cell;

#define NB_MAX 33
/* the cells of the seven specs in the x-cell tables (xtab_build), each
 * slab padded to 12 (its largest, a y slab) so that its scan has a fixed
 * count: 33 + 6 x 12 */
#define XT_SLAB 12
#define XT_ROW (NB_MAX + 6 * XT_SLAB)
#define XT_OWN (1 | 2 << 2 | 1 << 5) /* the code of dx = dy = dz = 0 */

/* Which neighbour cells to list: offsets lo[k]..hi[k] of z, y and of x in
 * the own row; an x slab (lo[0] == hi[0] = +-1) takes from the windows of
 * the rows above and below only their end cell on that side; xwin_only
 * lists only cell cu of the windows in the rows with offset y (the new cells
 * of a y crossing or a window event). */
typedef struct {
    int lo[3], hi[3];
    int xcell;     /* >= -nc-2: list just this unwrapped x cell in those rows */
} nb_spec;

static const nb_spec NB_ALL = {{-1, -1, -1}, {1, 1, 1}, -1000000};

/* The slab that enters on a crossing of wall 2 k + up: the full block with
 * offset k fixed at -1 or +1. */
static const nb_spec NB_SLAB[6] = {
    {{-1, -1, -1}, {-1, 1, 1}, -1000000}, {{1, -1, -1}, {1, 1, 1}, -1000000},
    {{-1, -1, -1}, {1, -1, 1}, -1000000}, {{-1, 1, -1}, {1, 1, 1}, -1000000},
    {{-1, -1, -1}, {1, 1, -1}, -1000000}, {{-1, -1, 1}, {1, 1, 1}, -1000000},
};

/* The x cells x0..x1 (unwrapped) of the row at offset dy from cell cx that
 * spec sp lists, with that row's x shift sx and x velocity shift svx: the own
 * row and rows at rest give cx + lo..hi; a sliding row (under shear) its
 * window of four cells, or the window's end cell for an x slab, or the one
 * cell sp->xcell. sl is the current slide s(t), k = kslide(s). */
static inline void row_window(const rg_sim *s, int cx, int dy,
                              const nb_spec *sp, double sl, int k, int *x0,
                              int *x1, double *sx, double *svx)
{
    *x0 = cx + sp->lo[0];
    *x1 = cx + sp->hi[0];
    *sx = *svx = 0.0;
    if (dy == 0 || s->vrow == 0.0) return;
    int w0 = dy > 0 ? cx - 2 - k : cx - 1 + k;
    *x0 = w0;
    *x1 = w0 + 3;
    if (sp->lo[0] == sp->hi[0]) *x0 = *x1 = sp->lo[0] > 0 ? w0 + 3 : w0;
    if (sp->xcell > -1000000) *x0 = *x1 = sp->xcell;
    *sx = dy * sl;
    *svx = dy * s->vrow;
}

/* Fill out[] with the neighbour cells of (cx, cy, cz) under spec at time t;
 * returns how many. */
static int neighbour_cells(const rg_sim *s, int cx, int cy, int cz,
                           const nb_spec *sp, double t, nb_cell *out)
{
    int nc = s->nc, n = 0, k = kslide(s);
    double L = s->L, sl = s->vrow != 0.0 ? slide(s, t) : 0.0;
    for (int dz = sp->lo[2]; dz <= sp->hi[2]; dz++) {
        int wz, z = wrap_cell(s, cz + dz, &wz);
        double sz = wz * L;
        for (int dy = sp->lo[1]; dy <= sp->hi[1]; dy++) {
            int wy, y = wrap_cell(s, cy + dy, &wy), x0, x1;
            double sy = wy * L, sx, svx;
            row_window(s, cx, dy, sp, sl, k, &x0, &x1, &sx, &svx);
            const int *row = s->head + (z * nc + y) * nc;
            for (int xu = x0; xu <= x1; xu++) {
                int wx, x = wrap_cell(s, xu, &wx);
                nb_cell *o = &out[n++];
                o->cell = (int)(row - s->head) + x;
                o->sr = rgv_make(sx + wx * L, sy, sz);
                o->svx = svx;
            }
        }
    }
    return n;
}

/* The x-cell tables (xt_off, xt_code) for window position kslide(s),
 * used by every scan under shear or at the box's faces: rebuilt at each
 * window event. */
static void xtab_build(rg_sim *s)
{
    int nc = s->nc, k = kslide(s);
    for (int t = 0; t < 7; t++) {
        const nb_spec *sp = t == 0 ? &NB_ALL : &NB_SLAB[t - 1];
        int n = 0, base = t == 0 ? 0 : NB_MAX + (t - 1) * XT_SLAB;
        for (int cx = 0; cx < nc; cx++) {
            int *off = s->xt_off + cx * XT_ROW + base;
            unsigned char *code = s->xt_code + cx * XT_ROW + base;
            n = 0;
            for (int dz = sp->lo[2]; dz <= sp->hi[2]; dz++)
                for (int dy = sp->lo[1]; dy <= sp->hi[1]; dy++) {
                    int x0, x1;
                    double sx, svx;
                    row_window(s, cx, dy, sp, 0.0, k, &x0, &x1, &sx, &svx);
                    for (int xu = x0; xu <= x1; xu++) {
                        int wx, x = wrap_cell(s, xu, &wx);
                        off[n] = (dz * nc + dy) * nc + x - cx;
                        code[n++] = (unsigned char)((dy + 1) | (wx + 2) << 2 |
                                                    (dz + 1) << 5);
                    }
                }
            /* padding (a slab, or all 27 cells without shear): the own
             * cell (no wrap), read, then ignored */
            for (int e = n; e < (t == 0 ? NB_MAX : XT_SLAB); e++)
                off[e] = 0, code[e] = XT_OWN;
        }
        s->xt_base[t] = base;
        s->xt_n[t] = n;
    }
    /* the distinct rows to the front (row cx moves to nd <= cx, over rows
     * already looked at) */
    int nd = 0;
    for (int cx = 0; cx < nc; cx++) {
        const int *off = s->xt_off + cx * XT_ROW;
        const unsigned char *code = s->xt_code + cx * XT_ROW;
        int d = 0;
        while (d < nd &&
               (memcmp(s->xt_off + d * XT_ROW, off, XT_ROW * sizeof *off) != 0 ||
                memcmp(s->xt_code + d * XT_ROW, code, XT_ROW) != 0))
            d++;
        if (d == nd) {
            if (nd != cx) {
                memcpy(s->xt_off + nd * XT_ROW, off, XT_ROW * sizeof *off);
                memcpy(s->xt_code + nd * XT_ROW, code, XT_ROW);
            }
            nd++;
        }
        s->xt_row[cx] = d;
    }
}

/* Are cell idx's rows and planes free of wraps (y and z off the box's
 * faces)? */
static inline int cell_interior_yz(const rg_sim *s, const int idx[3])
{
    int m = s->nc - 1;
    return idx[1] > 0 && idx[2] > 0 && idx[1] < m && idx[2] < m;
}

/* ------------------------------------------------------------------ */
/* prediction                                                          */

typedef struct {
    double tau;  /* time until the event, from now */
    int partner; /* -1: none */
} best_event;

/* Test j, seen through an image shifted by (sr, svx), against i for a first
 * collision; rs = r_i - sr. Mixtures (mixed, a constant in every copy):
 * contact at radi + rad_j; one species: at d = 1, as ever. */
static inline __attribute__((always_inline)) void
test_pair(const rg_sim *s, int j, rg_vec3 rs, rg_vec3 vi, double svx,
          int mixed, double radi, best_event *best)
{
    const particle *b = &s->pt[j];
    rg_vec3 dr = rgv_sub(pos_at(b, s->t), rs);
    rg_vec3 dv = rgv_sub(b->v, vi);
    dv.x += svx;
    double d2 = 1.0;
    if (mixed) {
        double sg = radi + s->rad[j];
        d2 = sg * sg;
    }
    double tau = rgp_pair_time_nobranch(dr, dv, d2);
    if (tau < best->tau) {
        best->tau = tau;
        best->partner = j;
    }
}

/* Scan the particles of one cell, from j on, seen through an image shifted
 * by (sr, svx), for the first collision with i; rs = r_i - sr. */
static inline __attribute__((always_inline)) void
scan_list(const rg_sim *s, int i, int j, rg_vec3 rs, rg_vec3 vi, double svx,
          int mixed, double radi, best_event *best)
{
    for (; j >= 0; j = s->next[j])
        if (j != i) test_pair(s, j, rs, vi, svx, mixed, radi, best);
}

static inline __attribute__((always_inline)) void
scan_cells_as(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi,
              const nb_cell *nb, int n, int mixed, best_event *best)
{
    double radi = mixed ? s->rad[i] : 0.0;
    for (int k = 0; k < n; k++) {
        int j = s->head[nb[k].cell];
        if (j < 0) continue;
        scan_list(s, i, j, rgv_sub(ri, nb[k].sr), vi, nb[k].svx, mixed, radi,
                  best);
    }
}

static void scan_cells(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi,
                       const nb_cell *nb, int n, best_event *best)
{
    if (s->mixed)
        scan_cells_as(s, i, ri, vi, nb, n, 1, best);
    else
        scan_cells_as(s, i, ri, vi, nb, n, 0, best);
}

/* Candidate partners gathered from the cell lists, then tested in a batch:
 * two pairs at a time with SSE2 (x86-64's baseline) on the same IEEE
 * operations, in the same order, as rgp_pair_time_nobranch, so that the
 * result is the very same bits as testing them one by one. Each candidate
 * refers to the image it is seen through (img: r_i minus the image's shift,
 * and the x velocity shift of its row), or all use (ri, 0) when uniform. */
#define CAND_MAX 128

typedef struct {
    int n;                     /* candidates gathered */
    int j[CAND_MAX];           /* their particles */
    unsigned char im[CAND_MAX]; /* their images */
    _Alignas(16) double img[NB_MAX][4]; /* rs.x, rs.y, rs.z, svx */
} cand_buf;

/* the scalar test of candidate k of cb against i (velocity vi) */
static inline __attribute__((always_inline)) void
test_one(const rg_sim *s, const cand_buf *cb, int k, int uniform, rg_vec3 ri,
         rg_vec3 vi, int mixed, double radi, best_event *best)
{
    rg_vec3 rs = ri;
    double svx = 0.0;
    if (!uniform) { /* cb->im is written only for batches with images */
        const double *im = cb->img[cb->im[k]];
        rs = rgv_make(im[0], im[1], im[2]);
        svx = im[3];
    }
    test_pair(s, cb->j[k], rs, vi, svx, mixed, radi, best);
}

/* Each SIMD lane keeps its own earliest time and the first candidate that
 * had it; apply_lanes merges them into best: the earliest wins, of equal
 * times the first gathered, exactly as one-by-one testing would choose. */
static inline void apply_lanes(const cand_buf *cb, const double *tv,
                               const double *kv, int lanes, best_event *best)
{
    int l = 0;
    for (int m = 1; m < lanes; m++)
        if (tv[m] < tv[l] || (tv[m] == tv[l] && kv[m] < kv[l])) l = m;
    if (tv[l] < best->tau) {
        best->tau = tv[l];
        best->partner = cb->j[(int)kv[l]];
    }
}

#ifdef __SSE2__
/* rgp_pair_time_nobranch on two lanes, operation for operation: the time
 * to contact of separations dr and velocities dv at the squared contact
 * distance d2, +inf for none (a NaN disc counts as none). */
static inline __attribute__((always_inline)) __m128d
pair_time2(__m128d drx, __m128d dry, __m128d drz, __m128d dvx, __m128d dvy,
           __m128d dvz, __m128d d2)
{
    const __m128d zero = _mm_setzero_pd(),
                  inf = _mm_set1_pd((double)INFINITY);
    __m128d b = _mm_add_pd(
        _mm_add_pd(_mm_mul_pd(drx, dvx), _mm_mul_pd(dry, dvy)),
        _mm_mul_pd(drz, dvz));
    __m128d c = _mm_sub_pd(
        _mm_add_pd(_mm_add_pd(_mm_mul_pd(drx, drx), _mm_mul_pd(dry, dry)),
                   _mm_mul_pd(drz, drz)),
        d2);
    __m128d a = _mm_add_pd(
        _mm_add_pd(_mm_mul_pd(dvx, dvx), _mm_mul_pd(dvy, dvy)),
        _mm_mul_pd(dvz, dvz));
    __m128d disc = _mm_sub_pd(_mm_mul_pd(b, b), _mm_mul_pd(a, c));
    /* max(disc, 0) returns 0 for NaN, as disc > 0 ? disc : 0 */
    __m128d root = _mm_sqrt_pd(_mm_max_pd(disc, zero));
    __m128d tau = _mm_div_pd(c, _mm_sub_pd(root, b));
    __m128d cle = _mm_cmple_pd(c, zero);
    tau = _mm_andnot_pd(cle, tau); /* c <= 0: +0 */
    __m128d hit = _mm_and_pd(_mm_cmplt_pd(b, zero),
                             _mm_or_pd(_mm_cmpgt_pd(disc, zero), cle));
    return _mm_or_pd(_mm_and_pd(hit, tau), _mm_andnot_pd(hit, inf));
}

/* Per lane: the earlier of tau and *bt, with its candidate index (kk or
 * *bk); a tie keeps the earlier candidate. */
static inline __attribute__((always_inline)) void
lane_min(__m128d tau, __m128d kk, __m128d *bt, __m128d *bk)
{
    __m128d lt = _mm_cmplt_pd(tau, *bt);
    *bt = _mm_or_pd(_mm_and_pd(lt, tau), _mm_andnot_pd(lt, *bt));
    *bk = _mm_or_pd(_mm_and_pd(lt, kk), _mm_andnot_pd(lt, *bk));
}

/* Candidates 0 .. 2 m - 1 of cb two at a time; returns 2 m. */
static inline __attribute__((always_inline)) int
batch_sse2(const rg_sim *s, const cand_buf *cb, int uniform, rg_vec3 ri,
           rg_vec3 vi, int mixed, double radi, best_event *best)
{
    int k = 0, n = cb->n;
    const particle *pt = s->pt;
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0),
                  inf = _mm_set1_pd((double)INFINITY), two = _mm_set1_pd(2.0),
                  t = _mm_set1_pd(s->t), vix = _mm_set1_pd(vi.x),
                  viy = _mm_set1_pd(vi.y), viz = _mm_set1_pd(vi.z);
    __m128d rsx = _mm_set1_pd(ri.x), rsy = _mm_set1_pd(ri.y),
            rsz = _mm_set1_pd(ri.z), svx = zero;
    __m128d bt = inf, bk = _mm_set1_pd(-1.0), kk = _mm_set_pd(1.0, 0.0);
    const __m128d radv = _mm_set1_pd(radi);
    (void)radv;
    for (; k + 1 < n; k += 2) {
        const particle *p0 = &pt[cb->j[k]], *p1 = &pt[cb->j[k + 1]];
        __m128d a0 = _mm_load_pd(&p0->r.x), b0 = _mm_load_pd(&p1->r.x);
        __m128d a1 = _mm_load_pd(&p0->r.z), b1 = _mm_load_pd(&p1->r.z);
        __m128d a2 = _mm_load_pd(&p0->v.x), b2 = _mm_load_pd(&p1->v.x);
        __m128d rx = _mm_unpacklo_pd(a0, b0), ry = _mm_unpackhi_pd(a0, b0);
        __m128d rz = _mm_unpacklo_pd(a1, b1), tj = _mm_unpackhi_pd(a1, b1);
        __m128d vx = _mm_unpacklo_pd(a2, b2), vy = _mm_unpackhi_pd(a2, b2);
        __m128d vz = _mm_loadh_pd(_mm_load_sd(&p0->v.z), &p1->v.z);
        if (!uniform) {
            const double *i0 = cb->img[cb->im[k]], *i1 = cb->img[cb->im[k + 1]];
            __m128d c0 = _mm_load_pd(i0), d0 = _mm_load_pd(i1);
            __m128d c1 = _mm_load_pd(i0 + 2), d1 = _mm_load_pd(i1 + 2);
            rsx = _mm_unpacklo_pd(c0, d0);
            rsy = _mm_unpackhi_pd(c0, d0);
            rsz = _mm_unpacklo_pd(c1, d1);
            svx = _mm_unpackhi_pd(c1, d1);
        }
        /* pos_at: r + (t - t_j) v; dr = pos - rs; dv = v - vi (+ svx) */
        __m128d dt = _mm_sub_pd(t, tj);
        __m128d drx = _mm_sub_pd(_mm_add_pd(rx, _mm_mul_pd(dt, vx)), rsx);
        __m128d dry = _mm_sub_pd(_mm_add_pd(ry, _mm_mul_pd(dt, vy)), rsy);
        __m128d drz = _mm_sub_pd(_mm_add_pd(rz, _mm_mul_pd(dt, vz)), rsz);
        __m128d dvx = _mm_add_pd(_mm_sub_pd(vx, vix), svx);
        __m128d dvy = _mm_sub_pd(vy, viy), dvz = _mm_sub_pd(vz, viz);
        __m128d d2 = one;
        if (mixed) { /* (radi + rad_j)^2, as test_pair */
            __m128d rj = _mm_loadh_pd(_mm_load_sd(&s->rad[cb->j[k]]),
                                      &s->rad[cb->j[k + 1]]);
            __m128d sg = _mm_add_pd(radv, rj);
            d2 = _mm_mul_pd(sg, sg);
        }
        lane_min(pair_time2(drx, dry, drz, dvx, dvy, dvz, d2), kk, &bt, &bk);
        kk = _mm_add_pd(kk, two);
    }
    double tv[2], kv[2];
    _mm_storeu_pd(tv, bt);
    _mm_storeu_pd(kv, bk);
    apply_lanes(cb, tv, kv, 2, best);
    return k;
}

#endif

/* Test the candidates of cb against i and empty the batch: pairs of them
 * with SSE2 unless s->simd is 0, the rest one by one. (Four at a time with
 * AVX was no faster: gathering the candidates costs more than testing.) */
static inline __attribute__((always_inline)) void
test_batch(const rg_sim *s, cand_buf *cb, int uniform, rg_vec3 ri, rg_vec3 vi,
           int mixed, double radi, best_event *best)
{
    int k = 0, n = cb->n;
#ifdef __SSE2__
    if (s->simd >= 1 && n >= 2)
        k = batch_sse2(s, cb, uniform, ri, vi, mixed, radi, best);
#endif
    for (; k < n; k++) test_one(s, cb, k, uniform, ri, vi, mixed, radi, best);
    cb->n = 0;
}

/* the copies of test_batch the scans call (not inlined: one copy each
 * keeps the many specialised scans small); the mixtures' copies apart */
static __attribute__((noinline)) void
test_uniform(const rg_sim *s, cand_buf *cb, rg_vec3 ri, rg_vec3 vi,
             best_event *best)
{
    test_batch(s, cb, 1, ri, vi, 0, 0.0, best);
}

static __attribute__((noinline)) void
test_images(const rg_sim *s, cand_buf *cb, rg_vec3 ri, rg_vec3 vi,
            best_event *best)
{
    test_batch(s, cb, 0, ri, vi, 0, 0.0, best);
}

static __attribute__((noinline)) void
test_uniform_mix(const rg_sim *s, cand_buf *cb, rg_vec3 ri, rg_vec3 vi,
                 double radi, best_event *best)
{
    test_batch(s, cb, 1, ri, vi, 1, radi, best);
}

static __attribute__((noinline)) void
test_images_mix(const rg_sim *s, cand_buf *cb, rg_vec3 ri, rg_vec3 vi,
                double radi, best_event *best)
{
    test_batch(s, cb, 0, ri, vi, 1, radi, best);
}

static inline __attribute__((always_inline)) void
test_any(const rg_sim *s, cand_buf *cb, int uniform, rg_vec3 ri, rg_vec3 vi,
         int mixed, double radi, best_event *best)
{
    /* a dilute gas mostly has none or one: no call */
    if (cb->n <= 1) {
        if (cb->n == 1) test_one(s, cb, 0, uniform, ri, vi, mixed, radi, best);
        cb->n = 0;
    } else if (mixed) {
        if (uniform)
            test_uniform_mix(s, cb, ri, vi, radi, best);
        else
            test_images_mix(s, cb, ri, vi, radi, best);
    } else if (uniform)
        test_uniform(s, cb, ri, vi, best);
    else
        test_images(s, cb, ri, vi, best);
}

/* Add the particles of the list starting at j (other than i) through image
 * im to the n candidates of cb; a full batch is tested first. Returns the
 * new count (kept in a register: cb->n would be reloaded after each store
 * to cb->j, which may alias it). */
static inline __attribute__((always_inline)) int
gather_list(const rg_sim *s, cand_buf *cb, int n, int i, int j, int im,
            int uniform, rg_vec3 ri, rg_vec3 vi, int mixed, double radi,
            best_event *best)
{
    const int *next = s->next;
    for (; j >= 0; j = next[j]) {
        if (n == CAND_MAX) {
            cb->n = n;
            test_any(s, cb, uniform, ri, vi, mixed, radi, best);
            n = 0;
        }
        cb->j[n] = j;
        if (!uniform) cb->im[n] = (unsigned char)im;
        n += j != i;
    }
    return n;
}

/* The particles of the cell list from j, seen through the image (rsx, ry,
 * rz) = r_i minus its shift, with x velocity shift svx: tested now
 * (batched 0), or added to cb as image *nimg (batched 1). Returns the new
 * candidate count. */
static inline __attribute__((always_inline)) int
scan_image(const rg_sim *s, cand_buf *cb, int ncand, int *nimg, int i, int j,
           double rsx, double ry, double rz, double svx, rg_vec3 ri,
           rg_vec3 vi, int batched, int mixed, double radi, best_event *best)
{
    if (!batched) {
        scan_list(s, i, j, rgv_make(rsx, ry, rz), vi, svx, mixed, radi, best);
        return ncand;
    }
    double *im = cb->img[*nimg];
    im[0] = rsx;
    im[1] = ry;
    im[2] = rz;
    im[3] = svx;
    return gather_list(s, cb, ncand, i, j, (*nimg)++, 0, ri, vi, mixed, radi,
                       best);
}

/* Is cell idx interior: all its neighbours without a wrap? */
static inline int cell_interior(const rg_sim *s, const int idx[3])
{
    int m = s->nc - 1;
    return idx[0] > 0 && idx[1] > 0 && idx[2] > 0 && idx[0] < m &&
           idx[1] < m && idx[2] < m;
}

/* i's next crossing (time from now, wall), worked out by a slab scan after
 * a crossing between the loads of its cells' heads and candidates and the
 * tests (crossing() needs none of them): its three divisions then overlap
 * the scan's loads and tests (a and b +4 to +5 % at N 8000, a -2.5 % at N
 * 1e6; in the full scans after a collision it gained nothing and cost the
 * mixture 1 %: docs/bench.md, Speed VII). NULL: no crossing wanted. */
typedef struct {
    double tau;
    int dir;
} xing;

static double crossing(const rg_sim *s, const particle *a, int *dir);

/* Scan the n neighbour cells at offsets off[] of interior cell idx, without
 * shear, in two passes: the non-empty cells first, without a branch on
 * emptiness (at phi 0.01, where 4 cells in 5 are empty, that branch was
 * mispredicted about once a scan), prefetching their first particles, then
 * the scan; the fetches overlap when the state does not fit in the caches
 * (N 1e6, phi 0.45: 7,900 -> 5,600 ns a collision in simultaneous runs;
 * N 8000: +1 %). */
static inline __attribute__((always_inline)) void
scan_table(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi, const int idx[3],
           const int *off, int n, int batched, int mixed, best_event *best,
           xing *cx)
{
    double radi = mixed ? s->rad[i] : 0.0;
    const int *head = s->head + cell_of(idx[0], idx[1], idx[2], s->nc);
    int first[27], nfirst = 0;
    for (int k = 0; k < n; k++) {
        int j = head[off[k]];
        first[nfirst] = j;
        nfirst += j >= 0;
    }
    for (int h = 0; h < nfirst; h++) __builtin_prefetch(&s->pt[first[h]]);
    if (cx) cx->tau = crossing(s, &s->pt[i], &cx->dir);
    if (!batched) {
        for (int h = 0; h < nfirst; h++)
            scan_list(s, i, first[h], ri, vi, 0.0, mixed, radi, best);
        return;
    }
    cand_buf cb;
    int ncand = 0;
    for (int h = 0; h < nfirst; h++)
        ncand = gather_list(s, &cb, ncand, i, first[h], 0, 1, ri, vi, mixed,
                            radi, best);
    cb.n = ncand;
    test_any(s, &cb, 1, ri, vi, mixed, radi, best);
}

/* Scan the cells of spec tab of cell idx (under shear, or at the box's
 * faces): as scan_table, the non-empty cells first, each with its image,
 * then the scan, with the arithmetic of the walk over the rows that it
 * replaced (the same bits: the x shift of the row at dy is dy sl plus the
 * x image, the y and z shifts the images of the rows and planes). A cell
 * at the y or z faces adds to each offset the wrap of its row and plane. */
static inline __attribute__((always_inline)) void
scan_xtab(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi, const int idx[3],
             int tab, int batched, int mixed, best_event *best, xing *cx)
{
    /* a fixed count, the slabs' padding included: the count of a slab
     * depends on its wall, a coin toss */
    int nmax = tab == 0 ? NB_MAX : XT_SLAB;
    double radi = mixed ? s->rad[i] : 0.0;
    const int *head = s->head + cell_of(idx[0], idx[1], idx[2], s->nc);
    int row = s->xt_row[idx[0]] * XT_ROW + s->xt_base[tab];
    const int *off = s->xt_off + row;
    const unsigned char *codeof = s->xt_code + row;
    int first[NB_MAX], nfirst = 0, n = s->xt_n[tab];
    unsigned char code[NB_MAX];
    double L = s->L, ry[3] = {ri.y, ri.y, ri.y}, rz[3] = {ri.z, ri.z, ri.z};
    if (cell_interior_yz(s, idx)) {
        for (int e = 0; e < nmax; e++) {
            int j = head[off[e]];
            j = e < n ? j : -1;
            first[nfirst] = j;
            code[nfirst] = codeof[e];
            nfirst += j >= 0;
        }
    } else {
        /* corr[4 (dz + 1) + dy + 1]: the wraps' change of the offset */
        int nc = s->nc, corr[12];
        for (int dz = -1; dz <= 1; dz++) {
            int wz;
            wrap_cell(s, idx[2] + dz, &wz);
            rz[dz + 1] = ri.z - wz * L;
            for (int dy = -1; dy <= 1; dy++) {
                int wy;
                wrap_cell(s, idx[1] + dy, &wy);
                ry[dy + 1] = ri.y - wy * L;
                corr[4 * (dz + 1) + dy + 1] = -(wz * nc + wy) * nc * nc;
            }
        }
        for (int e = 0; e < nmax; e++) {
            int c = codeof[e];
            int j = head[off[e] + corr[4 * (c >> 5) + (c & 3)]];
            j = e < n ? j : -1;
            first[nfirst] = j;
            code[nfirst] = (unsigned char)c;
            nfirst += j >= 0;
        }
    }
    /* the prefetch pass only when batched: in a dilute gas its loop, whose
     * count is a coin toss, cost more than it saved (a +3.9 % without it at
     * N 8000, nothing at 1e6: docs/bench.md) */
    if (batched)
        for (int h = 0; h < nfirst; h++) __builtin_prefetch(&s->pt[first[h]]);
    if (cx) cx->tau = crossing(s, &s->pt[i], &cx->dir);
    double sl = slide(s, s->t);
    /* without shear every row's shifts are 0.0, as in the walk it replaced */
    int sh = s->vrow != 0.0;
    double sx[3] = {sh ? -1 * sl : 0.0, 0.0, sh ? 1 * sl : 0.0};
    double svx[3] = {sh ? -1 * s->vrow : 0.0, 0.0, sh ? 1 * s->vrow : 0.0};
    cand_buf cb;
    int ncand = 0, nimg = 0;
    /* batched (dense: most cells full), the x shifts of all fifteen images
     * (wx -2 .. 2) first; else each non-empty cell's own */
    double rsx[20];
    if (batched)
        for (int c = 0; c < 20; c++) {
            int iy = c & 3, wx = (c >> 2) - 2;
            rsx[c] = iy < 3 ? ri.x - sx[iy] - wx * L : 0.0;
        }
    for (int h = 0; h < nfirst; h++) {
        int c = code[h], iy = c & 3, wx = (c >> 2 & 7) - 2, iz = c >> 5;
        ncand = scan_image(s, &cb, ncand, &nimg, i, first[h],
                           batched ? rsx[c & 31]
                                   : ri.x - sx[iy] - wx * L,
                           ry[iy], rz[iz], svx[iy], ri, vi, batched, mixed,
                           radi, best);
    }
    if (!batched) return;
    cb.n = ncand;
    test_any(s, &cb, 0, ri, vi, mixed, radi, best);
}

/* Scan the neighbour cells of i given by sp (NB_ALL or a slab of NB_SLAB):
 * testing each particle as its list is walked (batched 0: dilute gases), or
 * gathering the candidates and testing them in batches (batched 1: dense
 * gases). Forced inline: the hot call sites pass a constant spec and a
 * constant batched, so that each copy keeps only its own loops. Without
 * shear an interior cell takes its offsets from off_all or off_slab; every
 * other cell (under shear, or at the box's faces) from the tables of its x
 * cell (scan_xtab). */
static inline __attribute__((always_inline)) void
scan_nb_as(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi, const nb_spec *sp,
           int batched, int mixed, best_event *best)
{
    int idx[3];
    cell_coords(&s->pt[i], idx);
    assert(sp->xcell <= -1000000);
    if (s->vrow == 0.0 && cell_interior(s, idx)) {
        const int *off = s->off_all;
        int n = 27;
        for (int k = 0; k < 3; k++)
            if (sp->lo[k] == sp->hi[k]) {
                off = s->off_slab[2 * k + (sp->lo[k] > 0)];
                n = 9;
            }
        scan_table(s, i, ri, vi, idx, off, n, batched, mixed, best, NULL);
        return;
    }
    int tab = 0;
    for (int k = 0; k < 3; k++)
        if (sp->lo[k] == sp->hi[k]) tab = 1 + 2 * k + (sp->lo[k] > 0);
    scan_xtab(s, i, ri, vi, idx, tab, batched, mixed, best, NULL);
}

/* Scan the neighbour cells of i given by sp, one copy of scan_cells_as for
 * each way (one copy deciding at run time cost the direct scan 8 % more
 * instructions: docs/bench.md). */
static inline __attribute__((always_inline)) void
scan_spec(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi, const nb_spec *sp,
          int mixed, best_event *best)
{
    if (s->simd)
        scan_nb_as(s, i, ri, vi, sp, 1, mixed, best);
    else
        scan_nb_as(s, i, ri, vi, sp, 0, mixed, best);
}

/* Time and wall of i's next cell crossing (walls at rest in its frame).
 * The three divisions are independent, and the choice is made without
 * branches on their results. */
static double crossing(const rg_sim *s, const particle *a, int *dir)
{
    int idx[3];
    cell_coords(a, idx);
    double v[3] = {a->v.x, a->v.y, a->v.z}, tk[3];
#define WALL_TIME(k, pos)                                                   \
    tk[k] = rgp_wall_time(                                                  \
        pos, v[k], idx[k] * s->w,                                           \
        idx[k] == s->nc - 1 ? s->L : (idx[k] + 1) * s->w)
    WALL_TIME(0, a->r.x);
    WALL_TIME(1, a->r.y);
    WALL_TIME(2, a->r.z);
#undef WALL_TIME
    int k = tk[1] < tk[0];
    int z = tk[2] < tk[k];
    k += z * (2 - k); /* no branch: the wall is a coin toss */
    *dir = 2 * k + (v[k] > 0.0);
    return tk[k];
}

static inline void schedule(rg_sim *s, int i)
{
    double tc = s->ev[i].coll_t, tx = s->ev[i].cross_t;
    rgq_set(s->q, i, tc <= tx ? tc : tx);
}

static void remember(rg_sim *s, int i, const best_event *best)
{
    if (best->partner >= 0) {
        s->ev[i].coll_t = s->t + best->tau;
        s->ev[i].partner = best->partner;
        s->ev[i].pcount = s->pt[best->partner].count;
    } else {
        s->ev[i].coll_t = INFINITY;
        s->ev[i].partner = -1;
    }
}

/* keep i's next crossing, tau from now through wall dir */
static inline void keep_crossing(rg_sim *s, int i, double tau, int dir)
{
    s->ev[i].cross_t = s->t + tau;
    s->ev[i].cross_dir = (signed char)dir;
}

static void predict_crossing(rg_sim *s, int i)
{
    int dir;
    double tau = crossing(s, &s->pt[i], &dir);
    keep_crossing(s, i, tau, dir);
}

/* Predict i's next event from scratch; i must be at the current time.
 * One copy for one species, one for mixtures (mixed a constant in each). */
static inline __attribute__((always_inline)) void
predict_as(rg_sim *s, int i, int mixed)
{
    particle *a = &s->pt[i];
    best_event best = {INFINITY, -1};
    scan_spec(s, i, a->r, a->v, &NB_ALL, mixed, &best);
    remember(s, i, &best);
    predict_crossing(s, i);
    schedule(s, i);
}

static void predict_mono(rg_sim *s, int i) { predict_as(s, i, 0); }
static __attribute__((noinline)) void predict_mix(rg_sim *s, int i)
{
    predict_as(s, i, 1);
}

static void nl_predict(rg_sim *s, int i);

static inline void predict(rg_sim *s, int i)
{
    if (s->nl)
        nl_predict(s, i);
    else if (s->mixed)
        predict_mix(s, i);
    else
        predict_mono(s, i);
}

/* The cells extra[0 .. n-1] that a y crossing under shear adds: each the
 * one x cell extra[e].xcell of the row at offset dy = extra[e].lo[1], at z
 * offsets -1 .. 1. The same arithmetic and order as scan_nb_as on each
 * spec in turn (so the same bits), with the set-up done once. */
static inline __attribute__((always_inline)) void
scan_extra(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi,
           const nb_spec *extra, int n, int batched, int mixed,
           best_event *best)
{
    double radi = mixed ? s->rad[i] : 0.0;
    int nc = s->nc, idx[3];
    cell_coords(&s->pt[i], idx);
    double L = s->L, sl = slide(s, s->t);
    for (int e = 0; e < n; e++) {
        int dy = extra[e].lo[1];
        int wy, y = wrap_cell(s, idx[1] + dy, &wy);
        int wx, x = wrap_cell(s, extra[e].xcell, &wx);
        double ry = ri.y - wy * L, svx = dy * s->vrow;
        double rsx = ri.x - dy * sl - wx * L;
        cand_buf cb;
        int ncand = 0, nimg = 0;
        for (int dz = -1; dz <= 1; dz++) {
            int wz, z = wrap_cell(s, idx[2] + dz, &wz);
            double rz = ri.z - wz * L;
            int j = s->head[(z * nc + y) * nc + x];
            if (j < 0) continue;
            ncand = scan_image(s, &cb, ncand, &nimg, i, j, rsx, ry, rz, svx,
                               ri, vi, batched, mixed, radi, best);
        }
        if (!batched) continue;
        cb.n = ncand;
        test_any(s, &cb, 0, ri, vi, mixed, radi, best);
    }
}

/* After i crossed wall dir into its new cell: keep the remembered collision
 * when still valid and scan only the cells that came into range: the slab
 * NB_SLAB[dir] and, after a y crossing under shear, the cells extra[] that
 * the new window adds in the row left behind. */
static inline __attribute__((always_inline)) void
predict_after_crossing_as(rg_sim *s, int i, int dir, const nb_spec *extra,
                          int nextra, int mixed)
{
    int p = s->ev[i].partner;
    if (p >= 0 && s->pt[p].count != s->ev[i].pcount) {
        if (mixed)
            predict_mix(s, i);
        else
            predict_mono(s, i);
        return;
    }
    particle *a = &s->pt[i];
    best_event best = {p >= 0 ? s->ev[i].coll_t - s->t : (double)INFINITY, p};
    int idx[3];
    cell_coords(a, idx);
    xing cx;
    if (s->vrow == 0.0 && cell_interior(s, idx)) {
        /* the slab's offsets from the table, indexed by dir: no jump on
         * it (six targets at random, mispredicted 5 times in 6) */
        if (s->simd)
            scan_table(s, i, a->r, a->v, idx, s->off_slab[dir], 9, 1, mixed,
                       &best, &cx);
        else
            scan_table(s, i, a->r, a->v, idx, s->off_slab[dir], 9, 0, mixed,
                       &best, &cx);
    } else {
        /* sheared, or at the box's faces: from the tables of the cell's x
         * and the window position */
        if (s->simd)
            scan_xtab(s, i, a->r, a->v, idx, 1 + dir, 1, mixed, &best, &cx);
        else
            scan_xtab(s, i, a->r, a->v, idx, 1 + dir, 0, mixed, &best, &cx);
    }
    if (nextra > 0) {
        if (s->simd)
            scan_extra(s, i, a->r, a->v, extra, nextra, 1, mixed, &best);
        else
            scan_extra(s, i, a->r, a->v, extra, nextra, 0, mixed, &best);
    }
    remember(s, i, &best);
    keep_crossing(s, i, cx.tau, cx.dir); /* worked out by the scan */
    schedule(s, i);
}

static void predict_after_crossing_mono(rg_sim *s, int i, int dir,
                                        const nb_spec *extra, int nextra)
{
    predict_after_crossing_as(s, i, dir, extra, nextra, 0);
}

static __attribute__((noinline)) void
predict_after_crossing_mix(rg_sim *s, int i, int dir, const nb_spec *extra,
                           int nextra)
{
    predict_after_crossing_as(s, i, dir, extra, nextra, 1);
}

static inline void predict_after_crossing(rg_sim *s, int i, int dir,
                                          const nb_spec *extra, int nextra)
{
    if (s->mixed)
        predict_after_crossing_mix(s, i, dir, extra, nextra);
    else
        predict_after_crossing_mono(s, i, dir, extra, nextra);
}

/* ------------------------------------------------------------------ */
/* neighbour lists                                                     */

/* A list entry: the partner's slot in the low NL_SHIFT bits (N <= 1e8 <
 * 2^27), the image it is seen through above them: code (wx + 1) + 3 (wy +
 * 1) + 9 (wz + 1) for the shift (wx, wy, wz) L added to its position; the
 * partner's entry for i has the opposite image, 26 - code. */
#define NL_SHIFT 27
#define NL_ID ((1u << NL_SHIFT) - 1u)
#define NL_IMG0 13 /* no shift */

/* Test the entries e[0 .. n-1] of a list against i (at ri with vi) for a
 * first collision: each as test_pair with rs = ri minus its image's shift
 * (and the same + 0.0 on the x velocity as the cell scans), so that the
 * SSE2 pairs below give the same bits as one by one. */
static inline __attribute__((always_inline)) void
nl_test_one(const rg_sim *s, uint32_t e, rg_vec3 ri, rg_vec3 vi, int mixed,
            double radi, best_event *best)
{
    const double *im = s->nl_img[e >> NL_SHIFT];
    rg_vec3 rs = rgv_make(ri.x - im[0], ri.y - im[1], ri.z - im[2]);
    test_pair(s, (int)(e & NL_ID), rs, vi, 0.0, mixed, radi, best);
}

#ifdef __SSE2__
/* All n >= 1 entries two at a time (batch_sse2's arithmetic, with the
 * image shifts from nl_img); an odd last entry fills both lanes (the two
 * lanes then give the same time, and the first lane wins the tie, as one
 * by one). Returns n. */
static inline __attribute__((always_inline)) int
nl_batch_sse2(const rg_sim *s, const uint32_t *e, int n, rg_vec3 ri,
              rg_vec3 vi, int mixed, double radi, best_event *best)
{
    int k = 0;
    const particle *pt = s->pt;
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0),
                  inf = _mm_set1_pd((double)INFINITY), two = _mm_set1_pd(2.0),
                  t = _mm_set1_pd(s->t), vix = _mm_set1_pd(vi.x),
                  viy = _mm_set1_pd(vi.y), viz = _mm_set1_pd(vi.z),
                  rix = _mm_set1_pd(ri.x), riy = _mm_set1_pd(ri.y),
                  riz = _mm_set1_pd(ri.z);
    __m128d bt = inf, bk = _mm_set1_pd(-1.0), kk = _mm_set_pd(1.0, 0.0);
    const __m128d radv = _mm_set1_pd(radi);
    (void)radv;
    for (; k < n; k += 2) {
        uint32_t e0 = e[k], e1 = k + 1 < n ? e[k + 1] : e0;
        const particle *p0 = &pt[e0 & NL_ID], *p1 = &pt[e1 & NL_ID];
        const double *i0 = s->nl_img[e0 >> NL_SHIFT],
                     *i1 = s->nl_img[e1 >> NL_SHIFT];
        __m128d a0 = _mm_load_pd(&p0->r.x), b0 = _mm_load_pd(&p1->r.x);
        __m128d a1 = _mm_load_pd(&p0->r.z), b1 = _mm_load_pd(&p1->r.z);
        __m128d a2 = _mm_load_pd(&p0->v.x), b2 = _mm_load_pd(&p1->v.x);
        __m128d rx = _mm_unpacklo_pd(a0, b0), ry = _mm_unpackhi_pd(a0, b0);
        __m128d rz = _mm_unpacklo_pd(a1, b1), tj = _mm_unpackhi_pd(a1, b1);
        __m128d vx = _mm_unpacklo_pd(a2, b2), vy = _mm_unpackhi_pd(a2, b2);
        __m128d vz = _mm_loadh_pd(_mm_load_sd(&p0->v.z), &p1->v.z);
        __m128d c0 = _mm_load_pd(i0), d0 = _mm_load_pd(i1);
        __m128d c1 = _mm_load_sd(i0 + 2), d1 = _mm_load_sd(i1 + 2);
        __m128d rsx = _mm_sub_pd(rix, _mm_unpacklo_pd(c0, d0));
        __m128d rsy = _mm_sub_pd(riy, _mm_unpackhi_pd(c0, d0));
        __m128d rsz = _mm_sub_pd(riz, _mm_unpacklo_pd(c1, d1));
        __m128d dt = _mm_sub_pd(t, tj);
        __m128d drx = _mm_sub_pd(_mm_add_pd(rx, _mm_mul_pd(dt, vx)), rsx);
        __m128d dry = _mm_sub_pd(_mm_add_pd(ry, _mm_mul_pd(dt, vy)), rsy);
        __m128d drz = _mm_sub_pd(_mm_add_pd(rz, _mm_mul_pd(dt, vz)), rsz);
        __m128d dvx = _mm_add_pd(_mm_sub_pd(vx, vix), zero);
        __m128d dvy = _mm_sub_pd(vy, viy), dvz = _mm_sub_pd(vz, viz);
        __m128d d2 = one;
        if (mixed) {
            __m128d rj = _mm_loadh_pd(_mm_load_sd(&s->rad[e0 & NL_ID]),
                                      &s->rad[e1 & NL_ID]);
            __m128d sg = _mm_add_pd(radv, rj);
            d2 = _mm_mul_pd(sg, sg);
        }
        lane_min(pair_time2(drx, dry, drz, dvx, dvy, dvz, d2), kk, &bt, &bk);
        kk = _mm_add_pd(kk, two);
    }
    double tv[2], kv[2];
    _mm_storeu_pd(tv, bt);
    _mm_storeu_pd(kv, bk);
    int l = tv[1] < tv[0] || (tv[1] == tv[0] && kv[1] < kv[0]);
    if (tv[l] < best->tau) {
        int at = (int)kv[l];
        best->tau = tv[l];
        best->partner = (int)(e[at < n ? at : n - 1] & NL_ID);
    }
    return n;
}
#endif

/* the first collision of i with any particle of its list */
static inline __attribute__((always_inline)) void
nl_scan_as(const rg_sim *s, int i, rg_vec3 ri, rg_vec3 vi, int mixed,
           best_event *best)
{
    double radi = mixed ? s->rad[i] : 0.0;
    const uint32_t *e = s->nl_list + (size_t)i * (size_t)s->nl_cap;
    int n = s->nl_n[i], k = 0;
    /* every partner's line requested before the first test (+10 % on
     * case c in alternating runs: docs/bench.md) */
    for (int h = 0; h < n; h++) __builtin_prefetch(&s->pt[e[h] & NL_ID]);
#ifdef __SSE2__
    if (s->simd >= 1 && n >= 1)
        k = nl_batch_sse2(s, e, n, ri, vi, mixed, radi, best);
#endif
    for (; k < n; k++) nl_test_one(s, e[k], ri, vi, mixed, radi, best);
}

/* Time until i (at the current time) is nl_exit2 from its centre: the
 * larger root of |dr + v t|^2 = exit^2, without cancellation; 0 when it is
 * already out, inf when it stands still. */
static double nl_exit_time(const rg_sim *s, int i)
{
    const particle *a = &s->pt[i];
    rg_vec3 dr = rgv_sub(pos_at(a, s->t), s->nl_ctr[i]);
    double b = rgv_dot(dr, a->v), aa = rgv_norm2(a->v);
    double c = rgv_norm2(dr) - s->nl_exit2;
    if (!(aa > 0.0)) return (double)INFINITY;
    if (!(c < 0.0)) return 0.0;
    double root = sqrt(b * b - aa * c);
    return b <= 0.0 ? (root - b) / aa : -c / (b + root);
}

/* Predict i's next event from its list: its first collision, or leaving
 * its shell. */
static inline __attribute__((always_inline)) void
nl_predict_as(rg_sim *s, int i, int mixed)
{
    particle *a = &s->pt[i];
    best_event best = {INFINITY, -1};
    nl_scan_as(s, i, a->r, a->v, mixed, &best);
    remember(s, i, &best);
    s->ev[i].cross_t = s->t + nl_exit_time(s, i);
    s->ev[i].cross_dir = -1;
    schedule(s, i);
}

static void nl_predict_mono(rg_sim *s, int i) { nl_predict_as(s, i, 0); }
static __attribute__((noinline)) void nl_predict_mix(rg_sim *s, int i)
{
    nl_predict_as(s, i, 1);
}

static void nl_predict(rg_sim *s, int i)
{
    if (s->mixed)
        nl_predict_mix(s, i);
    else
        nl_predict_mono(s, i);
}

static int nl_tmp_room(rg_sim *s, int m);

/* Give every list room for cap entries (rows moved in place, the last
 * first); 0, or -1 out of memory (the lists are then unchanged). */
static int nl_grow(rg_sim *s, int cap)
{
    if (cap <= s->nl_cap) return 0;
    if (nl_tmp_room(s, cap) != 0) return -1; /* nl_permute moves a row there */
    size_t n = (size_t)s->N, old = (size_t)s->nl_cap, c = (size_t)cap;
    uint32_t *l = realloc(s->nl_list, n * c * sizeof *l);
    if (!l) return -1;
    for (size_t i = n; i-- > 0;)
        memmove(l + i * c, l + i * old, (size_t)s->nl_n[i] * sizeof *l);
    s->nl_list = l;
    s->nl_cap = cap;
    return 0;
}

/* room for m entries in the scratch list */
static int nl_tmp_room(rg_sim *s, int m)
{
    if (m <= s->nl_tmpcap) return 0;
    int cap = 2 * m;
    uint32_t *t = realloc(s->nl_tmp, (size_t)cap * sizeof *t);
    if (!t) return -1;
    s->nl_tmp = t;
    s->nl_tmpcap = cap;
    return 0;
}

/* The shells of i (centre ci) and j (seen through the image of shift im)
 * overlap: their centres are closer than rad_i + rad_j + 2 skin (r2: the
 * square of that for one species). */
static inline int nl_overlap(const rg_sim *s, rg_vec3 ci, double radi, int j,
                             const double *im, double r2)
{
    rg_vec3 cj = s->nl_ctr[j];
    rg_vec3 d = rgv_make(cj.x + im[0] - ci.x, cj.y + im[1] - ci.y,
                         cj.z + im[2] - ci.z);
    if (s->mixed) {
        double r = radi + s->rad[j] + 2.0 * s->nl_skin;
        r2 = r * r;
    }
    return rgv_norm2(d) < r2;
}

/* Gather into nl_tmp the particles (other than i, and with only_above
 * those above i) whose shells overlap i's, from the 27 cells around i's
 * centre cell; returns how many, or -1 out of memory. */
static int nl_gather(rg_sim *s, int i, int only_above)
{
    int nc = s->nc, idx[3], m = 0;
    cell_coords(&s->pt[i], idx);
    rg_vec3 ci = s->nl_ctr[i];
    double radi = s->mixed ? s->rad[i] : 0.0, r = 1.0 + 2.0 * s->nl_skin;
    int first[27], imgs[27], n = 0;
    for (int dz = -1; dz <= 1; dz++) {
        int wz, z = wrap_cell(s, idx[2] + dz, &wz);
        for (int dy = -1; dy <= 1; dy++) {
            int wy, y = wrap_cell(s, idx[1] + dy, &wy);
            for (int dx = -1; dx <= 1; dx++) {
                int wx, x = wrap_cell(s, idx[0] + dx, &wx);
                first[n] = s->head[cell_of(x, y, z, nc)];
                imgs[n++] = (wx + 1) + 3 * (wy + 1) + 9 * (wz + 1);
            }
        }
    }
    /* the cells' first particles and then their second ones fetched all
     * at once, before the walk: walking list after list waited on each
     * load in turn, a cache miss each at large N (c at N 1e6 -7 %,
     * docs/bench.md); an empty cell fetches i's own, at hand */
    for (int k = 0; k < 27; k++) {
        int j = first[k] >= 0 ? first[k] : i;
        __builtin_prefetch(&s->nl_ctr[j]);
        __builtin_prefetch(&s->next[j]);
    }
    for (int k = 0; k < 27; k++) {
        int j = first[k] >= 0 ? s->next[first[k]] : -1;
        j = j >= 0 ? j : i;
        __builtin_prefetch(&s->nl_ctr[j]);
        __builtin_prefetch(&s->next[j]);
    }
    for (int k = 0; k < 27; k++) {
        int img = imgs[k];
        const double *im = s->nl_img[img];
        for (int j = first[k]; j >= 0; j = s->next[j]) {
            if (m == s->nl_tmpcap && nl_tmp_room(s, m + 1) != 0)
                return -1;
            /* without a branch on the outcome (a coin toss) */
            s->nl_tmp[m] = (uint32_t)j | (uint32_t)img << NL_SHIFT;
            m += (j != i) & (!only_above | (j > i)) &
                 nl_overlap(s, ci, radi, j, im, r * r);
        }
    }
    return m;
}

/* Add the m entries of nl_tmp to i's list and i to each of theirs, growing
 * the lists when one would overflow; 0, or -1 out of memory. */
static int nl_link(rg_sim *s, int i, int m)
{
    int need = s->nl_n[i] + m;
    for (int k = 0; k < m; k++) {
        int j = (int)(s->nl_tmp[k] & NL_ID);
        if (s->nl_n[j] + 1 > need) need = s->nl_n[j] + 1;
    }
    if (need > s->nl_cap && nl_grow(s, need + need / 8 + 2) != 0) return -1;
    size_t cap = (size_t)s->nl_cap;
    uint32_t *li = s->nl_list + (size_t)i * cap;
    for (int k = 0; k < m; k++) {
        uint32_t e = s->nl_tmp[k];
        int j = (int)(e & NL_ID);
        uint32_t back = (uint32_t)i | (26u - (e >> NL_SHIFT)) << NL_SHIFT;
        li[s->nl_n[i]++] = e;
        s->nl_list[(size_t)j * cap + (size_t)s->nl_n[j]++] = back;
    }
    return 0;
}

/* Every list from scratch (the centres and cells set): each pair once. */
static int nl_build_all(rg_sim *s)
{
    for (int i = 0; i < s->N; i++) s->nl_n[i] = 0;
    for (int i = 0; i < s->N; i++) {
        int m = nl_gather(s, i, 1);
        if (m < 0 || nl_link(s, i, m) != 0) return -1;
    }
    return 0;
}

/* i has left its shell: a new shell at its position (brought into the
 * box), out of its old neighbours' lists, into those of the new ones. */
static void nl_rebuild(rg_sim *s, int i)
{
    particle *a = &s->pt[i];
    bring_up(a, s->t);
    size_t cap = (size_t)s->nl_cap;
    uint32_t *li = s->nl_list + (size_t)i * cap;
    /* every neighbour's list length and row requested before the first
     * search */
    for (int k = 0; k < s->nl_n[i]; k++) {
        int j = (int)(li[k] & NL_ID);
        __builtin_prefetch(&s->nl_n[j]);
        __builtin_prefetch(s->nl_list + (size_t)j * cap);
    }
    for (int k = 0; k < s->nl_n[i]; k++) {
        int j = (int)(li[k] & NL_ID);
        uint32_t *lj = s->nl_list + (size_t)j * cap;
        int nj = s->nl_n[j];
        for (int h = 0; h < nj; h++)
            if ((lj[h] & NL_ID) == (uint32_t)i) {
                lj[h] = lj[nj - 1]; /* the last takes its place */
                s->nl_n[j] = nj - 1;
                break;
            }
    }
    s->nl_n[i] = 0;
    double L = s->L;
    if (a->r.x < 0.0) a->r.x += L;
    else if (a->r.x >= L) a->r.x -= L;
    if (a->r.y < 0.0) a->r.y += L;
    else if (a->r.y >= L) a->r.y -= L;
    if (a->r.z < 0.0) a->r.z += L;
    else if (a->r.z >= L) a->r.z -= L;
    s->nl_ctr[i] = a->r;
    cell_remove(s, i);
    cell_insert(s, i, coord_cell(s, a->r.x), coord_cell(s, a->r.y),
                coord_cell(s, a->r.z));
    int m = nl_gather(s, i, 0);
    if (m < 0 || nl_link(s, i, m) != 0) {
        if (s->error[0] == '\0')
            snprintf(s->error, sizeof s->error,
                     "event %llu: out of memory for the neighbour lists",
                     (unsigned long long)s->nevent);
        return;
    }
    nl_predict(s, i);
}

/* ------------------------------------------------------------------ */
/* events                                                              */

/* What a list prediction of i reads beyond its particle record: its
 * list's length, shell centre and row (a row is nl_cap entries, up to
 * three cache lines). */
static inline __attribute__((always_inline)) void nl_prefetch(const rg_sim *s,
                                                              int i)
{
    const uint32_t *li = s->nl_list + (size_t)i * (size_t)s->nl_cap;
    __builtin_prefetch(&s->nl_n[i]);
    __builtin_prefetch(&s->nl_ctr[i]);
    __builtin_prefetch(li);
    __builtin_prefetch(li + s->nl_cap / 2);
    __builtin_prefetch(li + s->nl_cap - 1);
}

static void do_collision(rg_sim *s, int i, int j, rg_event *ev)
{
    /* with lists: what j's prediction will read, fetched ahead (i's came
     * with the hint of the last event; c at N 1e6 about -5 %) */
    if (s->nl) nl_prefetch(s, j);
    /* j's new time is set after i's prediction, which walks the bucket
     * list holding j: its queue record, the list's head and the head's
     * record fetched in stages, each when the one before is at hand (with
     * lists the record came an event ago, from step, so a stage earlier:
     * c at N 1e6 -2 %) */
    rgq_prefetch(s->q, j);
    if (s->nl) rgq_prefetch_place(s->q, j);
    particle *a = &s->pt[i], *b = &s->pt[j];
    double t = s->t, L = s->L;
    bring_up(a, t);
    bring_up(b, t);
    int ia[3], ib[3];
    cell_coords(a, ia);
    cell_coords(b, ib);
    /* the rows of a pair in contact are at most one apart */
    int drow = ib[1] - ia[1];
    if (drow > 1) drow -= s->nc;
    if (drow < -1) drow += s->nc;
    rg_vec3 rj = b->r, vj = b->v;
    double dy = rj.y - a->r.y;
    int image = 0; /* y image of j across the box boundary */
    if (dy > 0.5 * L) image = -1;
    else if (dy < -0.5 * L) image = 1;
    rj.y += image * L;
    if (s->vrow != 0.0 && drow != 0) {
        rj.x += drow * slide(s, t); /* into i's frame */
        vj.x += drow * s->vrow;
    }
    double dx = rj.x - a->r.x;
    while (dx > 0.5 * L) dx -= L, rj.x -= L;
    while (dx < -0.5 * L) dx += L, rj.x += L;
    double dz = rj.z - a->r.z;
    if (dz > 0.5 * L) rj.z -= L;
    else if (dz < -0.5 * L) rj.z += L;

    rg_vec3 rij = rgv_sub(a->r, rj);
    rg_vec3 n = rgv_scale(rij, 1.0 / sqrt(rgv_norm2(rij)));
    rg_collision out;
    /* TC model: a quick repeat collision is elastic and smooth */
    int tc = s->p.tc > 0.0 &&
             (t - s->last_coll[i] < s->p.tc || t - s->last_coll[j] < s->p.tc);
    s->last_coll[i] = s->last_coll[j] = t;
    if (s->mixed) { /* the general rule, with the pair's own law */
        int si = s->spc[i], sj = s->spc[j];
        const rg_body *bi = s->poly ? &s->pbody[i] : &s->body[si],
                      *bj = s->poly ? &s->pbody[j] : &s->body[sj];
        rgc_collide_pair(tc ? &s->tc_law : &s->mix.pair[si][sj], bi, bj, n,
                         &a->v, &vj, &s->spin[i], &s->spin[j], &out);
    } else {
        const rg_law *law = &s->law[tc];
        law->collide(law, n, &a->v, &vj, &s->spin[i], &s->spin[j], &out);
    }
    if (s->vrow != 0.0) vj.x -= drow * s->vrow;
    b->v = vj;
    if (!isfinite(a->v.x + a->v.y + a->v.z + b->v.x + b->v.y + b->v.z +
                  s->spin[i].x + s->spin[i].y + s->spin[i].z + s->spin[j].x +
                  s->spin[j].y + s->spin[j].z) &&
        s->error[0] == '\0')
        snprintf(s->error, sizeof s->error,
                 "event %llu: collision of %d and %d gave a non-finite "
                 "velocity or spin",
                 (unsigned long long)s->nevent, i, j);
    a->count++;
    b->count++;
    s->ncoll++;
    s->nslide += (uint64_t)out.slid;
    if (ev) {
        ev->kind = RG_EV_COLLISION;
        ev->j = s->orig[j];
        ev->image = image;
        ev->rij = rij;
        ev->impulse = out.impulse;
        ev->gn = out.gn;
        ev->dE = out.dE;
        ev->dE_n = out.dE_n;
        ev->dE_t = out.dE_t;
        ev->slid = out.slid;
    }
    if (s->nl) { /* and j's list's particles, while i's prediction runs */
        const uint32_t *lj = s->nl_list + (size_t)j * (size_t)s->nl_cap;
        for (int h = 0; h < s->nl_n[j]; h++)
            __builtin_prefetch(&s->pt[lj[h] & NL_ID]);
    }
    predict(s, i);
    if (s->nl)
        rgq_prefetch_link(s->q, j);
    else
        rgq_prefetch_place(s->q, j);
    predict(s, j);
}

static void do_crossing(rg_sim *s, int i)
{
    particle *a = &s->pt[i];
    int nc = s->nc, dir = s->ev[i].cross_dir, idx[3];
    cell_coords(a, idx);
    int k = dir >> 1, up = dir & 1, cx_old = idx[0];
    bring_up(a, s->t);
    cell_remove(s, i);
    idx[k] += 2 * up - 1; /* up is a coin toss: no branch on it */
    const double signs[2] = {-1.0, 1.0};
    double sign = signs[up];
    int wrapped = idx[k] == nc || idx[k] < 0;
    if (wrapped) idx[k] = up ? 0 : nc - 1;
    if (k == 0 && wrapped) a->r.x -= sign * s->L;
    if (k == 2 && wrapped) a->r.z -= sign * s->L;
    if (k == 1 && wrapped) a->r.y -= sign * s->L;
    nb_spec extra[4];
    int nextra = 0;
    if (s->vrow != 0.0 && k == 1) {
        /* into the frame of the new row: slide back by s, slow by shear w
         * going up (the reverse going down) */
        double xu = a->r.x - sign * slide(s, s->t);
        a->v.x -= sign * s->vrow;
        int mw = 0;
        while (xu >= s->L) xu -= s->L, mw++;
        while (xu < 0.0) xu += s->L, mw--;
        a->r.x = xu;
        idx[0] = coord_cell(s, xu);
        int cu = idx[0] + mw * nc; /* the new cell in the old numbering */
        /* The row left behind is now seen through a window of four cells,
         * lo .. lo+3 in the old numbering; those outside the old own row's
         * cx_old-1 .. cx_old+1 are new (one, or two after round-off). */
        int ks = kslide(s);
        int lo = up ? cu - 1 + ks : cu - 2 - ks;
        for (int xc = lo; xc <= lo + 3; xc++) {
            if (xc >= cx_old - 1 && xc <= cx_old + 1) continue;
            extra[nextra] = NB_ALL;
            extra[nextra].lo[1] = extra[nextra].hi[1] = up ? -1 : 1;
            extra[nextra].xcell = xc - mw * nc; /* relative to the new cell */
            nextra++;
        }
    }
    cell_insert(s, i, idx[0], idx[1], idx[2]);
    predict_after_crossing(s, i, dir, extra, nextra);
}

/* S has reached (kwin+1) w: advance the windows and let every particle scan
 * the cell that has just entered the window of the row above it. */
static void do_shift(rg_sim *s)
{
    int nc = s->nc;
    s->kwin++;
    if (s->kwin == 2 * nc) s->kwin = 0; /* S wraps from 2L to 0 */
    xtab_build(s);
    s->t_ref = s->t;
    rgq_set(s->q, s->N, s->t + s->dt_shift);
    /* the loops of neighbour_cells for the one new cell, cx - 2 - k of the
     * row above, at z offsets -1 .. 1 (the same arithmetic, so the same
     * bits), in cell order; in each row the non-empty cells are gathered
     * first, without a branch on emptiness */
    int k = kslide(s);
    double L = s->L, sl = slide(s, s->t), svx = 1 * s->vrow;
    for (int cz = 0; cz < nc; cz++)
        for (int cy = 0; cy < nc; cy++) {
            const int *row = s->head + (cz * nc + cy) * nc;
            int full[CELL_MAX], nfull = 0;
            for (int cx = 0; cx < nc; cx++) {
                full[nfull] = cx;
                nfull += row[cx] >= 0;
            }
            if (nfull == 0) continue;
            int wy, y = wrap_cell(s, cy + 1, &wy);
            double sy = wy * L;
            for (int h = 0; h < nfull; h++) {
                int cx = full[h], wx, x = wrap_cell(s, cx - 2 - k, &wx);
                nb_cell nb[3];
                for (int dz = -1; dz <= 1; dz++) {
                    int wz, z = wrap_cell(s, cz + dz, &wz);
                    nb[dz + 1].cell = (z * nc + y) * nc + x;
                    nb[dz + 1].sr = rgv_make(1 * sl + wx * L, sy, wz * L);
                    nb[dz + 1].svx = svx;
                }
                for (int i = row[cx]; i >= 0; i = s->next[i]) {
                    const particle *a = &s->pt[i];
                    best_event best = {s->ev[i].coll_t - s->t, -2};
                    scan_cells(s, i, pos_at(a, s->t), a->v, nb, 3, &best);
                    if (best.partner >= 0) {
                        remember(s, i, &best);
                        schedule(s, i);
                    }
                }
            }
        }
}

/* ------------------------------------------------------------------ */
/* spatial re-sorting                                                  */

/* Particles are renumbered in cell order every sort_every collisions, so
 * that the particles of neighbouring cells sit close in memory; public ids
 * are kept in orig[]. It happens at fixed collision counts, so runs stay
 * deterministic. The interval is the number of collisions per particle in
 * which a particle flies about one cell width, w / lambda (Enskog mean free
 * path lambda, docs/physics.md), and at least one: in a dense gas the particles
 * hardly move between collisions, and sorting every collision per particle
 * cost 10 % of the time at phi 0.45 (docs/bench.md). */
#ifndef RG_SORT_EVERY
#define RG_SORT_EVERY 1.0 /* multiplies the interval */
#endif

static uint64_t sort_interval(const rg_sim *s)
{
    double phi = s->p.phi, n = phi * 6.0 / M_PI;
    double chi = (1.0 - 0.5 * phi) / ((1.0 - phi) * (1.0 - phi) * (1.0 - phi));
    double lambda = 1.0 / (sqrt(2.0) * M_PI * n * chi);
    double cpp = s->w / lambda; /* collisions per particle */
    if (!(cpp > 1.0)) cpp = 1.0;
    if (cpp > 100.0) cpp = 100.0;
    return (uint64_t)(RG_SORT_EVERY * cpp * s->N / 2) + 1;
}

/* new[k] = old[perm[k]] for an array of n elements of size elem, in place,
 * following cycles; seen is scratch of n bits, tmp of elem bytes. */
static inline __attribute__((always_inline)) void
permute(void *base, size_t elem, const int *perm, int n, unsigned char *seen,
        unsigned char *tmp)
{
    unsigned char *b = base;
    memset(seen, 0, (size_t)n / 8 + 1);
    for (int k = 0; k < n; k++) {
        if (seen[k >> 3] & (1u << (k & 7))) continue;
        memcpy(tmp, b + (size_t)k * elem, elem);
        int j = k;
        for (;;) {
            seen[j >> 3] |= (unsigned char)(1u << (j & 7));
            int src = perm[j];
            if (src == k) {
                memcpy(b + (size_t)j * elem, tmp, elem);
                break;
            }
            memcpy(b + (size_t)j * elem, b + (size_t)src * elem, elem);
            j = src;
        }
    }
}

/* the neighbour lists in the new order: their rows and centres moved as
 * the particles, their entries renamed (inv: old slot -> new); rows 0:
 * the lists are empty (not yet built), and only the centres move */
static void nl_permute(rg_sim *s, const int *perm, const int *inv, int rows)
{
    int N = s->N;
    size_t cap = (size_t)s->nl_cap;
    for (int i = 0; i < N; i++) {
        uint32_t *li = s->nl_list + (size_t)i * cap;
        for (int k = 0; k < s->nl_n[i]; k++)
            li[k] = (li[k] & ~NL_ID) | (uint32_t)inv[li[k] & NL_ID];
    }
    unsigned char tmp[sizeof(rg_vec3)];
    permute(s->nl_ctr, sizeof *s->nl_ctr, perm, N, s->seen, tmp);
    permute(s->nl_n, sizeof *s->nl_n, perm, N, s->seen, tmp);
    if (!rows) return;
    /* rows: through the scratch list, which holds one row */
    if (nl_tmp_room(s, (int)cap) != 0) return; /* has room: nl_grow */
    memset(s->seen, 0, (size_t)N / 8 + 1);
    unsigned char *b = (unsigned char *)s->nl_list, *t = (unsigned char *)s->nl_tmp;
    size_t row = cap * sizeof *s->nl_list;
    for (int k = 0; k < N; k++) {
        if (s->seen[k >> 3] & (1u << (k & 7))) continue;
        memcpy(t, b + (size_t)k * row, row);
        int j = k;
        for (;;) {
            s->seen[j >> 3] |= (unsigned char)(1u << (j & 7));
            int src = perm[j];
            if (src == k) {
                memcpy(b + (size_t)j * row, t, row);
                break;
            }
            memcpy(b + (size_t)j * row, b + (size_t)src * row, row);
            j = src;
        }
    }
}

/* The particles of the cells in the block of side size at (x0, y0, z0)
 * (a power of two), in Morton order, appended to perm from k on; returns
 * the new k. Blocks beyond the nc cells a side are skipped whole. */
static int morton_walk(const rg_sim *s, int x0, int y0, int z0, int size,
                       int *perm, int k)
{
    int nc = s->nc;
    if (x0 >= nc || y0 >= nc || z0 >= nc) return k;
    if (size == 1) {
        for (int i = s->head[cell_of(x0, y0, z0, nc)]; i >= 0; i = s->next[i])
            if (k++ < s->N) perm[k - 1] = i; /* counted past N: a broken state */
        return k;
    }
    int h = size / 2;
    for (int o = 0; o < 8; o++)
        k = morton_walk(s, x0 + (o & 1) * h, y0 + (o >> 1 & 1) * h,
                        z0 + (o >> 2) * h, h, perm, k);
    return k;
}

/* Renumber the particles in the order of their cells, so that neighbours
 * lie near each other in memory; lists 0: the neighbour lists are not yet
 * built. Below RG_LARGE_N the cells go in their index order (x fastest);
 * from it on along a Morton curve, which keeps a cell's 26 neighbours
 * closer in memory than the rows and planes of the index order (c at N
 * 1e6 -6 %, a unchanged: docs/bench.md). */
static void sort_particles(rg_sim *s, int lists)
{
    int N = s->N;
    int *perm = s->prev, *inv = s->next; /* the lists are rebuilt below */
    int k = 0;
    if (N >= RG_LARGE_N) {
        int size = 1;
        while (size < s->nc) size *= 2;
        k = morton_walk(s, 0, 0, 0, size, perm, 0);
    } else {
        for (int c = 0; c < s->ncell; c++)
            for (int i = s->head[c]; i >= 0; i = s->next[i])
                if (k++ < N) perm[k - 1] = i;
    }
    if (k != N) { /* the cells do not hold every particle once: leave all */
        if (s->error[0] == '\0')
            snprintf(s->error, sizeof s->error,
                     "event %llu: the cells hold %d particles, not %d",
                     (unsigned long long)s->nevent, k, N);
        return;
    }
    for (k = 0; k < N; k++) inv[perm[k]] = k;
    for (int i = 0; i < N; i++)
        if (s->ev[i].partner >= 0) s->ev[i].partner = inv[s->ev[i].partner];
    unsigned char tmp[64];
    if (s->nl) nl_permute(s, perm, inv, lists);
    permute(s->pt, sizeof *s->pt, perm, N, s->seen, tmp);
    permute(s->spin, sizeof *s->spin, perm, N, s->seen, tmp);
    permute(s->last_coll, sizeof *s->last_coll, perm, N, s->seen, tmp);
    permute(s->orig, sizeof *s->orig, perm, N, s->seen, tmp);
    permute(s->ev, sizeof *s->ev, perm, N, s->seen, tmp);
    if (s->mixed) {
        permute(s->spc, sizeof *s->spc, perm, N, s->seen, tmp);
        permute(s->rad, sizeof *s->rad, perm, N, s->seen, tmp);
        if (s->poly)
            permute(s->pbody, sizeof *s->pbody, perm, N, s->seen, tmp);
    }
    rgq_permute(s->q, perm, N);
    /* rebuild the lists in the new order (backwards: heads come first) */
    for (int c = 0; c < s->ncell; c++) s->head[c] = -1;
    for (int i = N - 1; i >= 0; i--) {
        int idx[3];
        cell_coords(&s->pt[i], idx);
        cell_insert(s, i, idx[0], idx[1], idx[2]);
    }
}

static rg_status step(rg_sim *s, rg_event *ev);

rg_status rgs_step(rg_sim *s, rg_event *ev)
{
    if (s->error[0] != '\0') return RG_ERR_STATE;
    rg_status st = step(s, ev);
    if (st == RG_OK && s->error[0] != '\0') return RG_ERR_STATE;
    if (s->ncoll >= s->next_sort) {
        sort_particles(s, 1);
        s->next_sort = s->ncoll + s->sort_every;
    }

#ifdef RG_CHECK_EVERY
    /* debug builds: the full checker every RG_CHECK_EVERY events */
    if (st == RG_OK && s->nevent % (RG_CHECK_EVERY) == 0) {
        char msg[256];
        if (rgs_check(s, msg, sizeof msg) != 0) {
            snprintf(s->error, sizeof s->error, "event %llu: %s",
                     (unsigned long long)s->nevent, msg);
            return RG_ERR_STATE;
        }
    }
#endif
    return st;
}

static rg_status step(rg_sim *s, rg_event *ev)
{
    double t;
    int id = rgq_peek(s->q, &t);
    if (!isfinite(t)) return RG_END;
    /* with lists: the records of the probable next event, its list's
     * length and row included, fetched while this one runs (at large N
     * each is a cache miss; c -6 to -11 % ns per collision at N 8000-1e6,
     * the list -9 % more at 1e6; the cell engine's case a not better:
     * docs/bench.md) */
    if (s->nl) {
        int hint = rgq_hint_next(s->q);
        if (hint >= 0 && hint < s->N) {
            __builtin_prefetch(&s->pt[hint]);
            __builtin_prefetch(&s->ev[hint]);
            nl_prefetch(s, hint);
            /* its partner's particle and queue records (its event record
             * came as the id after the hint, an event ago) */
            int pj = s->ev[hint].partner;
            if (pj >= 0 && pj < s->N) {
                __builtin_prefetch(&s->pt[pj]);
                rgq_prefetch(s->q, pj);
            }
        }
        /* the records of the id after it, so that its partner can be
         * named at the next event (c at N 1e6 -2.5 %, N 8000 unchanged) */
        int h2 = rgq_hint_after(s->q);
        if (h2 >= 0 && h2 < s->N) {
            __builtin_prefetch(&s->pt[h2]);
            __builtin_prefetch(&s->ev[h2]);
        }
    } else if (s->N >= RG_LARGE_N) {
        /* the cell engine at large N: the records of the ids whose queue
         * records the calendar's last refill fetched ahead (2 to 4 events
         * on) and of the next event's id, so that they are at hand when
         * their events come (a at N 1e6 -4 to -8 % and -8 to -12 % more
         * with the next id; at N 8000 everything is in the caches, and the
         * next id's records cost 6 % there: docs/bench.md) */
        const int *ah = rgq_ahead(s->q);
        int hs[3] = {ah[0], ah[1], rgq_hint_next(s->q)};
        for (int k = 0; k < 3; k++) {
            int h = hs[k];
            if (h >= 0 && h < s->N) {
                __builtin_prefetch(&s->pt[h]);
                __builtin_prefetch(&s->ev[h]);
            }
        }
    }
    s->t = t;
    s->nevent++;
    if (ev) {
        ev->t = s->t_base + t;
        ev->i = id < s->N ? s->orig[id] : -1;
        ev->j = -1;
        ev->image = 0;
    }
    if (id == s->N) {
        do_shift(s);
        if (ev) ev->kind = RG_EV_SHIFT;
        return RG_OK;
    }
    int j = s->ev[id].partner;
    if (j < 0 || s->ev[id].cross_t < s->ev[id].coll_t) {
        if (s->nl)
            nl_rebuild(s, id);
        else
            do_crossing(s, id);
        if (ev) ev->kind = RG_EV_CELL;
    } else if (s->pt[j].count != s->ev[id].pcount) {
        bring_up(&s->pt[id], t);
        predict(s, id);
        if (ev) ev->kind = RG_EV_STALE;
    } else {
        do_collision(s, id, j, ev);
    }
    return RG_OK;
}

/* ------------------------------------------------------------------ */
/* creation                                                            */

/* The widest pair-test kernel this build has: 1 SSE2, 0 none */
static int simd_supported(void)
{
#ifdef __SSE2__
    return 1;
#else
    return 0;
#endif
}

int rgs_set_simd(rg_sim *s, int level)
{
    int max = simd_supported();
    s->simd = level < 0 ? 0 : level > max ? max : level;
    return s->simd;
}

int rgs_simd(const rg_sim *s) { return s->simd; }
int rgs_nlist(const rg_sim *s) { return s->nl; }
double rgs_nlist_skin(const rg_sim *s) { return s->nl ? s->nl_skin : 0.0; }

#ifndef RG_NL_SKIN
#define RG_NL_SKIN 0.3 /* the shell beyond the radius, in d (docs/bench.md) */
#endif

/* Neighbour lists or not (rg_params.nlist; never under shear): if so, the
 * cells hold shell centres and must be as wide as the largest shell pair,
 * dmax + 2 skin (wmin raised to that), at least 3 to a side. */
static void nl_choose(rg_sim *s, const rg_params *p, double *wmin)
{
    int want = p->nlist > 0 || (p->nlist == 0 && p->phi >= RG_NLIST_PHI);
    double wn = (s->mixed ? s->dmax : 1.0) + 2.0 * RG_NL_SKIN;
    s->nl = want && p->shear == 0.0 && floor(s->L / (wn * (1.0 + 1e-12))) >= 3.0;
    if (!s->nl) return;
    s->nl_skin = RG_NL_SKIN;
    double ex = RG_NL_SKIN * (1.0 - 1e-6); /* round-off margin */
    s->nl_exit2 = ex * ex;
    if (p->cell == 0.0 || *wmin < wn) *wmin = wn;
}

/* the neighbour lists' arrays and image shifts; 0, or -1 out of memory */
static int nl_alloc(rg_sim *s)
{
    size_t n = (size_t)s->N;
    double dens = s->N / (s->L * s->L * s->L), r = 1.0 + 2.0 * s->nl_skin;
    if (s->mixed) r = s->dmax + 2.0 * s->nl_skin;
    /* room for twice the mean number of shells around one: grows if not */
    double mean = dens * (4.0 * M_PI / 3.0) * r * r * r;
    s->nl_cap = (int)(1.0 * mean) + 4;
    s->nl_ctr = malloc(n * sizeof *s->nl_ctr);
    s->nl_n = calloc(n, sizeof *s->nl_n);
    s->nl_list = malloc(n * (size_t)s->nl_cap * sizeof *s->nl_list);
    if (!s->nl_ctr || !s->nl_n || !s->nl_list ||
        nl_tmp_room(s, s->nl_cap) != 0)
        return -1;
    for (int c = 0; c < 27; c++) {
        s->nl_img[c][0] = (c % 3 - 1) * s->L;
        s->nl_img[c][1] = (c / 3 % 3 - 1) * s->L;
        s->nl_img[c][2] = (c / 9 - 1) * s->L;
        s->nl_img[c][3] = 0.0;
    }
    return 0;
}

static rg_status alloc_sim(const rg_params *p, rg_sim **out, char *err,
                           size_t errlen)
{
    rg_status st = rgs_params_check(p, err, errlen);
    if (st != RG_OK) return st;
    rg_sim *s = calloc(1, sizeof *s);
    if (!s) goto nomem;
    mono_params(p, &s->p);
    p = &s->p;
    s->mat = (rg_material){p->e, p->beta, p->kappa, 1.0};
    rgl_choose(p, &s->law[0]);
    rgl_elastic(p->kappa, &s->law[1]);
    s->friction = p->mu < HUGE_VAL;
    s->N = p->N;
    s->L = rgs_box_side(p->N, p->phi);
    double wmin =
        p->cell > 0.0 ? p->cell : auto_cell_width(p->phi * 6.0 / M_PI, p->N);
    int counts[RG_SPECIES_MAX];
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
        s->dmax = mixture_dmax(umix, counts);
        s->poly = rgs_mixture_is_poly(umix);
        if (s->poly) poly_volume(p, &s->dmax); /* cells for the largest */
        s->L = rgs_box_side_params(p); /* s->mix still has species_of */
        s->mix.species_of = NULL; /* until species_pub exists */
        /* cells at least as wide as the largest pair's contact distance;
         * automatic widths from the number density as for one species */
        double n = p->N / (s->L * s->L * s->L);
        wmin = p->cell > 0.0 ? p->cell : auto_cell_width(n, p->N);
        if (wmin < s->dmax) wmin = s->dmax;
    }
    nl_choose(s, p, &wmin);
    s->nc = (int)floor(s->L / (wmin * (1.0 + 1e-12)));
    if (s->nc > CELL_MAX) s->nc = CELL_MAX;
    if (p->cell == 0.0 && s->nc < 3 && s->L >= 3.0 * (s->mixed ? s->dmax : 1.0))
        s->nc = 3; /* small box */
    if (s->nc < 3) {
        snprintf(err, errlen,
                 "box side L = %.4g d holds fewer than 3 cells of width "
                 "%.4g d: use a smaller cell width or a larger box",
                 s->L, wmin);
        free(s);
        return RG_ERR_PARAM;
    }
    int nc = s->nc;
    s->ncell = nc * nc * nc;
    s->w = s->L / nc;
    s->inv_w = 1.0 / s->w;
    s->shear = p->shear;
    s->vrow = p->shear * s->w;
    size_t n = (size_t)s->N;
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
    s->u_row = malloc((size_t)nc * sizeof *s->u_row);
    s->wrap_idx = malloc((size_t)(3 * nc + 4) * sizeof *s->wrap_idx);
    s->wrap_img = malloc((size_t)(3 * nc + 4) * sizeof *s->wrap_img);
    s->q = rgq_create(s->N + 1);
    s->xt_off = malloc((size_t)nc * XT_ROW * sizeof *s->xt_off);
    s->xt_code = malloc((size_t)nc * XT_ROW);
    s->xt_row = malloc((size_t)nc * sizeof *s->xt_row);
    if (s->mixed) {
        s->species_pub = malloc(n * sizeof *s->species_pub);
        s->spc = malloc(n);
        s->rad = malloc(n * sizeof *s->rad);
        if (s->species_pub && s->spc && s->rad) {
            species_by_id(umix, p->N, counts, s->species_pub);
            s->mix.species_of = s->species_pub;
        }
    }
    if (s->poly) {
        s->diam_pub = malloc(n * sizeof *s->diam_pub);
        s->mass_pub = malloc(n * sizeof *s->mass_pub);
        s->pbody = malloc(n * sizeof *s->pbody);
        rg_params up = *p;
        up.mix = umix; /* the caller's table: its species_of, diameter_of */
        if (s->diam_pub && s->mass_pub && s->pbody &&
            rgs_mixture_sizes(&up, s->diam_pub, s->mass_pub, err, errlen) == 0) {
            s->mix.diameter_of = s->diam_pub;
            s->mix.mass_of = s->mass_pub;
        } else {
            free(s->pbody);
            s->pbody = NULL; /* out of memory below */
        }
    }
    if ((s->poly && !s->pbody) || (s->nl && nl_alloc(s) != 0) ||
        (s->mixed && (!s->species_pub || !s->spc || !s->rad)) ||
        !s->pt || !s->spin || !s->last_coll || !s->orig || !s->seen ||
        !s->ev ||
        !s->next || !s->prev || !s->head || !s->u_row || !s->wrap_idx ||
        !s->wrap_img || !s->q ||
        !s->xt_off || !s->xt_code || !s->xt_row) {
        rgs_destroy(s);
        goto nomem;
    }
    for (int c = 0; c < s->ncell; c++) s->head[c] = -1;
    for (int cy = 0; cy < nc; cy++)
        s->u_row[cy] = p->shear * ((cy + 0.5) * s->w - 0.5 * s->L);
    int nall = 0, nslab[6] = {0};
    for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                int off = (dz * nc + dy) * nc + dx, d[3] = {dx, dy, dz};
                s->off_all[nall++] = off;
                for (int k = 0; k < 3; k++)
                    if (d[k] != 0) {
                        int wall = 2 * k + (d[k] > 0);
                        s->off_slab[wall][nslab[wall]++] = off;
                    }
            }
    for (int cu = -nc - 2; cu < 2 * nc + 2; cu++) {
        int k = 0, c = cu;
        while (c < 0) c += nc, k--;
        while (c >= nc) c -= nc, k++;
        s->wrap_idx[cu + nc + 2] = c;
        s->wrap_img[cu + nc + 2] = (signed char)k;
    }
    s->dt_shift = p->shear > 0.0 ? 1.0 / p->shear : (double)INFINITY;
    xtab_build(s);
    s->sort_every = sort_interval(s);
    /* SIMD batches pay off once a full scan meets about 8 candidates (phi
     * above about 0.15; below, gathering them costs more than it saves:
     * docs/bench.md) */
    double cand = 27.0 * p->phi * (6.0 / M_PI) * s->w * s->w * s->w;
    if (s->mixed) cand = 27.0 * (p->N / (s->L * s->L * s->L)) * s->w * s->w * s->w;
    s->simd = cand >= 8.0 || s->nl ? simd_supported() : 0;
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
    double h = 0.5 * s->L;
    if (!(delta0 >= 0.0 && delta0 < s->L) || (s->shear == 0.0 && delta0 != 0.0)) {
        snprintf(err, errlen,
                 "shear offset %.17g is out of range: need 0 <= offset < L = "
                 "%.17g, and 0 without shear",
                 delta0, s->L);
        return RG_ERR_PARAM;
    }
    if (delta0 != 0.0) s->t_ref = -(delta0 / s->nc) / s->vrow;
    for (int i = 0; i < s->N; i++) {
        double x[9] = {r[i].x, r[i].y, r[i].z, v[i].x, v[i].y,
                       v[i].z, w[i].x, w[i].y, w[i].z};
        for (int k = 0; k < 9; k++)
            if (!isfinite(x[k])) {
                snprintf(err, errlen, "particle %d has a non-finite value", i);
                return RG_ERR_STATE;
            }
        for (int k = 0; k < 3; k++)
            if (x[k] < -h || x[k] >= h) {
                snprintf(err, errlen,
                         "particle %d lies outside the box [-%.6g, %.6g)", i, h,
                         h);
                return RG_ERR_STATE;
            }
        particle *a = &s->pt[i];
        a->r = rgv_make(r[i].x + h, r[i].y + h, r[i].z + h);
        /* r + h can round up to L */
        if (a->r.x >= s->L) a->r.x = 0.0;
        if (a->r.y >= s->L) a->r.y = 0.0;
        if (a->r.z >= s->L) a->r.z = 0.0;
        int cy = coord_cell(s, a->r.y);
        if (s->shear > 0.0 && delta0 != 0.0) { /* into the row's frame */
            double xf = a->r.x - row_offset(s, cy, 0.0);
            if (xf < 0.0) xf += s->L;
            if (xf >= s->L) xf -= s->L;
            a->r.x = xf < s->L ? xf : 0.0;
        }
        a->v = v[i];
        a->v.x -= s->u_row[cy];
        a->t = 0.0;
        a->count = 0;
        s->last_coll[i] = -HUGE_VAL;
        s->ev[i] = (evrec){INFINITY, INFINITY, -1, 0, -1}; /* none yet */
        s->orig[i] = i;
        s->spin[i] = w[i];
        if (s->mixed) set_slot(s, i, i);
        cell_insert(s, i, coord_cell(s, a->r.x), cy, coord_cell(s, a->r.z));
        if (s->nl) s->nl_ctr[i] = a->r;
    }
    /* at large N sorted from the start: the first re-sort may be far off
     * (50 collisions a particle in dense gases), and in the order of
     * creation (random lattice sites) neighbours lie anywhere in memory
     * (c at N 1e6 -20 %: docs/bench.md) */
    if (s->N >= RG_LARGE_N) {
        sort_particles(s, 0);
        if (s->error[0] != '\0') {
            snprintf(err, errlen, "%s", s->error);
            return RG_ERR_STATE;
        }
    }
    if (s->nl && nl_build_all(s) != 0) {
        snprintf(err, errlen, "out of memory for the neighbour lists of N = %d",
                 s->N);
        return RG_ERR_NOMEM;
    }
    char msg[256];
    if (rgs_check(s, msg, sizeof msg) != 0) {
        snprintf(err, errlen, "inconsistent state: %s", msg);
        return RG_ERR_STATE;
    }
    for (int i = 0; i < s->N; i++) predict(s, i);
    if (s->shear > 0.0) rgq_set(s->q, s->N, s->t_ref + s->dt_shift);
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
    double L = rgs_box_side_params(p);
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
    species_by_id(m, p->N, counts, sp);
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
    if (rgi_positions_mix(p->N, L, diam, &g, r, err, errlen) != 0) {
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
    if (p->mix && !mixture_is_mono(p->mix))
        return create_mixture(p, out, err, errlen);
    rg_params q;
    mono_params(p, &q);
    p = &q;
    double L = rgs_box_side(p->N, p->phi);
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
    if (rgi_positions(p->N, L, &g, r, err, errlen) != 0) {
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
    free(s->wrap_idx);
    free(s->wrap_img);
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
    rgq_destroy(s->q);
    free(s);
}

/* ------------------------------------------------------------------ */
/* whole-state operations                                              */

/* a position of the lists' engine (up to the skin outside [0, L)) in the
 * box */
static rg_vec3 nl_wrap(const rg_sim *s, rg_vec3 p)
{
    double x[3] = {p.x, p.y, p.z}, L = s->L;
    for (int k = 0; k < 3; k++) {
        if (x[k] < 0.0) x[k] += L;
        else if (x[k] >= L) x[k] -= L;
        if (x[k] >= L) x[k] = 0.0; /* -tiny + L rounds to L */
    }
    return rgv_make(x[0], x[1], x[2]);
}

void rgs_state(const rg_sim *s, rg_vec3 *r, rg_vec3 *v, rg_vec3 *w)
{
    double h = 0.5 * s->L;
    for (int k = 0; k < s->N; k++) {
        const particle *a = &s->pt[k];
        int i = s->orig[k]; /* the public id */
        int idx[3];
        cell_coords(a, idx);
        if (r) {
            rg_vec3 p = pos_at(a, s->t);
            if (s->nl) p = nl_wrap(s, p);
            if (s->vrow != 0.0) {
                p.x += row_offset(s, idx[1], s->t);
                if (p.x >= s->L) p.x -= s->L;
                if (p.x < 0.0) p.x += s->L;
                if (p.x >= s->L) p.x = 0.0;
            }
            r[i] = rgv_make(p.x - h, p.y - h, p.z - h);
        }
        if (v) {
            v[i] = a->v;
            v[i].x += s->u_row[idx[1]];
        }
        if (w) w[i] = s->spin[k];
    }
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
}

rg_status rgs_rescale(rg_sim *s, double f)
{
    if (s->shear != 0.0 || !(f > 0.0) || !isfinite(f)) return RG_ERR_PARAM;
    for (int i = 0; i < s->N; i++) {
        bring_up(&s->pt[i], s->t);
        s->pt[i].v = rgv_scale(s->pt[i].v, f);
        s->spin[i] = rgv_scale(s->spin[i], f);
    }
    for (int i = 0; i < s->N; i++) predict(s, i);
    rgq_rebuild(s->q);
    return RG_OK;
}

/* ------------------------------------------------------------------ */
/* the checker                                                         */

/* The lists: entries in range, each pair in both lists with opposite
 * images and only once, every pair of overlapping shells listed (beyond
 * round-off), no pair listed whose shells are apart. */
static rg_status nl_check(const rg_sim *s, char *msg, size_t len)
{
    size_t cap = (size_t)s->nl_cap;
    for (int i = 0; i < s->N; i++) {
        const uint32_t *li = s->nl_list + (size_t)i * cap;
        if (s->nl_n[i] < 0 || (size_t)s->nl_n[i] > cap) {
            snprintf(msg, len, "neighbour list of %d has %d entries", i,
                     s->nl_n[i]);
            return RG_ERR_STATE;
        }
        for (int k = 0; k < s->nl_n[i]; k++) {
            uint32_t e = li[k], j = e & NL_ID, img = e >> NL_SHIFT;
            if (j >= (uint32_t)s->N || j == (uint32_t)i || img > 26) {
                snprintf(msg, len, "neighbour list of %d: bad entry %u", i,
                         (unsigned)e);
                return RG_ERR_STATE;
            }
            int back = 0, twice = 0;
            const uint32_t *lj = s->nl_list + (size_t)j * cap;
            for (int h = 0; h < s->nl_n[j]; h++)
                back += lj[h] == ((uint32_t)i | (26u - img) << NL_SHIFT);
            for (int h = 0; h < s->nl_n[i]; h++) twice += (li[h] & NL_ID) == j;
            if (back != 1 || twice != 1) {
                snprintf(msg, len, "neighbour lists of %d and %u disagree", i,
                         (unsigned)j);
                return RG_ERR_STATE;
            }
            /* listed: the shells overlap, to round-off */
            const double *im = s->nl_img[img];
            rg_vec3 ci = s->nl_ctr[i], cj = s->nl_ctr[j];
            rg_vec3 d = rgv_make(cj.x + im[0] - ci.x, cj.y + im[1] - ci.y,
                                 cj.z + im[2] - ci.z);
            double r = (s->mixed ? s->rad[i] + s->rad[j] : 1.0) +
                       2.0 * s->nl_skin;
            if (!(sqrt(rgv_norm2(d)) < r * (1.0 + 1e-9))) {
                snprintf(msg, len, "neighbour lists hold %d and %u, whose "
                         "shells are apart", i, (unsigned)j);
                return RG_ERR_STATE;
            }
        }
    }
    /* every overlapping pair listed (each list's length already bounds
     * the search) */
    int nc = s->nc;
    for (int i = 0; i < s->N; i++) {
        int idx[3];
        cell_coords(&s->pt[i], idx);
        const uint32_t *li = s->nl_list + (size_t)i * cap;
        for (int dz = -1; dz <= 1; dz++)
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    int wx, wy, wz, x = wrap_cell(s, idx[0] + dx, &wx),
                                    y = wrap_cell(s, idx[1] + dy, &wy),
                                    z = wrap_cell(s, idx[2] + dz, &wz);
                    int img = (wx + 1) + 3 * (wy + 1) + 9 * (wz + 1);
                    for (int j = s->head[cell_of(x, y, z, nc)]; j >= 0;
                         j = s->next[j]) {
                        if (j == i) continue;
                        const double *im = s->nl_img[img];
                        rg_vec3 ci = s->nl_ctr[i], cj = s->nl_ctr[j];
                        rg_vec3 d = rgv_make(cj.x + im[0] - ci.x,
                                             cj.y + im[1] - ci.y,
                                             cj.z + im[2] - ci.z);
                        double r = (s->mixed ? s->rad[i] + s->rad[j] : 1.0) +
                                   2.0 * s->nl_skin;
                        if (!(sqrt(rgv_norm2(d)) < r * (1.0 - 1e-9))) continue;
                        int found = 0;
                        for (int h = 0; h < s->nl_n[i]; h++)
                            found |= li[h] == ((uint32_t)j |
                                               (uint32_t)img << NL_SHIFT);
                        if (!found) {
                            snprintf(msg, len, "the shells of %d and %d "
                                     "overlap, but neither lists the other",
                                     i, j);
                            return RG_ERR_STATE;
                        }
                    }
                }
    }
    return RG_OK;
}

rg_status rgs_check(const rg_sim *s, char *msg, size_t len)
{
    int nc = s->nc;
    double tol = 1e-9 * s->L + 1e-12;
    /* every particle listed once, in the cell that contains it */
    int listed = 0;
    for (int c = 0; c < s->ncell; c++)
        for (int i = s->head[c]; i >= 0; i = s->next[i]) {
            if (cell_index(s, &s->pt[i]) != c) {
                snprintf(msg, len, "cell list of cell %d broken at particle %d",
                         c, i);
                return RG_ERR_STATE;
            }
            if (++listed > s->N) {
                snprintf(msg, len, "cell lists hold more than N particles");
                return RG_ERR_STATE;
            }
        }
    if (listed != s->N) {
        snprintf(msg, len, "cell lists hold %d of %d particles", listed, s->N);
        return RG_ERR_STATE;
    }
    for (int i = 0; i < s->N; i++) {
        const particle *a = &s->pt[i];
        rg_vec3 p = pos_at(a, s->t);
        double x[3] = {p.x, p.y, p.z};
        int idx[3];
        cell_coords(a, idx);
        if (!isfinite(p.x + p.y + p.z + a->v.x + a->v.y + a->v.z +
                      s->spin[i].x + s->spin[i].y + s->spin[i].z)) {
            snprintf(msg, len, "particle %d has a non-finite value", i);
            return RG_ERR_STATE;
        }
        if (a->t > s->t) {
            snprintf(msg, len, "particle %d is ahead of the clock", i);
            return RG_ERR_STATE;
        }
        if (s->nl) { /* the centre in the cell, the particle in its shell */
            rg_vec3 c = s->nl_ctr[i];
            x[0] = c.x, x[1] = c.y, x[2] = c.z;
            double d = sqrt(rgv_norm2(rgv_sub(p, c)));
            if (!(d <= s->nl_skin + tol)) {
                snprintf(msg, len, "particle %d is %.17g from its shell's "
                         "centre, beyond the skin %.17g", i, d, s->nl_skin);
                return RG_ERR_STATE;
            }
        }
        for (int k = 0; k < 3; k++) {
            double lo = idx[k] * s->w;
            double hi = idx[k] == nc - 1 ? s->L : (idx[k] + 1) * s->w;
            if (x[k] < lo - tol || x[k] > hi + tol) {
                snprintf(msg, len,
                         "particle %d at %.17g (axis %d) is outside its cell "
                         "[%.17g, %.17g)",
                         i, x[k], k, lo, hi);
                return RG_ERR_STATE;
            }
        }
        if (rgq_time(s->q, i) < s->t) {
            snprintf(msg, len, "particle %d has an event in the past", i);
            return RG_ERR_STATE;
        }
    }
    /* no overlaps beyond round-off: every pair within the neighbour cells */
    for (int i = 0; i < s->N; i++) {
        const particle *a = &s->pt[i];
        rg_vec3 ri = pos_at(a, s->t);
        int idx[3];
        cell_coords(a, idx);
        nb_cell nb[NB_MAX];
        int n = neighbour_cells(s, idx[0], idx[1], idx[2], &NB_ALL, s->t, nb);
        for (int k = 0; k < n; k++)
            for (int j = s->head[nb[k].cell]; j >= 0; j = s->next[j]) {
                if (j == i) continue;
                rg_vec3 d = rgv_sub(rgv_add(pos_at(&s->pt[j], s->t), nb[k].sr),
                                    ri);
                /* contact distance squared: 1, or (r_i + r_j)^2 */
                double s2 = 1.0;
                if (s->mixed) {
                    double sg = s->rad[i] + s->rad[j];
                    s2 = sg * sg;
                }
                if (rgv_norm2(d) < s2 - 1e-8 * s2) {
                    snprintf(msg, len,
                             "particles %d and %d overlap (distance %.12g)", i,
                             j, sqrt(rgv_norm2(d)));
                    return RG_ERR_STATE;
                }
            }
    }
    if (s->nl && nl_check(s, msg, len) != RG_OK) return RG_ERR_STATE;
    if (rgq_check(s->q, msg, len) != RG_OK) return RG_ERR_STATE;
    if (s->shear != 0.0) {
        double S = slide2(s, s->t);
        if (!(S >= s->kwin * s->w - tol && S <= (s->kwin + 1) * s->w + tol &&
              s->kwin >= 0 && s->kwin < 2 * nc)) {
            snprintf(msg, len,
                     "row slide %.17g outside [%d w, %d w] or [0, 2L)", S,
                     s->kwin, s->kwin + 1);
            return RG_ERR_STATE;
        }
    }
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
double rgs_L(const rg_sim *s) { return s->L; }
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
int rgs_cells_per_side(const rg_sim *s) { return s->nc; }
const char *rgs_error(const rg_sim *s) { return s->error; }

double rgs_shear_offset(const rg_sim *s)
{
    /* delta = shear L t = nc S (mod L) */
    if (s->shear == 0.0) return 0.0;
    double d = fmod(s->nc * slide2(s, s->t), s->L);
    if (d < 0.0) d += s->L;
    return d >= s->L ? 0.0 : d;
}

size_t rgs_bytes(const rg_sim *s)
{
    size_t n = (size_t)s->N;
    return sizeof *s +
           n * (sizeof *s->pt + sizeof *s->spin + sizeof *s->last_coll +
                sizeof *s->ev + 2 * sizeof(int)) +
           (size_t)s->ncell * sizeof *s->head + rgq_bytes(s->q) +
           (s->xt_off ? (size_t)s->nc * (XT_ROW * (sizeof *s->xt_off + 1) +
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

/* ------------------------------------------------------------------ */
/* raw state, for checkpoints                                          */

/* The blob: a fixed header of scalars, then every per-particle and
 * per-cell array as it is in memory. Restoring it gives back the very same
 * future (cell-list order and event times included), so a resumed run is
 * bit-identical to one never interrupted. */
typedef struct {
    uint64_t magic;     /* RAW_MAGIC */
    uint64_t N, ncell;  /* sizes the arrays must have */
    double L, w;        /* the box and cells it was made for */
    double t, t_base, t_ref;
    int64_t kwin;
    uint64_t ncoll, nevent, next_sort;
    uint64_t nslide;    /* format 3 on (format 2 ends before it) */
} raw_header;

#define RAW_MAGIC 0x3357415253475231ULL    /* "1RGSRAW3" */
/* Format 2 (before friction): the same without nslide; its runs had
 * constant beta, so nothing slid. */
#define RAW_MAGIC_V2 0x3257415253475231ULL /* "1RGSRAW2" */
#define RAW_HEADER_V2 offsetof(raw_header, nslide)
/* The neighbour lists' engine (rgs_nlist): format 3's blob with this
 * magic, then the lists' capacity (u64), centres, lengths and rows. */
#define RAW_MAGIC_NL 0x4e57415253475231ULL /* "1RGSRAWN" */

/* bytes of the lists' part for capacity cap */
static size_t raw_nl_size(const rg_sim *s, size_t cap)
{
    size_t n = (size_t)s->N;
    return sizeof(uint64_t) +
           n * (sizeof *s->nl_ctr + sizeof *s->nl_n + cap * sizeof *s->nl_list);
}

/* One per-particle array of the blob: N elements of elem bytes, stride
 * bytes apart in memory. The fields of the event records are written as
 * arrays of their own, so the blob does not depend on the record layout. */
typedef struct {
    unsigned char *base; /* the first element */
    size_t elem, stride;
} raw_array;

#define RAW_NARRAY 10
static size_t raw_arrays(const rg_sim *s, raw_array a[RAW_NARRAY])
{
#define RAW_PLAIN(k, p)                                                     \
    a[k] = (raw_array){(unsigned char *)(p), sizeof *(p), sizeof *(p)}
#define RAW_FIELD(k, f)                                                     \
    a[k] = (raw_array){(unsigned char *)&s->ev[0].f, sizeof s->ev[0].f,     \
                       sizeof *s->ev}
    RAW_PLAIN(0, s->pt);
    RAW_PLAIN(1, s->spin);
    RAW_FIELD(2, coll_t);
    RAW_FIELD(3, partner);
    RAW_FIELD(4, pcount);
    RAW_FIELD(5, cross_t);
    RAW_FIELD(6, cross_dir);
    RAW_PLAIN(7, s->next);
    RAW_PLAIN(8, s->last_coll);
    RAW_PLAIN(9, s->orig);
#undef RAW_PLAIN
#undef RAW_FIELD
    return RAW_NARRAY;
}

/* copy array a (n elements) into the blob at p; returns the end */
static unsigned char *raw_put(unsigned char *p, const raw_array *a, size_t n)
{
    if (a->elem == a->stride) {
        memcpy(p, a->base, n * a->elem);
        return p + n * a->elem;
    }
    for (size_t i = 0; i < n; i++, p += a->elem)
        memcpy(p, a->base + i * a->stride, a->elem);
    return p;
}

/* copy array a (n elements) from the blob at p; returns the end */
static const unsigned char *raw_get(const unsigned char *p,
                                    const raw_array *a, size_t n)
{
    if (a->elem == a->stride) {
        memcpy(a->base, p, n * a->elem);
        return p + n * a->elem;
    }
    for (size_t i = 0; i < n; i++, p += a->elem)
        memcpy(a->base + i * a->stride, p, a->elem);
    return p;
}

size_t rgs_raw_size(const rg_sim *s)
{
    raw_array arr[RAW_NARRAY];
    size_t total = sizeof(raw_header);
    size_t k = raw_arrays(s, arr);
    for (size_t a = 0; a < k; a++) total += (size_t)s->N * arr[a].elem;
    total += (size_t)s->N * sizeof *s->prev;
    total += (size_t)s->ncell * sizeof *s->head;
    total += (size_t)(s->N + 1) * sizeof(double); /* queue times */
    if (s->nl) total += raw_nl_size(s, (size_t)s->nl_cap);
    return total;
}

void rgs_raw_write(const rg_sim *s, void *buf)
{
    raw_header h = {s->nl ? RAW_MAGIC_NL : RAW_MAGIC, (uint64_t)s->N, (uint64_t)s->ncell, s->L, s->w,
                    s->t, s->t_base, s->t_ref, s->kwin, s->ncoll, s->nevent,
                    s->next_sort, s->nslide};
    unsigned char *p = buf;
    memcpy(p, &h, sizeof h);
    p += sizeof h;
    raw_array arr[RAW_NARRAY];
    size_t k = raw_arrays(s, arr);
    for (size_t a = 0; a < k; a++) p = raw_put(p, &arr[a], (size_t)s->N);
    /* each particle's predecessor in its cell list (-1 first): the lists
     * are singly linked now, and the format keeps the array */
    for (int c = 0; c < s->ncell; c++)
        for (int i = s->head[c], pr = -1; i >= 0; pr = i, i = s->next[i])
            memcpy(p + (size_t)i * sizeof pr, &pr, sizeof pr);
    p += (size_t)s->N * sizeof *s->prev;
    memcpy(p, s->head, (size_t)s->ncell * sizeof *s->head);
    p += (size_t)s->ncell * sizeof *s->head;
    for (int id = 0; id <= s->N; id++) {
        double t = rgq_time(s->q, id);
        memcpy(p, &t, sizeof t);
        p += sizeof t;
    }
    if (!s->nl) return;
    size_t n = (size_t)s->N;
    uint64_t cap = (uint64_t)s->nl_cap;
    memcpy(p, &cap, sizeof cap);
    p += sizeof cap;
    memcpy(p, s->nl_ctr, n * sizeof *s->nl_ctr);
    p += n * sizeof *s->nl_ctr;
    memcpy(p, s->nl_n, n * sizeof *s->nl_n);
    p += n * sizeof *s->nl_n;
    memcpy(p, s->nl_list, n * (size_t)s->nl_cap * sizeof *s->nl_list);
}

/* the lists' part of a blob (capacity cap, at least the engine's) */
static rg_status raw_nl_read(rg_sim *s, const unsigned char *p, size_t cap,
                             char *err, size_t errlen)
{
    size_t n = (size_t)s->N;
    p += sizeof(uint64_t);
    memcpy(s->nl_ctr, p, n * sizeof *s->nl_ctr);
    p += n * sizeof *s->nl_ctr;
    memcpy(s->nl_n, p, n * sizeof *s->nl_n);
    p += n * sizeof *s->nl_n;
    s->nl_cap = (int)cap; /* nl_grow made room for it */
    memcpy(s->nl_list, p, n * cap * sizeof *s->nl_list);
    for (size_t i = 0; i < n; i++) {
        rg_vec3 c = s->nl_ctr[i];
        if (s->nl_n[i] < 0 || (size_t)s->nl_n[i] > cap ||
            !(c.x >= 0.0 && c.x <= s->L && c.y >= 0.0 && c.y <= s->L &&
              c.z >= 0.0 && c.z <= s->L) ||
            s->ev[i].cross_dir != -1) {
            snprintf(err, errlen, "engine state has a corrupt neighbour list "
                                  "%zu", i);
            return RG_ERR_STATE;
        }
        /* entries in range before rgs_check follows them */
        for (int k = 0; k < s->nl_n[i]; k++) {
            uint32_t e = s->nl_list[i * cap + (size_t)k];
            if ((e & NL_ID) >= (uint32_t)s->N || (e >> NL_SHIFT) > 26) {
                snprintf(err, errlen, "engine state has a corrupt neighbour "
                                      "list %zu", i);
                return RG_ERR_STATE;
            }
        }
    }
    return RG_OK;
}

int rgs_raw_nlist(const void *buf, size_t len)
{
    uint64_t magic = 0;
    if (len >= sizeof magic) memcpy(&magic, buf, sizeof magic);
    return magic == RAW_MAGIC_NL;
}

rg_status rgs_raw_read(rg_sim *s, const void *buf, size_t len, char *err,
                       size_t errlen)
{
    raw_header h;
    uint64_t magic = 0;
    if (len >= sizeof magic) memcpy(&magic, buf, sizeof magic);
    /* format 2: a shorter header */
    size_t hlen = magic == RAW_MAGIC_V2 ? RAW_HEADER_V2 : sizeof h;
    if ((magic == RAW_MAGIC_NL) != (s->nl != 0)) {
        snprintf(err, errlen, "engine state is %s neighbour lists, the "
                              "engine %s",
                 magic == RAW_MAGIC_NL ? "with" : "without",
                 s->nl ? "has them" : "has none");
        return RG_ERR_STATE;
    }
    size_t want = rgs_raw_size(s) - sizeof h + hlen;
    uint64_t nlcap = 0;
    if (s->nl) { /* the blob's capacity may have grown */
        size_t base = want - raw_nl_size(s, (size_t)s->nl_cap);
        if (len >= base + sizeof nlcap)
            memcpy(&nlcap, (const unsigned char *)buf + base, sizeof nlcap);
        if (nlcap < 1 || nlcap > 1000000 ||
            nl_grow(s, (int)nlcap) != 0) {
            snprintf(err, errlen, "engine state has a corrupt neighbour list "
                                  "capacity");
            return RG_ERR_STATE;
        }
        want = base + raw_nl_size(s, (size_t)nlcap);
    }
    if (len != want) {
        snprintf(err, errlen, "engine state has %zu bytes, expected %zu", len,
                 want);
        return RG_ERR_STATE;
    }
    const unsigned char *p = buf;
    memset(&h, 0, sizeof h);
    memcpy(&h, p, hlen);
    p += hlen;
    if (magic == RAW_MAGIC_V2) {
        if (s->friction) {
            snprintf(err, errlen, "engine state of format 2 (before "
                                  "friction) for a run with finite mu");
            return RG_ERR_STATE;
        }
        h.magic = RAW_MAGIC, h.nslide = 0;
    }
    if (h.magic == RAW_MAGIC_NL) h.magic = RAW_MAGIC; /* checked above */
    if (h.magic != RAW_MAGIC || h.N != (uint64_t)s->N ||
        h.ncell != (uint64_t)s->ncell || h.L != s->L || h.w != s->w) {
        snprintf(err, errlen, "engine state is for another system");
        return RG_ERR_STATE;
    }
    if (!(isfinite(h.t) && isfinite(h.t_base) && isfinite(h.t_ref)) ||
        h.kwin < 0 || h.kwin >= 2 * s->nc || h.nslide > h.ncoll) {
        snprintf(err, errlen, "engine state has a corrupt clock");
        return RG_ERR_STATE;
    }
    raw_array arr[RAW_NARRAY];
    size_t k = raw_arrays(s, arr);
    for (size_t a = 0; a < k; a++) p = raw_get(p, &arr[a], (size_t)s->N);
    memcpy(s->prev, p, (size_t)s->N * sizeof *s->prev);
    p += (size_t)s->N * sizeof *s->prev;
    memcpy(s->head, p, (size_t)s->ncell * sizeof *s->head);
    p += (size_t)s->ncell * sizeof *s->head;
    s->t = h.t;
    s->t_base = h.t_base;
    s->t_ref = h.t_ref;
    s->kwin = (int)h.kwin;
    xtab_build(s);
    s->ncoll = h.ncoll;
    s->nslide = h.nslide;
    s->nevent = h.nevent;
    s->next_sort = h.next_sort;
    /* indices in range before anything follows a link */
    for (int i = 0; i < s->N; i++) {
        int idx[3];
        cell_coords(&s->pt[i], idx);
        int pa = s->ev[i].partner;
        if (idx[0] >= s->nc || idx[1] >= s->nc || idx[2] >= s->nc ||
            s->next[i] < -1 || s->next[i] >= s->N || s->prev[i] < -1 ||
            s->prev[i] >= s->N || pa < -1 || pa >= s->N || pa == i ||
            s->ev[i].cross_dir < -1 || s->ev[i].cross_dir > 5 ||
            (!s->nl && s->ev[i].cross_dir < 0 &&
             s->ev[i].cross_t < HUGE_VAL) ||
            s->orig[i] < 0 || s->orig[i] >= s->N) {
            snprintf(err, errlen, "engine state has a corrupt particle %d", i);
            return RG_ERR_STATE;
        }
    }
    /* public ids: a permutation of 0..N-1 (seen[] is free scratch here) */
    memset(s->seen, 0, (size_t)s->N / 8 + 1);
    for (int i = 0; i < s->N; i++) {
        int o = s->orig[i];
        if (s->seen[o >> 3] & (1u << (o & 7))) {
            snprintf(err, errlen, "engine state repeats particle id %d", o);
            return RG_ERR_STATE;
        }
        s->seen[o >> 3] |= (unsigned char)(1u << (o & 7));
    }
    for (int c = 0; c < s->ncell; c++)
        if (s->head[c] < -1 || s->head[c] >= s->N) {
            snprintf(err, errlen, "engine state has a corrupt cell %d", c);
            return RG_ERR_STATE;
        }
    /* the predecessors the file holds (s->prev, scratch otherwise) agree
     * with the lists, which hold at most N particles in all */
    int listed = 0;
    for (int c = 0; c < s->ncell; c++)
        for (int i = s->head[c], pr = -1; i >= 0; pr = i, i = s->next[i])
            if (s->prev[i] != pr || ++listed > s->N) {
                snprintf(err, errlen, "engine state has a corrupt cell %d", c);
                return RG_ERR_STATE;
            }
    /* mixtures: each slot's species and radius follow from its public id
     * (the blob does not hold them; the parameters do) */
    if (s->mixed)
        for (int i = 0; i < s->N; i++) set_slot(s, i, s->orig[i]);
    for (int id = 0; id <= s->N; id++) {
        double t;
        memcpy(&t, p, sizeof t);
        p += sizeof t;
        if (isnan(t)) {
            snprintf(err, errlen, "engine state has a corrupt event time");
            return RG_ERR_STATE;
        }
        rgq_set(s->q, id, t);
    }
    if (s->nl && raw_nl_read(s, p, (size_t)nlcap, err, errlen) != RG_OK)
        return RG_ERR_STATE;
    char msg[256];
    if (rgs_check(s, msg, sizeof msg) != 0) {
        snprintf(err, errlen, "engine state is inconsistent: %s", msg);
        return RG_ERR_STATE;
    }
    return RG_OK;
}
