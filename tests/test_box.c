/*
 * test_box.c - boxes of three unequal sides (rg_params.box) in the engine.
 *
 * Each check stands on the geometry, not on the engine's own numbers: at
 * every collision the two centres, taken from the public state with the
 * minimum image of each axis's own side, are a diameter apart; at the end
 * no pair of the whole box overlaps (all pairs, every image); every
 * centre lies in the box; an elastic gas keeps its energy; the collision
 * rate of a dilute gas is Enskog's at the density N / (LX LY LZ); a
 * sheared box long along z meets the same collisions on other cells, each
 * at contact through its Lees-Edwards image; gravity's column between
 * walls balances its weight; a given box of the cube's sides is the cube,
 * bit for bit; impossible boxes are refused.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "sim.h"

/* elastic rough spheres in a periodic box of sides b holding N */
static rg_params boxed(int N, double bx, double by, double bz, uint64_t seed)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = N;
    p.shear = 0.0;
    p.seed = seed;
    p.e = 1.0;
    p.beta = 1.0;
    p.box[0] = bx;
    p.box[1] = by;
    p.box[2] = bz;
    p.phi = rgs_box_phi(&p);
    return p;
}

/* d brought to the nearest image of the period L */
static double near_image(double d, double L)
{
    return d - L * floor(d / L + 0.5);
}

/* a - b through the nearest image of each side of the box L, the images
 * across y shifted along x by delta (Lees-Edwards; 0 without shear) */
static rg_vec3 separation(rg_vec3 a, rg_vec3 b, const double L[3],
                          double delta)
{
    double dy = a.y - b.y, k = floor(dy / L[1] + 0.5);
    return rgv_make(near_image(a.x - b.x - k * delta, L[0]), dy - k * L[1],
                    near_image(a.z - b.z, L[2]));
}

static double dist2(rg_vec3 a, rg_vec3 b, const double L[3], double delta)
{
    return rgv_norm2(separation(a, b, L, delta));
}

/* the deepest overlap among all pairs (every axis's nearest image) */
static double overlap(int N, const rg_vec3 *r, const double L[3],
                      double delta)
{
    double over = 0.0;
    for (int i = 0; i < N; i++)
        for (int j = i + 1; j < N; j++) {
            double d2 = dist2(r[i], r[j], L, delta);
            if (d2 < 1.0 && 1.0 - sqrt(d2) > over) over = 1.0 - sqrt(d2);
        }
    return over;
}

static double energy(int N, const rg_vec3 *v, const rg_vec3 *w, double kappa)
{
    double K = 0.0;
    for (int i = 0; i < N; i++)
        K += 0.5 * rgv_norm2(v[i]) + 0.125 * kappa * rgv_norm2(w[i]);
    return K;
}

/* Run n events of the gas p (cell width cell, lists nlist, shear): every
 * collision's pair a diameter apart along the line of centres through its
 * nearest image (Lees-Edwards under shear), every centre in the box, no
 * pair overlapping every 200 events; without shear the energy kept. The
 * collisions' pairs and times into pairs[] / times[] (the first m). */
static void run_box(rg_params p, int n, int m, int *pairs, double *times,
                    const char *what)
{
    char err[256];
    rg_sim *s = NULL;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "%s: %s", what, err);
    if (!s) return;
    int N = p.N;
    double L[3];
    rgs_box(s, L);
    CHECK(L[0] == p.box[0] && L[1] == p.box[1] && L[2] == p.box[2],
          "%s: rgs_box %g %g %g, asked for %g %g %g", what, L[0], L[1], L[2],
          p.box[0], p.box[1], p.box[2]);
    CHECK(rgs_nlist(s) == (p.nlist > 0), "%s: lists %d", what, rgs_nlist(s));
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    rgs_state(s, r, v, w);
    CHECK(overlap(N, r, L, 0.0) < 1e-9, "%s: the first state overlaps by "
          "%.3g", what, overlap(N, r, L, 0.0));
    double K0 = energy(N, v, w, p.kappa), worst = 0.0, wrong = 0.0, over = 0.0;
    int k = 0, outside = 0;
    rg_event ev;
    for (int e = 0; e < n; e++) {
        CHECK(rgs_step(s, &ev) == RG_OK, "%s: step %d: %s", what, e,
              rgs_error(s));
        if (e % 200 == 199) { /* no pair overlaps: no collision missed */
            rgs_state(s, r, NULL, NULL);
            double o = overlap(N, r, L, rgs_shear_offset(s));
            if (o > over) over = o;
        }
        if (ev.kind != RG_EV_COLLISION) continue;
        rgs_state(s, r, NULL, NULL);
        /* the contact's line of centres, r_i - r_j through its image */
        rg_vec3 rij = separation(r[ev.i], r[ev.j], L, rgs_shear_offset(s));
        double d = sqrt(rgv_norm2(rij));
        if (fabs(d - 1.0) > worst) worst = fabs(d - 1.0);
        double dr = sqrt(rgv_norm2(rgv_sub(rij, ev.rij)));
        if (dr > wrong) wrong = dr;
        if (k < m) {
            pairs[2 * k] = ev.i < ev.j ? ev.i : ev.j;
            pairs[2 * k + 1] = ev.i < ev.j ? ev.j : ev.i;
            times[k] = ev.t;
        }
        k++;
        if (k % 2000 == 0)
            for (int i = 0; i < N; i++)
                outside += !(fabs(r[i].x) <= 0.5 * L[0] &&
                             fabs(r[i].y) <= 0.5 * L[1] &&
                             fabs(r[i].z) <= 0.5 * L[2]);
    }
    char msg[256];
    CHECK(rgs_check(s, msg, sizeof msg) == RG_OK, "%s: %s", what, msg);
    CHECK(k > m, "%s: %d collisions in %d events", what, k, n);
    CHECK(worst < 1e-9, "%s: a colliding pair %.3g off contact", what, worst);
    CHECK(wrong < 1e-9, "%s: a collision's line of centres %.3g off the "
          "pair's nearest images", what, wrong);
    CHECK(outside == 0, "%s: %d centres outside the box", what, outside);
    rgs_state(s, r, v, w);
    double o = overlap(N, r, L, rgs_shear_offset(s));
    if (o > over) over = o;
    CHECK(over < 1e-9, "%s: a pair overlaps by %.3g", what, over);
    double K1 = energy(N, v, w, p.kappa);
    CHECK(p.shear > 0.0 || fabs(K1 - K0) < 1e-10 * K0,
          "%s: energy %.17g -> %.17g", what, K0, K1);
    free(r);
    rgs_destroy(s);
}

/* The first of m collisions where two ways (pairs pa, pb and times ta,
 * tb) differ in the pair or the time (beyond 1e-9); -1 if none does */
static int first_differing(const int *pa, const double *ta, const int *pb,
                           const double *tb, int m)
{
    for (int k = 0; k < m; k++)
        if (pb[2 * k] != pa[2 * k] || pb[2 * k + 1] != pa[2 * k + 1] ||
            fabs(tb[k] - ta[k]) > 1e-9 * (1.0 + ta[k]))
            return k;
    return -1;
}

/* One gas of three unequal sides on cells of the automatic width, on
 * wider cells (other counts along each axis) and on neighbour lists: the
 * same collisions at the same times, each at contact. */
static void cells_agree(void)
{
    rg_params p = boxed(500, 9.0, 6.5, 14.0, 11);
    enum { M = 3000 };
    static int pr[3][2 * M];
    static double tm[3][M];
    run_box(p, 40000, M, pr[0], tm[0], "automatic cells");
    p.cell = 2.1;
    run_box(p, 40000, M, pr[1], tm[1], "cells of 2.1");
    p.cell = 0.0;
    p.nlist = 1;
    run_box(p, 40000, M, pr[2], tm[2], "neighbour lists");
    for (int c = 1; c < 3; c++) {
        int bad = first_differing(pr[0], tm[0], pr[c], tm[c], M);
        CHECK(bad < 0, "way %d: collision %d differs (%d-%d at %.17g, not "
              "%d-%d at %.17g)", c, bad, pr[c][2 * (bad > 0 ? bad : 0)],
              pr[c][2 * (bad > 0 ? bad : 0) + 1], tm[c][bad > 0 ? bad : 0],
              pr[0][2 * (bad > 0 ? bad : 0)], pr[0][2 * (bad > 0 ? bad : 0) + 1],
              tm[0][bad > 0 ? bad : 0]);
    }
}

/* Lees-Edwards shear in a box of LX = LY = 9 and LZ of its own: on cells
 * of the automatic width and on wider ones (other windows, other counts
 * along z), the same collisions at the same times, each at contact through
 * its sheared image. */
static void sheared_z_of(int N, double Lz, double cell)
{
    rg_params p = boxed(N, 9.0, 9.0, Lz, 13);
    p.shear = 1.0;
    p.e = 0.9;
    p.beta = 0.0;
    enum { M = 3000 };
    static int pr[2][2 * M];
    static double tm[2][M];
    run_box(p, 40000, M, pr[0], tm[0], "sheared, automatic cells");
    p.cell = cell;
    run_box(p, 40000, M, pr[1], tm[1], "sheared, wider cells");
    /* round-off grows apart along the ways' own arithmetic: compare the
     * first 5 collisions a particle */
    int bad = first_differing(pr[0], tm[0], pr[1], tm[1], 5 * N < M ? 5 * N : M);
    CHECK(bad < 0, "LZ %g: collision %d differs between the cell widths", Lz,
          bad);
}

/* (and short along z: three planes of cells, each at a face) */
static void sheared_long_z(void)
{
    sheared_z_of(600, 15.0, 2.2);
    sheared_z_of(120, 3.7, 1.2);
}

/* A dilute elastic smooth gas in a long flat box: its collision rate per
 * particle, 4 n chi sqrt(pi T) at n = N / (LX LY LZ) (Enskog, d = m = 1). */
static void rate(void)
{
    rg_params p = boxed(300, 48.0, 9.0, 20.0, 5);
    p.beta = -1.0;
    char err[256];
    rg_sim *s = NULL;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "%s", err);
    if (!s) return;
    int N = p.N;
    rg_vec3 *v = malloc((size_t)N * 2 * sizeof *v), *r = v + N;
    rgs_state(s, r, v, NULL);
    double L[3];
    rgs_box(s, L);
    CHECK(overlap(N, r, L, 0.0) < 1e-9, "inserted spheres overlap by %.3g",
          overlap(N, r, L, 0.0));
    double T = 0.0;
    for (int i = 0; i < N; i++) T += rgv_norm2(v[i]) / (3.0 * N);
    rg_event ev;
    uint64_t c0 = rgs_collisions(s);
    double t0 = rgs_time(s);
    while (rgs_collisions(s) - c0 < 60000)
        CHECK(rgs_step(s, &ev) == RG_OK, "%s", rgs_error(s));
    double nu = 2.0 * (double)(rgs_collisions(s) - c0) / N / (rgs_time(s) - t0);
    double phi = p.phi, n = N / (48.0 * 9.0 * 20.0);
    double chi = (1.0 - 0.5 * phi) / pow(1.0 - phi, 3);
    double nu_th = 4.0 * n * chi * sqrt(M_PI * T);
    printf("  collision rate %.5g, Enskog %.5g at n = N / (LX LY LZ)\n", nu,
           nu_th);
    /* 60000 collisions: a relative error of about 0.4 % */
    CHECK(fabs(nu / nu_th - 1.0) < 0.02, "collision rate %g, Enskog %g", nu,
          nu_th);
    free(v);
    rgs_destroy(s);
}

/* The first states of boxes of unequal sides, by each way of placing
 * them: random insertion near its limit (one species, and a binary
 * mixture of diameters 1 and 1.6, which only insertion places there), the
 * FCC lattice of as many cells as each side holds (phi 0.45): no pair
 * overlaps through any image, every centre in the box. */
static void placed(void)
{
    for (int way = 0; way < 3; way++) {
        rg_params p = boxed(way == 2 ? 560 : 380, 10.0, 6.0, 14.0, 21);
        rg_mixture m;
        if (way == 1) {
            p.N = 150;
            rgs_mixture_init(&m, 2, &p);
            m.sp[0].fraction = m.sp[1].fraction = 0.5;
            m.sp[1].diameter = 1.6;
            m.sp[1].mass = 1.6 * 1.6 * 1.6;
            p.mix = &m;
            p.phi = rgs_box_phi(&p);
        }
        char err[256];
        rg_sim *s = NULL;
        CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "way %d: %s", way,
              err);
        if (!s) continue;
        int N = p.N;
        rg_vec3 *r = malloc((size_t)N * sizeof *r);
        rgs_state(s, r, NULL, NULL);
        double L[3], over = 0.0;
        rgs_box(s, L);
        int outside = 0;
        for (int i = 0; i < N; i++) {
            outside += !(fabs(r[i].x) <= 0.5 * L[0] &&
                         fabs(r[i].y) <= 0.5 * L[1] &&
                         fabs(r[i].z) <= 0.5 * L[2]);
            for (int j = i + 1; j < N; j++) {
                double sg = 0.5 * (rgs_diameter(s, i) + rgs_diameter(s, j));
                double d = sqrt(dist2(r[i], r[j], L, 0.0));
                if (sg - d > over) over = sg - d;
            }
        }
        printf("  way %d: N %d, phi %.3f, deepest overlap %.3g\n", way, N,
               p.phi, over);
        CHECK(over < 1e-9 && outside == 0,
              "way %d: overlap %.3g, %d centres outside", way, over, outside);
        free(r);
        rgs_destroy(s);
    }
}

/* Elastic smooth spheres between flat elastic walls under gravity in a box
 * of unequal sides: the walls' impulse along y balances the weight and
 * the momentum's change, energy with the potential is kept, every centre
 * stays between the walls and in x and z within its own sides. */
static void walls_column(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 400;
    p.shear = 0.0;
    p.seed = 3;
    p.e = 1.0;
    p.beta = -1.0;
    p.walls = RG_WALLS_FLAT;
    p.gravity = 0.4;
    p.box[0] = 14.0;
    p.box[1] = 12.0;
    p.box[2] = 9.0;
    p.phi = rgs_box_phi(&p);
    char err[256];
    rg_sim *s = NULL;
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "%s", err);
    if (!s) return;
    int N = p.N;
    double L[3];
    rgs_box(s, L);
    CHECK(L[0] == 14.0 && L[1] == 12.0 && L[2] == 9.0 && rgs_LY(s) == 12.0,
          "box %g %g %g, height %g", L[0], L[1], L[2], rgs_LY(s));
    rg_vec3 *r = malloc((size_t)N * 3 * sizeof *r), *v = r + N, *w = r + 2 * N;
    rgs_state(s, r, v, w);
    double y0 = rgs_floor_y(s), t0 = rgs_time(s), E0 = 0.0, Py0 = 0.0;
    for (int i = 0; i < N; i++) {
        E0 += 0.5 * rgv_norm2(v[i]) + p.gravity * (r[i].y - y0);
        Py0 += v[i].y;
    }
    double J = 0.0;
    int bad = 0;
    rg_event ev;
    for (int k = 0; k < 150000; k++) {
        CHECK(rgs_step(s, &ev) == RG_OK, "step %d: %s", k, rgs_error(s));
        if (ev.kind == RG_EV_WALL) J += ev.impulse.y;
        if (k % 15000 == 14999) {
            rgs_state(s, r, NULL, NULL);
            for (int i = 0; i < N; i++)
                bad += !(r[i].y - y0 >= 0.5 - 1e-9 &&
                         r[i].y - y0 <= 12.0 - 0.5 + 1e-9 &&
                         fabs(r[i].x) <= 7.0 && fabs(r[i].z) <= 4.5);
            rgs_rebase(s);
        }
    }
    rgs_state(s, r, v, w);
    double E1 = 0.0, Py1 = 0.0;
    for (int i = 0; i < N; i++) {
        E1 += 0.5 * rgv_norm2(v[i]) + p.gravity * (r[i].y - y0);
        Py1 += v[i].y;
    }
    double weight = N * p.gravity * (rgs_time(s) - t0);
    double bal = J - weight - (Py1 - Py0);
    CHECK(fabs(bal) < 1e-9 * weight, "impulse %g - weight %g - dP %g = %g", J,
          weight, Py1 - Py0, bal);
    CHECK(fabs(E1 - E0) < 1e-9 * E0, "energy with the potential %.17g -> %.17g",
          E0, E1);
    CHECK(bad == 0, "%d centres outside the walls or the box", bad);
    char msg[256];
    CHECK(rgs_check(s, msg, sizeof msg) == RG_OK, "%s", msg);
    free(r);
    rgs_destroy(s);
}

/* The distance from a point (engine x in [0, Lx), height h above the
 * wall's plane, z in [0, Lz)) to the nearest centre of a lattice of bumps
 * of diameter 1 on sides Lx by Lz (bump.h's lattice, built here from its
 * definition): nx = floor(Lx) a row at sx = Lx / nx; square rows floor(Lz),
 * hexagonal the even number 2 floor(Lz / (sx sqrt 3)) with odd rows
 * offset by sx / 2; the lattice moved by shift along x. */
static double bump_dist(double x, double h, double z, double Lx, double Lz,
                        int hex, double shift)
{
    int nx = (int)floor(Lx), nz = (int)floor(Lz);
    double sx = Lx / nx;
    if (hex) nz = 2 * (int)floor(Lz / (sx * sqrt(3.0)));
    double sz = Lz / nz, best = HUGE_VAL;
    for (int j = 0; j < nz; j++)
        for (int i = 0; i < nx; i++) {
            double bx = i * sx + (hex && (j & 1) ? 0.5 * sx : 0.0) + shift;
            double dx = near_image(x - bx, Lx), dz = near_image(z - j * sz, Lz);
            double d = sqrt(dx * dx + h * h + dz * dz);
            if (d < best) best = d;
        }
    return best;
}

/* Inelastic rough spheres between moving bumpy walls of unequal x and z
 * sides (square and hexagonal bumps): the engine's invariants over many
 * events, and at every wall contact the sphere a contact distance (1)
 * from the nearest bump of the lattice the sides make. */
static void bumpy_rect(void)
{
    for (int hex = 0; hex < 2; hex++) {
        rg_params p;
        rgs_params_default(&p);
        p.N = 300;
        p.shear = 0.0;
        p.seed = 9;
        p.e = 0.9;
        p.beta = 0.3;
        p.walls = RG_WALLS_BUMPY;
        p.wall_speed = 2.0;
        p.wall_bump_lattice = hex;
        p.box[0] = 15.5;
        p.box[1] = 10.0;
        p.box[2] = 8.3;
        p.phi = rgs_box_phi(&p);
        char err[256], msg[256];
        rg_sim *s = NULL;
        CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "%s", err);
        if (!s) continue;
        rg_event ev;
        uint64_t nw = 0;
        double worst = 0.0, LY = rgs_LY(s), y0 = rgs_floor_y(s);
        rg_vec3 *r = malloc((size_t)p.N * sizeof *r);
        for (int k = 0; k < 60000; k++) {
            CHECK(rgs_step(s, &ev) == RG_OK, "step %d: %s", k, rgs_error(s));
            if (k % 6000 == 5999)
                CHECK(rgs_check(s, msg, sizeof msg) == RG_OK, "%s: %s",
                      hex ? "hex" : "square", msg);
            if (ev.kind != RG_EV_WALL) continue;
            nw++;
            rgs_state(s, r, NULL, NULL);
            int top = ev.image == 1;
            /* the floor's bumps move at -U/2, the ceiling's at +U/2 */
            double shift = (top ? 0.5 : -0.5) * p.wall_speed * ev.t;
            double h = r[ev.i].y - y0 - (top ? LY : 0.0);
            double d = bump_dist(r[ev.i].x + 0.5 * p.box[0], h,
                                 r[ev.i].z + 0.5 * p.box[2], p.box[0],
                                 p.box[2], hex, shift);
            if (fabs(d - 1.0) > worst) worst = fabs(d - 1.0);
        }
        CHECK(nw > 1000, "%llu wall contacts", (unsigned long long)nw);
        CHECK(worst < 1e-9, "%s: a wall contact %.3g off the nearest bump",
              hex ? "hex" : "square", worst);
        free(r);
        rgs_destroy(s);
    }
}

/* Two gases' states after n events, bit for bit */
static int same_run(const rg_params *a, const rg_params *b, int n)
{
    char err[256];
    rg_sim *s = NULL, *t = NULL;
    if (rgs_create(a, &s, err, sizeof err) != RG_OK ||
        rgs_create(b, &t, err, sizeof err) != RG_OK) {
        fprintf(stderr, "  %s\n", err);
        rgs_destroy(s);
        return 0;
    }
    rg_event ev;
    for (int k = 0; k < n; k++) {
        if (rgs_step(s, &ev) != RG_OK || rgs_step(t, &ev) != RG_OK) break;
    }
    int N = a->N;
    rg_vec3 *x = malloc((size_t)N * 6 * sizeof *x), *y = x + 3 * N;
    rgs_state(s, x, x + N, x + 2 * N);
    rgs_state(t, y, y + N, y + 2 * N);
    int same = memcmp(x, y, (size_t)N * 3 * sizeof *x) == 0 &&
               rgs_collisions(s) == rgs_collisions(t);
    free(x);
    rgs_destroy(s);
    rgs_destroy(t);
    return same;
}

/* A box given with the sides of the default cube (between walls, L by
 * L - gap by L) is that cube, bit for bit. */
static void cube_same(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 500;
    p.phi = 0.1;
    p.shear = 0.0;
    rg_params q = p;
    double L = rgs_box_side_params(&p);
    q.box[0] = q.box[1] = q.box[2] = L;
    CHECK(same_run(&p, &q, 20000), "a periodic cube given as a box differs");
    p.walls = q.walls = RG_WALLS_FLAT;
    p.gravity = q.gravity = 0.2;
    L = rgs_box_side_params(&p);
    q.box[0] = q.box[2] = L;
    q.box[1] = L - rgs_wall_gap_params(&p);
    q.phi = rgs_box_phi(&q);
    CHECK(fabs(q.phi / p.phi - 1.0) < 1e-12, "walled cube's phi %.17g, %.17g",
          q.phi, p.phi);
    q.phi = p.phi;
    CHECK(same_run(&p, &q, 20000), "a walled cube given as a box differs");
}

static void refused_one(const rg_params *p, const char *want)
{
    char err[256] = "";
    rg_sim *s = NULL;
    rg_status st = rgs_create(p, &s, err, sizeof err);
    CHECK(st == RG_ERR_PARAM && strstr(err, want) && !strchr(err, '\n'),
          "want an error naming '%s', got %d '%s'", want, (int)st, err);
    rgs_destroy(s);
}

/* Impossible boxes: one line each, naming the problem. */
static void refused(void)
{
    rg_params p = boxed(400, 10.0, 8.0, 12.0, 1);
    rg_params q = p;
    q.phi *= 1.01;
    refused_one(&q, "does not match");
    q = p;
    q.box[2] = 0.0;
    refused_one(&q, "box-z");
    q = p;
    q.shear = 1.0;
    refused_one(&q, "x and y sides must be equal");
    q = boxed(20, 10.0, 2.5, 12.0, 1);
    refused_one(&q, "box-y");
    q = boxed(20, 10.0, 1.5, 12.0, 1);
    q.walls = RG_WALLS_FLAT;
    q.phi = rgs_box_phi(&q);
    refused_one(&q, "apart");
    q = boxed(40, 1.5, 10.0, 12.0, 1);
    q.walls = RG_WALLS_BUMPY;
    q.wall_bump_d = 1.0;
    q.phi = rgs_box_phi(&q);
    refused_one(&q, "box-x");
}

static const rgt_case cases[] = {
    {"cells_agree", cells_agree},
    {"rate", rate},
    {"placed", placed},
    {"sheared_long_z", sheared_long_z},
    {"walls_column", walls_column},
    {"bumpy_rect", bumpy_rect},
    {"cube_same", cube_same},
    {"refused", refused},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
