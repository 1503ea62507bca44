/*
 * test_predict.c - unit tests of free-flight event prediction (rgp_).
 *
 * rgp_pair_time is compared with a brute-force search that knows nothing of
 * the quadratic: it walks along the actual relative motion in long double,
 * with steps no longer than the current gap divided by the relative speed
 * (the gap shrinks at most that fast, so no contact is stepped over) and a
 * floor of 1e-7 d/|dv|, then bisects the first bracket. Hits, grazing hits
 * and near misses, receding and overlapping pairs, a cancellation-prone
 * case against a long-double Newton reference, and a pair across the
 * Lees-Edwards boundary (the moving, shifted image) are covered.
 * rgp_wall_time is checked for exact hits, vel = 0 and round-off overshoot.
 */
#include <math.h>
#include <stdint.h>

#include "harness.h"
#include "predict.h"
#include "rng.h"
#include "vec.h"

#define EPS 2.220446049250313e-16
/* INFINITY is a float; cast once so -Wdouble-promotion stays quiet */
#define INF ((double)INFINITY)

/* ---- helpers ---------------------------------------------------------- */

static rg_vec3 rand_normal3(rg_rng *g, double s)
{
    double x = rgrng_normal(g), y = rgrng_normal(g), z = rgrng_normal(g);
    return rgv_make(s * x, s * y, s * z);
}

static rg_vec3 rand_unit(rg_rng *g)
{
    for (;;) {
        rg_vec3 a = rand_normal3(g, 1.0);
        double r = sqrt(rgv_norm2(a));
        if (r > 1e-3) return rgv_scale(a, 1.0 / r);
    }
}

static double vnorm(rg_vec3 a) { return sqrt(rgv_norm2(a)); }

/* A unit vector perpendicular to the unit vector u. */
static rg_vec3 rand_perp(rg_rng *g, rg_vec3 u)
{
    for (;;) {
        rg_vec3 a = rand_unit(g);
        rg_vec3 p = rgv_axpy(a, -rgv_dot(a, u), u);
        double r = vnorm(p);
        if (r > 1e-2) return rgv_scale(p, 1.0 / r);
    }
}

/* Relative motion of j with respect to i, as the brute force sees it.
 * Plain pair: r(t) = dr + dv t. Lees-Edwards: j's image is shifted by
 * delta(t) = (delta0 + shear L t) mod L in x and by L in y; x is periodic,
 * so the nearest x image is taken (which also makes the wrap of delta
 * harmless, as it must be). */
typedef struct {
    long double dr[3]; /* r_j - r_i at t = 0 (without the LE shift) */
    long double dv[3]; /* v_j - v_i (without the LE image velocity) */
    long double d;     /* contact distance */
    int le;            /* 1: j is seen through the sheared y boundary */
    long double L;     /* box side */
    long double delta0;/* shear offset at t = 0, in [0, L) */
    long double shear; /* shear rate */
} motion;

static long double gap_at(const motion *m, long double t)
{
    long double x = m->dr[0] + m->dv[0] * t;
    long double y = m->dr[1] + m->dv[1] * t;
    long double z = m->dr[2] + m->dv[2] * t;
    if (!m->le) return sqrtl(x * x + y * y + z * z) - m->d;
    long double delta = fmodl(m->delta0 + m->shear * m->L * t, m->L);
    y += m->L;
    long double xx = x + delta;
    xx -= m->L * roundl(xx / m->L); /* nearest periodic image in x */
    return sqrtl(xx * xx + y * y + z * z) - m->d;
}

/* First t in [0, tmax] with gap <= 0, or INFINITY. vmax bounds the rate of
 * change of the gap (the relative speed, including the image velocity). */
static double brute_time(const motion *m, long double vmax, long double tmax)
{
    long double hmin = 1e-7L * m->d / vmax;
    long double t = 0.0L, tprev = 0.0L;
    long double gp = gap_at(m, 0.0L);
    if (gp <= 0.0L) return 0.0;
    int found = 0;
    for (long iter = 0; iter < 50000000L && !found; iter++) {
        long double step = gp / vmax;
        if (step < hmin) step = hmin;
        tprev = t;
        t += step;
        if (t > tmax) return INF;
        long double gg = gap_at(m, t);
        if (gg <= 0.0L) found = 1;
        else gp = gg;
    }
    if (!found) return (double)NAN; /* undecided: makes the caller fail */
    /* the gap is convex in t on each image, so [tprev, t] holds one root */
    long double lo = tprev, hi = t;
    for (int k = 0; k < 200 && hi - lo > 0.0L; k++) {
        long double mid = 0.5L * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        if (gap_at(m, mid) > 0.0L) lo = mid;
        else hi = mid;
    }
    return (double)(0.5L * (lo + hi));
}

static motion plain_motion(rg_vec3 dr, rg_vec3 dv, double d)
{
    typedef long double ld;
    motion m = {{(ld)dr.x, (ld)dr.y, (ld)dr.z},
                {(ld)dv.x, (ld)dv.y, (ld)dv.z},
                (ld)d, 0, 0, 0, 0};
    return m;
}

/* Long-double data of the quadratic |dr + dv t|^2 = d^2 for tolerances. */
typedef struct {
    long double a, b, c, disc;
} quad;

static quad quad_of(rg_vec3 dr, rg_vec3 dv, double d2)
{
    long double rx = (long double)dr.x, ry = (long double)dr.y,
                rz = (long double)dr.z;
    long double vx = (long double)dv.x, vy = (long double)dv.y,
                vz = (long double)dv.z;
    quad q;
    q.a = vx * vx + vy * vy + vz * vz;
    q.b = rx * vx + ry * vy + rz * vz;
    q.c = rx * rx + ry * ry + rz * rz - (long double)d2;
    /* b^2 - a c = a d^2 - |dr x dv|^2, free of cancellation */
    long double cx = ry * vz - rz * vy, cy = rz * vx - rx * vz,
                cz = rx * vy - ry * vx;
    q.disc = q.a * (long double)d2 - (cx * cx + cy * cy + cz * cz);
    return q;
}

/* Tolerance on t: the conditioning of the smaller root. An error of
 * eps |dr|^2 |dv|^2 in the discriminant (forming b^2 - a c in double) moves
 * the root by that over 2 a sqrt(disc); the rest is a few ulps of t. */
static double time_tol(rg_vec3 dr, rg_vec3 dv, double d2, double t)
{
    quad q = quad_of(dr, dv, d2);
    double a = (double)q.a;
    double sd = sqrt(fmax((double)q.disc, 0.0));
    double r2 = rgv_norm2(dr);
    double ddisc = 8.0 * EPS * (r2 * a + fabs((double)q.c) * a);
    double tol = 32.0 * EPS * t + 4.0 * EPS * sqrt(d2 / a);
    if (sd > 0.0) tol += ddisc / (2.0 * a * sd);
    return tol;
}

/* An approaching pair at distance r with impact parameter bimp along a
 * random geometry: dv = speed (-cos(a) rhat + sin(a) p), |dr x dv^| = bimp. */
static void make_pair(rg_rng *g, double r, double bimp, double speed,
                      rg_vec3 *dr, rg_vec3 *dv)
{
    rg_vec3 u = rand_unit(g);
    rg_vec3 p = rand_perp(g, u);
    double s = bimp / r;
    double cs = sqrt(1.0 - s * s);
    *dr = rgv_scale(u, r);
    *dv = rgv_scale(rgv_axpy(rgv_scale(u, -cs), s, p), speed);
}

/* ---- pair time against brute force ----------------------------------- */

static void check_against_brute(rg_vec3 dr, rg_vec3 dv, double d, int expect,
                                const char *what, int k, int *bad,
                                double *worst)
{
    double d2 = d * d;
    double t = rgp_pair_time(dr, dv, d2);
    quad q = quad_of(dr, dv, d2);
    long double vmax = sqrtl(q.a);
    long double tmax = 2.0L * fabsl(q.b) / q.a + 10.0L * (long double)d / vmax;
    motion m = plain_motion(dr, dv, d);
    double tb = brute_time(&m, vmax, (long double)tmax);
    if (expect == 0 && !(isinf(t) && isinf(tb))) {
        if (*bad < 5)
            fprintf(stderr, "  %s %d: miss expected, got t=%.17g brute %.17g\n",
                    what, k, t, tb);
        (*bad)++;
        return;
    }
    if (expect == 1) {
        double tol = time_tol(dr, dv, d2, tb);
        double err = fabs(t - tb);
        if (!(err <= tol) || !(t > 0.0)) {
            if (*bad < 5)
                fprintf(stderr, "  %s %d: t=%.17g brute %.17g tol %g\n", what,
                        k, t, tb, tol);
            (*bad)++;
        }
        if (isfinite(err) && err / tol > *worst) *worst = err / tol;
    }
}

/* Hits with impact parameter uniform in [0, d), distances 1.0001 .. 9 d,
 * speeds over three decades, d = 1 and d = 1.9137. */
static void t_random_hits(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x9e3d0001u);
    int bad = 0;
    double worst = 0;
    for (int k = 0; k < 1500; k++) {
        double d = (k % 5 == 4) ? 1.9137 : 1.0;
        double r = d * (1.0001 + 8.0 * rgrng_uniform(&g));
        double bimp = d * 0.9999 * rgrng_uniform(&g);
        double speed = 2.385 * exp(2.0 * rgrng_normal(&g));
        rg_vec3 dr, dv;
        make_pair(&g, r, bimp, speed, &dr, &dv);
        check_against_brute(dr, dv, d, 1, "hit", k, &bad, &worst);
    }
    CHECK(bad == 0, "%d of 1500 hits disagree with brute force", bad);
    fprintf(stderr, "  worst |t - brute| / tol = %.3g\n", worst);
}

/* Grazing hits bimp = d (1 - 10^-k) and near misses bimp = d (1 + 10^-k),
 * k = 2 .. 9. */
static void t_grazing(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x9e3d0002u);
    int bad_hit = 0, bad_miss = 0;
    double worst = 0;
    for (int rep = 0; rep < 40; rep++) {
        for (int k = 2; k <= 9; k++) {
            double ep = pow(10.0, -k) * (1.0 + 0.5 * rgrng_uniform(&g));
            double r = 1.5 + 6.0 * rgrng_uniform(&g);
            double speed = 0.731 + 3.0 * rgrng_uniform(&g);
            rg_vec3 dr, dv;
            make_pair(&g, r, 1.0 - ep, speed, &dr, &dv);
            check_against_brute(dr, dv, 1.0, 1, "graze", k, &bad_hit, &worst);
            make_pair(&g, r, 1.0 + ep, speed, &dr, &dv);
            check_against_brute(dr, dv, 1.0, 0, "near miss", k, &bad_miss,
                                &worst);
        }
    }
    CHECK(bad_hit == 0, "%d grazing hits wrong", bad_hit);
    CHECK(bad_miss == 0, "%d near misses wrong", bad_miss);
    fprintf(stderr, "  worst |t - brute| / tol = %.3g\n", worst);
}

/* Grazes too fine for the brute force, |bimp - d| = 1e-10 .. 1e-16 d: the
 * answer is INFINITY or a time within the (tiny) contact window around the
 * closest approach t* = -b/a, half-width sqrt(disc)/a ~
 * sqrt(2 |1 - bimp/d|) d/|dv| -- never NaN, never negative. */
static void t_extreme_grazing(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x9e3d0009u);
    int bad = 0, nhit = 0, nmiss = 0;
    for (int rep = 0; rep < 50; rep++) {
        for (int k = 10; k <= 16; k++) {
            for (int side = -1; side <= 1; side += 2) {
                double ep = pow(10.0, -k) * (1.0 + rgrng_uniform(&g));
                double r = 1.5 + 6.0 * rgrng_uniform(&g);
                double speed = 0.731 + 3.0 * rgrng_uniform(&g);
                rg_vec3 dr, dv;
                make_pair(&g, r, 1.0 + side * ep, speed, &dr, &dv);
                double t = rgp_pair_time(dr, dv, 1.0);
                double tca = -rgv_dot(dr, dv) / rgv_norm2(dv);
                /* the window of the stored inputs (not of the nominal
                 * bimp, which rounding has moved by ~eps |dr|), widened by
                 * the round-off of b^2 - a c in double */
                quad q = quad_of(dr, dv, 1.0);
                double a = (double)q.a;
                double r2c = rgv_norm2(dr) + fabs((double)q.c);
                double w2 = fmax((double)q.disc, 0.0) + 16.0 * EPS * r2c * a;
                double win = sqrt(w2) / a + 16.0 * EPS * tca;
                if (isinf(t) && t > 0) {
                    nmiss++;
                } else if (t >= 0.0 && fabs(t - tca) <= win) {
                    nhit++;
                } else {
                    if (bad < 5)
                        fprintf(stderr, "  eps %g: t=%.17g t*=%.17g\n",
                                side * ep, t, tca);
                    bad++;
                }
            }
        }
    }
    CHECK(bad == 0, "%d extreme grazes gave NaN, <0 or a time off the window",
          bad);
    fprintf(stderr, "  %d reported hits, %d misses\n", nhit, nmiss);
}

/* Clear misses (bimp in (1.01 d, 4 d)): INFINITY; the brute force agrees. */
static void t_misses(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x9e3d0003u);
    int bad = 0;
    double worst = 0;
    for (int k = 0; k < 500; k++) {
        double r = 4.5 + 4.0 * rgrng_uniform(&g);
        double bimp = 1.01 + 2.99 * rgrng_uniform(&g);
        rg_vec3 dr, dv;
        make_pair(&g, r, bimp, 0.37 + 5.0 * rgrng_uniform(&g), &dr, &dv);
        check_against_brute(dr, dv, 1.0, 0, "miss", k, &bad, &worst);
    }
    CHECK(bad == 0, "%d misses wrong", bad);
}

/* Receding pairs (dr.dv > 0), separated or overlapping, never collide;
 * neither does a pair at relative rest, or one moving exactly sideways
 * (dr.dv = 0) while separated. */
static void t_receding(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x9e3d0004u);
    int bad = 0;
    for (int k = 0; k < 1000; k++) {
        rg_vec3 u = rand_unit(&g);
        double r = (k % 2) ? 1.0 + 5.0 * rgrng_uniform(&g)
                           : 0.5 + 0.4999 * rgrng_uniform(&g); /* overlap */
        rg_vec3 dr = rgv_scale(u, r);
        rg_vec3 dv = rand_normal3(&g, 2.385);
        if (rgv_dot(dr, dv) <= 0.0) dv = rgv_scale(dv, -1.0);
        double t = rgp_pair_time(dr, dv, 1.0);
        if (!isinf(t) || t < 0) bad++;
    }
    CHECK(bad == 0, "%d receding pairs predicted to collide", bad);
    rg_vec3 zero = rgv_make(0, 0, 0);
    CHECK(isinf(rgp_pair_time(rgv_make(2.385, -0.5, 0.25), zero, 1.0)),
          "pair at rest");
    CHECK(isinf(rgp_pair_time(rgv_make(0.0, 1.5, 0.0),
                              rgv_make(0.731, 0.0, -0.2), 1.0)),
          "sideways motion, b = 0");
    CHECK(isinf(rgp_pair_time(rgv_make(0.0, 0.75, 0.0),
                              rgv_make(0.731, 0.0, -0.2), 1.0)),
          "overlapping, b = 0");
}

/* A touching pair that approaches collides now (t = 0); an overlapping
 * approaching pair too; an overlapping receding one is ignored. */
static void t_touching_overlapping(void)
{
    /* exactly representable contact: |dr|^2 == d^2 in double */
    rg_vec3 dv = rgv_make(-2.385, 0.4, 0.1);
    CHECK(rgp_pair_time(rgv_make(1, 0, 0), dv, 1.0) == 0.0, "touching x");
    CHECK(rgp_pair_time(rgv_make(0, -0.75, 0), rgv_make(0.1, 1.3, 0.2),
                        0.5625) == 0.0,
          "touching, d = 0.75");
    CHECK(rgp_pair_time(rgv_make(0.6875, 0.0, 0.0), dv, 1.0) == 0.0,
          "overlapping approaching");
    CHECK(isinf(rgp_pair_time(rgv_make(0.6875, 0.0, 0.0),
                              rgv_scale(dv, -1.0), 1.0)),
          "overlapping receding");
    /* touching along random directions: |dr|^2 - 1 is round-off, so the
     * time must be 0 or round-off small and never negative */
    rg_rng g;
    rgrng_seed(&g, 0x9e3d0005u);
    int bad = 0;
    for (int k = 0; k < 1000; k++) {
        rg_vec3 u = rand_unit(&g);
        rg_vec3 v = rand_normal3(&g, 1.731);
        if (rgv_dot(u, v) >= 0.0) v = rgv_scale(v, -1.0);
        double t = rgp_pair_time(u, v, 1.0);
        double lim = 8.0 * EPS / fabs(rgv_dot(u, v));
        if (!(t >= 0.0 && t <= lim)) bad++;
        /* and deep overlaps approaching: exactly 0 */
        if (rgp_pair_time(rgv_scale(u, 0.5 + 0.49 * rgrng_uniform(&g)), v,
                          1.0) != 0.0)
            bad++;
    }
    CHECK(bad == 0, "%d touching/overlapping pairs not 0", bad);
}

/* Newton from t = 0 on f(t) = c + t (2 b + a t) (convex, f(0) > 0,
 * f'(0) < 0) converges monotonically to the smaller root. a, b, c are
 * formed in long double from the double inputs (c exactly in the cases
 * below), and f is evaluated in this expanded form: evaluating
 * |dr + dv t|^2 - d^2 directly would cancel as badly as the formula under
 * test. */
static long double newton_root(rg_vec3 dr, rg_vec3 dv, long double d2)
{
    quad q = quad_of(dr, dv, 0.0);
    long double c = q.c - d2;
    long double t = 0.0L;
    for (int k = 0; k < 200; k++) {
        long double f = c + t * (2.0L * q.b + q.a * t);
        long double fp = 2.0L * (q.b + q.a * t);
        long double tn = t - f / fp;
        if (!(tn > t)) break; /* monotone: stop when no more progress */
        t = tn;
    }
    return t;
}

/* Contact a hair away, c = |dr|^2 - d^2 exactly representable and tiny
 * relative to |dr|^2 (2^-52 of it): the textbook root (-b - sqrt(disc))/a
 * cancels to 0 or garbage; c / (-b + sqrt(disc)) keeps full precision.
 * Both at d = 1 and at a large scale |dr| = d = 1024. Also a far pair at
 * |dr| = 1000 against the same reference, to the conditioning tolerance. */
static void t_cancellation(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x9e3d0006u);
    const double h = 0x1p-26;
    const rg_vec3 drs[6] = {{1, h, 0},  {0, -1, h},
                            {-h, 0, 1}, {-1, 0, h},
                            {1024, 0, 1.0 / 65536},
                            {0, -1024, -1.0 / 65536}};
    const double d2s[6] = {1, 1, 1, 1, 1048576.0, 1048576.0};
    int bad = 0;
    double worst = 0, worstf = 0;
    for (int k = 0; k < 6; k++) {
        /* check the construction: c is exact and tiny */
        double c = rgv_norm2(drs[k]) - d2s[k];
        CHECK(c > 0.0 && c <= 0x1p-30, "construction %d: c = %g", k, c);
        for (int rep = 0; rep < 50; rep++) {
            rg_vec3 dv = rand_normal3(&g, 2.385);
            if (rgv_dot(drs[k], dv) >= 0.0) dv = rgv_scale(dv, -1.0);
            double t = rgp_pair_time(drs[k], dv, d2s[k]);
            long double tr = newton_root(drs[k], dv, (long double)d2s[k]);
            double rel = (double)(fabsl((long double)t - tr) / tr);
            worst = fmax(worst, rel);
            if (!(t > 0.0) || !(rel <= 16 * EPS)) {
                if (bad < 5)
                    fprintf(stderr, "  case %d: t=%.17g ref %.17Lg rel %g\n", k,
                            t, tr, rel);
                bad++;
            }
        }
    }
    CHECK(bad == 0, "%d near-contact cases lose precision", bad);

    /* far pairs: |dr| = 1000 d, head-on-ish and grazing */
    int badf = 0;
    for (int k = 0; k < 200; k++) {
        rg_vec3 dr, dv;
        double bimp = (k % 2) ? 0.5 * rgrng_uniform(&g)
                              : 1.0 - 1e-4 * rgrng_uniform(&g);
        make_pair(&g, 1000.0 + rgrng_uniform(&g), bimp, 1.3, &dr, &dv);
        double t = rgp_pair_time(dr, dv, 1.0);
        long double tr = newton_root(dr, dv, 1.0L);
        double tol = time_tol(dr, dv, 1.0, (double)tr);
        worstf = fmax(worstf, fabs((double)((long double)t - tr)) / tol);
        if (!(fabs((double)((long double)t - tr)) <= tol)) {
            if (badf < 5)
                fprintf(stderr, "  far %d: t=%.17g ref %.17Lg tol %g\n", k, t,
                        tr, tol);
            badf++;
        }
    }
    CHECK(badf == 0, "%d far pairs off the long-double reference", badf);
    fprintf(stderr, "  near contact worst rel err %.3g; far err/tol %.3g\n",
            worst, worstf);
}

/* Lees-Edwards: i just below the top (y = +L/2), j just above the bottom;
 * j's image sits at r_j + (delta, L, 0) and moves with v_j + (shear L, 0, 0).
 * The prediction from the image dr, dv (minimum over the x images) must
 * match brute force on the actual image motion with delta(t) = (delta0 +
 * shear L t) mod L, including runs where delta wraps before contact. */
static void t_lees_edwards(void)
{
    rg_rng g;
    rgrng_seed(&g, 0x9e3d0007u);
    const double L = 9.3713, shear = 1.0;
    int bad = 0, hits = 0, wraps = 0;
    for (int k = 0; k < 300; k++) {
        rg_vec3 ri = rgv_make(L * (rgrng_uniform(&g) - 0.5),
                              0.5 * L - 0.5 - 1.5 * rgrng_uniform(&g),
                              L * (rgrng_uniform(&g) - 0.5));
        rg_vec3 rj = rgv_make(L * (rgrng_uniform(&g) - 0.5),
                              -0.5 * L + 0.5 + 1.5 * rgrng_uniform(&g),
                              ri.z + 2.0 * (rgrng_uniform(&g) - 0.5));
        rg_vec3 vi = rand_normal3(&g, 1.7);
        rg_vec3 vj = rand_normal3(&g, 1.7);
        vi.y = fabs(vi.y) + 0.2; /* i rises to the top, j sinks: they meet */
        vj.y = -fabs(vj.y) - 0.2;
        double delta0 = L * rgrng_uniform(&g);
        double tmax = 8.0;

        rg_vec3 dv = rgv_sub(rgv_make(vj.x + shear * L, vj.y, vj.z), vi);
        double tp = INF;
        /* the shear drifts the image by up to 12 L in x before tmax, so
         * every x image it can meet in that window is tried */
        for (int kx = -16; kx <= 16; kx++) {
            rg_vec3 dr = rgv_sub(
                rgv_make(rj.x + delta0 + kx * L, rj.y + L, rj.z), ri);
            double t = rgp_pair_time(dr, dv, 1.0);
            if (t < tp) tp = t;
        }
        typedef long double ld;
        motion m = {{(ld)rj.x - (ld)ri.x, (ld)rj.y - (ld)ri.y,
                     (ld)rj.z - (ld)ri.z},
                    {(ld)vj.x - (ld)vi.x, (ld)vj.y - (ld)vi.y,
                     (ld)vj.z - (ld)vi.z},
                    1.0L, 1, (ld)L, (ld)delta0, (ld)shear};
        long double vmax = sqrtl((long double)rgv_norm2(dv));
        double tb = brute_time(&m, vmax, (long double)tmax);
        if (tp > tmax) tp = INF; /* beyond the brute-force window */
        if (isinf(tb) || isinf(tp)) {
            if (!(isinf(tb) && isinf(tp))) {
                if (bad < 5)
                    fprintf(stderr, "  LE %d: predicted %.17g brute %.17g\n", k,
                            tp, tb);
                bad++;
            }
            continue;
        }
        hits++;
        if (delta0 + shear * L * tb >= L) wraps++;
        /* tolerance: brute force works in long double on the unshifted
         * coordinates; the prediction adds delta0 and L in double first */
        double tol = 1e-11 * (1.0 + tb);
        if (!(fabs(tp - tb) <= tol)) {
            if (bad < 5)
                fprintf(stderr, "  LE %d: predicted %.17g brute %.17g\n", k, tp,
                        tb);
            bad++;
        }
    }
    CHECK(bad == 0, "%d Lees-Edwards pairs disagree", bad);
    CHECK(hits >= 50, "only %d LE hits: the test lost its teeth", hits);
    CHECK(wraps >= 5, "only %d LE hits after a wrap of delta", wraps);
    fprintf(stderr, "  LE: %d hits, %d after delta wrapped\n", hits, wraps);
}

/* ---- wall time -------------------------------------------------------- */

static void t_wall_time(void)
{
    /* exact, hand-checked values (dyadic, so exactly representable) */
    CHECK(rgp_wall_time(0.3125, 2.5, -4.0, 4.0) == (4.0 - 0.3125) / 2.5,
          "towards hi");
    CHECK(rgp_wall_time(0.3125, -0.25, -4.0, 4.0) == 17.25, "towards lo");
    CHECK(rgp_wall_time(-4.0, 0.5, -4.0, 4.0) == 16.0, "from lo to hi");
    CHECK(rgp_wall_time(-4.0, -0.5, -4.0, 4.0) == 0.0, "at lo leaving");
    CHECK(rgp_wall_time(4.0, 0.5, -4.0, 4.0) == 0.0, "at hi leaving");
    /* vel = 0: never */
    CHECK(isinf(rgp_wall_time(0.3125, 0.0, -4.0, 4.0)), "vel 0");
    CHECK(isinf(rgp_wall_time(0.3125, -0.0, -4.0, 4.0)), "vel -0");
    CHECK(isinf(rgp_wall_time(0.3125, (double)NAN, -4.0, 4.0)), "vel NaN");
    CHECK(isinf(rgp_wall_time(4.0 + 1e-15, 0.0, -4.0, 4.0)), "vel 0 outside");
    /* past the wall by round-off: 0, never negative */
    double t = rgp_wall_time(4.0 + 4 * EPS * 4.0, 1.3, -4.0, 4.0);
    CHECK(t == 0.0 && !signbit(t), "past hi: %g", t);
    t = rgp_wall_time(-4.0 - 4 * EPS * 4.0, -1.3, -4.0, 4.0);
    CHECK(t == 0.0 && !signbit(t), "past lo: %g", t);
    /* past a wall but moving back in: the far wall */
    t = rgp_wall_time(4.0 + 1e-14, -2.0, -4.0, 4.0);
    CHECK_NEAR(t, (8.0 + 1e-14) / 2.0, 1e-14, "past hi moving down");

    /* random: the hit lands on the wall it moves towards */
    rg_rng g;
    rgrng_seed(&g, 0x9e3d0008u);
    int bad = 0;
    for (int k = 0; k < 10000; k++) {
        double lo = -3.0 * rgrng_uniform(&g) - 0.1;
        double hi = 3.0 * rgrng_uniform(&g) + 0.1;
        double pos = lo + (hi - lo) * rgrng_uniform(&g);
        double vel = 2.385 * rgrng_normal(&g);
        double tw = rgp_wall_time(pos, vel, lo, hi);
        double wall = vel > 0 ? hi : lo;
        double land = pos + vel * tw;
        double tol = 4 * EPS * (fabs(wall) + fabs(pos));
        if (!(tw >= 0.0) || !(fabs(land - wall) <= tol)) bad++;
    }
    CHECK(bad == 0, "%d random wall times wrong", bad);
}

/* The branch-free variant the engine uses gives the very same bits as
 * rgp_pair_time for hits, misses, receding, touching and overlapping pairs. */
static void t_nobranch_equal(void)
{
    rg_rng g;
    rgrng_seed(&g, 4242);
    int diff = 0, n = 0;
    for (int k = 0; k < 200000; k++) {
        double scale = (k % 4 == 0) ? 0.6 : (k % 4 == 1 ? 1.0 : 3.7);
        rg_vec3 dr = rgv_make(scale * (2 * rgrng_uniform(&g) - 1),
                              scale * (2 * rgrng_uniform(&g) - 1),
                              scale * (2 * rgrng_uniform(&g) - 1));
        rg_vec3 dv = rgv_make(rgrng_normal(&g), rgrng_normal(&g),
                              rgrng_normal(&g));
        if (k % 97 == 0) dv = rgv_make(0, 0, 0);
        if (k % 89 == 0) { /* exactly touching */
            double l = sqrt(rgv_norm2(dr));
            dr = rgv_scale(dr, 1.0 / l);
        }
        double a = rgp_pair_time(dr, dv, 1.0);
        double b = rgp_pair_time_nobranch(dr, dv, 1.0);
        n++;
        if (!(a == b || (isinf(a) && isinf(b)))) {
            if (diff < 5)
                fprintf(stderr, "  differ: %.17g vs %.17g\n", a, b);
            diff++;
        }
    }
    CHECK(diff == 0, "%d of %d pairs differ", diff, n);
}

static const rgt_case cases[] = {
    {"random_hits", t_random_hits},
    {"grazing", t_grazing},
    {"extreme_grazing", t_extreme_grazing},
    {"misses", t_misses},
    {"receding", t_receding},
    {"touching_overlapping", t_touching_overlapping},
    {"cancellation", t_cancellation},
    {"lees_edwards", t_lees_edwards},
    {"wall_time", t_wall_time},
    {"nobranch_equal", t_nobranch_equal},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
