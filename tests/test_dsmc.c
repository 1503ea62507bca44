/*
 * test_dsmc.c - the engine against an independent oracle: a homogeneous
 * DSMC solution of the Boltzmann equation of rough inelastic spheres
 * (tests/dsmc.c, its own collision rule and random numbers, written from
 * docs/physics.md alone).
 *
 * Quick cases (make test):
 * - rule: the oracle's collision rule on random states with random e, beta,
 *   kappa and mu (constant beta, Walton, mu = 0): linear momentum, angular
 *   momentum about an arbitrary fixed point, the energy change against the
 *   closed forms of physics.md and friction.md, n.g' = -e n.g, g_t' =
 *   -beta g_t when sticking, |J_t| = mu |J_n| when sliding.
 * - dsmc_exact: what the DSMC must give exactly: the collision rate of a
 *   Maxwellian gas (<|v_ij|> = 4 sqrt(T/pi) with n pi d^2 = 1), perfectly
 *   rough elastic spheres (e = 1, beta = 1) keep theta = T and T + theta.
 * - dsmc_closure: the DSMC cooling state and sheared state against the
 *   Maxwellian closure (Huthmann & Zippelius 1997, Luding et al. 1998); the
 *   closure is an approximation: agreement to a few per cent is what is
 *   expected (the measured deviations are printed), and Walton's cooling
 *   state at mu 0.1 must run away (theta/T without bound).
 * - hcs_quick, usf_quick: engine against DSMC at (e, beta) = (0.9, 0), and
 *   under shear also Walton's e 0.9, beta0 0.4, mu 0.1: short runs with a
 *   3 % tolerance (the tight checks are the long cases).
 * Long cases (make check-long): theta/T of the engine against the DSMC
 * within 1 % at four points each, in the homogeneous cooling state and in
 * dilute uniform shear flow, each combined standard error bounded at
 * 0.33 % so that 1 % is three of them.
 * Every case prints what it measured. Fixed seeds: deterministic.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dsmc.h"
#include "harness.h"
#include "run.h"
#include "stats.h"
#include "vec.h"

static double cpu(void) { return (double)clock() / CLOCKS_PER_SEC; }

static const double KAPPA = 0.4;

/* ------------------------------------------------------------------ */
/* Maxwellian closure (derived from the rule of physics.md): per collision
 * with Maxwellian, uncorrelated velocities and spins,
 *   dT/dt = -(4/3) nu (A T - B theta),  dtheta/dt = (4/3) nu (B T - C theta)
 * with eta = kappa (1+beta) / (2 (1+kappa)), A = (1-e^2)/4 + eta (1-eta),
 * B = eta^2/kappa, C = (eta/kappa)(1 - eta/kappa). Cooling state: both
 * decay alike, B r^2 + (C - A) r - B = 0; shear (only T heated): r = B/C,
 * which is kappa (1+beta) / (1 + 2 kappa - beta). */
static void closure_abc(double e, double beta, double *A, double *B,
                        double *C)
{
    double eta = KAPPA * (1.0 + beta) / (2.0 * (1.0 + KAPPA));
    *A = 0.25 * (1.0 - e * e) + eta * (1.0 - eta);
    *B = eta * eta / KAPPA;
    *C = (eta / KAPPA) * (1.0 - eta / KAPPA);
}

static double closure_hcs(double e, double beta)
{
    double A, B, C;
    closure_abc(e, beta, &A, &B, &C);
    return (A - C + sqrt((A - C) * (A - C) + 4.0 * B * B)) / (2.0 * B);
}

static double closure_usf(double beta)
{
    return KAPPA * (1.0 + beta) / (1.0 + 2.0 * KAPPA - beta);
}

/* ------------------------------------------------------------------ */
/* the collision rule's invariants                                     */

static void v3_cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double v3_norm(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static void test_rule(void)
{
    dsmc_rng r;
    dsmc_rng_seed(&r, 20261225);
    double worst_p = 0, worst_L = 0, worst_E = 0, worst_n = 0, worst_t = 0,
           worst_s = 0, worst_w = 0;
    int nslid = 0, nstick = 0, ncases = 20000;
    for (int c = 0; c < ncases; c++) {
        dsmc_law law;
        law.e = dsmc_uniform(&r);
        law.beta = 2.0 * dsmc_uniform(&r) - 1.0;
        law.kappa = 0.05 + (2.0 / 3.0 - 0.05) * dsmc_uniform(&r);
        int kind = c % 3; /* constant beta, Walton, smooth-by-mu */
        law.mu = kind == 0 ? HUGE_VAL : kind == 1 ? dsmc_uniform(&r) : 0.0;
        double I = law.kappa / 4.0;
        double n[3], vi[3], vj[3], wi[3], wj[3], ri[3], rj[3], o[3];
        for (int k = 0; k < 3; k++) n[k] = dsmc_gauss(&r);
        double l = v3_norm(n);
        double ws = c % 2 ? 5.0 : 1.0; /* spin-dominated contacts too */
        for (int k = 0; k < 3; k++) {
            n[k] /= l;
            vi[k] = dsmc_gauss(&r);
            vj[k] = dsmc_gauss(&r);
            wi[k] = ws * dsmc_gauss(&r);
            wj[k] = ws * dsmc_gauss(&r);
            rj[k] = 10.0 * dsmc_gauss(&r);
            ri[k] = rj[k] + n[k]; /* touching: |r_i - r_j| = d = 1 */
            o[k] = 10.0 * dsmc_gauss(&r);
        }
        /* momentum, angular momentum about o, energy before */
        double P0[3], L0[3], L1[3], P1[3], E0 = 0, E1 = 0;
        double wi0[3], wj0[3];
        memcpy(wi0, wi, sizeof wi0);
        memcpy(wj0, wj, sizeof wj0);
        for (int pass = 0; pass < 2; pass++) {
            double *P = pass ? P1 : P0, *L = pass ? L1 : L0, E = 0;
            double ai[3], aj[3], li[3], lj[3];
            for (int k = 0; k < 3; k++) {
                P[k] = vi[k] + vj[k];
                ai[k] = ri[k] - o[k];
                aj[k] = rj[k] - o[k];
                E += 0.5 * (vi[k] * vi[k] + vj[k] * vj[k]) +
                     0.5 * I * (wi[k] * wi[k] + wj[k] * wj[k]);
            }
            v3_cross(ai, vi, li);
            v3_cross(aj, vj, lj);
            for (int k = 0; k < 3; k++)
                L[k] = li[k] + lj[k] + I * (wi[k] + wj[k]);
            if (pass) E1 = E;
            else E0 = E;
            if (!pass) {
                dsmc_event ev;
                dsmc_collide(&law, n, vi, vj, wi, wj, &ev);
                double gn = fabs(ev.gn_before), gt = v3_norm(ev.gt_before);
                double scale = gn + gt + 1e-300;
                double dEn = -0.25 * (1.0 - law.e * law.e) * gn * gn, dEt;
                worst_n = fmax(worst_n, fabs(ev.gn_after + law.e * ev.gn_before) /
                                            scale);
                if (ev.slid) {
                    nslid++;
                    double f = law.mu * (1.0 + law.e) * gn;
                    dEt = -(0.5 * f) *
                          (gt - f * (1.0 + law.kappa) / (2.0 * law.kappa));
                    /* |J_t| = mu |J_n|: the spins changed by (2/kappa) |n x J|
                     * with |J|^2 = J_n^2 (1 + mu^2) */
                    double dw[3];
                    for (int k = 0; k < 3; k++) dw[k] = wi[k] - wi0[k];
                    double Jt = v3_norm(dw) * I / 0.5;
                    double Jn = 0.5 * (1.0 + law.e) * gn;
                    worst_s = fmax(worst_s, fabs(Jt - law.mu * Jn) / scale);
                } else {
                    nstick++;
                    dEt = -0.25 * law.kappa / (1.0 + law.kappa) *
                          (1.0 - law.beta * law.beta) * gt * gt;
                    for (int k = 0; k < 3; k++)
                        worst_t = fmax(worst_t,
                                       fabs(ev.gt_after[k] +
                                            law.beta * ev.gt_before[k]) /
                                           scale);
                }
                worst_E = fmax(worst_E, fabs(dEn + dEt - ev.dE) /
                                            (scale * scale));
                E0 += dEn + dEt; /* compared with E1 below */
                /* mu 0: the spins change only by the round-off of
                 * n x (J_n n), against the scale J_n / I of a change */
                if (law.mu == 0.0)
                    for (int k = 0; k < 3; k++)
                        worst_w = fmax(worst_w,
                                       (fabs(wi[k] - wi0[k]) +
                                        fabs(wj[k] - wj0[k])) /
                                           (0.5 * (1.0 + law.e) * gn / I +
                                            1e-300));
            }
        }
        double sc = fabs(E0) + 1.0;
        worst_E = fmax(worst_E, fabs(E1 - E0) / sc);
        for (int k = 0; k < 3; k++) {
            worst_p = fmax(worst_p, fabs(P1[k] - P0[k]) /
                                        (fabs(P0[k]) + 1.0));
            worst_L = fmax(worst_L, fabs(L1[k] - L0[k]) /
                                        (fabs(L0[k]) + 10.0));
        }
    }
    fprintf(stderr,
            "  %d random collisions (%d sliding, %d sticking): worst "
            "relative momentum %.2g, angular momentum %.2g, energy %.2g, "
            "n.g' + e n.g %.2g, g_t' + beta g_t %.2g, |J_t| - mu |J_n| "
            "%.2g, spin change at mu 0 %.2g\n",
            ncases, nslid, nstick, worst_p, worst_L, worst_E, worst_n,
            worst_t, worst_s, worst_w);
    CHECK(nslid > ncases / 10 && nstick > ncases / 3, "branches %d %d",
          nslid, nstick);
    CHECK(worst_p <= 1e-14, "momentum %g", worst_p);
    CHECK(worst_L <= 1e-13, "angular momentum %g", worst_L);
    CHECK(worst_E <= 1e-13, "energy %g", worst_E);
    CHECK(worst_n <= 1e-14, "normal restitution %g", worst_n);
    CHECK(worst_t <= 1e-13, "tangential restitution %g", worst_t);
    CHECK(worst_s <= 1e-13, "Coulomb limit %g", worst_s);
    CHECK(worst_w <= 1e-14, "mu 0 changed a spin by %g", worst_w);
}

/* ------------------------------------------------------------------ */
/* DSMC runs                                                           */

typedef struct {
    double e, beta, mu, shear;
    int N;
    double warm, cpp;     /* collisions per particle: discarded, measured */
    double per_step;      /* collisions per particle a step */
    uint64_t seed;
} dsmc_case;

typedef struct {
    double r, r_err;      /* theta/T: mean over samples, blocking error */
    double r1, r2;        /* the first and second half of the measurement */
    double T;             /* mean T (sheared: the steady value) */
    double astar;         /* shear / (collisions per particle per time) */
    double slid;          /* sliding fraction */
    double secs;
} dsmc_out;

/* Samples every 0.5 collisions per particle; without shear the gas is
 * brought back to T = 1 every 0.5 collisions per particle (hard spheres
 * have no energy scale, so this changes no ratio). dt follows the current
 * collision rate nu = 4 sqrt(T / pi). */
static int dsmc_run(const dsmc_case *dc, dsmc_out *o)
{
    double t0 = cpu();
    dsmc_law law = {dc->e, dc->beta, dc->mu, KAPPA};
    dsmc d;
    if (dsmc_init(&d, dc->N, &law, dc->shear, 1.0, 1.0, dc->seed) != 0)
        return -1;
    size_t cap = (size_t)(2.0 * dc->cpp) + 8, ns = 0;
    double *q = malloc(cap * sizeof *q);
    if (!q) {
        dsmc_free(&d);
        return -1;
    }
    double T, th, next = 0.5, sT = 0, c0 = -1, tm0 = 0, nsl0 = 0, nc0 = 0;
    dsmc_temps(&d, &T, &th);
    for (;;) {
        double nu = 4.0 * sqrt(T / 3.141592653589793);
        dsmc_step(&d, dc->per_step / nu);
        double c = 2.0 * d.ncoll / dc->N;
        if (c < next) continue;
        next += 0.5;
        dsmc_temps(&d, &T, &th);
        double ratio = th / T, Tnow = T;
        if (dc->shear == 0.0) {
            dsmc_rescale(&d, 1.0);
            T = 1.0;
        }
        if (c < dc->warm) continue;
        if (c0 < 0) c0 = c, tm0 = d.t, nsl0 = d.nslid, nc0 = d.ncoll;
        if (ns < cap) q[ns++] = ratio;
        sT += Tnow;
        if (c >= dc->warm + dc->cpp) break;
    }
    rg_estimate est = rgst_block_mean(q, ns);
    o->r = est.mean;
    o->r_err = est.err;
    o->r1 = o->r2 = 0;
    for (size_t k = 0; k < ns; k++) {
        if (k < ns / 2) o->r1 += q[k] / (double)(ns / 2);
        else o->r2 += q[k] / (double)(ns - ns / 2);
    }
    o->T = sT / (double)ns;
    double rate = (2.0 * d.ncoll / dc->N - c0) / (d.t - tm0);
    o->astar = dc->shear / rate;
    o->slid = (d.nslid - nsl0) / (d.ncoll - nc0);
    o->secs = cpu() - t0;
    free(q);
    dsmc_free(&d);
    return 0;
}

/* ------------------------------------------------------------------ */
/* engine runs                                                         */

typedef struct {
    double e, beta, mu, shear, phi, T0;
    int N;
    double warm, cpp;
    uint64_t seed;
} engine_case;

typedef struct {
    double r, r_err, r1, r2;
    double T;        /* mean T (sheared) */
    double astar;    /* shear / collision rate */
    double slid;
    double secs;
} engine_out;

/* One run of the library's driver from config c (a state when r0 is not
 * NULL); appends theta/T of every measured sample to q and their T to qT;
 * the final state into r1, v1, w1 when not NULL. */
static int driver_segment(const rg_run_config *c, const rg_vec3 *r0,
                          const rg_vec3 *v0, const rg_vec3 *w0, double *q,
                          double *qT, size_t cap, size_t *m, rg_vec3 *r1,
                          rg_vec3 *v1, rg_vec3 *w1, rg_result *res)
{
    char err[256];
    rg_run *r = NULL;
    rg_status st = r0 ? rgrun_create_state(c, r0, v0, w0, &r, err, sizeof err)
                      : rgrun_create(c, &r, err, sizeof err);
    CHECK(st == RG_OK, "rgrun_create: %s", err);
    if (st != RG_OK) return -1;
    while ((st = rgrun_advance(r, 1u << 20)) == RG_OK) {
    }
    CHECK(st == RG_END, "run stopped: %s", rgrun_error(r));
    if (st != RG_END) {
        rgrun_destroy(r);
        return -1;
    }
    size_t ns;
    const rg_sample *smp = rgrun_samples(r, &ns);
    for (size_t k = 0; k < ns; k++)
        if (smp[k].measuring && *m < cap) {
            q[*m] = smp[k].o.theta / smp[k].o.T;
            qT[(*m)++] = smp[k].o.T;
        }
    if (r1) rgrun_state(r, r1, v1, w1, NULL);
    rgrun_result(r, res);
    rgrun_destroy(r);
    return 0;
}

/* theta/T of the true gas at every measured sample (0.5 collisions per
 * particle apart), averaged with its blocking error.
 *
 * Free cooling runs in segments of at most 200 collisions per particle:
 * each starts from the state the previous one ended in, its mean velocity
 * removed and scaled back to T = 1 (theta/T kept), with no warm-up. Within
 * a segment the library rescales as it does; the segments keep the true
 * temperature above about 1e-17 T0, because the driver rescales the lab
 * velocities (their round-off mean included) and by T/T0 ~ 1e-33, some 400
 * collisions per particle at these points, that mean motion is all there
 * is left: T stops falling, theta/T drops to zero and the run crawls
 * through cell crossings. */
static int engine_run(const engine_case *ec, engine_out *o)
{
    double t0 = cpu();
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = ec->N;
    c.p.phi = ec->phi;
    c.p.e = ec->e;
    c.p.beta = ec->beta;
    c.p.mu = ec->mu;
    c.p.kappa = KAPPA;
    c.p.shear = ec->shear;
    c.p.T0 = ec->T0;
    c.p.seed = ec->seed;
    c.warmup = ec->warm;
    c.sample_every = 0.5;
    size_t cap = (size_t)(2.0 * ec->cpp) + 16, m = 0;
    int N = ec->N;
    double *q = malloc(cap * sizeof *q), *qT = malloc(cap * sizeof *qT);
    rg_vec3 *r1 = malloc((size_t)N * sizeof *r1),
            *v1 = malloc((size_t)N * sizeof *v1),
            *w1 = malloc((size_t)N * sizeof *w1);
    rg_result res;
    int rc = q && qT && r1 && v1 && w1 ? 0 : -1;
    double seg = ec->shear == 0.0 ? 200.0 - ec->warm : ec->cpp, done = 0;
    double rate_sum = 0, slid_sum = 0;
    int nseg = 0;
    while (rc == 0 && done < ec->cpp - 1e-9) {
        c.collisions = fmin(seg, ec->cpp - done);
        rc = driver_segment(&c, nseg ? r1 : NULL, v1, w1, q, qT, cap, &m,
                            r1, v1, w1, &res);
        if (rc != 0) break;
        done += c.collisions;
        rate_sum += res.collision_rate;
        slid_sum += res.sliding_fraction;
        nseg++;
        /* the next segment: mean velocity removed, back to T = 1 */
        rg_vec3 mv = {0, 0, 0};
        for (int i = 0; i < N; i++) mv = rgv_add(mv, rgv_scale(v1[i], 1.0 / N));
        double sv = 0;
        for (int i = 0; i < N; i++) {
            v1[i] = rgv_sub(v1[i], mv);
            sv += rgv_norm2(v1[i]);
        }
        double f = sqrt(3.0 * N / sv);
        for (int i = 0; i < N; i++) {
            v1[i] = rgv_scale(v1[i], f);
            w1[i] = rgv_scale(w1[i], f);
        }
        c.warmup = 0;
        c.p.T0 = 1.0;
        seg = 200.0;
    }
    if (rc == 0) {
        rg_estimate est = rgst_block_mean(q, m);
        o->r = est.mean;
        o->r_err = est.err;
        o->r1 = o->r2 = o->T = 0;
        for (size_t k = 0; k < m; k++) {
            if (k < m / 2) o->r1 += q[k] / (double)(m / 2);
            else o->r2 += q[k] / (double)(m - m / 2);
            o->T += qT[k] / (double)m;
        }
        /* sheared: one segment, its collision rate; cooling: unused */
        o->astar = ec->shear / (rate_sum / nseg);
        o->slid = slid_sum / nseg;
    }
    o->secs = cpu() - t0;
    free(q);
    free(qT);
    free(r1);
    free(v1);
    free(w1);
    return rc;
}

/* ------------------------------------------------------------------ */
/* what the DSMC must give exactly                                     */

static void test_dsmc_exact(void)
{
    double t0 = cpu();
    /* elastic smooth spheres: the gas stays Maxwellian at T = 1, and a
     * particle collides at <|v_i - v_j|> = 4 sqrt(T / pi) */
    dsmc_law smooth = {1.0, -1.0, HUGE_VAL, KAPPA};
    dsmc d;
    if (dsmc_init(&d, 20000, &smooth, 0.0, 1.0, 1.0, 11) != 0) return;
    double T, th, E0, E1;
    dsmc_temps(&d, &T, &th);
    E0 = T;
    while (2.0 * d.ncoll / d.N < 40.0) dsmc_step(&d, 0.01);
    dsmc_temps(&d, &T, &th);
    E1 = T;
    double rate = 2.0 * d.ncoll / d.N / d.t,
           want = 4.0 * sqrt(T / 3.141592653589793);
    /* collisions are nearly Poisson: relative error 1/sqrt(binary count) */
    double rerr = 1.0 / sqrt(d.ncoll);
    fprintf(stderr,
            "  elastic smooth: collision rate %.5f vs 4 sqrt(T/pi) = %.5f "
            "(%+.2f sigma), T %.15g -> %.15g\n",
            rate, want, (rate / want - 1.0) / rerr, E0, E1);
    CHECK_SIGMA(rate / want, 1.0, 4.0, rerr, 0.002, "collision rate");
    CHECK(fabs(E1 / E0 - 1.0) < 1e-12, "elastic smooth T changed %.3g",
          E1 / E0 - 1.0);
    dsmc_free(&d);

    /* perfectly rough elastic spheres: every collision conserves energy,
     * and a start with theta = T / 4 ends at theta = T */
    dsmc_law rough = {1.0, 1.0, HUGE_VAL, KAPPA};
    if (dsmc_init(&d, 20000, &rough, 0.0, 1.0, 0.25, 12) != 0) return;
    double Es0 = 0, Es1 = 0;
    for (int k = 0; k < 3 * d.N; k++)
        Es0 += 0.5 * d.v[k] * d.v[k] + 0.5 * (KAPPA / 4.0) * d.w[k] * d.w[k];
    double q[200];
    size_t n = 0;
    while (2.0 * d.ncoll / d.N < 100.0) {
        dsmc_step(&d, 0.2);
        if (2.0 * d.ncoll / d.N > 20.0 && n < 200) {
            dsmc_temps(&d, &T, &th);
            q[n++] = th / T;
        }
    }
    for (int k = 0; k < 3 * d.N; k++)
        Es1 += 0.5 * d.v[k] * d.v[k] + 0.5 * (KAPPA / 4.0) * d.w[k] * d.w[k];
    rg_estimate eq = rgst_block_mean(q, n);
    fprintf(stderr,
            "  elastic rough: theta/T %.5f +- %.5f over 20-100 collisions "
            "per particle (from 0.25), energy %.15g -> %.15g; %.1f s\n",
            eq.mean, eq.err, Es0, Es1, cpu() - t0);
    CHECK_SIGMA(eq.mean, 1.0, 4.0, eq.err, 0.003, "elastic rough theta/T");
    CHECK(fabs(Es1 / Es0 - 1.0) < 1e-11, "elastic rough energy %.3g",
          Es1 / Es0 - 1.0);
    dsmc_free(&d);
}

/* the constant-beta points of the comparison */
static const double PTS[3][2] = {{0.9, 0.0}, {0.7, 0.5}, {0.9, -0.5}};

/* The DSMC against the Maxwellian closure: the closure ignores the
 * non-Gaussian velocity distribution and the correlation of velocity and
 * spin, so it holds only to several per cent (measured: the cooling state
 * 2-5 % below it, the sheared state 2-9 % above it at these points); 12 %
 * still tells a wrong rule (a factor in eta, a sign of the spin term) from
 * that closure error. */
static void test_dsmc_closure(void)
{
    double t0 = cpu();
    for (int k = 0; k < 3; k++) {
        for (int sh = 0; sh < 2; sh++) {
            dsmc_case dc = {PTS[k][0], PTS[k][1], HUGE_VAL, (double)sh,
                            5000, 40, 100, sh ? 0.02 : 0.05,
                            (uint64_t)(100 + 2 * k + sh)};
            dsmc_out o;
            if (dsmc_run(&dc, &o) != 0) return;
            double th = sh ? closure_usf(dc.beta) : closure_hcs(dc.e, dc.beta);
            fprintf(stderr,
                    "  %s e %.1f beta %+.1f: DSMC theta/T %.4f +- %.4f, "
                    "closure %.4f (%+.2f %%)\n",
                    sh ? "shear  " : "cooling", dc.e, dc.beta, o.r, o.r_err, th,
                    100.0 * (o.r / th - 1.0));
            CHECK_NEAR(o.r / th, 1.0, 0.12, sh ? "sheared vs closure"
                                               : "cooling vs closure");
        }
    }
    /* Walton, e 0.9, beta0 0.4, mu 0.1: the sliding friction takes a spin
     * down by a fixed amount per collision whatever its size, so in free
     * cooling the fast-spinning tail outlives the translational energy
     * and theta/T grows without bound (the engine reports this state as
     * not settled, test_friction) */
    dsmc_law w = {0.9, 0.4, 0.1, KAPPA};
    dsmc d;
    if (dsmc_init(&d, 5000, &w, 0.0, 1.0, 1.0, 13) != 0) return;
    double T, th, r40 = 0;
    while (2.0 * d.ncoll / d.N < 150.0) {
        dsmc_step(&d, 0.05);
        dsmc_rescale(&d, 1.0);
        if (r40 == 0 && 2.0 * d.ncoll / d.N >= 40.0) {
            dsmc_temps(&d, &T, &th);
            r40 = th / T;
        }
    }
    dsmc_temps(&d, &T, &th);
    fprintf(stderr,
            "  Walton mu 0.1 cooling: theta/T %.4g after 40 collisions per "
            "particle, %.4g after 150; %.1f s\n",
            r40, th / T, cpu() - t0);
    CHECK(th / T > 100.0 * r40, "mu 0.1: theta/T %g -> %g, no runaway", r40,
          th / T);
    dsmc_free(&d);
}

/* ------------------------------------------------------------------ */
/* engine against DSMC                                                 */

typedef struct {
    double e, beta, mu; /* mu HUGE_VAL: constant beta */
} point;

/* theta/T of the two halves of a measurement, r1 and r2. They agree within
 * 3 %: a ratio that drifts (a cooling state with Coulomb friction whose
 * fast-spinning tail has begun to outlive the translational energy) has
 * no value to compare. */
static void settled(double r1, double r2, const char *who)
{
    CHECK(fabs(r2 / r1 - 1.0) < 0.03,
          "%s: theta/T %.4g in the first half, %.4g in the second", who, r1,
          r2);
}

/* The homogeneous cooling state at phi 0.005: N = 2000 spheres in a box
 * of about 2.5 mean free paths, far below the size at which the cooling
 * gas forms vortices and clusters (at e 0.7 too), so the gas stays
 * homogeneous; Enskog's chi multiplies every collision rate alike, so
 * theta/T of the cooling state does not depend on density and the dilute
 * DSMC is compared directly. Both start at theta = T and discard 50
 * collisions per particle (the ratio relaxes within about 20). */
static void compare_hcs(const point *p, double cpp, double tol,
                        double maxerr, uint64_t seed)
{
    dsmc_case dc = {p->e, p->beta, p->mu, 0.0, 20000, 50, cpp, 0.05, seed};
    engine_case ec = {p->e, p->beta, p->mu, 0.0, 0.005, 1.0, 2000, 50, cpp,
                      seed};
    dsmc_out d;
    engine_out g;
    if (dsmc_run(&dc, &d) != 0 || engine_run(&ec, &g) != 0) return;
    double q = g.r / d.r;
    double err = q * sqrt(pow(g.r_err / g.r, 2) + pow(d.r_err / d.r, 2));
    fprintf(stderr,
            "  cooling e %.1f beta %+.1f mu %g: engine theta/T %.4f +- %.4f "
            "(halves %.4f %.4f, %.1f s), DSMC %.4f +- %.4f (halves %.4f "
            "%.4f, %.1f s), engine/DSMC - 1 = %+.2f %% +- %.2f %%, closure "
            "%.4f\n",
            p->e, p->beta, p->mu, g.r, g.r_err, g.r1, g.r2, g.secs, d.r,
            d.r_err, d.r1, d.r2, d.secs, 100.0 * (q - 1.0), 100.0 * err,
            isinf(p->mu) ? closure_hcs(p->e, p->beta) : (double)NAN);
    CHECK(err <= maxerr, "combined error %.3g above %.3g", err, maxerr);
    CHECK_NEAR(q, 1.0, tol, "cooling theta/T engine over DSMC");
    settled(g.r1, g.r2, "engine");
    settled(d.r1, d.r2, "DSMC");
}

/* Uniform shear flow: the engine at phi (Lees-Edwards, shear 1, N 2000)
 * started at the DSMC's steady temperature converted to its density
 * (T scales as (shear / (n pi d^2 chi))^2, n pi d^2 = 6 phi), so that
 * 100 collisions per particle of warm-up are plenty; the DSMC in units
 * n pi d^2 = 1 with shear 1 reaches the same reduced shear rate by itself. */
static void compare_usf(const point *p, double phi, double cpp, double tol,
                        double maxerr, uint64_t seed)
{
    dsmc_case dc = {p->e, p->beta, p->mu, 1.0, 20000, 50, cpp, 0.02, seed};
    dsmc_out d;
    if (dsmc_run(&dc, &d) != 0) return;
    double chi = (1.0 - phi / 2.0) / pow(1.0 - phi, 3);
    double T0 = d.T / pow(6.0 * phi * chi, 2);
    engine_case ec = {p->e, p->beta, p->mu, 1.0, phi, T0, 2000, 100, cpp,
                      seed};
    engine_out g;
    if (engine_run(&ec, &g) != 0) return;
    double q = g.r / d.r;
    double err = q * sqrt(pow(g.r_err / g.r, 2) + pow(d.r_err / d.r, 2));
    fprintf(stderr,
            "  shear e %.1f beta %+.1f mu %g phi %g: engine theta/T %.4f +- "
            "%.4f (halves %.4f %.4f, %.1f s), DSMC %.4f +- %.4f (halves "
            "%.4f %.4f, %.1f s), engine/DSMC - 1 = %+.2f %% +- %.2f %%; "
            "reduced shear rate shear/nu engine %.4f, DSMC %.4f; T engine "
            "%.4g from %.4g; sliding engine %.3f, DSMC %.3f; closure %.4f\n",
            p->e, p->beta, p->mu, phi, g.r, g.r_err, g.r1, g.r2, g.secs, d.r,
            d.r_err, d.r1, d.r2, d.secs, 100.0 * (q - 1.0), 100.0 * err,
            g.astar, d.astar, g.T, T0, g.slid, d.slid,
            isinf(p->mu) ? closure_usf(p->beta) : (double)NAN);
    CHECK(err <= maxerr, "combined error %.3g above %.3g", err, maxerr);
    CHECK_NEAR(q, 1.0, tol, "sheared theta/T engine over DSMC");
    settled(g.r1, g.r2, "engine");
    settled(d.r1, d.r2, "DSMC");
    if (!isinf(p->mu))
        CHECK_NEAR(g.slid, d.slid, 0.03, "sliding fraction engine vs DSMC");
}

static const point P_HCS[4] = {{0.9, 0.0, HUGE_VAL},
                               {0.7, 0.5, HUGE_VAL},
                               {0.9, -0.5, HUGE_VAL},
                               {0.9, 0.4, 1.0}};
static const point P_USF[4] = {{0.9, 0.0, HUGE_VAL},
                               {0.7, 0.5, HUGE_VAL},
                               {0.9, -0.5, HUGE_VAL},
                               {0.9, 0.4, 0.1}};

/* quick: 200 collisions per particle, 3 %; the cooling state at (0.9, 0),
 * the sheared one at (0.9, 0) and with Walton's friction */
static void test_hcs_quick(void) { compare_hcs(&P_HCS[0], 200, 0.03, 0.01, 21); }
static void test_usf_quick(void)
{
    compare_usf(&P_USF[0], 0.01, 200, 0.03, 0.01, 22);
    compare_usf(&P_USF[3], 0.01, 200, 0.03, 0.01, 23);
}

/* long: every point within 1 %, the combined error at most 0.33 % */
static void test_hcs_long(void)
{
    static const double cpp[4] = {3000, 1200, 4000, 1200};
    for (int k = 0; k < 4; k++)
        compare_hcs(&P_HCS[k], cpp[k], 0.01, 0.0033, 31 + (uint64_t)k);
}

static void test_usf_long(void)
{
    for (int k = 0; k < 4; k++)
        compare_usf(&P_USF[k], 0.01, 1200, 0.01, 0.0033, 41 + (uint64_t)k);
}

static const rgt_case cases[] = {
    {"rule", test_rule},
    {"dsmc_exact", test_dsmc_exact},
    {"dsmc_closure", test_dsmc_closure},
    {"hcs_quick", test_hcs_quick},
    {"usf_quick", test_usf_quick},
};

static const rgt_case long_cases[] = {
    {"hcs_long", test_hcs_long},
    {"usf_long", test_usf_long},
};

int main(int argc, char **argv)
{
    return rgt_main_long(argc, argv, cases,
                         (int)(sizeof cases / sizeof cases[0]), long_cases,
                         (int)(sizeof long_cases / sizeof long_cases[0]));
}
