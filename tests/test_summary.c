/*
 * test_summary.c - numbers of summary.json (rgrun_result, rgout_summary)
 * against references computed in the test, read back from the file.
 *
 * - split_*: dissipation_rate, dissipation_normal and
 *   dissipation_tangential of sheared runs against a sum over every
 *   collision taken apart here from the velocities and spins before and
 *   after it: the run is advanced one event at a time, and each collision
 *   found from the state alone (the two particles whose velocity or spin
 *   changed, their positions at contact giving the normal and the
 *   Lees-Edwards image), nothing the engine says of the event. A
 *   collision's energy change is
 *   the change of the pair's kinetic energy, translational and rotational,
 *   with the partner's Lees-Edwards image velocity; its normal part is
 *   that of the normal relative velocity, (m_ij / 2) ((n.v_ij')^2 -
 *   (n.v_ij)^2), exact since the normal and tangential impulses are
 *   orthogonal; the tangential part is the rest. Per particle and unit
 *   time: the sum over N and the measured time. Constant beta, Walton
 *   friction (with sliding_fraction against the engine's sliding count),
 *   and smooth spheres (beta -1), whose tangential part is exactly 0.
 * - classes_equipartition: a polydisperse (log-normal, width 0.2) elastic
 *   gas of perfectly rough spheres (e 1, beta 1: every collision conserves
 *   the kinetic energy, so the gas reaches equilibrium) has theta = T in
 *   each of summary.json's size classes, whatever the class's diameters,
 *   masses and inertias (equipartition: 3T/2 in each of the translational
 *   and rotational degrees of freedom of every particle). A collision rule
 *   or an observable with a wrong moment of inertia puts the classes'
 *   theta / T at the ratio of the wrong to the right inertia, some 20 %
 *   off for the outer classes.
 * - averages: T, theta, theta_over_T, Lambda, T_xy, collision_rate and
 *   theta_over_T_theory of a sheared rough run against the plain means
 *   of its measured samples (rgrun_samples), their ratio, twice the
 *   collisions per particle and measured time, and the closure
 *   kappa (1 + beta) / (1 + 2 kappa - beta) written here: each key reads
 *   the value it names.
 * About 1 s at -O2.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "harness.h"
#include "output.h"
#include "run.h"
#include "sim.h"
#include "vec.h"

/* ------------------------------------------------------------------ */
/* summary.json, read back                                             */

static char json[1 << 17];

/* Writes res of r as dir/summary.json and reads the file into json. */
static int write_and_read(const rg_run *r, const rg_result *res)
{
    char dir[] = "/tmp/rgt_summary_XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    char path[64], err[256] = "";
    snprintf(path, sizeof path, "%s/summary.json", dir);
    rg_timing tm = {0, 0};
    rg_status st = rgout_summary(dir, r, res, &tm, err, sizeof err);
    CHECK(st == RG_OK, "rgout_summary: %s", err);
    json[0] = '\0';
    FILE *f = fopen(path, "r");
    CHECK(f != NULL, "cannot read %s", path);
    if (f) {
        size_t n = fread(json, 1, sizeof json - 1, f);
        json[n] = '\0';
        fclose(f);
    }
    remove(path);
    rmdir(dir);
    return st == RG_OK && f ? 0 : -1;
}

/* The number of "key": after from (NaN when absent or null). */
static double num_after(const char *from, const char *key)
{
    char pat[80];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = from ? strstr(from, pat) : NULL;
    if (!p) return NAN;
    p += strlen(pat);
    char *end;
    double x = strtod(p, &end);
    return end == p ? (double)NAN : x;
}

static double num(const char *key) { return num_after(json, key); }

/* ------------------------------------------------------------------ */
/* the dissipation split                                               */

typedef struct {
    double diss, diss_n, diss_t; /* sums of -dE, -dE_n, -dE_t */
    uint64_t ncoll, nimage;      /* nimage: across the sheared boundary */
    double t;                    /* time of the last collision */
} sums;

/* The partner j's image of a pair at contact (public positions, box side
 * L, shear offset delta): -1, 0 or +1 across the y boundary, and r_i -
 * r_j(image) with the periodic images in x and z. */
static int contact_image(rg_vec3 ri, rg_vec3 rj, double L, double delta,
                         rg_vec3 *rij)
{
    double dy = ri.y - rj.y;
    int image = dy > 0.5 * L ? 1 : dy < -0.5 * L ? -1 : 0;
    /* the image above sits at y + L, shifted by +delta in x */
    double dx = ri.x - (rj.x + image * delta);
    dy -= image * L;
    double dz = ri.z - rj.z;
    dx -= L * floor(dx / L + 0.5);
    dz -= L * floor(dz / L + 0.5);
    *rij = rgv_make(dx, dy, dz);
    return image;
}

/* Advances r one event at a time to its end, taking each collision apart
 * from the states before and after it: the two particles whose velocity
 * or spin changed, their positions at contact (so also the normal and the
 * Lees-Edwards image), nothing the engine says of the event. */
static void collision_sums(rg_run *r, sums *z)
{
    const rg_sim *s = rgrun_sim(r);
    const rg_params *p = rgs_params(s);
    int N = rgs_N(s);
    double L = rgs_L(s), I = 0.25 * p->kappa; /* m = d = 1 */
    size_t sz = (size_t)N * sizeof(rg_vec3);
    rg_vec3 *pos = malloc(sz), *v0 = malloc(sz), *w0 = malloc(sz),
            *v1 = malloc(sz), *w1 = malloc(sz);
    memset(z, 0, sizeof *z);
    rgs_state(s, NULL, v0, w0);
    int bad = 0;
    for (;;) {
        uint64_t nc = rgs_collisions(s);
        rg_status st = rgrun_advance(r, 1);
        if (st != RG_OK && st != RG_END) {
            CHECK(0, "the run stopped: %s", rgrun_error(r));
            break;
        }
        rgs_state(s, pos, v1, w1);
        if (rgs_collisions(s) == nc + 1) {
            int who[2] = {-1, -1}, nw = 0;
            for (int k = 0; k < N; k++)
                if (memcmp(&v0[k], &v1[k], sizeof v0[k]) != 0 ||
                    memcmp(&w0[k], &w1[k], sizeof w0[k]) != 0) {
                    if (nw < 2) who[nw] = k;
                    nw++;
                }
            rg_vec3 rij = {0, 0, 0};
            int image = 0;
            if (nw == 2)
                image = contact_image(pos[who[0]], pos[who[1]], L,
                                      rgs_shear_offset(s), &rij);
            double dist = sqrt(rgv_norm2(rij));
            if (nw != 2 || fabs(dist - 1.0) > 1e-9) {
                if (bad++ == 0)
                    CHECK(0, "collision %llu: %d particles changed, at "
                             "distance %.17g",
                          (unsigned long long)nc + 1, nw, dist);
            } else {
                int i = who[0], j = who[1];
                rg_vec3 n = rgv_scale(rij, 1.0 / dist);
                /* the partner's image above (+1) moves with +shear L in x */
                rg_vec3 U = rgv_make(image * p->shear * L, 0, 0);
                rg_vec3 vj0 = rgv_add(v0[j], U), vj1 = rgv_add(v1[j], U);
                double dK = 0.5 * (rgv_norm2(v1[i]) - rgv_norm2(v0[i]) +
                                   rgv_norm2(vj1) - rgv_norm2(vj0));
                double dR = 0.5 * I *
                            (rgv_norm2(w1[i]) - rgv_norm2(w0[i]) +
                             rgv_norm2(w1[j]) - rgv_norm2(w0[j]));
                double gn0 = rgv_dot(n, rgv_sub(v0[i], vj0));
                double gn1 = rgv_dot(n, rgv_sub(v1[i], vj1));
                double dEn = 0.5 * 0.5 * (gn1 * gn1 - gn0 * gn0); /* m_ij 1/2 */
                z->diss -= dK + dR;
                z->diss_n -= dEn;
                z->diss_t -= dK + dR - dEn;
                z->nimage += image != 0;
            }
            z->ncoll++;
            z->t = rgs_time(s);
        }
        rg_vec3 *t;
        t = v0, v0 = v1, v1 = t;
        t = w0, w0 = w1, w1 = t;
        if (st == RG_END) break;
    }
    free(pos), free(v0), free(w0), free(v1), free(w1);
}

/* A sheared run without warm-up (every collision measured) against the
 * sums over its collisions. */
static void split(double e, double beta, double mu, uint64_t seed)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 400, c.p.phi = 0.05, c.p.e = e, c.p.beta = beta, c.p.mu = mu;
    c.p.shear = 1.0, c.p.seed = seed, c.p.T0 = 2.0;
    c.warmup = 0, c.collisions = 30, c.sample_every = 1;
    char err[256] = "";
    rg_run *r = NULL;
    CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return;
    sums z;
    collision_sums(r, &z);
    CHECK(rgrun_done(r), "the run did not end");
    rg_result res;
    CHECK(rgrun_result(r, &res) == RG_OK, "rgrun_result");
    if (write_and_read(r, &res) != 0) {
        rgrun_destroy(r);
        return;
    }
    uint64_t nslid = rgs_sliding(rgrun_sim(r));
    int N = c.p.N;
    double D = z.diss / (N * z.t), Dn = z.diss_n / (N * z.t),
           Dt = z.diss_t / (N * z.t);
    double json_D = num("dissipation_rate"), json_Dn = num("dissipation_normal"),
           json_Dt = num("dissipation_tangential");
    fprintf(stderr,
            "  %llu collisions (%llu slid, %llu across the boundary) in t "
            "%.5g: dissipation per particle and time: summary %.10g = %.10g "
            "+ %.10g, collisions %.10g = %.10g + %.10g\n",
            (unsigned long long)z.ncoll, (unsigned long long)nslid,
            (unsigned long long)z.nimage, z.t, json_D, json_Dn, json_Dt, D, Dn,
            Dt);
    CHECK(z.ncoll == rgs_collisions(rgrun_sim(r)), "%llu collisions seen",
          (unsigned long long)z.ncoll);
    CHECK(z.nimage > 0, "no collision across the sheared boundary");
    CHECK_NEAR(num("time"), z.t, 1e-12 * z.t, "measured time");
    double tol = 1e-9 * D;
    CHECK_NEAR(json_D, D, tol, "dissipation_rate");
    CHECK_NEAR(json_Dn, Dn, tol, "dissipation_normal");
    if (beta == -1.0) {
        /* smooth: no tangential impulse, the spins untouched */
        CHECK(json_Dt == 0.0, "dissipation_tangential %.17g, not 0", json_Dt);
        CHECK(fabs(Dt) < 1e-12 * D, "the collisions' tangential part %g", Dt);
    } else {
        CHECK_NEAR(json_Dt, Dt, tol, "dissipation_tangential");
        /* the premise: both parts count */
        CHECK(Dt > 0.05 * D && Dn > 0.05 * D, "parts %g, %g of %g", Dn, Dt, D);
    }
    if (mu < HUGE_VAL) {
        CHECK(nslid > z.ncoll / 10 && nslid < z.ncoll - z.ncoll / 10,
              "%llu of %llu slid: both branches wanted",
              (unsigned long long)nslid, (unsigned long long)z.ncoll);
        CHECK(num("sliding_fraction") == (double)nslid / (double)z.ncoll,
              "sliding_fraction %.17g, the engine's %llu / %llu",
              num("sliding_fraction"), (unsigned long long)nslid,
              (unsigned long long)z.ncoll);
    }
    rgrun_destroy(r);
}

static void t_split_rough(void) { split(0.8, 0.3, HUGE_VAL, 31); }
static void t_split_friction(void) { split(0.9, 0.4, 0.2, 32); }
static void t_split_smooth(void) { split(0.8, -1.0, HUGE_VAL, 33); }

/* ------------------------------------------------------------------ */
/* polydisperse equipartition                                          */

static void t_classes_equipartition(void)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 1000, c.p.phi = 0.1, c.p.e = 1.0, c.p.beta = 1.0, c.p.shear = 0.0;
    c.p.seed = 41;
    c.warmup = 20, c.collisions = 100, c.sample_every = 1;
    c.nspecies = 1;
    rgs_mixture_init(&c.mix, 1, &c.p);
    c.mix.sp[0].dist = RG_DIST_LOGNORMAL;
    c.mix.sp[0].width = 0.2;
    snprintf(c.species_name[0], RGRUN_NAME_MAX, "poly");
    char err[256] = "";
    rg_run *r = NULL;
    CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return;
    rg_status st;
    while ((st = rgrun_advance(r, 1u << 16)) == RG_OK) {
    }
    CHECK(st == RG_END, "the run stopped: %s", rgrun_error(r));
    rg_result res;
    CHECK(rgrun_result(r, &res) == RG_OK, "rgrun_result");
    if (write_and_read(r, &res) != 0) {
        rgrun_destroy(r);
        return;
    }
    const char *cls = strstr(json, "\"size_classes\"");
    CHECK(cls != NULL, "summary.json has no size_classes");
    if (!cls) {
        rgrun_destroy(r);
        return;
    }
    double dlo = HUGE_VAL, dhi = 0.0;
    for (int k = 1; k <= 4; k++) {
        char key[16];
        snprintf(key, sizeof key, "\"q%d\": {", k);
        const char *q = strstr(cls, key);
        CHECK(q != NULL, "no class q%d", k);
        if (!q) continue;
        double T = num_after(q, "T"), Te = num_after(q, "T_err");
        double th = num_after(q, "theta"), the = num_after(q, "theta_err");
        double dm = num_after(q, "d_mean");
        dlo = fmin(dlo, dm), dhi = fmax(dhi, dm);
        double ratio = th / T, err_r = ratio * sqrt(pow(Te / T, 2) +
                                                    pow(the / th, 2));
        fprintf(stderr, "  q%d: d_mean %.4f, T %.5f +- %.5f, theta %.5f +- "
                        "%.5f, theta/T %.4f +- %.4f\n",
                k, dm, T, Te, th, the, ratio, err_r);
        /* the two errors combined as if independent (a class's T and
         * theta exchange energy, so the ratio's true error is somewhat
         * larger: 4 of these errors leave room); bounded at 1.5 % so that
         * a wrong inertia (some 20 % on the outer classes) fails */
        CHECK_SIGMA(ratio, 1.0, 4.0, err_r, 0.015, "theta/T of the class");
    }
    /* the premise: classes of clearly different sizes */
    CHECK(dhi / dlo > 1.4, "class diameters %g .. %g", dlo, dhi);
    CHECK(strstr(json, "\"state\": \"equilibrium\"") != NULL,
          "the run is not reported in equilibrium");
    rgrun_destroy(r);
}

/* ------------------------------------------------------------------ */
/* the averages and their keys                                         */

static void t_averages(void)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 300, c.p.phi = 0.08, c.p.e = 0.85, c.p.beta = 0.35;
    c.p.kappa = 0.385, c.p.shear = 1.0, c.p.seed = 2385, c.p.T0 = 1.5;
    c.warmup = 0, c.collisions = 40, c.sample_every = 1;
    char err[256] = "";
    rg_run *r = NULL;
    CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return;
    rg_status st;
    while ((st = rgrun_advance(r, 1u << 16)) == RG_OK) {
    }
    CHECK(st == RG_END, "the run stopped: %s", rgrun_error(r));
    rg_result res;
    CHECK(rgrun_result(r, &res) == RG_OK, "rgrun_result");
    if (write_and_read(r, &res) != 0) {
        rgrun_destroy(r);
        return;
    }
    size_t n;
    const rg_sample *smp = rgrun_samples(r, &n);
    double sT = 0, sth = 0, sL = 0, sxy = 0;
    size_t m = 0;
    for (size_t k = 0; k < n; k++) {
        if (!smp[k].measuring) continue;
        sT += smp[k].o.T, sth += smp[k].o.theta, sL += smp[k].o.Lambda;
        sxy += smp[k].o.Txy;
        m++;
    }
    CHECK(m >= 20, "%zu measured samples", m);
    if (m == 0) m = 1;
    double T = sT / (double)m, th = sth / (double)m, Lam = sL / (double)m;
    double Txy = sxy / (double)m;
    double t = num("time");
    double rate = 2.0 * (double)rgs_collisions(rgrun_sim(r)) / (c.p.N * t);
    double k = c.p.kappa, b = c.p.beta;
    double closure = k * (1.0 + b) / (1.0 + 2.0 * k - b);
    fprintf(stderr, "  %zu samples: T %.8g, theta %.8g, Lambda %.6g, T_xy "
                    "%.6g, collision rate %.8g, closure %.8g\n",
            m, T, th, Lam, Txy, rate, closure);
    /* the premise: the keys' values differ from one another */
    CHECK(fabs(th / T - 1.0) > 0.05, "theta %g too near T %g", th, T);
    CHECK(Txy < -0.01 * T, "T_xy %g", Txy);
    CHECK_NEAR(num("T"), T, 1e-12 * T, "T");
    CHECK_NEAR(num("theta"), th, 1e-12 * th, "theta");
    CHECK_NEAR(num("theta_over_T"), th / T, 1e-12 * th / T, "theta_over_T");
    CHECK_NEAR(num("Lambda"), Lam, 1e-12 * Lam, "Lambda");
    CHECK_NEAR(num("T_xy"), Txy, 1e-12 * fabs(Txy), "T_xy");
    CHECK_NEAR(num("collision_rate"), rate, 1e-12 * rate, "collision_rate");
    CHECK_NEAR(num("theta_over_T_theory"), closure, 1e-12 * closure,
               "theta_over_T_theory");
    rgrun_destroy(r);
}

/* theta_over_T_theory of a cooling run is the cooling state's closure
 * (Huthmann and Zippelius): with eta = kappa (1 + beta) / (2 (1 + kappa)),
 * A = (1 - e^2)/4 + eta (1 - eta), B = eta^2 / kappa, C = (eta / kappa)
 * (1 - eta / kappa), the positive root r of B r^2 - (A - C) r - B = 0; of
 * a driven one (white noise on the translations) B / C. Both worked out
 * here from the closure's equations, not from the library. */
static double summary_theory(double e, double drive)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 200, c.p.phi = 0.05, c.p.e = e, c.p.beta = 0.2, c.p.kappa = 0.4;
    c.p.shear = 0.0, c.p.seed = 5, c.p.drive_white = drive;
    c.warmup = 0, c.collisions = 2, c.sample_every = 1;
    char err[256] = "";
    rg_run *r = NULL;
    CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return (double)NAN;
    while (rgrun_advance(r, 1u << 16) == RG_OK) {
    }
    rg_result res;
    double x = (double)NAN;
    if (rgrun_result(r, &res) == RG_OK && write_and_read(r, &res) == 0)
        x = num("theta_over_T_theory");
    rgrun_destroy(r);
    return x;
}

static void t_theory_states(void)
{
    double k = 0.4, b = 0.2, eta = k * (1.0 + b) / (2.0 * (1.0 + k));
    double B = eta * eta / k, C = (eta / k) * (1.0 - eta / k);
    const double es[] = {0.9, 0.6};
    for (int q = 0; q < 2; q++) {
        double e = es[q], A = 0.25 * (1.0 - e * e) + eta * (1.0 - eta);
        double want = ((A - C) + sqrt((A - C) * (A - C) + 4.0 * B * B)) /
                      (2.0 * B);
        double got = summary_theory(e, 0.0);
        fprintf(stderr, "  cooling, e %g: theta_over_T_theory %.10g, the "
                        "closure's root %.10g\n", e, got, want);
        CHECK(fabs(got - want) <= 1e-12 * want, "cooling theory at e %g: %.15g against %.15g", e, got, want);
    }
    double got = summary_theory(0.8, 1.0);
    CHECK_NEAR(got, B / C, 1e-12 * B / C, "white-noise theory");
    /* the closures are of one species: a binary mixture (masses 1 and 2)
     * gets none, sheared or driven */
    for (int q = 0; q < 2; q++) {
        rg_run_config c;
        rgrun_config_default(&c);
        c.p.N = 200, c.p.phi = 0.05, c.p.e = 0.8, c.p.beta = 0.2;
        c.p.shear = q ? 0.0 : 1.0, c.p.drive_white = q ? 1.0 : 0.0;
        c.p.seed = 5, c.warmup = 0, c.collisions = 2, c.sample_every = 1;
        c.nspecies = 2;
        rgs_mixture_init(&c.mix, 2, &c.p);
        c.mix.sp[0].fraction = c.mix.sp[1].fraction = 0.5;
        c.mix.sp[1].mass = 2.0;
        snprintf(c.species_name[0], RGRUN_NAME_MAX, "a");
        snprintf(c.species_name[1], RGRUN_NAME_MAX, "b");
        char err[256] = "";
        rg_run *r = NULL;
        CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
        if (!r) continue;
        while (rgrun_advance(r, 1u << 16) == RG_OK) {
        }
        rg_result res;
        int ok = rgrun_result(r, &res) == RG_OK && write_and_read(r, &res) == 0;
        CHECK(ok && strstr(json, "\"theta_over_T_theory\": null") != NULL,
              "a %s binary mixture has a theta_over_T_theory: %.6g",
              q ? "driven" : "sheared", num("theta_over_T_theory"));
        rgrun_destroy(r);
    }
}

static const rgt_case cases[] = {
    {"split_rough", t_split_rough},
    {"theory_states", t_theory_states},
    {"split_friction", t_split_friction},
    {"split_smooth", t_split_smooth},
    {"classes_equipartition", t_classes_equipartition},
    {"averages", t_averages},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
