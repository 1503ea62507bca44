/*
 * test_physics.c - the engine against theory (docs/physics.md) and invariants.
 *
 * Every expected value here comes from docs/physics.md or from exact statistical
 * mechanics, never from numbers the code printed: energy conservation of
 * elastic spheres; Maxwell velocities (kurtosis, Kolmogorov-Smirnov) reached
 * from a non-Maxwellian start; the Carnahan-Starling pressure from the
 * collisional virial and the Enskog collision rate at phi = 0.3;
 * equipartition of rough elastic spheres reached from theta != T; Haff's law
 * of free cooling; the sheared steady state (theta/T of Lun / Huthmann &
 * Zippelius, the linear velocity profile, seed independence, steadiness, and
 * the absence of a steady state without dissipation). Seeds are fixed; each
 * case prints its measurement, the theory and the statistical error on
 * stderr. The whole file runs in about 30 s at -O2 (one core).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "harness.h"
#include "observe.h"
#include "run.h"
#include "sim.h"
#include "stats.h"
#include "vec.h"

/* ------------------------------------------------------------------ */
/* helpers                                                             */

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}


/* Carnahan-Starling contact value and Enskog collision frequency per
 * particle (docs/physics.md), d = m = 1. */
static double chi_cs(double phi)
{
    return (1.0 - 0.5 * phi) / pow(1.0 - phi, 3);
}

static double nu_enskog(double phi, double T)
{
    double n = 6.0 * phi / M_PI;
    return 4.0 * chi_cs(phi) * n * sqrt(M_PI * T);
}

static double z_cs(double phi)
{
    return (1.0 + phi + phi * phi - phi * phi * phi) / pow(1.0 - phi, 3);
}

/* Translational kinetic energy (lab frame) and rotational energy. */
static double kinetic_energy(int N, const rg_vec3 *v)
{
    double e = 0.0;
    for (int i = 0; i < N; i++) e += 0.5 * rgv_norm2(v[i]);
    return e;
}

/* T = <C.C>/3 with C = v - <v> (no shear), theta = (I/3) <W.W> with
 * W = w - <w>, I = kappa/4: docs/physics.md's definitions, computed here. */
static void temperatures(int N, const rg_vec3 *v, const rg_vec3 *w,
                         double kappa, double *T, double *theta)
{
    rg_vec3 mv = {0, 0, 0}, mw = {0, 0, 0};
    for (int i = 0; i < N; i++) {
        mv = rgv_add(mv, v[i]);
        mw = rgv_add(mw, w[i]);
    }
    mv = rgv_scale(mv, 1.0 / N);
    mw = rgv_scale(mw, 1.0 / N);
    double sv = 0.0, sw = 0.0;
    for (int i = 0; i < N; i++) {
        sv += rgv_norm2(rgv_sub(v[i], mv));
        sw += rgv_norm2(rgv_sub(w[i], mw));
    }
    *T = sv / (3.0 * N);
    *theta = 0.25 * kappa * sw / (3.0 * N);
}

/* Step the raw engine until `ncoll` more binary collisions have happened. */
static int step_collisions(rg_sim *s, uint64_t ncoll)
{
    uint64_t target = rgs_collisions(s) + ncoll;
    while (rgs_collisions(s) < target) {
        rg_status st = rgs_step(s, NULL);
        if (st != RG_OK) return -1;
    }
    return 0;
}

/* Run the driver to its end; 0 on success. */
static int run_to_end(rg_run *r)
{
    rg_status st;
    while ((st = rgrun_advance(r, 1u << 20)) == RG_OK) {
    }
    return st == RG_END ? 0 : -1;
}

/* A driver run of config c to completion, with its result; the run is
 * returned for its samples (caller destroys), NULL on failure. */
static rg_run *driver_run(const rg_run_config *c, rg_result *res)
{
    char err[256];
    rg_run *r = NULL;
    rg_status st = rgrun_create(c, &r, err, sizeof err);
    CHECK(st == RG_OK, "rgrun_create: %s", err);
    if (st != RG_OK) return NULL;
    int rc = run_to_end(r);
    CHECK(rc == 0, "the run stopped with an error");
    if (rc != 0) {
        rgrun_destroy(r);
        return NULL;
    }
    char msg[256];
    CHECK(rgs_check(rgrun_sim(r), msg, sizeof msg) == 0, "invariants: %s",
          msg);
    rgrun_result(r, res);
    return r;
}

/* A state of N spheres at volume fraction phi with the positions of the
 * library's initialiser (seed) and velocities chosen here. */
static int initial_positions(const rg_params *p, rg_vec3 *r)
{
    char err[256];
    rg_sim *s = NULL;
    rg_status st = rgs_create(p, &s, err, sizeof err);
    CHECK(st == RG_OK, "rgs_create: %s", err);
    if (st != RG_OK) return -1;
    rgs_state(s, r, NULL, NULL);
    rgs_destroy(s);
    return 0;
}

/* Remove the mean of N vectors. */
static void remove_mean(int N, rg_vec3 *v)
{
    rg_vec3 m = {0, 0, 0};
    for (int i = 0; i < N; i++) m = rgv_add(m, v[i]);
    m = rgv_scale(m, 1.0 / N);
    for (int i = 0; i < N; i++) v[i] = rgv_sub(v[i], m);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* ------------------------------------------------------------------ */
/* 1. energy conservation of elastic smooth spheres                    */

static void test_elastic_energy(void)
{
    double t0 = now();
    rg_params p;
    rgs_params_default(&p);
    p.N = 500;
    p.phi = 0.2;
    p.e = 1.0;
    p.beta = -1.0;
    p.shear = 0.0;
    p.seed = 2385;
    char err[256];
    rg_sim *s = NULL;
    rg_status st = rgs_create(&p, &s, err, sizeof err);
    CHECK(st == RG_OK, "rgs_create: %s", err);
    if (st != RG_OK) return;
    int N = p.N;
    rg_vec3 *v = malloc((size_t)N * sizeof *v);
    rg_vec3 *w = malloc((size_t)N * sizeof *w);
    rgs_state(s, NULL, v, w);
    double E0 = kinetic_energy(N, v);
    double Erot0 = 0.25 * p.kappa * kinetic_energy(N, w);
    double worst = 0.0, worst_rot = 0.0, worst_p = 0.0;
    const uint64_t total = 1000000, chunk = 10000;
    int ok = 1;
    for (uint64_t done = 0; done < total && ok; done += chunk) {
        if (step_collisions(s, chunk) != 0) ok = 0;
        rgs_rebase(s); /* as a long run does */
        rgs_state(s, NULL, v, w);
        double dE = fabs(kinetic_energy(N, v) / E0 - 1.0);
        double dR = fabs(0.25 * p.kappa * kinetic_energy(N, w) / Erot0 - 1.0);
        rg_vec3 P = {0, 0, 0};
        for (int i = 0; i < N; i++) P = rgv_add(P, v[i]);
        double dP = sqrt(rgv_norm2(P) / (2.0 * E0 * N)); /* |P| / (N v_rms) */
        if (dE > worst) worst = dE;
        if (dR > worst_rot) worst_rot = dR;
        if (dP > worst_p) worst_p = dP;
    }
    CHECK(ok, "the engine stopped before %llu collisions",
          (unsigned long long)total);
    char msg[256];
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "invariants: %s", msg);
    fprintf(stderr,
            "  N %d phi %g: %llu collisions, max |E/E0 - 1| = %.3g "
            "(tol 1e-10), "
            "spin energy %.3g, |P|/(N v_rms) %.3g, %.1f s\n",
            N, p.phi, (unsigned long long)rgs_collisions(s), worst, worst_rot,
            worst_p, now() - t0);
    CHECK(rgs_collisions(s) >= total, "only %llu collisions",
          (unsigned long long)rgs_collisions(s));
    CHECK(worst <= 1e-10, "kinetic energy drifted by %.3g relative", worst);
    CHECK(worst_rot == 0.0 || worst_rot <= 1e-14,
          "smooth spheres changed the spins: %.3g", worst_rot);
    CHECK(worst_p <= 1e-12, "total momentum drifted: %.3g", worst_p);
    free(v);
    free(w);
    rgs_destroy(s);
}

/* ------------------------------------------------------------------ */
/* 2. Maxwell velocities from a non-Maxwellian start                   */

/* Standard normal CDF */
static double phi_cdf(double x)
{
    return 0.5 * erfc(-x / sqrt(2.0));
}

static void test_maxwell(void)
{
    double t0 = now();
    rg_params p;
    rgs_params_default(&p);
    p.N = 1000;
    p.phi = 0.1;
    p.e = 1.0;
    p.beta = -1.0;
    p.shear = 0.0;
    p.seed = 7411;
    int N = p.N;
    size_t n = (size_t)N;
    rg_vec3 *r = malloc(n * sizeof *r), *v = malloc(n * sizeof *v),
            *w = calloc(n, sizeof *w);
    if (initial_positions(&p, r) != 0) {
        free(r);
        free(v);
        free(w);
        return;
    }
    /* every speed the same, directions isotropic: a component is uniform
     * on [-s, s] (kurtosis 1.8), far from a Gaussian */
    uint64_t g = 0x5eed2385ULL;
    for (int i = 0; i < N; i++) {
        double cz = 2.0 * mix_uniform(&g) - 1.0;
        double ph = 2.0 * M_PI * mix_uniform(&g);
        double sz = sqrt(1.0 - cz * cz), sp = sqrt(3.0);
        v[i] = rgv_make(sp * sz * cos(ph), sp * sz * sin(ph), sp * cz);
    }
    remove_mean(N, v);
    {
        /* the start really is far from a Gaussian */
        double m2 = 0, m4 = 0;
        for (int i = 0; i < N; i++) {
            double c[3] = {v[i].x, v[i].y, v[i].z};
            for (int a = 0; a < 3; a++) {
                m2 += c[a] * c[a];
                m4 += c[a] * c[a] * c[a] * c[a];
            }
        }
        double k0 = (m4 / (3 * N)) / ((m2 / (3 * N)) * (m2 / (3 * N)));
        fprintf(stderr, "  initial kurtosis %.3f (uniform components: 1.8)\n",
                k0);
        CHECK(k0 < 2.0, "initial kurtosis %g", k0);
    }
    char err[256];
    rg_sim *s = NULL;
    rg_status st = rgs_create_state(&p, r, v, w, &s, err, sizeof err);
    CHECK(st == RG_OK, "rgs_create_state: %s", err);
    if (st != RG_OK) {
        free(r);
        free(v);
        free(w);
        return;
    }
    double T;
    {
        double th;
        temperatures(N, v, w, p.kappa, &T, &th);
    }
    /* melt: 30 collisions per particle (the velocity memory decays as
     * exp(-2 nu t / 3), Enskog) */
    CHECK(step_collisions(s, (uint64_t)(30 * N / 2)) == 0, "engine stopped");
    /* snapshots 5 collisions per particle apart: velocity correlation
     * exp(-10/3) = 0.04 between them, negligible for fourth moments */
    enum { NSNAP = 400, NBATCH = 20 };
    size_t nval = (size_t)NSNAP * 3 * n;
    double *x = malloc(nval * sizeof *x);
    /* sums of c^2 and c^4 per batch of snapshots, per component (x, y, z)
     * and pooled (index 3) */
    double b2[NBATCH][4], b4[NBATCH][4];
    memset(b2, 0, sizeof b2);
    memset(b4, 0, sizeof b4);
    size_t m = 0;
    for (int k = 0; k < NSNAP; k++) {
        if (step_collisions(s, (uint64_t)(5 * N / 2)) != 0) break;
        rgs_rebase(s);
        rgs_state(s, NULL, v, NULL);
        double sd = sqrt(T); /* elastic: T is constant (test 1) */
        int b = k * NBATCH / NSNAP;
        for (int i = 0; i < N; i++) {
            double c[3] = {v[i].x / sd, v[i].y / sd, v[i].z / sd};
            for (int a = 0; a < 3; a++) {
                double c2 = c[a] * c[a];
                b2[b][a] += c2;
                b4[b][a] += c2 * c2;
                b2[b][3] += c2;
                b4[b][3] += c2 * c2;
                x[m++] = c[a];
            }
        }
    }
    CHECK(m == nval, "only %zu of %zu values", m, nval);
    /* microcanonical, zero momentum: velocities uniform on a sphere of
     * D = 3(N-1) dimensions, whose projections have kurtosis 3D/(D+2) */
    double D = 3.0 * (N - 1);
    double k_theory = 3.0 * D / (D + 2.0);
    const char *name[4] = {"x", "y", "z", "pooled"};
    for (int a = 0; a < 4; a++) {
        double cnt = (double)NSNAP * N * (a == 3 ? 3.0 : 1.0); /* values */
        double S2 = 0, S4 = 0, kb[NBATCH], kbm = 0, kbv = 0;
        for (int b = 0; b < NBATCH; b++) {
            S2 += b2[b][a];
            S4 += b4[b][a];
            kb[b] = b4[b][a] * (cnt / NBATCH) / (b2[b][a] * b2[b][a]);
            kbm += kb[b] / NBATCH;
        }
        for (int b = 0; b < NBATCH; b++) kbv += (kb[b] - kbm) * (kb[b] - kbm);
        double kurt = S4 * cnt / (S2 * S2);
        double err_batch = sqrt(kbv / (NBATCH - 1) / NBATCH);
        double err_gauss = sqrt(24.0 / cnt); /* independent Gaussian values */
        double sig = fmax(err_batch, err_gauss);
        fprintf(stderr,
                "  kurtosis <c^4>/<c^2>^2 (%s) = %.4f vs %.4f: %+.1f sigma "
                "(sigma %.4f: batches %.4f, Gaussian sampling %.4f)\n",
                name[a], kurt, k_theory, (kurt - k_theory) / sig, sig,
                err_batch, err_gauss);
        CHECK_NEAR(kurt, k_theory, 4.0 * sig, "kurtosis");
        CHECK(sig < 0.02, "kurtosis error %g too large to tell", sig);
    }
    /* Kolmogorov-Smirnov of the pooled components against N(0, 1) */
    qsort(x, m, sizeof *x, cmp_double);
    double dks = 0.0;
    for (size_t i = 0; i < m; i++) {
        double F = phi_cdf(x[i]);
        double lo = F - (double)i / (double)m;
        double hi = (double)(i + 1) / (double)m - F;
        if (lo > dks) dks = lo;
        if (hi > dks) dks = hi;
    }
    /* independent values: P(sqrt(n) D > 1.95) = 0.001. The three components
     * of one snapshot are not independent of each other only through the
     * fixed energy (order 1/N), so take n = the number of values. */
    double dcrit = 1.95 / sqrt((double)m);
    fprintf(stderr,
            "  KS distance to the Gaussian D = %.5f over %zu values "
            "(critical %.5f at p = 0.001), %.1f s\n",
            dks, m, dcrit, now() - t0);
    CHECK(dks < dcrit, "KS distance %.5f above %.5f", dks, dcrit);
    free(x);
    free(r);
    free(v);
    free(w);
    rgs_destroy(s);
}

/* ------------------------------------------------------------------ */
/* 3. Carnahan-Starling pressure and Enskog collision rate, phi = 0.3  */

static void test_pressure_cs(void)
{
    double t0 = now();
    enum { NRUN = 4 };
    double phi = 0.3;
    double Z[NRUN], Rn[NRUN], G[NRUN];
    int N = 2000;
    for (int k = 0; k < NRUN; k++) {
        rg_run_config c;
        rgrun_config_default(&c);
        c.p.N = N;
        c.p.phi = phi;
        c.p.e = 1.0;
        c.p.beta = -1.0;
        c.p.shear = 0.0;
        c.p.seed = 301 + (uint64_t)k;
        c.warmup = 50;   /* melts the lattice start */
        c.collisions = 400;
        c.sample_every = 2;
        rg_result res;
        rg_run *r = driver_run(&c, &res);
        if (!r) return;
        double L = rgs_L(rgrun_sim(r));
        double n = N / (L * L * L);
        double P = (res.P[0][0] + res.P[1][1] + res.P[2][2]) / 3.0;
        Z[k] = P / (n * res.T.mean);
        Rn[k] = res.collision_rate / nu_enskog(phi, res.T.mean);
        /* both measure g(1+): Z - 1 = 4 phi g(1+) and nu = 4 g(1+) n
         * sqrt(pi T), exactly in equilibrium */
        G[k] = ((Z[k] - 1.0) / (4.0 * phi)) /
               (res.collision_rate / (4.0 * n * sqrt(M_PI * res.T.mean)));
        fprintf(stderr,
                "  seed %llu: T %.6f, Z %.5f, nu / nu_Enskog %.5f, steady %d\n",
                (unsigned long long)c.p.seed, res.T.mean, Z[k], Rn[k],
                res.steady);
        CHECK(res.steady == 1, "equilibrium not reported as steady");
        CHECK(fabs(res.P[0][1]) < 0.02 * P && fabs(res.P[0][2]) < 0.02 * P &&
                  fabs(res.P[1][2]) < 0.02 * P,
              "off-diagonal pressure in equilibrium: %g %g %g", res.P[0][1],
              res.P[0][2], res.P[1][2]);
        rgrun_destroy(r);
    }
    double zm = 0, zv = 0, rm = 0, rv = 0, gm = 0;
    for (int k = 0; k < NRUN; k++) {
        zm += Z[k] / NRUN;
        rm += Rn[k] / NRUN;
        gm += G[k] / NRUN;
    }
    for (int k = 0; k < NRUN; k++) {
        zv += (Z[k] - zm) * (Z[k] - zm);
        rv += (Rn[k] - rm) * (Rn[k] - rm);
    }
    double zerr = sqrt(zv / (NRUN - 1) / NRUN);
    double rerr = sqrt(rv / (NRUN - 1) / NRUN);
    double zcs = z_cs(phi);
    fprintf(stderr,
            "  phi %g N %d: Z = %.5f +- %.5f vs Carnahan-Starling %.5f "
            "(%+.2f%%, tol 0.5%%); nu/nu_Enskog = %.5f +- %.5f (%+.2f%%, tol "
            "1%%); %.1f s\n",
            phi, N, zm, zerr, zcs, 100.0 * (zm / zcs - 1.0), rm, rerr,
            100.0 * (rm - 1.0), now() - t0);
    fprintf(stderr,
            "  g(1+) from the virial / g(1+) from the collision rate = %.5f "
            "(exactly 1 in equilibrium; tol 0.3%%)\n",
            gm);
    CHECK_NEAR(gm, 1.0, 0.003, "virial vs collision-rate contact value");
    /* the tolerances are at least 3 standard errors: 0.5 % of Z and 1 % of
     * the rate (Carnahan-Starling itself is within 0.1 % of the hard-sphere
     * pressure at phi 0.3) */
    CHECK(zerr > 0.0 && zerr <= 0.005 / 3.0 * zcs,
          "statistical error of Z %g: above a third of the tolerance", zerr);
    CHECK(rerr > 0.0 && rerr <= 0.01 / 3.0,
          "statistical error of the rate %g: above a third of the tolerance",
          rerr);
    CHECK_NEAR(zm / zcs, 1.0, 0.005, "Z / Z_CS");
    CHECK_NEAR(rm, 1.0, 0.01, "collision rate / Enskog");
}

/* ------------------------------------------------------------------ */
/* 4. equipartition of rough elastic spheres                           */

static void test_rough_equipartition(void)
{
    double t0 = now();
    rg_params p;
    rgs_params_default(&p);
    p.N = 1000;
    p.phi = 0.1;
    p.e = 1.0;
    p.beta = 1.0;
    p.shear = 0.0;
    p.seed = 9173;
    int N = p.N;
    size_t n = (size_t)N;
    rg_vec3 *r = malloc(n * sizeof *r), *v = malloc(n * sizeof *v),
            *w = malloc(n * sizeof *w);
    if (initial_positions(&p, r) != 0) {
        free(r);
        free(v);
        free(w);
        return;
    }
    /* T = 1.6, theta = 0.4: the equilibrium has T = theta = 1 */
    uint64_t g = 0xabcdef12ULL;
    double Tstart = 1.6, thstart = 0.4, inertia = 0.25 * p.kappa;
    for (int i = 0; i < N; i++) {
        v[i] = rgv_make(mix_normal(&g), mix_normal(&g), mix_normal(&g));
        w[i] = rgv_make(mix_normal(&g), mix_normal(&g), mix_normal(&g));
    }
    remove_mean(N, v);
    remove_mean(N, w);
    double T, th;
    temperatures(N, v, w, p.kappa, &T, &th);
    for (int i = 0; i < N; i++) {
        v[i] = rgv_scale(v[i], sqrt(Tstart / T));
        w[i] = rgv_scale(w[i], sqrt(thstart / th));
    }
    temperatures(N, v, w, p.kappa, &T, &th);
    double E0 = kinetic_energy(N, v) + inertia * kinetic_energy(N, w);
    char err[256];
    rg_sim *s = NULL;
    rg_status st = rgs_create_state(&p, r, v, w, &s, err, sizeof err);
    CHECK(st == RG_OK, "rgs_create_state: %s", err);
    if (st != RG_OK) {
        free(r);
        free(v);
        free(w);
        return;
    }
    fprintf(stderr, "  start: T %.4f theta %.4f\n", T, th);
    /* relaxation: 20 collisions per particle */
    CHECK(step_collisions(s, (uint64_t)(20 * N / 2)) == 0, "engine stopped");
    rgs_state(s, NULL, v, w);
    temperatures(N, v, w, p.kappa, &T, &th);
    fprintf(stderr, "  after 20 coll/particle: T %.4f theta %.4f\n", T, th);
    enum { NS = 1000 };
    double *a = malloc(NS * sizeof *a), *b = malloc(NS * sizeof *b);
    double worstE = 0.0;
    for (int k = 0; k < NS; k++) {
        if (step_collisions(s, (uint64_t)(N / 2)) != 0) break;
        rgs_rebase(s);
        rgs_state(s, NULL, v, w);
        temperatures(N, v, w, p.kappa, &a[k], &b[k]);
        double E = kinetic_energy(N, v) + inertia * kinetic_energy(N, w);
        if (fabs(E / E0 - 1.0) > worstE) worstE = fabs(E / E0 - 1.0);
    }
    rg_estimate q = rgst_block_ratio(b, a, NS);
    rg_estimate Tm = rgst_block_mean(a, NS), thm = rgst_block_mean(b, NS);
    fprintf(stderr,
            "  N %d phi %g kappa %g: T %.4f theta %.4f, "
            "theta/T = %.4f +- %.4f vs "
            "1 (tol 4 sigma); |E/E0 - 1| <= %.2g; %.1f s\n",
            N, p.phi, p.kappa, Tm.mean, thm.mean, q.mean, q.err, worstE,
            now() - t0);
    CHECK(q.err > 0.0 && q.err <= 0.003, "error of theta/T %g: too large "
          "to tell", q.err);
    CHECK_NEAR(q.mean, 1.0, 4.0 * q.err, "theta / T");
    CHECK(worstE < 1e-10, "rough elastic energy drifted by %g", worstE);
    /* the total energy fixes T + theta = 2 here (E0 = 3/2 N (1.6 + 0.4)) */
    CHECK_NEAR(Tm.mean + thm.mean, Tstart + thstart, 0.01, "T + theta");
    free(a);
    free(b);
    free(r);
    free(v);
    free(w);
    rgs_destroy(s);
}

/* ------------------------------------------------------------------ */
/* 5. Haff's law of free cooling                                       */

/* Homogeneous cooling of smooth spheres (physics.md): with
 * zeta = (1 - e^2) nu(T0) / 3 (1 + 3 a2 / 16), 1 / sqrt(T) grows linearly,
 * 1/sqrt(T0) (1 + zeta t / 2). a2 = 16 (1 - e)(1 - 2 e^2) / (81 - 17 e +
 * 30 e^2 (1 - e)) is the first Sonine coefficient of the homogeneous
 * cooling state (van Noije & Ernst, Granular Matter 1, 57 (1998)): -0.0146
 * at e = 0.9, a 0.27 % slower cooling than the Maxwellian estimate. One run
 * gives the fitted slope over the theory's and the worst T / T_Haff - 1
 * down to T0 / 100. */
typedef struct {
    double slope_ratio; /* fitted d(1/sqrt(T))/dt over the theory's */
    double worst, worst_t, dev_end, Tlast;
    int used, rescales, steady, monotone_t;
} haff_out;

static int haff_run(uint64_t seed, haff_out *h)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 4000;
    c.p.phi = 0.01;
    c.p.e = 0.9;
    c.p.beta = -1.0;
    c.p.shear = 0.0;
    c.p.T0 = 1.0;
    c.p.seed = seed;
    c.warmup = 0;
    /* 6 / (1 - e^2) ln(10) = 73 collisions per particle bring T to T0/100 */
    c.collisions = 80;
    c.sample_every = 0.5;
    rg_result res;
    rg_run *r = driver_run(&c, &res);
    if (!r) return -1;
    const double e = c.p.e;
    double a2 = 16.0 * (1.0 - e) * (1.0 - 2.0 * e * e) /
                (81.0 - 17.0 * e + 30.0 * e * e * (1.0 - e));
    double zeta = (1.0 - e * e) * nu_enskog(c.p.phi, c.p.T0) / 3.0 *
                  (1.0 + 3.0 * a2 / 16.0);
    size_t ns;
    const rg_sample *smp = rgrun_samples(r, &ns);
    double *x = malloc((ns ? ns : 1) * sizeof *x);
    double *y = malloc((ns ? ns : 1) * sizeof *y);
    memset(h, 0, sizeof *h);
    h->Tlast = c.p.T0;
    h->monotone_t = 1;
    for (size_t k = 0; k < ns && x && y; k++) {
        if (k > 0 && !(smp[k].t >= smp[k - 1].t)) h->monotone_t = 0;
        double a = 1.0 + 0.5 * zeta * smp[k].t;
        double Th = c.p.T0 / (a * a);
        if (Th < 0.01 * c.p.T0) break; /* the homogeneous stage, T0 .. T0/100 */
        double dev = smp[k].o.T / Th - 1.0;
        if (fabs(dev) > fabs(h->worst)) {
            h->worst = dev;
            h->worst_t = smp[k].t;
        }
        h->Tlast = smp[k].o.T;
        h->dev_end = dev;
        x[h->used] = smp[k].t;
        y[h->used] = 1.0 / sqrt(smp[k].o.T / c.p.T0);
        h->used++;
    }
    double slope = NAN, icpt = NAN;
    if (x && y && rgst_line_fit(x, y, (size_t)h->used, &slope, &icpt) == 0)
        h->slope_ratio = slope / (0.5 * zeta);
    else
        h->slope_ratio = NAN;
    h->rescales = res.rescales;
    h->steady = res.steady;
    free(x);
    free(y);
    rgrun_destroy(r);
    return 0;
}

static void test_haff(void)
{
    double t0 = now();
    haff_out h;
    if (haff_run(5501, &h) != 0) return;
    fprintf(stderr,
            "  N 4000 phi 0.01 e 0.9: %d samples down to T = %.4f T0; fitted "
            "cooling rate / theory = %.5f (tol 1%%); worst T/T_Haff - 1 = "
            "%+.4f at t = %.1f, at the end %+.4f (tol 3%%); %d rescales; "
            "%.1f s\n",
            h.used, h.Tlast, h.slope_ratio, h.worst, h.worst_t, h.dev_end,
            h.rescales, now() - t0);
    CHECK(h.monotone_t, "sample times are not increasing");
    CHECK(h.used >= 100, "only %d samples in the homogeneous stage", h.used);
    CHECK(h.Tlast < 0.02, "T fell only to %g T0", h.Tlast);
    /* one run: the rate scatters by about 0.5 % from seed to seed
     * (haff_seeds), so 1 % is about 2 standard errors */
    CHECK_NEAR(h.slope_ratio, 1.0, 0.01, "cooling rate / Haff");
    /* the single samples: the start's relaxation to the cooling state and
     * the fluctuations reach 2.2 % in one of nine seeds */
    CHECK(fabs(h.worst) <= 0.03, "T / T_Haff - 1 = %g at t = %g", h.worst,
          h.worst_t);
    CHECK(h.rescales > 0, "the run never rescaled (test meant to cover it)");
    CHECK(h.steady == 0, "free cooling reported as steady");
}

/* Long: eight seeds; their mean rate within 4 standard errors of the
 * theory, the standard error from their spread and bounded. */
static void test_haff_seeds(void)
{
    double t0 = now();
    enum { NS = 8 };
    double q[NS], m = 0.0, v = 0.0;
    for (int k = 0; k < NS; k++) {
        haff_out h;
        if (haff_run(7001 + (uint64_t)k, &h) != 0) return;
        q[k] = h.slope_ratio;
        m += q[k] / NS;
        CHECK(fabs(h.worst) <= 0.03, "seed %d: T / T_Haff - 1 = %g", k,
              h.worst);
    }
    for (int k = 0; k < NS; k++) v += (q[k] - m) * (q[k] - m);
    double err = sqrt(v / (NS - 1) / NS);
    fprintf(stderr,
            "  %d seeds: cooling rate / theory = %.5f +- %.5f (%+.1f sigma); "
            "%.1f s\n",
            NS, m, err, (m - 1.0) / err, now() - t0);
    /* the rate scatters by about 0.5 % from seed to seed (two sets of eight
     * seeds gave 0.36 % and 0.60 %), a standard error of about 0.0018 for
     * eight; the bound keeps the mean's test at 4 errors within 1.2 % */
    CHECK(err > 0.0 && err <= 0.003, "error of the rate %g", err);
    CHECK_NEAR(m, 1.0, 4.0 * err, "cooling rate / Haff (8 seeds)");
}

/* ------------------------------------------------------------------ */
/* 5b. rough free cooling: theta / T reaches a constant                */

/* Rough inelastic spheres cool with theta/T tending to a constant: with
 * the Maxwellian closure of Luding, Huthmann, McNamara & Zippelius (PRE 58,
 * 3416 (1998)) for 3D, dT/dt = G sqrt(T) (-A T + B theta), dtheta/dt =
 * G sqrt(T) (B T - C theta), A = (1 - e^2)/4 + eta (1 - eta), B = eta^2 /
 * kappa, C = (eta / kappa)(1 - eta / kappa), eta = kappa (1 + beta) /
 * (2 (1 + kappa)), so r = theta / T obeys B r^2 + (C - A) r - B = 0. (In
 * steady shear the same closure gives physics.md's r = B / C.) One run from
 * theta = T: theta/T over collisions per particle [15, 45) and [45, 75). */
typedef struct {
    double r0, r1, r1_err, r2, r2_err;
} rough_out;

static double r_hcs(double e, double beta, double kappa)
{
    double eta = kappa * (1.0 + beta) / (2.0 * (1.0 + kappa));
    double A = 0.25 * (1.0 - e * e) + eta * (1.0 - eta);
    double B = eta * eta / kappa;
    double C = (eta / kappa) * (1.0 - eta / kappa);
    return (A - C + sqrt((A - C) * (A - C) + 4.0 * B * B)) / (2.0 * B);
}

static int rough_run(uint64_t seed, rough_out *o)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 2000;
    c.p.phi = 0.01;
    c.p.e = 0.9;
    c.p.beta = 0.0;
    c.p.kappa = 0.4;
    c.p.shear = 0.0;
    c.p.T0 = 1.0;
    c.p.seed = seed;
    c.warmup = 0;
    c.collisions = 75;
    c.sample_every = 0.25;
    rg_result res;
    rg_run *r = driver_run(&c, &res);
    if (!r) return -1;
    size_t ns;
    const rg_sample *smp = rgrun_samples(r, &ns);
    double *a = malloc((ns ? ns : 1) * sizeof *a);
    double *b = malloc((ns ? ns : 1) * sizeof *b);
    size_t na = 0, nb = 0;
    o->r0 = ns ? smp[0].o.theta / smp[0].o.T : (double)NAN;
    for (size_t k = 0; k < ns && a && b; k++) {
        double q = smp[k].o.theta / smp[k].o.T;
        if (smp[k].cpp >= 15.0 && smp[k].cpp < 45.0) a[na++] = q;
        else if (smp[k].cpp >= 45.0) b[nb++] = q;
    }
    rg_estimate e1 = rgst_block_mean(a, na), e2 = rgst_block_mean(b, nb);
    o->r1 = e1.mean;
    o->r1_err = e1.err;
    o->r2 = e2.mean;
    o->r2_err = e2.err;
    free(a);
    free(b);
    rgrun_destroy(r);
    return 0;
}

static void test_rough_cooling(void)
{
    double t0 = now();
    rough_out o;
    if (rough_run(41, &o) != 0) return;
    double th = r_hcs(0.9, 0.0, 0.4);
    fprintf(stderr,
            "  e 0.9 beta 0 kappa 0.4: theta/T %.3f at the start, %.4f +- "
            "%.4f over 15-45 collisions per particle, %.4f +- %.4f over "
            "45-75; closure theory %.4f; %.1f s\n",
            o.r0, o.r1, o.r1_err, o.r2, o.r2_err, th, now() - t0);
    /* it moved far from the start, to a value that stays put: the two
     * windows agree within 6 % (their ratio scatters by about 2 % from
     * seed to seed; rough_cooling_seeds tests the mean change against its
     * error), near the closure's value (which, like the sheared one, holds
     * to a few per cent) */
    CHECK(fabs(o.r0 - 1.0) < 0.05, "start: theta/T = %g, not 1", o.r0);
    CHECK(fabs(o.r1 - o.r0) > 0.3, "theta/T hardly moved: %g -> %g", o.r0,
          o.r1);
    CHECK_NEAR(o.r2 / o.r1, 1.0, 0.06, "theta/T late over early");
    CHECK_NEAR(o.r1 / th, 1.0, 0.10, "theta/T vs the closure theory");
    CHECK_NEAR(o.r2 / th, 1.0, 0.10, "theta/T vs the closure theory (late)");
}

/* Long: ten seeds; the change of theta/T from the early to the late window,
 * averaged, is zero within 4 standard errors (taken from the spread over
 * seeds, bounded above at 1 %). */
static void test_rough_cooling_seeds(void)
{
    double t0 = now();
    enum { NS = 10 };
    double d[NS], m = 0.0, v = 0.0, rm = 0.0;
    for (int k = 0; k < NS; k++) {
        rough_out o;
        if (rough_run(51 + (uint64_t)k, &o) != 0) return;
        d[k] = o.r2 / o.r1 - 1.0;
        m += d[k] / NS;
        rm += 0.5 * (o.r1 + o.r2) / NS;
    }
    for (int k = 0; k < NS; k++) v += (d[k] - m) * (d[k] - m);
    double err = sqrt(v / (NS - 1) / NS);
    double th = r_hcs(0.9, 0.0, 0.4);
    fprintf(stderr,
            "  %d seeds: late / early theta/T - 1 = %+.4f +- %.4f; mean "
            "theta/T %.4f vs closure %.4f (%+.1f%%); %.1f s\n",
            NS, m, err, rm, th, 100.0 * (rm / th - 1.0), now() - t0);
    CHECK(err > 0.0 && err <= 0.01, "error %g", err);
    CHECK_NEAR(m, 0.0, 4.0 * err, "change of theta/T");
    CHECK_NEAR(rm / th, 1.0, 0.10, "theta/T vs the closure theory");
}

/* ------------------------------------------------------------------ */
/* 6. uniform shear                                                    */

typedef struct {
    double beta;
    uint64_t seed;
    rg_result res;
    double L, N;
    double slope_err; /* standard error of the fitted profile slope */
    double Edot;      /* d(1.5 (T + theta))/dt over the measured samples */
    double Edot_err;  /* its error from the fluctuations of T + theta */
} shear_case;

/* The profile slope's standard error from the scatter of the bins about
 * the line (least squares: s^2 / Sxx, s^2 = sum of squared residuals over
 * nb - 2), and the energy change rate per particle over the measurement. */
static void shear_extras(const rg_run *r, shear_case *sc)
{
    int nb = rgrun_config(r)->profile_bins;
    double y[64], vx[64];
    sc->slope_err = NAN;
    if (nb >= 3 && nb <= 64) {
        rgrun_profile(r, y, vx);
        double my = 0, mv = 0, sxx = 0, sxy = 0, ss = 0;
        for (int b = 0; b < nb; b++) my += y[b] / nb, mv += vx[b] / nb;
        for (int b = 0; b < nb; b++) {
            sxx += (y[b] - my) * (y[b] - my);
            sxy += (y[b] - my) * (vx[b] - mv);
        }
        double sl = sxy / sxx;
        for (int b = 0; b < nb; b++) {
            double d = vx[b] - mv - sl * (y[b] - my);
            ss += d * d;
        }
        sc->slope_err = sqrt(ss / (nb - 2) / sxx);
    }
    size_t ns, k0 = 0;
    const rg_sample *smp = rgrun_samples(r, &ns);
    while (k0 < ns && !smp[k0].measuring) k0++;
    sc->Edot = sc->Edot_err = NAN;
    if (ns >= k0 + 2) {
        const rg_obs *a = &smp[k0].o, *b = &smp[ns - 1].o;
        double dt = smp[ns - 1].t - smp[k0].t;
        sc->Edot = 1.5 * ((b->T + b->theta) - (a->T + a->theta)) / dt;
        /* each end fluctuates by about (T + theta) sqrt(2 / (3 N)) */
        sc->Edot_err = 1.5 * sqrt(2.0) * (a->T + a->theta) *
                       sqrt(2.0 / (3.0 * sc->N)) / dt;
    }
}

static int shear_run(shear_case *sc)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 2000;
    c.p.phi = 0.01;
    c.p.e = 0.9;
    c.p.beta = sc->beta;
    c.p.kappa = 0.4;
    c.p.shear = 1.0;
    c.p.T0 = 1.0;
    c.p.seed = sc->seed;
    c.warmup = 150;
    c.collisions = 300;
    c.sample_every = 1;
    rg_run *r = driver_run(&c, &sc->res);
    if (!r) return -1;
    sc->L = rgs_L(rgrun_sim(r));
    sc->N = c.p.N;
    shear_extras(r, sc);
    rgrun_destroy(r);
    return 0;
}

static void test_shear_theta(void)
{
    double t0 = now();
    const double betas[3] = {-0.5, 0.0, 0.5};
    for (int k = 0; k < 3; k++) {
        double t1 = now();
        shear_case sc;
        memset(&sc, 0, sizeof sc);
        sc.beta = betas[k];
        sc.seed = 11;
        if (shear_run(&sc) != 0) return;
        const rg_result *res = &sc.res;
        double th = rgc_theta_over_T_theory(0.4, sc.beta);
        double th_here = 0.4 * (1.0 + sc.beta) / (1.0 + 0.8 - sc.beta);
        CHECK_NEAR(th, th_here, 1e-12, "rgc_theta_over_T_theory");
        double dev = res->theta_over_T.mean / th_here - 1.0;
        double srel = (res->profile_slope - 1.0);
        double rrel = res->profile_rms / (1.0 * sc.L);
        fprintf(stderr,
                "  beta %+.1f: T %.3f +- %.3f, theta/T = %.4f +- %.4f vs %.4f "
                "(%+.2f%%, tol 10%%); slope %.4f +- %.4f (%+.1f sigma), rms "
                "%.4f shear L; steady %d (drift %+.3f); %.1f s\n",
                sc.beta, res->T.mean, res->T.err, res->theta_over_T.mean,
                res->theta_over_T.err, th_here, 100.0 * dev, res->profile_slope,
                sc.slope_err, srel / sc.slope_err, rrel, res->steady,
                res->T_drift, now() - t1);
        CHECK(fabs(dev) <= 0.10, "beta %g: theta/T %g vs %g", sc.beta,
              res->theta_over_T.mean, th_here);
        /* the imposed rate within 4 standard errors of the fit, the error
         * bounded (so that a few sigma are a few tenths of a per cent) */
        CHECK(sc.slope_err > 0.0 && sc.slope_err <= 0.005,
              "beta %g: slope error %g", sc.beta, sc.slope_err);
        CHECK(fabs(srel) <= 4.0 * sc.slope_err,
              "beta %g: profile slope %g +- %g", sc.beta, res->profile_slope,
              sc.slope_err);
        /* energy balance of the steady state: the shear work per particle
         * and time, -shear P_yx V / N (P_yx: the flux of x momentum across
         * a y plane), equals the dissipation rate plus the (small) change of
         * the energy 3/2 (T + theta). The collisional parts of both are
         * sums over the same collisions; what is left is the sampling of
         * the kinetic part n <C_x C_y> and of T at the two ends. */
        {
            double V = sc.L * sc.L * sc.L, shear = 1.0;
            double W = -shear * res->P[1][0] * V / sc.N;
            double D = res->dissipation_rate;
            double sW = shear * res->Txy.err; /* n V / N = 1 */
            double sig = sqrt(sW * sW + sc.Edot_err * sc.Edot_err);
            double gap = W - D - sc.Edot;
            fprintf(stderr,
                    "    energy balance: shear work %.5f, dissipation %.5f, "
                    "dE/dt %+.5f per particle and time: gap %+.5f = %+.1f "
                    "sigma (sigma %.5f = %.2f%% of the dissipation)\n",
                    W, D, sc.Edot, gap, gap / sig, sig, 100.0 * sig / D);
            CHECK(sig > 0.0 && sig <= 0.01 * D,
                  "beta %g: energy balance error %g: above 1%% of %g", sc.beta,
                  sig, D);
            CHECK(fabs(gap) <= 4.0 * sig,
                  "beta %g: shear work %g vs dissipation %g + dE/dt %g",
                  sc.beta, W, D, sc.Edot);
        }
        CHECK(rrel <= 0.01, "beta %g: profile rms %g shear L", sc.beta, rrel);
        CHECK(res->steady == 1, "beta %g: not steady (%s)", sc.beta,
              res->reason ? res->reason : "");
        CHECK(res->Txy.mean < 0.0, "beta %g: <C_x C_y> = %g not negative",
              sc.beta, res->Txy.mean);
    }
    fprintf(stderr, "  %.1f s\n", now() - t0);
}

static void test_shear_seeds(void)
{
    double t0 = now();
    enum { NSEED = 4 };
    shear_case sc[NSEED];
    for (int k = 0; k < NSEED; k++) {
        memset(&sc[k], 0, sizeof sc[k]);
        sc[k].beta = 0.0;
        sc[k].seed = 21 + (uint64_t)k;
        if (shear_run(&sc[k]) != 0) return;
        fprintf(stderr, "  beta 0 seed %llu: T %.4f +- %.4f, steady %d\n",
                (unsigned long long)sc[k].seed, sc[k].res.T.mean,
                sc[k].res.T.err, sc[k].res.steady);
        CHECK(sc[k].res.steady == 1, "seed %llu not steady",
              (unsigned long long)sc[k].seed);
        CHECK(isfinite(sc[k].res.T.err) && sc[k].res.T.err > 0.0,
              "no error bar");
    }
    /* a fixed tolerance: 3 % of T apart at most, each T known to 1 %
     * or better (a pair differs by at most 1.4 % in one standard error) */
    for (int k = 0; k < NSEED; k++)
        CHECK(sc[k].res.T.err <= 0.01 * sc[k].res.T.mean,
              "seed %llu: error of T %g too large to tell",
              (unsigned long long)sc[k].seed, sc[k].res.T.err);
    for (int a = 0; a < NSEED; a++)
        for (int b = a + 1; b < NSEED; b++) {
            const rg_estimate *x = &sc[a].res.T, *y = &sc[b].res.T;
            double tol = 0.03 * 0.5 * (x->mean + y->mean);
            fprintf(stderr, "  |T%d - T%d| = %.4f (tol %.4f, 3%%)\n", a + 1,
                    b + 1, fabs(x->mean - y->mean), tol);
            CHECK(fabs(x->mean - y->mean) <= tol, "seeds %d, %d: T %g vs %g",
                  a + 1, b + 1, x->mean, y->mean);
        }
    fprintf(stderr, "  %.1f s\n", now() - t0);
}

static void test_shear_heating(void)
{
    double t0 = now();
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 2000;
    c.p.phi = 0.01;
    c.p.e = 1.0;
    c.p.beta = 1.0;
    c.p.shear = 1.0;
    c.p.seed = 31;
    c.warmup = 0;
    c.collisions = 20;
    c.sample_every = 1;
    rg_result res;
    rg_run *r = driver_run(&c, &res);
    if (!r) return;
    size_t ns;
    const rg_sample *smp = rgrun_samples(r, &ns);
    double T_first = smp[0].o.T, T_last = smp[ns - 1].o.T;
    fprintf(stderr,
            "  e 1 beta 1 shear 1: T %.3f -> %.3f over %.0f coll/particle, "
            "drift %+.3f, steady %d (\"%s\"); %.1f s\n",
            T_first, T_last, c.collisions, res.T_drift, res.steady,
            res.state ? res.state : "", now() - t0);
    CHECK(res.steady == 0, "a heating gas reported as steady");
    CHECK(T_last > 2.0 * T_first, "T did not grow: %g -> %g", T_first, T_last);
    CHECK(res.T_drift > 0.05, "T drift %g", res.T_drift);
    rgrun_destroy(r);
}

/* A long free-cooling run with rescaling (T falls by 1e-40, over a dozen
 * rescales): the centre of mass stays at rest relative to the thermal
 * speed, the events per collision stay those of a homogeneous gas, and
 * theta/T holds a cooling state's value rather than falling away. Without
 * the removal of the centre-of-mass velocity at each rescale, its
 * round-off grows with each rescale until it carries the energy, T stops
 * falling and the events run away; a cap on the events stops such a run. */
static void test_cooling_rescaled(void)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 2000;
    c.p.phi = 0.01;
    c.p.e = 0.9;
    c.p.beta = 0.0;
    c.p.shear = 0.0;
    c.p.seed = 21;
    c.warmup = 400;
    c.collisions = 200;
    char err[256];
    rg_run *r = NULL;
    if (rgrun_create(&c, &r, err, sizeof err) != RG_OK) {
        CHECK(0, "rgrun_create: %s", err);
        return;
    }
    /* a homogeneous dilute gas takes about 16 events a collision */
    uint64_t cap = (uint64_t)(40.0 * (c.warmup + c.collisions) * c.p.N / 2);
    rg_status st = RG_OK;
    while (st == RG_OK && rgs_events(rgrun_sim(r)) < cap)
        st = rgrun_advance(r, 1u << 18);
    const rg_sim *s = rgrun_sim(r);
    double epc = (double)rgs_events(s) / (double)rgs_collisions(s);
    CHECK(st == RG_END, "the run ended (status %d after %.3g events, %.1f "
          "a collision)", (int)st, (double)rgs_events(s), epc);
    CHECK(epc < 25.0, "events per collision %.1f (homogeneous: about 16)", epc);
    int N = rgs_N(s);
    rg_vec3 *v = malloc((size_t)N * sizeof *v);
    rgs_state(s, NULL, v, NULL);
    rg_vec3 u = rgv_make(0, 0, 0);
    for (int i = 0; i < N; i++) u = rgv_add(u, v[i]);
    u = rgv_scale(u, 1.0 / N);
    double T = 0.0;
    for (int i = 0; i < N; i++) T += rgv_norm2(rgv_sub(v[i], u));
    T /= 3.0 * N;
    free(v);
    /* round-off of N velocities: |u| about sqrt(T / N) * 1e-15 */
    CHECK(rgv_norm2(u) < 1e-12 * T, "centre-of-mass speed^2 %.3g against T %.3g",
          rgv_norm2(u), T);
    rg_result res;
    rgrun_result(r, &res);
    double want = r_hcs(c.p.e, c.p.beta, c.p.kappa);
    printf("  %.0f events a collision, %d rescales, theta/T %.4f +- %.4f "
           "(closure %.4f)\n", epc, res.rescales, res.theta_over_T.mean,
           res.theta_over_T.err, want);
    CHECK(res.rescales >= 10, "%d rescales", res.rescales);
    CHECK(fabs(res.theta_over_T.mean / want - 1.0) < 0.1,
          "theta/T %.4f against the cooling state's closure %.4f (10 %%)",
          res.theta_over_T.mean, want);
    rgrun_destroy(r);
}

static const rgt_case cases[] = {
    {"elastic_energy", test_elastic_energy},
    {"maxwell", test_maxwell},
    {"pressure_cs", test_pressure_cs},
    {"rough_equipartition", test_rough_equipartition},
    {"haff", test_haff},
    {"rough_cooling", test_rough_cooling},
    {"cooling_rescaled", test_cooling_rescaled},
    {"shear_theta", test_shear_theta},
    {"shear_heating", test_shear_heating},
};

/* make check-long (--long): several seeds each */
static const rgt_case long_cases[] = {
    {"haff_seeds", test_haff_seeds},
    {"rough_cooling_seeds", test_rough_cooling_seeds},
    {"shear_seeds", test_shear_seeds},
};

int main(int argc, char **argv)
{
    return rgt_main_long(argc, argv, cases,
                         (int)(sizeof cases / sizeof cases[0]), long_cases,
                         (int)(sizeof long_cases / sizeof long_cases[0]));
}
