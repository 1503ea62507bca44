/*
 * init.c - initial positions, velocities and spins (see init.h).
 *
 * Random insertion uses a scratch grid of cells at least d wide, so a trial
 * position is tested against the spheres of 27 cells only; when a trial fails
 * too often the lattice is used instead. Mixtures: insertion, a rock-salt
 * lattice, and where neither fits, growth from small sizes (Monte Carlo).
 */
#include "init.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "boundary.h"

#define INSERT_PHI_MAX 0.25 /* above this, go straight to the lattice */
#define INSERT_TRIES 2000   /* failed trials per sphere before giving up */

static int fcc_cells(int N)
{
    int M = 1;
    while (4 * M * M * M < N) M++;
    return M;
}

double rgi_phi_max(int N)
{
    /* FCC with M^3 unit cells of side a = sqrt(2) d: L = M sqrt(2) */
    double M = fcc_cells(N);
    double L = M * sqrt(2.0);
    return N * (M_PI / 6.0) / (L * L * L);
}

static double wrap_delta(double d, double L)
{
    if (d > 0.5 * L) d -= L;
    if (d < -0.5 * L) d += L;
    return d;
}

static double dist2_periodic(rg_vec3 a, rg_vec3 b, const double L[3])
{
    double dx = wrap_delta(a.x - b.x, L[0]), dy = wrap_delta(a.y - b.y, L[1]),
           dz = wrap_delta(a.z - b.z, L[2]);
    return dx * dx + dy * dy + dz * dz;
}

static int is_cube(const double L[3])
{
    return L[0] == L[1] && L[1] == L[2];
}

/* The insertion grid along each axis of the box L: about a cell of width
 * wmin a side, at most 1024 and about 8 N cells in all; one cell (test
 * against every sphere) when fewer than 3 fit. */
static void insert_grid(int N, const double L[3], double wmin, int ng[3],
                        double w[3])
{
    double ngmax = cbrt(8.0 * N) + 1.0;
    for (int k = 0; k < 3; k++) {
        ng[k] = (int)floor(L[k] / wmin);
        if (ng[k] > 1024) ng[k] = 1024;
        if (ng[k] > ngmax) ng[k] = (int)ngmax;
        if (ng[k] < 3) ng[k] = 1;
        w[k] = L[k] / ng[k];
    }
}

/* The linear index of insertion-grid cell c */
static size_t grid_index(const int c[3], const int ng[3])
{
    return ((size_t)c[2] * (size_t)ng[1] + (size_t)c[1]) * (size_t)ng[0] +
           (size_t)c[0];
}

/* Is p clear of the spheres already in the insertion grid (ng cells of
 * widths w along the sides L; lists head, next)? Contact at 1, or with
 * diam at (dk + diam[j]) / 2. Its cell into c. */
static int grid_near(rg_vec3 p, const double L[3], const int ng[3],
                     const double w[3], int c[3], const int *head,
                     const int *next, const rg_vec3 *r, const double *diam,
                     double dk)
{
    c[0] = (int)((p.x + 0.5 * L[0]) / w[0]);
    c[1] = (int)((p.y + 0.5 * L[1]) / w[1]);
    c[2] = (int)((p.z + 0.5 * L[2]) / w[2]);
    int span[3];
    for (int a = 0; a < 3; a++) {
        if (c[a] >= ng[a]) c[a] = ng[a] - 1;
        if (c[a] < 0) c[a] = 0;
        span[a] = ng[a] == 1 ? 0 : 1;
    }
    for (int dz = -span[2]; dz <= span[2]; dz++)
        for (int dy = -span[1]; dy <= span[1]; dy++)
            for (int dx = -span[0]; dx <= span[0]; dx++) {
                int n[3] = {(c[0] + dx + ng[0]) % ng[0],
                            (c[1] + dy + ng[1]) % ng[1],
                            (c[2] + dz + ng[2]) % ng[2]};
                for (int j = head[grid_index(n, ng)]; j >= 0; j = next[j]) {
                    double sg = diam ? 0.5 * (dk + diam[j]) : 1.0;
                    if (dist2_periodic(p, r[j], L) < sg * sg) return 0;
                }
            }
    return 1;
}

/* A step of a partial Fisher-Yates shuffle: swaps a uniformly chosen one
 * of the unused sites site[k .. nsite-1] into site[k] and returns it. */
static int draw_site(int *site, int k, int nsite, rg_rng *g)
{
    int pick = k + (int)(rgrng_uniform(g) * (nsite - k));
    int tmp = site[k];
    site[k] = site[pick];
    site[pick] = tmp;
    return site[k];
}

/* FCC: M[0] M[1] M[2] cubic cells, of sides a[k] = L[k] / M[k] (the
 * fewest cells that hold N in a cube, the most that fit along each side
 * otherwise), nearest neighbours at least amin / sqrt 2 apart. */
static int lattice_positions(int N, const double L[3], rg_rng *g, rg_vec3 *r)
{
    int M[3];
    double a[3], amin = HUGE_VAL;
    for (int k = 0; k < 3; k++) {
        M[k] = is_cube(L) ? fcc_cells(N)
                          : (int)floor(L[k] / (sqrt(2.0) * (1.0 + 1e-12)));
        if (M[k] < 1) return -1;
        a[k] = L[k] / M[k];
        if (a[k] < amin) amin = a[k];
    }
    if ((double)M[0] * M[1] * M[2] * 4.0 < N) return -1;
    int nsite = 4 * M[0] * M[1] * M[2];
    if (amin / sqrt(2.0) < 1.0 + 1e-12) return -1;
    int *site = malloc((size_t)nsite * sizeof *site);
    if (!site) return -1;
    for (int k = 0; k < nsite; k++) site[k] = k;
    static const double basis[4][3] = {
        {0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    /* jitter that keeps nearest neighbours (a/sqrt 2 apart) at least d apart */
    double jitter = 0.45 * (amin / sqrt(2.0) - 1.0) / sqrt(3.0);
    for (int k = 0; k < N; k++) {
        int sidx = draw_site(site, k, nsite, g), b = sidx % 4, cell = sidx / 4;
        int ix = cell % M[0], iy = (cell / M[0]) % M[1],
            iz = cell / (M[0] * M[1]);
        double p[3] = {ix + basis[b][0], iy + basis[b][1], iz + basis[b][2]};
        double q[3];
        for (int c = 0; c < 3; c++) {
            q[c] = (p[c] + 0.25) * a[c] - 0.5 * L[c] +
                   jitter * (2.0 * rgrng_uniform(g) - 1.0);
            if (q[c] >= 0.5 * L[c]) q[c] -= L[c];
            if (q[c] < -0.5 * L[c]) q[c] += L[c];
        }
        r[k] = rgv_make(q[0], q[1], q[2]);
    }
    free(site);
    return 0;
}

/* Random sequential insertion; returns -1 when it gives up. slab > 0:
 * centres only at y in [y0 + 1/2, y0 + slab - 1/2] (between walls slab
 * apart, the floor at y0). */
static int insert_positions(int N, const double L[3], double slab,
                            double y0, rg_rng *g, rg_vec3 *r)
{
    int ng[3];
    double w[3];
    insert_grid(N, L, 1.0, ng, w);
    size_t ncell = (size_t)ng[0] * (size_t)ng[1] * (size_t)ng[2];
    int *head = malloc(ncell * sizeof *head);
    int *next = malloc((size_t)N * sizeof *next);
    if (!head || !next) {
        free(head);
        free(next);
        return -1;
    }
    for (size_t c = 0; c < ncell; c++) head[c] = -1;
    int status = 0;
    for (int k = 0; k < N && status == 0; k++) {
        int tries = 0;
        for (;;) {
            rg_vec3 p = rgv_make((rgrng_uniform(g) - 0.5) * L[0],
                                 (rgrng_uniform(g) - 0.5) * L[1],
                                 (rgrng_uniform(g) - 0.5) * L[2]);
            /* between walls: y from the draws' order of rgv_make's
             * arguments as gcc evaluates them, the y draw rescaled */
            if (slab > 0.0)
                p.y = y0 + 0.5 + (p.y / L[1] + 0.5) * (slab - 1.0);
            int c[3];
            if (grid_near(p, L, ng, w, c, head, next, r, NULL, 0.0)) {
                size_t cell = grid_index(c, ng);
                r[k] = p;
                next[k] = head[cell];
                head[cell] = k;
                break;
            }
            if (++tries >= INSERT_TRIES) {
                status = -1;
                break;
            }
        }
    }
    free(head);
    free(next);
    return status;
}

rg_status rgi_positions(int N, const double L[3], rg_rng *g, rg_vec3 *r,
                        char *err, size_t errlen)
{
    double phi = N * (M_PI / 6.0) / (L[0] * L[1] * L[2]);
    if (phi <= INSERT_PHI_MAX && insert_positions(N, L, 0.0, 0.0, g, r) == 0)
        return RG_OK;
    if (lattice_positions(N, L, g, r) == 0) return RG_OK;
    snprintf(err, errlen,
             "phi = %.4g is above what the initialiser reaches for N = %d "
             "(at most %.4f)",
             phi, N, rgi_phi_max(N));
    return RG_ERR_DENSITY;
}

/* Between walls LY apart (the floor at y0): the (100) layers of an FCC
 * lattice parallel to the walls, Mx x Mz cells of sides ax = Lx/Mx in x
 * and az = Lz/Mz in z (each >= sqrt 2, the largest M), the layers a/2
 * apart (a the smaller side) from y0 + 1/2 up to y0 + LY - 1/2, each with
 * 2 Mx Mz sites; N random sites, jittered within the walls. Nearest
 * neighbours are at least a/sqrt 2 apart, in a layer and between layers.
 * Returns -1 when the sites are too few. */
static int lattice_positions_walls(int N, const double L[3], double LY,
                                   double y0, rg_rng *g, rg_vec3 *r)
{
    int Mx = (int)floor(L[0] / (sqrt(2.0) * (1.0 + 1e-12)));
    int Mz = (int)floor(L[2] / (sqrt(2.0) * (1.0 + 1e-12)));
    if (Mx < 1 || Mz < 1) return -1;
    double ax = L[0] / Mx, az = L[2] / Mz, a = ax < az ? ax : az;
    int K = (int)floor((LY - 1.0) / (0.5 * a)) + 1;
    if (K < 1 || (double)K * 2.0 * Mx * Mz < N) return -1;
    int nsite = K * 2 * Mx * Mz;
    int *site = malloc((size_t)nsite * sizeof *site);
    if (!site) return -1;
    for (int k = 0; k < nsite; k++) site[k] = k;
    double jitter = 0.45 * (a / sqrt(2.0) - 1.0) / sqrt(3.0);
    for (int k = 0; k < N; k++) {
        /* site = ((layer * Mz + iz) * Mx + ix) * 2 + b */
        int s = draw_site(site, k, nsite, g), b = s % 2, ix = (s / 2) % Mx,
            iz = (s / (2 * Mx)) % Mz;
        int layer = s / (2 * Mx * Mz);
        /* even layers at (0, 0) and (1/2, 1/2) of a cell, odd ones at
         * (1/2, 0) and (0, 1/2) */
        double fx = ix + 0.5 * ((b + layer) % 2), fz = iz + 0.5 * b;
        double q[3] = {(fx + 0.25) * ax - 0.5 * L[0],
                       y0 + 0.5 + 0.5 * a * layer,
                       (fz + 0.25) * az - 0.5 * L[2]};
        for (int c = 0; c < 3; c++) {
            q[c] += jitter * (2.0 * rgrng_uniform(g) - 1.0);
            if (c == 1) {
                if (q[c] < y0 + 0.5) q[c] = y0 + 0.5;
                if (q[c] > y0 + LY - 0.5) q[c] = y0 + LY - 0.5;
            } else {
                if (q[c] >= 0.5 * L[c]) q[c] -= L[c];
                if (q[c] < -0.5 * L[c]) q[c] += L[c];
            }
        }
        r[k] = rgv_make(q[0], q[1], q[2]);
    }
    free(site);
    return 0;
}

rg_status rgi_positions_walls(int N, const double L[3], double LY, double y0,
                              rg_rng *g, rg_vec3 *r, char *err, size_t errlen)
{
    double phi = N * (M_PI / 6.0) / (L[0] * L[2] * LY);
    if (phi <= INSERT_PHI_MAX && insert_positions(N, L, LY, y0, g, r) == 0)
        return RG_OK;
    if (lattice_positions_walls(N, L, LY, y0, g, r) == 0) return RG_OK;
    snprintf(err, errlen,
             "phi = %.4g between walls is above what the initialiser "
             "reaches for N = %d (the layers of an FCC lattice between the "
             "walls)",
             phi, N);
    return RG_ERR_DENSITY;
}

void rgi_velocities(int N, double T0, double kappa, double shear,
                    const rg_vec3 *r, rg_rng *g, rg_vec3 *v, rg_vec3 *w)
{
    double inertia = 0.25 * kappa;
    rg_vec3 sv = {0, 0, 0}, sw = {0, 0, 0};
    for (int i = 0; i < N; i++) {
        v[i] = rgv_make(rgrng_normal(g), rgrng_normal(g), rgrng_normal(g));
        w[i] = rgv_make(rgrng_normal(g), rgrng_normal(g), rgrng_normal(g));
        sv = rgv_add(sv, v[i]);
        sw = rgv_add(sw, w[i]);
    }
    sv = rgv_scale(sv, 1.0 / N);
    sw = rgv_scale(sw, 1.0 / N);
    double cv = 0, cw = 0;
    for (int i = 0; i < N; i++) {
        v[i] = rgv_sub(v[i], sv);
        w[i] = rgv_sub(w[i], sw);
        cv += rgv_norm2(v[i]);
        cw += rgv_norm2(w[i]);
    }
    /* T = <C.C>/3 = T0 and theta = I <W.W>/3 = T0 exactly */
    double fv = cv > 0 ? sqrt(3.0 * N * T0 / cv) : 0.0;
    double fw = cw > 0 ? sqrt(3.0 * N * T0 / (inertia * cw)) : 0.0;
    for (int i = 0; i < N; i++) {
        v[i] = rgv_scale(v[i], fv);
        v[i].x += rgb_flow(shear, r[i].y);
        w[i] = rgv_scale(w[i], fw);
        w[i].z -= 0.5 * shear;
    }
}

/* ------------------------------------------------------------------ */
/* mixtures                                                            */

static int cmp_desc(const void *a, const void *b, const double *key)
{
    int i = *(const int *)a, j = *(const int *)b;
    if (key[i] > key[j]) return -1;
    if (key[i] < key[j]) return 1;
    return (i > j) - (i < j); /* stable: ties in id order */
}

/* ids sorted by decreasing diameter, ties in id order: a merge sort (stable,
 * N log N also for a continuous size distribution) */
static void sort_by_size(int *id, int *tmp, int n, const double *diam)
{
    if (n < 2) return;
    int h = n / 2;
    sort_by_size(id, tmp, h, diam);
    sort_by_size(id + h, tmp, n - h, diam);
    int a = 0, b = h, k = 0;
    while (a < h && b < n)
        tmp[k++] = cmp_desc(&id[b], &id[a], diam) < 0 ? id[b++] : id[a++];
    while (a < h) tmp[k++] = id[a++];
    while (b < n) tmp[k++] = id[b++];
    for (k = 0; k < n; k++) id[k] = tmp[k];
}

/* slab > 0: centres only at y in [y0 + d/2, y0 + slab - d/2], as
 * insert_positions */
static int insert_positions_mix(int N, const double L[3], double slab,
                                double y0, const double *diam,
                                const int *order, rg_rng *g, rg_vec3 *r)
{
    int ng[3];
    double w[3];
    insert_grid(N, L, diam[order[0]], ng, w);
    size_t ncell = (size_t)ng[0] * (size_t)ng[1] * (size_t)ng[2];
    int *head = malloc(ncell * sizeof *head);
    int *next = malloc((size_t)N * sizeof *next);
    if (!head || !next) {
        free(head);
        free(next);
        return -1;
    }
    for (size_t c = 0; c < ncell; c++) head[c] = -1;
    int status = 0;
    for (int q = 0; q < N && status == 0; q++) {
        int k = order[q], tries = 0;
        for (;;) {
            rg_vec3 p = rgv_make((rgrng_uniform(g) - 0.5) * L[0],
                                 (rgrng_uniform(g) - 0.5) * L[1],
                                 (rgrng_uniform(g) - 0.5) * L[2]);
            if (slab > 0.0)
                p.y = y0 + 0.5 * diam[k] +
                      (p.y / L[1] + 0.5) * (slab - diam[k]);
            int c[3];
            if (grid_near(p, L, ng, w, c, head, next, r, diam, diam[k])) {
                size_t cell = grid_index(c, ng);
                r[k] = p;
                next[k] = head[cell];
                head[cell] = k;
                break;
            }
            if (++tries >= INSERT_TRIES) {
                status = -1;
                break;
            }
        }
    }
    free(head);
    free(next);
    return status;
}

/* Rock-salt lattice: M^3 cubic cells of side a = L/M, sublattice A at the
 * FCC sites, B at the octahedral holes (A shifted by a/2 in x). Like
 * spheres sit a/sqrt 2 apart, A next to B a/2. The largest particles take
 * random sites of A, the rest random sites of B (and of A if B is full). */
static int lattice_positions_mix(int N, double L, const double *diam,
                                 const int *order, rg_rng *g, rg_vec3 *r)
{
    int M = 1;
    while (8 * M * M * M < N) M++;
    int nA = 4 * M * M * M;
    double a = L / M;
    /* the largest diameter on each sublattice: A holds order[0 .. nA-1] */
    double dA = diam[order[0]], dB = N > nA ? diam[order[nA]] : 0.0;
    double slack_AA = a / sqrt(2.0) - dA, slack_AB = 0.5 * a - 0.5 * (dA + dB);
    double slack = slack_AA < slack_AB ? slack_AA : slack_AB;
    if (N <= nA) slack = slack_AA; /* B empty */
    if (!(slack > 1e-12 * a)) return -1;
    int *site = malloc((size_t)nA * sizeof *site);
    if (!site) return -1;
    static const double basis[4][3] = {
        {0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    double jitter = 0.45 * slack / sqrt(3.0);
    for (int sub = 0; sub < 2; sub++) {
        int first = sub == 0 ? 0 : nA, last = sub == 0 ? (N < nA ? N : nA) : N;
        for (int k = 0; k < nA; k++) site[k] = k;
        for (int q = first; q < last; q++) {
            int k = q - first;
            int pick = k + (int)(rgrng_uniform(g) * (nA - k));
            int tmp = site[k];
            site[k] = site[pick];
            site[pick] = tmp;
            int sidx = site[k], b = sidx % 4, cell = sidx / 4;
            int ix = cell % M, iy = (cell / M) % M, iz = cell / (M * M);
            double p[3] = {ix + basis[b][0] + 0.5 * sub, iy + basis[b][1],
                           iz + basis[b][2]};
            double x[3];
            for (int c = 0; c < 3; c++) {
                x[c] = (p[c] + 0.25) * a - 0.5 * L +
                       jitter * (2.0 * rgrng_uniform(g) - 1.0);
                while (x[c] >= 0.5 * L) x[c] -= L;
                while (x[c] < -0.5 * L) x[c] += L;
            }
            r[order[q]] = rgv_make(x[0], x[1], x[2]);
        }
    }
    free(site);
    return 0;
}

/* Growth (for mixtures neither insertion nor the lattice can place):
 * random insertion at diameters lam0 d_i small enough to succeed, then
 * sweeps of Monte Carlo displacements (refused when they overlap at the
 * current sizes) each followed by letting every sphere grow into its free
 * space, lam_i = min(1, min_j (r_ij - lam_j d_j/2) / (d_i/2)), until all
 * have their full size. Each sphere grows on its own, so that the smallest
 * gap of the whole system does not hold the others back (a uniform
 * compression would crawl at large N). */
#define GROW_SWEEPS 20000
#define GROW_CAP_STEP 0.005 /* rise of the size cap */
#define GROW_STALL 1000     /* sweeps without progress: jammed */
#define GROW_PHI0 0.2
#ifndef GROW_FRAC
#define GROW_FRAC 0.5 /* share of its free space a sphere grows into */
#endif

typedef struct {
    int ng;      /* grid cells per side (1: every sphere is a neighbour) */
    double w;    /* cell width >= the largest diameter */
    int *head, *next, *prev, *cell;
} grow_grid;

static int grid_cell(const grow_grid *gr, rg_vec3 p, double L)
{
    int c[3] = {(int)((p.x + 0.5 * L) / gr->w), (int)((p.y + 0.5 * L) / gr->w),
                (int)((p.z + 0.5 * L) / gr->w)};
    for (int a = 0; a < 3; a++) {
        if (c[a] >= gr->ng) c[a] = gr->ng - 1;
        if (c[a] < 0) c[a] = 0;
    }
    return (c[2] * gr->ng + c[1]) * gr->ng + c[0];
}

static void grid_insert(grow_grid *gr, int i, int c)
{
    gr->cell[i] = c;
    gr->prev[i] = -1;
    gr->next[i] = gr->head[c];
    if (gr->head[c] >= 0) gr->prev[gr->head[c]] = i;
    gr->head[c] = i;
}

static void grid_remove(grow_grid *gr, int i)
{
    if (gr->prev[i] >= 0) gr->next[gr->prev[i]] = gr->next[i];
    else gr->head[gr->cell[i]] = gr->next[i];
    if (gr->next[i] >= 0) gr->prev[gr->next[i]] = gr->prev[i];
}

/* The smallest (r_ij - a_j) over the neighbours j != i of a sphere at p,
 * a_j = lam_j d_j / 2 (HUGE_VAL when none is within reach). */
static double free_space(const grow_grid *gr, int i, rg_vec3 p,
                         const rg_vec3 *r, const double *diam,
                         const double *lam, double L)
{
    double best = HUGE_VAL;
    int c = grid_cell(gr, p, L), ng = gr->ng, span = ng == 1 ? 0 : 1;
    int cx = c % ng, cy = (c / ng) % ng, cz = c / (ng * ng);
    for (int dz = -span; dz <= span; dz++)
        for (int dy = -span; dy <= span; dy++)
            for (int dx = -span; dx <= span; dx++) {
                int x = (cx + dx + ng) % ng, y = (cy + dy + ng) % ng,
                    z = (cz + dz + ng) % ng;
                for (int j = gr->head[(z * ng + y) * ng + x]; j >= 0;
                     j = gr->next[j]) {
                    if (j == i) continue;
                    double f = sqrt(dist2_periodic(
                                   p, r[j], (const double[3]){L, L, L})) -
                               0.5 * lam[j] * diam[j];
                    if (f < best) best = f;
                }
            }
    return best;
}

static int grow_positions_mix(int N, double L, const double *diam,
                              const int *order, double phi, rg_rng *g,
                              rg_vec3 *r)
{
    double dmax = diam[order[0]];
    double lam0 = phi > GROW_PHI0 ? cbrt(GROW_PHI0 / phi) : 1.0;
    double *lam = malloc((size_t)N * sizeof *lam);
    double *sd = malloc((size_t)N * sizeof *sd);
    grow_grid gr = {0, 0.0, NULL, NULL, NULL, NULL};
    gr.ng = (int)floor(L / dmax);
    if (gr.ng > 1024) gr.ng = 1024;
    double ngmax = cbrt(2.0 * N) + 1.0;
    if (gr.ng > ngmax) gr.ng = (int)ngmax;
    if (gr.ng < 3) gr.ng = 1;
    gr.w = L / gr.ng;
    size_t ncell = (size_t)gr.ng * (size_t)gr.ng * (size_t)gr.ng;
    gr.head = malloc(ncell * sizeof *gr.head);
    gr.next = malloc((size_t)N * sizeof *gr.next);
    gr.prev = malloc((size_t)N * sizeof *gr.prev);
    gr.cell = malloc((size_t)N * sizeof *gr.cell);
    int st = -1;
    if (!lam || !sd || !gr.head || !gr.next || !gr.prev || !gr.cell) goto done;
    for (int i = 0; i < N; i++) {
        lam[i] = lam0;
        sd[i] = lam0 * diam[i];
    }
    if (insert_positions_mix(N, (const double[3]){L, L, L}, 0.0, 0.0, sd,
                             order, g, r) != 0)
        goto done;
    for (size_t c = 0; c < ncell; c++) gr.head[c] = -1;
    for (int i = 0; i < N; i++) grid_insert(&gr, i, grid_cell(&gr, r[i], L));
    double step = 0.1; /* trial displacement, in units of the own diameter */
    double cap = lam0; /* no sphere grows beyond cap (rising to 1) */
    int last_rise = 0, best_at_cap = 0; /* progress: the last sweep that
                                           raised the cap or the best count */
    for (int sweep = 0; sweep < GROW_SWEEPS && st != 0; sweep++) {
        long acc = 0;
        for (int i = 0; i < N; i++) {
            double h = step * diam[i];
            rg_vec3 p = rgv_make(r[i].x + h * (2.0 * rgrng_uniform(g) - 1.0),
                                 r[i].y + h * (2.0 * rgrng_uniform(g) - 1.0),
                                 r[i].z + h * (2.0 * rgrng_uniform(g) - 1.0));
            double q[3] = {p.x, p.y, p.z};
            for (int a = 0; a < 3; a++) {
                if (q[a] >= 0.5 * L) q[a] -= L;
                if (q[a] < -0.5 * L) q[a] += L;
            }
            p = rgv_make(q[0], q[1], q[2]);
            if (free_space(&gr, i, p, r, diam, lam, L) < 0.5 * lam[i] * diam[i])
                continue;
            grid_remove(&gr, i);
            r[i] = p;
            grid_insert(&gr, i, grid_cell(&gr, p, L));
            acc++;
        }
        /* about a third accepted: steps neither wasted nor timid */
        step *= acc > N / 3 ? 1.1 : 0.9;
        if (step > 0.5) step = 0.5;
        if (step < 1e-4) step = 1e-4;
        int at_cap = 0;
        for (int i = 0; i < N; i++) {
            if (lam[i] < cap) {
                double f = free_space(&gr, i, r[i], r, diam, lam, L);
                double l = f / (0.5 * diam[i]) * (1.0 - 1e-12);
                /* part of the way only: spheres left touching would
                 * refuse most moves and jam */
                double to = lam[i] + GROW_FRAC * (l - lam[i]);
                lam[i] = l >= cap ? cap : to > lam[i] ? to : lam[i];
            }
            at_cap += lam[i] == cap;
        }
        if (at_cap == N && cap == 1.0) st = 0;
        /* all grow together (as in Lubachevsky-Stillinger): the cap rises
         * once nearly every sphere has reached it, so that none is left
         * small in a cavity the others have closed */
        if (at_cap > best_at_cap) best_at_cap = at_cap, last_rise = sweep;
        if (at_cap >= N - N / 50 && cap < 1.0) {
            cap = cap + GROW_CAP_STEP < 1.0 ? cap + GROW_CAP_STEP : 1.0;
            last_rise = sweep;
            best_at_cap = 0;
        }
        /* jammed: no sphere has reached the cap for so long */
        if (sweep - last_rise > GROW_STALL) break;
    }
done:
    free(lam);
    free(sd);
    free(gr.head);
    free(gr.next);
    free(gr.prev);
    free(gr.cell);
    return st;
}

/* The ids 0 .. N-1 by decreasing diameter (NULL when out of memory, with
 * a message), and the spheres' volume. */
static int *size_order(int N, const double *diam, double *vol, char *err,
                       size_t errlen)
{
    int *order = malloc((size_t)N * sizeof *order);
    int *tmp = malloc((size_t)N * sizeof *tmp);
    if (!order || !tmp) {
        free(order);
        free(tmp);
        snprintf(err, errlen, "out of memory for N = %d", N);
        return NULL;
    }
    *vol = 0.0;
    for (int i = 0; i < N; i++) {
        order[i] = i;
        *vol += (M_PI / 6.0) * diam[i] * diam[i] * diam[i];
    }
    sort_by_size(order, tmp, N, diam);
    free(tmp);
    return order;
}

int rgi_positions_mix(int N, const double L[3], const double *diam,
                      rg_rng *g, rg_vec3 *r, char *err, size_t errlen)
{
    double vol;
    int *order = size_order(N, diam, &vol, err, errlen);
    if (!order) return -1;
    double phi = vol / (L[0] * L[1] * L[2]);
    int st = -1, cube = is_cube(L);
    if (phi <= INSERT_PHI_MAX)
        st = insert_positions_mix(N, L, 0.0, 0.0, diam, order, g, r);
    if (st != 0 && cube)
        st = lattice_positions_mix(N, L[0], diam, order, g, r);
    if (st != 0 && cube)
        st = grow_positions_mix(N, L[0], diam, order, phi, g, r);
    free(order);
    if (st != 0 && !cube)
        snprintf(err, errlen,
                 "phi = %.4g is above what random insertion reaches for this "
                 "mixture of N = %d in a box of unequal sides (it places "
                 "spheres up to phi %.2g)", phi, N, INSERT_PHI_MAX);
    else if (st != 0)
        snprintf(err, errlen,
                 "phi = %.4g is above what the initialiser reaches for this "
                 "mixture of N = %d",
                 phi, N);
    return st;
}

int rgi_positions_mix_walls(int N, const double L[3], double LY, double y0,
                            const double *diam, rg_rng *g, rg_vec3 *r,
                            char *err, size_t errlen)
{
    double vol;
    int *order = size_order(N, diam, &vol, err, errlen);
    if (!order) return -1;
    double phi = vol / (L[0] * L[2] * LY);
    int st = -1;
    if (phi <= INSERT_PHI_MAX)
        st = insert_positions_mix(N, L, LY, y0, diam, order, g, r);
    free(order);
    if (st != 0)
        snprintf(err, errlen,
                 "phi = %.4g between walls is above what random insertion "
                 "reaches for this mixture of N = %d (it places spheres up to "
                 "phi %.2g)",
                 phi, N, INSERT_PHI_MAX);
    return st;
}

void rgi_velocities_mix(int N, double T0, const double *mass,
                        const double *inertia, double shear, const rg_vec3 *r,
                        rg_rng *g, rg_vec3 *v, rg_vec3 *w)
{
    rg_vec3 pv = {0, 0, 0}, pw = {0, 0, 0};
    double M = 0.0, I = 0.0;
    for (int i = 0; i < N; i++) {
        /* each at its own equipartition scale: sqrt(T/m), sqrt(T/I) */
        double sv = 1.0 / sqrt(mass[i]), sw = 1.0 / sqrt(inertia[i]);
        v[i] = rgv_make(sv * rgrng_normal(g), sv * rgrng_normal(g),
                        sv * rgrng_normal(g));
        w[i] = rgv_make(sw * rgrng_normal(g), sw * rgrng_normal(g),
                        sw * rgrng_normal(g));
        pv = rgv_axpy(pv, mass[i], v[i]);
        pw = rgv_axpy(pw, inertia[i], w[i]);
        M += mass[i];
        I += inertia[i];
    }
    pv = rgv_scale(pv, 1.0 / M); /* velocity of the centre of mass */
    pw = rgv_scale(pw, 1.0 / I);
    double cv = 0, cw = 0;
    for (int i = 0; i < N; i++) {
        v[i] = rgv_sub(v[i], pv);
        w[i] = rgv_sub(w[i], pw);
        cv += mass[i] * rgv_norm2(v[i]);
        cw += inertia[i] * rgv_norm2(w[i]);
    }
    double fv = cv > 0 ? sqrt(3.0 * N * T0 / cv) : 0.0;
    double fw = cw > 0 ? sqrt(3.0 * N * T0 / cw) : 0.0;
    for (int i = 0; i < N; i++) {
        v[i] = rgv_scale(v[i], fv);
        v[i].x += rgb_flow(shear, r[i].y);
        w[i] = rgv_scale(w[i], fw);
        w[i].z -= 0.5 * shear;
    }
}
