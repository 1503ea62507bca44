/*
 * test_collapse3.c - the inelastic collapse of a light sphere between two
 * heavy ones: why a 1:4 binary (masses 1:64) at phi 0.3 stops at
 * its start with "inelastic collapse ... time has stopped". Not a false
 * alarm of the detector: the engine's collisions pile up at one instant
 * exactly when the theory of the three-body problem says they must.
 *
 * Theory (independent of the engine): three spheres on a line, masses M,
 * m, M, the light one in the middle, smooth. With a, b the closing rates
 * of the left and right gaps, a collision on the left maps (a, b) to
 * (-e a, b + c a), one on the right to (a + c b, -e b), c = (1 + e) M /
 * (M + m). Two collisions in turn are the matrix [[-e, -e c], [c, c^2 - e]]
 * of trace c^2 - 2e and determinant e^2: the sequence goes on for ever
 * (collapse, in a finite time) when its eigenvalues are real, c^2 >= 4e,
 * and ends after finitely many collisions when they are complex. Equal
 * masses give the classic e_c = 7 - 4 sqrt(3) (Bernu & Mazighi 1990);
 * M/m = 64 gives e_c = 0.7025, and heavy spheres held by their neighbours
 * (M -> infinity: c = 1 + e) collapse at any e < 1, which is what happens
 * to the small spheres caged by big ones in the dense binary.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "sim.h"

/* The critical e of masses M, m, M: the root of (1 + e) r = 2 sqrt(e),
 * r = M / (M + m), below which the three collapse. */
static double e_critical(double M, double m)
{
    double r = M / (M + m);
    double s = (1.0 - sqrt(1.0 - r * r)) / r; /* sqrt(e_c) */
    return s * s;
}

/* Three spheres on the x axis, big (d 4, m 64), small (d 1, m 1), big,
 * the bigs approaching at unit speed: collisions among them until the
 * bigs separate or n_max collisions; *span the time of the last 90 % of
 * them. Returns the collisions. */
static long three_body(double e, long n_max, double *span, int *separated)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 3;
    p.phi = 0.001;
    p.shear = 0.0;
    p.e = e;
    p.beta = -1.0; /* smooth */
    rg_mixture mx;
    rgs_mixture_init(&mx, 2, &p);
    mx.sp[0].count = 1; /* id 0: the small one */
    mx.sp[1].count = 2;
    mx.sp[1].diameter = 4.0;
    mx.sp[1].mass = 64.0;
    p.mix = &mx;
    rg_vec3 r[3] = {{0.2, 0, 0}, {-3.0, 0, 0}, {3.4, 0, 0}};
    rg_vec3 v[3] = {{0, 0, 0}, {1.0, 0, 0}, {-1.0, 0, 0}};
    rg_vec3 w[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    rg_sim *s = NULL;
    char err[300];
    CHECK(rgs_create_state(&p, r, v, w, &s, err, sizeof err) == RG_OK, "%s", err);
    if (!s) return 0;
    CHECK(rgs_diameter(s, 1) == 4.0 && rgs_mass(s, 0) == 1.0, "the table");
    long n = 0;
    double t_mark = NAN, t_last = NAN;
    *separated = 0;
    rg_event ev;
    for (long k = 0; k < 50 * n_max && n < n_max; k++) {
        if (rgs_step(s, &ev) != RG_OK) break;
        if (ev.kind != RG_EV_COLLISION) continue;
        n++;
        t_last = ev.t;
        if (n == n_max / 10) t_mark = ev.t;
        /* after each collision: are the bigs moving apart with the small
         * one no longer between closing gaps? */
        rg_vec3 rr[3], vv[3], ww[3];
        rgs_state(s, rr, vv, ww);
        if (vv[1].x <= vv[0].x && vv[0].x <= vv[2].x) {
            *separated = 1;
            break;
        }
    }
    *span = t_last - t_mark;
    rgs_destroy(s);
    return n;
}

static void t_theory(void)
{
    CHECK_NEAR(e_critical(1, 1), 7.0 - 4.0 * sqrt(3.0), 1e-14,
               "equal masses: e_c = 7 - 4 sqrt(3)");
    double ec = e_critical(64, 1);
    fprintf(stderr, "  M/m = 64: e_c = %.4f\n", ec);
    CHECK(ec > 0.70 && ec < 0.705, "e_c(64) = %.5f", ec);
}

/* Above e_c the three part after a few collisions; below it the engine's
 * collisions pile up at one instant (what the collapse detector sees). */
static void t_engine(void)
{
    double ec = e_critical(64, 1), span;
    int sep;
    long n = three_body(ec + 0.02, 20000, &span, &sep);
    fprintf(stderr, "  e = %.3f: %ld collisions, separated %d\n", ec + 0.02,
            n, sep);
    CHECK(sep && n < 200, "above e_c: %ld collisions, separated %d", n, sep);
    n = three_body(ec - 0.02, 20000, &span, &sep);
    fprintf(stderr, "  e = %.3f: %ld collisions, separated %d, the last 90 %% "
            "in %.3g\n", ec - 0.02, n, sep, span);
    CHECK(!sep && n == 20000, "below e_c: %ld collisions, separated %d", n, sep);
    CHECK(span < 1e-9, "below e_c: the last collisions took %.3g", span);
    n = three_body(0.9, 20000, &span, &sep);
    CHECK(sep, "e = 0.9, free heavy spheres: no collapse (%ld collisions)", n);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"theory", t_theory},
        {"engine", t_engine},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
