/*
 * test_visco.c - the viscoelastic contact law (law_visco.c, docs/
 * viscoelastic.md) against the contact it stands for, the invariants of a
 * collision, and its free-cooling law; and the law table's choice.
 *
 * - The table picks the viscoelastic row for visco > 0, Walton's for a
 *   finite mu, constant beta otherwise; rgs_params_check refuses visco
 *   with friction, with a mixture and below 0.
 * - e -> 1 as the impact speed g -> 0, as 1 - C_1 b g^(1/5) (C_1 in
 *   closed form); e falls with g and stays at e(delta = 1) beyond.
 * - The series against the contact itself: two unit masses under Hertz's
 *   force plus the viscoelastic dissipative force, integrated here by RK4
 *   (in the time s with dt = sqrt(xi) ds, where the contact is a smooth
 *   polynomial system), to the series' truncation accuracy for delta <=
 *   0.5; the integration alone gives C_1 of the closed form.
 * - A sphere meeting a flat wall: the engine's wall contacts against the
 *   same contact with the wall's R_eff = R and m_eff = m.
 * - Each collision (random states, spins, tangential parts) conserves
 *   momentum and angular momentum, has n.g' = -e(|g_n|) n.g and g_t' =
 *   -beta g_t, and its reported dE, dE_n, dE_t are those of the states.
 * - Free cooling of smooth viscoelastic spheres: T ~ t^(-5/3) at late
 *   times (Schwager & Poeschel 1998), against Haff's t^(-2) for constant e
 *   in the same run length; each within 10 %.
 * - Rough viscoelastic spheres (beta 0): theta/T is no constant but
 *   follows the constant-e cooling state's value at the e of the moment.
 * Seeds are fixed; each case prints what it measured. About 2 s at -O2.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "law.h"
#include "run.h"
#include "sim.h"
#include "stats.h"
#include "vec.h"

/* the first coefficient, Gamma(3/5) sqrt(pi) / (2^(1/5) 5^(2/5) Gamma(21/10)) */
static double c1(void)
{
    return tgamma(0.6) * sqrt(M_PI) /
           (pow(2.0, 0.2) * pow(5.0, 0.4) * tgamma(2.1));
}

static rg_law law_of(double visco, double beta, double kappa, double mu)
{
    rg_params p;
    rgs_params_default(&p);
    p.visco = visco;
    p.beta = beta;
    p.kappa = kappa;
    p.mu = mu;
    rg_law law;
    rgl_choose(&p, &law);
    return law;
}

/* e of a head-on impact at normal speed g, through the law */
static double law_e(const rg_law *law, double g)
{
    rg_vec3 n = rgv_make(1.0, 0.0, 0.0);
    rg_vec3 vi = rgv_make(-0.5 * g, 0.0, 0.0), vj = rgv_make(0.5 * g, 0.0, 0.0);
    rg_vec3 wi = rgv_make(0.0, 0.0, 0.0), wj = wi;
    rg_collision out;
    law->collide(law, n, &vi, &vj, &wi, &wj, &out);
    return (vi.x - vj.x) / g;
}

static void t_table(void)
{
    rg_law a = law_of(0.3, 0.0, 0.4, HUGE_VAL), b = law_of(0.0, 0.0, 0.4, 0.5),
           c = law_of(0.0, 0.0, 0.4, HUGE_VAL);
    CHECK(strcmp(a.name, "viscoelastic") == 0, "visco > 0: %s", a.name);
    CHECK(strcmp(b.name, "Walton friction") == 0, "finite mu: %s", b.name);
    CHECK(strcmp(c.name, "constant beta") == 0, "neither: %s", c.name);
    CHECK(a.k[0] == 0.3, "b = %g", a.k[0]);
    rg_params p;
    rgs_params_default(&p);
    CHECK(p.visco == 0.0, "default visco %g", p.visco);
    char err[200];
    p.visco = 0.3;
    CHECK(rgs_params_check(&p, err, sizeof err) == RG_OK, "%s", err);
    p.mu = 0.5;
    CHECK(rgs_params_check(&p, err, sizeof err) == RG_ERR_PARAM,
          "visco with friction accepted");
    printf("  visco with mu: %s\n", err);
    p.mu = HUGE_VAL;
    p.visco = -0.1;
    CHECK(rgs_params_check(&p, err, sizeof err) == RG_ERR_PARAM,
          "visco < 0 accepted");
    rg_mixture m;
    p.visco = 0.3;
    rgs_mixture_init(&m, 2, &p);
    p.mix = &m;
    CHECK(rgs_params_check(&p, err, sizeof err) == RG_ERR_PARAM,
          "visco with a mixture accepted");
}

static void t_elastic_limit(void)
{
    const double b = 0.2385;
    rg_law law = law_of(b, 0.0, 0.4, HUGE_VAL);
    CHECK(law_e(&law, 1e-300) == 1.0, "e(1e-300) = %.17g", law_e(&law, 1e-300));
    double prev = 1.0, worst = 0.0;
    for (double g = 1e-15; g < 1e3; g *= 3.7) {
        double e = law_e(&law, g), d = b * pow(g, 0.2);
        CHECK(e < prev || d > 1.0, "e not falling at g %g: %.17g", g, e);
        CHECK(e > 0.0 && e < 1.0, "e(%g) = %g", g, e);
        if (d < 0.1) { /* 1 - e = C_1 d - C_2 d^2 + ..., C_2 / C_1 = 0.69 */
            double r = (1.0 - e) / (c1() * d) - 1.0;
            CHECK(fabs(r) <= 0.7 * d, "g %g: (1 - e) / (C1 delta) - 1 = %g",
                  g, r);
            if (fabs(r) > worst) worst = fabs(r);
        }
        prev = e;
    }
    double e1 = law_e(&law, pow(1.0 / b, 5.0)), e2 = law_e(&law, 1e6);
    CHECK(fabs(e2 - e1) <= 1e-15, "beyond delta 1: %.17g vs %.17g", e2, e1);
    printf("  C1 = %.10f; delta = 1: e = %.6f, held beyond\n", c1(), e1);
}

/* ------------------------------------------------------------------ */
/* the contact, integrated                                             */

typedef struct {
    double alpha, A; /* rho / m_eff, the dissipative constant */
} contact;

/* u = sqrt(xi), w = dxi/dt, in the time s with dt = u ds:
 * du/ds = w / 2, dw/ds = -alpha u (u^3 + (3/2) A u w) */
static void rhs(const contact *c, double u, double w, double *du, double *dw)
{
    *du = 0.5 * w;
    *dw = -c->alpha * u * (u * u * u + 1.5 * c->A * u * w);
}

static void rk4(const contact *c, double *u, double *w, double h)
{
    double a1, b1, a2, b2, a3, b3, a4, b4;
    rhs(c, *u, *w, &a1, &b1);
    rhs(c, *u + 0.5 * h * a1, *w + 0.5 * h * b1, &a2, &b2);
    rhs(c, *u + 0.5 * h * a2, *w + 0.5 * h * b2, &a3, &b3);
    rhs(c, *u + h * a3, *w + h * b3, &a4, &b4);
    *u += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    *w += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
}

/* e of the contact at impact speed g: from xi = 0 until it closes again */
static double contact_e(const contact *c, double g)
{
    /* the contact's time and length scales, tau = (alpha g^(1/2))^(-2/5),
     * L = g tau, make a step of 1/1000 of the scaled time */
    double tau = pow(c->alpha * sqrt(g), -0.4), L = g * tau;
    double h = 1e-3 * tau / sqrt(L);
    double u = 0.0, w = g;
    for (long n = 0; n < 1000000; n++) {
        double u0 = u, w0 = w;
        rk4(c, &u, &w, h);
        if (n > 10 && u <= 0.0) { /* back, then Newton steps onto u = 0 */
            u = u0, w = w0;
            for (int it = 0; it < 8; it++) rk4(c, &u, &w, -2.0 * u / w);
            return -w / g;
        }
    }
    return (double)NAN;
}

static void t_series_vs_contact(void)
{
    /* two unit masses, m_eff = 1/2; b = A kappa_B^(2/5) with kappa_B =
     * (3/2)^(5/2) rho / m_eff */
    const double rho = 2385.0, A = 6.73e-3;
    contact c = {rho / 0.5, A};
    double b = A * pow(pow(1.5, 2.5) * c.alpha, 0.4);
    rg_law law = law_of(b, 0.0, 0.4, HUGE_VAL);
    /* the integration alone: (1 - e) / delta = C_1 - C_2 delta + ... */
    double d0 = 1e-4, g0 = pow(d0 / b, 5.0);
    double c1_int = (1.0 - contact_e(&c, g0)) / d0 + 0.79826658 * d0;
    printf("  b = %.6f; C1 from the integration %.9f, closed form %.9f\n", b,
           c1_int, c1());
    CHECK_NEAR(c1_int, c1(), 1e-6, "C1 of the integrated contact");
    const double deltas[] = {0.003, 0.01, 0.03, 0.1, 0.2, 0.3, 0.4, 0.5};
    for (size_t k = 0; k < sizeof deltas / sizeof deltas[0]; k++) {
        double d = deltas[k], g = pow(d / b, 5.0);
        double ec = contact_e(&c, g), el = law_e(&law, g);
        /* the first term left out is about 0.023 delta^11 */
        double tol = 2.0 * 0.0229 * pow(d, 11.0) + 1e-9;
        printf("  delta %.3f (g %.4g): contact %.12f, series %.12f, "
               "diff %+.2e (tol %.1e)\n",
               d, g, ec, el, el - ec, tol);
        CHECK(fabs(el - ec) <= tol, "delta %g: %.15g vs %.15g", d, el, ec);
    }
}

/* A sphere meeting a flat wall of its own material: the contact is that of
 * two spheres with R_eff = R and m_eff = m (against R/2 and m/2), so rho
 * grows by sqrt(2) and alpha = rho / m_eff is that of the pair over
 * sqrt(2). The restitution of the engine's wall contacts, from their
 * impulses, against this contact integrated. */
static void t_wall_contact(void)
{
    const double rho = 2385.0, A = 6.73e-3;
    contact pair = {rho / 0.5, A}, wall = {rho * sqrt(2.0), A};
    double b = A * pow(pow(1.5, 2.5) * pair.alpha, 0.4);
    double bw = A * pow(pow(1.5, 2.5) * wall.alpha, 0.4);
    rg_params p;
    rgs_params_default(&p);
    p.N = 200;
    p.phi = 0.05;
    p.shear = 0.0;
    p.seed = 5;
    p.visco = b;
    p.beta = -1.0;
    p.walls = RG_WALLS_FLAT;
    rg_sim *s = NULL;
    char err[256];
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "%s", err);
    if (!s) return;
    int seen = 0;
    double worst = 0.0;
    rg_event ev;
    for (long k = 0; k < 200000 && seen < 40; k++) {
        if (rgs_step(s, &ev) != RG_OK) {
            CHECK(0, "step %ld: %s", k, rgs_error(s));
            break;
        }
        if (ev.kind != RG_EV_WALL) continue;
        double g = fabs(ev.gn), d = bw * pow(g, 0.2);
        if (d > 0.5 || d < 0.05) continue;
        seen++;
        double e = fabs(ev.impulse.y) / g - 1.0, ec = contact_e(&wall, g);
        double tol = 2.0 * 0.0229 * pow(d, 11.0) + 1e-9;
        if (fabs(e - ec) > worst) worst = fabs(e - ec);
        CHECK(fabs(e - ec) <= tol, "wall impact at %g (delta %g): e %.12f, "
              "the contact %.12f", g, d, e, ec);
    }
    printf("  b %.6f between spheres, %.6f at the wall; %d wall contacts, "
           "largest |e - contact| %.2e\n", b, bw, seen, worst);
    CHECK(seen == 40, "only %d wall contacts in range", seen);
    CHECK_NEAR(bw / b, pow(2.0, -0.2), 1e-12, "b at the wall over b");
    rgs_destroy(s);
}

/* ------------------------------------------------------------------ */
/* one collision's invariants                                          */

static rg_vec3 rvec(uint64_t *s, double sc)
{
    return rgv_make(sc * mix_normal(s), sc * mix_normal(s), sc * mix_normal(s));
}

static double energy(double I, rg_vec3 vi, rg_vec3 vj, rg_vec3 wi, rg_vec3 wj)
{
    return 0.5 * (rgv_norm2(vi) + rgv_norm2(vj)) +
           0.5 * I * (rgv_norm2(wi) + rgv_norm2(wj));
}

static rg_vec3 angmom(double I, rg_vec3 n, rg_vec3 vi, rg_vec3 vj, rg_vec3 wi,
                      rg_vec3 wj)
{
    /* about the contact point: i at +n/2, j at -n/2 (d = 1) */
    rg_vec3 l = rgv_sub(rgv_cross(rgv_scale(n, 0.5), vi),
                        rgv_cross(rgv_scale(n, 0.5), vj));
    return rgv_add(l, rgv_scale(rgv_add(wi, wj), I));
}

static void t_collision_invariants(void)
{
    const double b = 0.3, beta = 0.37, kappa = 0.4, I = kappa / 4.0;
    rg_law law = law_of(b, beta, kappa, HUGE_VAL);
    uint64_t seed = 90210;
    double worst_p = 0, worst_l = 0, worst_e = 0, worst_n = 0, worst_t = 0;
    int bad = 0;
    for (int k = 0; k < 2000; k++) {
        rg_vec3 n = rvec(&seed, 1.0);
        n = rgv_scale(n, 1.0 / sqrt(rgv_norm2(n)));
        double sc = k % 10 == 9 ? 300.0 : 1.0; /* some past delta = 1 */
        rg_vec3 vi = rvec(&seed, sc), vj = rvec(&seed, sc);
        rg_vec3 wi = rvec(&seed, 2.0 * sc), wj = rvec(&seed, 2.0 * sc);
        rg_vec3 g = rgc_contact_velocity(&law.mat, n, vi, vj, wi, wj);
        double gn = rgv_dot(n, g);
        if (gn >= 0.0) { /* approaching only */
            rg_vec3 t = vi;
            vi = vj, vj = t;
            g = rgc_contact_velocity(&law.mat, n, vi, vj, wi, wj);
            gn = rgv_dot(n, g);
        }
        rg_vec3 gt = rgv_axpy(g, -gn, n);
        double E0 = energy(I, vi, vj, wi, wj);
        rg_vec3 P0 = rgv_add(vi, vj), L0 = angmom(I, n, vi, vj, wi, wj);
        rg_vec3 Vi = vi, Vj = vj, Wi = wi, Wj = wj;
        rg_collision out;
        law.collide(&law, n, &Vi, &Vj, &Wi, &Wj, &out);
        rg_vec3 g1 = rgc_contact_velocity(&law.mat, n, Vi, Vj, Wi, Wj);
        double gn1 = rgv_dot(n, g1);
        rg_vec3 gt1 = rgv_axpy(g1, -gn1, n);
        double e = law_e(&law, fabs(gn));
        double scale = E0 + 1.0;
        double dp = sqrt(rgv_norm2(rgv_sub(rgv_add(Vi, Vj), P0))) / sqrt(scale);
        double dl = sqrt(rgv_norm2(rgv_sub(angmom(I, n, Vi, Vj, Wi, Wj), L0))) /
                    sqrt(scale);
        double dn = fabs(gn1 + e * gn) / (fabs(gn) + 1e-300);
        double dt = sqrt(rgv_norm2(rgv_axpy(gt1, beta, gt))) /
                    (sqrt(rgv_norm2(gt)) + 1e-300);
        /* the split from the states: the normal part is the change of the
         * normal relative energy (m_eff / 2) g_n^2, the rest tangential */
        double dE = energy(I, Vi, Vj, Wi, Wj) - E0;
        double dEn = 0.25 * (gn1 * gn1 - gn * gn);
        double de = fmax(fabs(dE - out.dE),
                         fmax(fabs(dEn - out.dE_n),
                              fabs((dE - dEn) - out.dE_t))) / scale;
        if (dp > worst_p) worst_p = dp;
        if (dl > worst_l) worst_l = dl;
        if (dn > worst_n) worst_n = dn;
        if (dt > worst_t) worst_t = dt;
        if (de > worst_e) worst_e = de;
        bad += !(out.dE_n <= 0.0 && out.dE_t <= 0.0 &&
                 out.dE == out.dE_n + out.dE_t && out.gn == gn && !out.slid);
    }
    printf("  2000 collisions: worst |dP| %.1e, |dL| %.1e, n.g' + e n.g "
           "%.1e, g_t' + beta g_t %.1e, energy split %.1e (relative)\n",
           worst_p, worst_l, worst_n, worst_t, worst_e);
    CHECK(worst_p <= 1e-14, "momentum %g", worst_p);
    CHECK(worst_l <= 1e-14, "angular momentum %g", worst_l);
    CHECK(worst_n <= 1e-12, "normal restitution %g", worst_n);
    CHECK(worst_t <= 1e-12, "tangential restitution %g", worst_t);
    CHECK(worst_e <= 1e-13, "energy split %g", worst_e);
    CHECK(bad == 0, "%d collisions with a wrong sign, sum or record", bad);
}

/* ------------------------------------------------------------------ */
/* free cooling                                                        */

/* The slope of ln T against ln t over [ta, tb] (21 log-spaced samples),
 * T = sum |v - V|^2 / (3 N), of a free-cooling run of p; NAN on failure. */
static double cooling_slope(const rg_params *p, double ta, double tb,
                            double *Tb)
{
    rg_sim *s = NULL;
    char err[200];
    if (rgs_create(p, &s, err, sizeof err) != RG_OK) {
        CHECK(0, "rgs_create: %s", err);
        return (double)NAN;
    }
    int N = p->N;
    rg_vec3 *r = malloc((size_t)N * sizeof *r), *v = malloc((size_t)N * sizeof *v),
            *w = malloc((size_t)N * sizeof *w);
    enum { K = 21 };
    double x[K], y[K], slope = (double)NAN, icpt;
    int k = 0;
    while (r && v && w && k < K) {
        double tk = ta * pow(tb / ta, (double)k / (K - 1));
        while (rgs_time(s) < tk)
            if (rgs_step(s, NULL) != RG_OK) goto done;
        rgs_state(s, r, v, w);
        rg_vec3 V = rgv_make(0.0, 0.0, 0.0);
        for (int i = 0; i < N; i++) V = rgv_add(V, v[i]);
        V = rgv_scale(V, 1.0 / N);
        double sum = 0.0;
        for (int i = 0; i < N; i++) sum += rgv_norm2(rgv_sub(v[i], V));
        x[k] = log(rgs_time(s));
        y[k] = log(sum / (3.0 * N));
        k++;
    }
    if (k == K && rgst_line_fit(x, y, K, &slope, &icpt) == RG_OK)
        *Tb = exp(y[K - 1]);
    printf("    %llu collisions (%.0f per particle)\n",
           (unsigned long long)rgs_collisions(s),
           2.0 * (double)rgs_collisions(s) / N);
done:
    free(r);
    free(v);
    free(w);
    rgs_destroy(s);
    return slope;
}

/* The run driver refuses its free-cooling rescale with the viscoelastic
 * law (whose e depends on the speed the rescale changes), and accepts the
 * same run without it, or under shear. */
static void t_run_rescale(void)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 200;
    c.p.shear = 0;
    c.p.visco = 0.05;
    char err[256] = "";
    CHECK(rgrun_config_check(&c, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "rescale") != NULL,
          "free cooling, visco and rescale: refused naming rescale ('%s')", err);
    c.rescale = 0;
    CHECK(rgrun_config_check(&c, err, sizeof err) == RG_OK,
          "free cooling, visco, no rescale: accepted (%s)", err);
    c.rescale = 1;
    c.p.shear = 1;
    CHECK(rgrun_config_check(&c, err, sizeof err) == RG_OK,
          "sheared, visco: accepted (%s)", err);
}

static void t_free_cooling(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 4000;
    p.phi = 0.01;
    p.beta = -1.0; /* smooth: no tangential loss, which would cool as Haff */
    p.shear = 0.0;
    p.T0 = 1.0;
    p.seed = 4242;
    /* delta about 0.3 at the start (e about 0.7), 0.1 at the end; the
     * slope over t = 1e4 .. 1e5 (T0 / 5e3 .. T0 / 2e5) */
    p.visco = 0.3;
    double Tv = NAN, Th = NAN;
    double sv = cooling_slope(&p, 1e4, 1e5, &Tv);
    p.visco = 0.0;
    p.e = 0.9;
    double sh = cooling_slope(&p, 1e4, 1e5, &Th);
    printf("  d ln T / d ln t over t = 1e4 .. 1e5: viscoelastic %.4f "
           "(-5/3: %+.1f %%, T end %.3g), constant e 0.9 %.4f (-2: %+.1f %%, "
           "T end %.3g)\n",
           sv, 100.0 * (sv / (-5.0 / 3.0) - 1.0), Tv, sh,
           100.0 * (sh / -2.0 - 1.0), Th);
    CHECK(fabs(sv / (-5.0 / 3.0) - 1.0) <= 0.1, "viscoelastic slope %g", sv);
    CHECK(fabs(sh / -2.0 - 1.0) <= 0.1, "Haff slope %g", sh);
}

/* theta/T of the homogeneous cooling state of rough spheres at constant e
 * and beta, under the Maxwellian closure of Luding, Huthmann, McNamara &
 * Zippelius (PRE 58, 3416 (1998)), as in test_physics.c: B r^2 + (C - A) r
 * - B = 0 with A = (1 - e^2)/4 + eta (1 - eta), B = eta^2 / kappa,
 * C = (eta / kappa)(1 - eta / kappa), eta = kappa (1 + beta) / (2 (1 +
 * kappa)). */
static double r_hcs(double e, double beta, double kappa)
{
    double eta = kappa * (1.0 + beta) / (2.0 * (1.0 + kappa));
    double A = 0.25 * (1.0 - e * e) + eta * (1.0 - eta);
    double B = eta * eta / kappa;
    double C = (eta / kappa) * (1.0 - eta / kappa);
    return (A - C + sqrt((A - C) * (A - C) + 4.0 * B * B)) / (2.0 * B);
}

/* Rough viscoelastic spheres: e drifts towards 1 as the gas cools, and
 * theta/T follows the constant-e value at the e of the moment: in windows
 * of 8 collisions per particle, the mean of theta/T at four points of the
 * window against r_hcs(e_w), 1 - e_w^2 = sum (-4 dE_n) / sum g_n^2 over the window's
 * collisions (the loss-weighted e). */
static void t_rough_theta(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 4000;
    p.phi = 0.01;
    p.beta = 0.0;
    p.kappa = 0.4;
    p.shear = 0.0;
    p.seed = 777;
    p.visco = 0.5;
    rg_sim *s = NULL;
    char err[200];
    if (rgs_create(&p, &s, err, sizeof err) != RG_OK) {
        CHECK(0, "rgs_create: %s", err);
        return;
    }
    int N = p.N;
    rg_vec3 *r = malloc((size_t)N * sizeof *r), *v = malloc((size_t)N * sizeof *v),
            *w = malloc((size_t)N * sizeof *w);
    double first = NAN, last = NAN, worst = 0.0, e_first = NAN, e_last = NAN;
    uint64_t per = (uint64_t)(4 * N); /* 8 collisions per particle */
    for (int win = 0; win < 10 && r && v && w; win++) {
        double loss = 0.0, g2 = 0.0, q = 0.0;
        for (int part = 0; part < 4; part++) { /* theta/T 4 times a window */
            uint64_t n0 = rgs_collisions(s);
            while (rgs_collisions(s) - n0 < per / 4) {
                rg_event ev;
                if (rgs_step(s, &ev) != RG_OK) {
                    CHECK(0, "step: %s", rgs_error(s));
                    goto done;
                }
                if (ev.kind != RG_EV_COLLISION) continue;
                loss += -4.0 * ev.dE_n;
                g2 += ev.gn * ev.gn;
            }
            rgs_state(s, r, v, w);
            double sv = 0.0, sw = 0.0;
            for (int i = 0; i < N; i++) {
                sv += rgv_norm2(v[i]);
                sw += rgv_norm2(w[i]);
            }
            q += 0.25 * (0.25 * p.kappa * sw) / sv;
        }
        if (win < 2) continue; /* theta/T settles in about 15 per particle */
        double ew = sqrt(1.0 - loss / g2), th = r_hcs(ew, p.beta, p.kappa);
        printf("  %3.0f collisions per particle: e_w %.4f, theta/T %.4f, "
               "closure at e_w %.4f (%+.1f %%)\n",
               2.0 * (double)rgs_collisions(s) / N, ew, q, th,
               100.0 * (q / th - 1.0));
        if (fabs(q / th - 1.0) > worst) worst = fabs(q / th - 1.0);
        if (isnan(first)) first = q, e_first = ew;
        last = q, e_last = ew;
    }
    CHECK(worst <= 0.1, "theta/T off the closure at e_w by %g", worst);
    CHECK(e_last - e_first > 0.03, "e_w hardly moved: %g -> %g", e_first,
          e_last);
    CHECK(first / last > 1.1, "theta/T hardly moved: %g -> %g", first, last);
done:
    free(r);
    free(v);
    free(w);
    rgs_destroy(s);
}

static const rgt_case cases[] = {
    {"table", t_table},
    {"elastic_limit", t_elastic_limit},
    {"series_vs_contact", t_series_vs_contact},
    {"wall_contact", t_wall_contact},
    {"collision_invariants", t_collision_invariants},
    {"run_rescale", t_run_rescale},
    {"free_cooling", t_free_cooling},
    {"rough_theta", t_rough_theta},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
