/*
 * test_boundary.c - unit tests of the boundaries and free flight (rgb_).
 *
 * The imposed flow and free flight against their formulas (the SSE2 flight
 * bit for bit against the scalar one); the next cell crossing against the
 * three walls' times taken one by one, and the particle on that wall
 * after it; the shell exit on its sphere; the wrap tables, coordinate
 * wraps and their edge (-tiny + L); and the Lees-Edwards rows taken
 * together: adjacent rows' frames differ by the slide, a particle that
 * crosses a row boundary (rgb_row_change) keeps its lab position and
 * velocity, the image offset advances with shear L, and the windows list
 * the cells sim.c's file comment describes.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "boundary.h"
#include "harness.h"
#include "rng.h"
#include "vec.h"

#define INF ((double)INFINITY)

static double uni(rg_rng *g, double lo, double hi)
{
    return lo + (hi - lo) * rgrng_uniform(g);
}

/* x mod L in [0, L) */
static double modL(double x, double L)
{
    double m = fmod(x, L);
    return m < 0.0 ? m + L : m;
}

/* distance of a and b on a circle of length L */
static double circ(double a, double b, double L)
{
    double d = modL(a - b, L);
    return d < L - d ? d : L - d;
}

static void t_flow_flight(void)
{
    CHECK(rgb_flow(2.385, -1.25) == 2.385 * -1.25, "flow %.17g",
          rgb_flow(2.385, -1.25));
    rg_vec3 r = rgv_make(0.3, -1.7, 2.9), v = rgv_make(-0.61, 1.37, 0.05);
    rg_vec3 p = rgb_flight_pos(r, 0.813, v);
    CHECK(p.x == 0.3 + 0.813 * -0.61 && p.y == -1.7 + 0.813 * 1.37 &&
              p.z == 2.9 + 0.813 * 0.05,
          "flight %.17g %.17g %.17g", p.x, p.y, p.z);
    rg_vec3 w = rgb_flight_vel(v, 0.813);
    CHECK(w.x == v.x && w.y == v.y && w.z == v.z, "velocity changed");
#ifdef __SSE2__
    __m128d r2 = _mm_set_pd(r.y, r.x), v2 = _mm_set_pd(v.y, v.x),
            dt = _mm_set_pd(0.813, 0.813);
    double o[2];
    _mm_storeu_pd(o, rgb_flight_pos2(r2, dt, v2));
    CHECK(o[0] == p.x && o[1] == p.y, "SSE2 flight %.17g %.17g", o[0], o[1]);
#endif
}

static void t_crossing(void)
{
    rg_rng g;
    rgrng_seed(&g, 2385);
    /* a box of three sides, each cut into its own number of cells */
    int nc[3] = {7, 4, 9}, bad = 0;
    double L[3] = {9.31, 5.2, 13.7}, w[3];
    for (int k = 0; k < 3; k++) w[k] = L[k] / nc[k];
    for (int n = 0; n < 20000; n++) {
        int idx[3];
        double pos[3], vel[3];
        for (int k = 0; k < 3; k++) {
            idx[k] = (int)(rgrng_uniform(&g) * nc[k]);
            double lo = idx[k] * w[k];
            double hi = idx[k] == nc[k] - 1 ? L[k] : lo + w[k];
            pos[k] = uni(&g, lo, hi);
            vel[k] = rgrng_normal(&g);
        }
        rg_vec3 r = rgv_make(pos[0], pos[1], pos[2]);
        rg_vec3 v = rgv_make(vel[0], vel[1], vel[2]);
        int dir;
        double t = rgb_crossing(idx, &r, &v, w, nc, L, &dir);
        /* the earliest of the axes' own times, and its wall */
        double best = INF;
        int bk = -1;
        for (int k = 0; k < 3; k++) {
            double lo = idx[k] * w[k];
            double hi = idx[k] == nc[k] - 1 ? L[k] : lo + w[k];
            double tk = ((vel[k] > 0.0 ? hi : lo) - pos[k]) / vel[k];
            if (tk < best) best = tk, bk = k;
        }
        int want = 2 * bk + (vel[bk] > 0.0);
        double at = pos[bk] + t * vel[bk];
        double wall = vel[bk] > 0.0 ? (idx[bk] == nc[bk] - 1 ? L[bk]
                                                             : (idx[bk] + 1) * w[bk])
                                    : idx[bk] * w[bk];
        if (t != best || dir != want || fabs(at - wall) > 1e-12 * L[bk]) {
            if (bad < 3)
                fprintf(stderr, "  crossing %.17g (wall %d), want %.17g (%d)\n",
                        t, dir, best, want);
            bad++;
        }
    }
    CHECK(bad == 0, "%d of 20000 crossings wrong", bad);
    int idx0[3] = {2, 3, 4};
    rg_vec3 r0 = rgv_make(3.0, 4.0, 5.5), v0 = rgv_make(0.0, 0.0, 0.0);
    int dir;
    CHECK(isinf(rgb_crossing(idx0, &r0, &v0, w, nc, L, &dir)),
          "a particle at rest crosses");
}

static void t_exit_time(void)
{
    rg_rng g;
    rgrng_seed(&g, 4711);
    double e2 = 0.3 * 0.3;
    int bad = 0;
    for (int n = 0; n < 20000; n++) {
        rg_vec3 dr = rgv_make(uni(&g, -0.17, 0.17), uni(&g, -0.17, 0.17),
                              uni(&g, -0.17, 0.17));
        rg_vec3 v = rgv_make(rgrng_normal(&g), rgrng_normal(&g),
                             rgrng_normal(&g));
        double t = rgb_exit_time(dr, v, e2);
        rg_vec3 at = rgv_axpy(dr, t, v);
        if (!(t > 0.0) || fabs(rgv_norm2(at) - e2) > 1e-12) bad++;
    }
    CHECK(bad == 0, "%d of 20000 exits off the sphere", bad);
    CHECK(rgb_exit_time(rgv_make(0.4, 0.0, 0.0), rgv_make(1.0, 0.0, 0.0),
                        e2) == 0.0,
          "a particle outside its shell leaves later than at once");
    CHECK(isinf(rgb_exit_time(rgv_make(0.1, 0.0, 0.0),
                              rgv_make(0.0, 0.0, 0.0), e2)),
          "a particle at rest leaves");
}

static void t_wraps(void)
{
    int nc = 5, idx[3 * 5 + 4];
    signed char img[3 * 5 + 4];
    rgb_wrap_tables(nc, idx, img);
    for (int cu = -nc - 2; cu <= 2 * nc + 1; cu++) {
        int wr, c = rgb_wrap_cell(idx, img, nc, cu, &wr);
        CHECK(c >= 0 && c < nc && c + wr * nc == cu,
              "cell %d wraps to %d image %d", cu, c, wr);
    }
    double L = 7.25;
    CHECK(rgb_wrap1(-0.5, L) == L - 0.5 && rgb_wrap1(L + 0.25, L) == 0.25 &&
              rgb_wrap1(3.0, L) == 3.0,
          "coordinate wraps");
    rg_vec3 p = rgb_wrap_pos(rgv_make(-1e-300, L, 1.5), (double[3]){L, L, L});
    CHECK(p.x == 0.0 && p.y == 0.0 && p.z == 1.5,
          "position wrap %.17g %.17g %.17g", p.x, p.y, p.z);
    /* each axis by its own side */
    p = rgb_wrap_pos(rgv_make(-0.5, 2.5, 3.5), (double[3]){L, 2.0, 3.0});
    CHECK(p.x == L - 0.5 && p.y == 0.5 && p.z == 0.5,
          "position wrap of a box of three sides %.17g %.17g %.17g", p.x, p.y,
          p.z);
}

/* The rows: frames that differ by the slide, row flows one vrow apart, and
 * a crossing of a row boundary that keeps the lab position and velocity. */
static void t_rows(void)
{
    rg_rng g;
    rgrng_seed(&g, 1913);
    int nc = 6;
    double L = 8.4, w = L / nc, shear = 0.73, vrow = rgb_flow(shear, w);
    int bad = 0;
    for (int n = 0; n < 5000; n++) {
        int kwin = (int)(rgrng_uniform(&g) * 2 * nc);
        double t_ref = uni(&g, -3.0, 0.0), t = uni(&g, 0.0, 1.0 / shear);
        double t0 = t_ref + t;
        double S = rgb_slide(kwin, w, vrow, t0, t_ref);
        double s = rgb_slide(rgb_kslide(kwin, nc), w, vrow, t0, t_ref);
        int cy = (int)(rgrng_uniform(&g) * (nc - 1)); /* a row below the top */
        double o0 = rgb_row_offset(cy, nc, S, L);
        double o1 = rgb_row_offset(cy + 1, nc, S, L);
        if (!(o0 >= 0.0 && o0 < L) || circ(o1 - o0, s, L) > 1e-9) bad++;
        /* each row's frame moves with the flow at its centre: off_cy =
         * u_cy (S / vrow) mod L */
        double u0 = rgb_row_flow(shear, cy, w, L);
        if (circ(o0, u0 * (S / vrow), L) > 1e-9) bad++;
        double flow_step = rgb_row_flow(shear, cy + 1, w, L) -
                           rgb_row_flow(shear, cy, w, L);
        if (fabs(flow_step - vrow) > 1e-12) bad++;
        /* a particle in row cy's frame crosses up into row cy + 1 */
        double x = uni(&g, 0.0, L), vx = rgrng_normal(&g);
        double xlab = rgb_from_row_frame(x, o0, L);
        double vlab = vx + rgb_row_flow(shear, cy, w, L);
        double x1 = x, vx1 = vx;
        int mw = rgb_row_change(&x1, &vx1, 1.0, s, vrow, L);
        double xlab1 = rgb_from_row_frame(x1, o1, L);
        double vlab1 = vx1 + rgb_row_flow(shear, cy + 1, w, L);
        if (!(x1 >= 0.0 && x1 < L) || circ(xlab1, xlab, L) > 1e-9 ||
            fabs(vlab1 - vlab) > 1e-12 || x1 + mw * L - (x - s) > 1e-9 ||
            x1 + mw * L - (x - s) < -1e-9)
            bad++;
        /* and back down */
        double x2 = x1, vx2 = vx1;
        rgb_row_change(&x2, &vx2, -1.0, s, vrow, L);
        if (circ(x2, x, L) > 1e-9 || fabs(vx2 - vx) > 1e-12) bad++;
        /* a lab coordinate into a frame and back */
        double xf = rgb_to_row_frame(xlab, o0, L);
        if (!(xf >= 0.0 && xf < L) || circ(xf, x, L) > 1e-9) bad++;
    }
    CHECK(bad == 0, "%d row checks of 5000 x 6 failed", bad);
}

/* The image offset: nc S mod L, and moving with shear L. */
static void t_offset(void)
{
    int nc = 6;
    double L = 8.4, w = L / nc, shear = 0.73, vrow = rgb_flow(shear, w);
    double S = rgb_slide(9, w, vrow, 0.31, 0.0);
    double d = rgb_shear_offset(nc, S, L);
    CHECK(d >= 0.0 && d < L && fabs(d - modL(nc * S, L)) < 1e-12,
          "offset %.17g, want %.17g", d, modL(nc * S, L));
    double d1 = rgb_offset_after(d, shear, L, 0.5);
    CHECK(fabs(d1 - modL(d + shear * L * 0.5, L)) < 1e-12, "offset after %.17g",
          d1);
    /* one period 1 / shear later the image is where it was */
    double d2 = rgb_offset_after(d, shear, L, 1.0 / shear);
    CHECK(circ(d2, d, L) < 1e-12, "offset after a period %.17g, was %.17g", d2,
          d);
    CHECK(rgb_offset_after(d, shear, L, 0.0) == d, "offset after 0 moved");
}

/* The windows: the own row and rows at rest three cells, a sliding row
 * four cells shifted by the slide (above cx-2-k .. cx+1-k, below cx-1+k ..
 * cx+2+k), an x slab the end cell on its side, xcell one cell. */
static void t_windows(void)
{
    int x0, x1;
    double sx, svx;
    rgb_row_window(4, 0, -1, 1, -1000000, 0.7, 2, 0.5, &x0, &x1, &sx, &svx);
    CHECK(x0 == 3 && x1 == 5 && sx == 0.0 && svx == 0.0, "own row %d..%d",
          x0, x1);
    rgb_row_window(4, 1, -1, 1, -1000000, 0.7, 2, 0.0, &x0, &x1, &sx, &svx);
    CHECK(x0 == 3 && x1 == 5 && sx == 0.0 && svx == 0.0, "row at rest");
    rgb_row_window(4, 1, -1, 1, -1000000, 0.7, 2, 0.5, &x0, &x1, &sx, &svx);
    CHECK(x0 == 0 && x1 == 3 && sx == 0.7 && svx == 0.5,
          "row above %d..%d, shift %g %g", x0, x1, sx, svx);
    rgb_row_window(4, -1, -1, 1, -1000000, 0.7, 2, 0.5, &x0, &x1, &sx, &svx);
    CHECK(x0 == 5 && x1 == 8 && sx == -0.7 && svx == -0.5,
          "row below %d..%d, shift %g %g", x0, x1, sx, svx);
    rgb_row_window(4, 1, 1, 1, -1000000, 0.7, 2, 0.5, &x0, &x1, &sx, &svx);
    CHECK(x0 == 3 && x1 == 3, "x slab above %d..%d", x0, x1);
    rgb_row_window(4, -1, -1, -1, -1000000, 0.7, 2, 0.5, &x0, &x1, &sx, &svx);
    CHECK(x0 == 5 && x1 == 5, "x slab below %d..%d", x0, x1);
    rgb_row_window(4, 1, -1, 1, 9, 0.7, 2, 0.5, &x0, &x1, &sx, &svx);
    CHECK(x0 == 9 && x1 == 9, "one cell %d..%d", x0, x1);
}

static const rgt_case cases[] = {
    {"flow_flight", t_flow_flight}, {"crossing", t_crossing},
    {"exit_time", t_exit_time},     {"wraps", t_wraps},
    {"rows", t_rows},               {"offset", t_offset},
    {"windows", t_windows},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
