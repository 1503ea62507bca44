/*
 * test_friction.c - Coulomb friction (Walton's rule) in the engine and the
 * run, against physics rather than numbers the code printed.
 *
 * - The rotational energy balance of a sheared steady state, measured from
 *   the collisions: spins change only in collisions, so in a steady state
 *   what the tangential impulses take from translation and put into
 *   rotation equals what they dissipate there. Each collision's energy is
 *   taken apart from the states before and after (rigid-body impulse
 *   response, the partner's Lees-Edwards image velocity), independently of
 *   the closed forms the engine reports, and checked against them.
 * - Free cooling at small mu (e 0.9, beta0 0.4, mu 0.1): the rotational
 *   energy outlives the translational (Herbst, Huthmann & Zippelius,
 *   Granular Matter 2, 211 (2000)), theta/T grows without end, and the run
 *   must say so instead of reporting a converged ratio.
 * - At large mu the constant-beta homogeneous cooling state is recovered.
 * - mu = 0 leaves every spin untouched for a whole run; a run with
 *   friction restored from its raw state has the same future, bit for bit.
 * Seeds are fixed; each case prints what it measured. About 5 s at -O2.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "checkpoint.h"
#include "harness.h"
#include "run.h"
#include "sim.h"
#include "vec.h"

static double vnorm(rg_vec3 a) { return sqrt(rgv_norm2(a)); }

static double rot_energy(int N, double kappa, const rg_vec3 *w)
{
    double s = 0;
    for (int i = 0; i < N; i++) s += rgv_norm2(w[i]);
    return 0.5 * (kappa / 4.0) * s; /* I = kappa m d^2 / 4, m = d = 1 */
}

/* Energy flows of the collisions of one stretch, from the states. */
typedef struct {
    double to_rot;   /* sum of -dK_t: translation given up to the tangential
                        impulses (and through them to rotation) */
    double diss_t;   /* sum of -dE_t the engine reports */
    double d_rot;    /* sum of the rotational energy changes */
    double e_rot0, e_rot1; /* rotational energy at the start and the end */
    uint64_t ncoll, nslid, nimage; /* nimage: across the sheared boundary */
    int bad_split, bad_slide; /* collisions whose parts do not add up */
    double worst;
} flows;

/* Step s until ncoll more collisions have happened, taking every collision
 * apart. v, w: scratch of N vectors holding the state after the previous
 * event on entry, kept up to date. */
static void measure(rg_sim *s, uint64_t ncoll, rg_vec3 *v, rg_vec3 *w,
                    flows *f)
{
    const rg_params *p = rgs_params(s);
    int N = rgs_N(s);
    double L = rgs_L(s), kappa = p->kappa;
    memset(f, 0, sizeof *f);
    rgs_state(s, NULL, v, w);
    f->e_rot0 = rot_energy(N, kappa, w);
    uint64_t end = rgs_collisions(s) + ncoll;
    while (rgs_collisions(s) < end) {
        rg_event ev;
        if (rgs_step(s, &ev) != RG_OK) break;
        if (ev.kind != RG_EV_COLLISION) continue;
        int i = ev.i, j = ev.j;
        rgs_state(s, NULL, v, w);
        rg_vec3 J = ev.impulse;
        rg_vec3 n = rgv_scale(ev.rij, 1.0 / vnorm(ev.rij));
        /* before: v_i - J, v_j + J; both spins changed by
         * (arm x J) / I with arm_i = -(1/2) n and arm_j x (-J) the same */
        rg_vec3 dw = rgv_scale(rgv_cross(n, J), -2.0 / kappa);
        rg_vec3 vi0 = rgv_sub(v[i], J), vj0 = rgv_add(v[j], J);
        rg_vec3 wi0 = rgv_sub(w[i], dw), wj0 = rgv_sub(w[j], dw);
        /* the partner's image above (+1) moves with +shear L in x */
        rg_vec3 vj_img = rgv_axpy(vj0, ev.image * p->shear * L,
                                  rgv_make(1, 0, 0));
        rg_vec3 vrel = rgv_sub(vi0, vj_img);
        rg_vec3 Jn = rgv_scale(n, rgv_dot(J, n));
        rg_vec3 Jt = rgv_sub(J, Jn);
        /* m = 1: dK = J.v_rel + |J|^2 / (2 m_ij), m_ij = 1/2; J_n . J_t = 0 */
        double dKn = rgv_dot(Jn, vrel) + rgv_norm2(Jn);
        double dKt = rgv_dot(Jt, vrel) + rgv_norm2(Jt);
        double dR = 0.5 * (kappa / 4.0) *
                    (rgv_norm2(w[i]) - rgv_norm2(wi0) + rgv_norm2(w[j]) -
                     rgv_norm2(wj0));
        double sc = rgv_norm2(vrel) + (kappa / 4.0) *
                                          (rgv_norm2(wi0) + rgv_norm2(wj0)) +
                    1e-300;
        double en = fabs(dKn - ev.dE_n) / sc, et = fabs(dKt + dR - ev.dE_t) / sc;
        f->worst = fmax(f->worst, fmax(en, et));
        if (en > 1e-11 || et > 1e-11) f->bad_split++;
        if (ev.slid &&
            fabs(vnorm(Jt) - p->mu * vnorm(Jn)) > 1e-12 * (vnorm(J) + 1e-300))
            f->bad_slide++;
        f->to_rot -= dKt;
        f->diss_t -= ev.dE_t;
        f->d_rot += dR;
        f->ncoll++;
        f->nslid += (uint64_t)ev.slid;
        f->nimage += ev.image != 0;
    }
    f->e_rot1 = rot_energy(N, kappa, w);
}

/* Sheared steady state, e 0.9, beta0 0.4, mu 0.2: after the warm-up, what
 * the tangential impulses take from translation equals what they dissipate
 * (the rotational energy does not drift); in the first collisions of the
 * start (theta = T0 far above its steady value) it does not - the balance
 * is a property of the steady state, not an identity. */
static void t_rotational_balance(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 1000;
    p.phi = 0.02;
    p.e = 0.9;
    p.beta = 0.4;
    p.mu = 0.2;
    p.shear = 1.0;
    p.T0 = 40.0;
    p.seed = 7;
    rg_sim *s = NULL;
    char err[256];
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "create: %s", err);
    if (!s) return;
    rg_vec3 *v = malloc((size_t)p.N * sizeof *v), *w = malloc((size_t)p.N * sizeof *w);
    flows f0, f;
    /* the start: 3 collisions per particle */
    measure(s, (uint64_t)(1.5 * p.N), v, w, &f0);
    /* warm-up to 60 collisions per particle, then 100 measured */
    measure(s, (uint64_t)(28.5 * p.N), v, w, &f);
    measure(s, (uint64_t)(50 * p.N), v, w, &f);
    double r0 = f0.to_rot / f0.diss_t, r = f.to_rot / f.diss_t;
    fprintf(stderr,
            "  start: put into rotation / dissipated there %.4f; steady: %.5f "
            "(%llu collisions, %llu across the boundary, %.3f slid; "
            "rotational energy %.6g -> %.6g)\n",
            r0, r, (unsigned long long)f.ncoll, (unsigned long long)f.nimage,
            (double)f.nslid / (double)f.ncoll, f.e_rot0, f.e_rot1);
    fprintf(stderr, "  worst relative error of the energy parts %.2g\n",
            fmax(f.worst, f0.worst));
    CHECK(f0.bad_split == 0 && f.bad_split == 0,
          "%d collisions: dK_n != dE_n or dK_t + dE_rot != dE_t (worst %g)",
          f0.bad_split + f.bad_split, fmax(f.worst, f0.worst));
    CHECK(f0.bad_slide == 0 && f.bad_slide == 0,
          "%d sliding collisions with |J_t| != mu |J_n|",
          f0.bad_slide + f.bad_slide);
    /* spins change only in collisions: the sum of the collisions' changes
     * is the change of the rotational energy */
    CHECK(fabs(f.d_rot - (f.e_rot1 - f.e_rot0)) <= 1e-9 * f.e_rot0,
          "sum of dE_rot %.10g, change of E_rot %.10g", f.d_rot,
          f.e_rot1 - f.e_rot0);
    CHECK(f.nimage > 100, "only %llu collisions across the boundary",
          (unsigned long long)f.nimage);
    CHECK(f.nslid > f.ncoll / 10 && f.nslid < f.ncoll,
          "%llu of %llu collisions slid", (unsigned long long)f.nslid,
          (unsigned long long)f.ncoll);
    CHECK(fabs(r - 1.0) < 0.02, "steady: put into rotation / dissipated "
                                "there = %.5f, not 1",
          r);
    CHECK(fabs(r0 - 1.0) > 0.1, "start: the balance %.4f holds already",
          r0);
    free(v);
    free(w);
    rgs_destroy(s);
}

/* A free-cooling run of N 1000 at phi 0.01 (a box of about 3 mean free
 * paths: it stays homogeneous) with e 0.9, beta0 0.4. */
static rg_run *cooling_run(double mu, rg_result *res)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 1000;
    c.p.phi = 0.01;
    c.p.e = 0.9;
    c.p.beta = 0.4;
    c.p.mu = mu;
    c.p.shear = 0.0;
    c.p.seed = 11;
    c.warmup = 60;
    c.collisions = 240;
    c.sample_every = 2;
    rg_run *r = NULL;
    char err[256];
    CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "create: %s", err);
    if (!r) return NULL;
    rg_status st;
    while ((st = rgrun_advance(r, 1u << 20)) == RG_OK) {
    }
    CHECK(st == RG_END, "run: %s", rgrun_error(r));
    rgrun_result(r, res);
    return r;
}

/* theta and T of the measured samples at the first and the last one. */
static void ends(const rg_run *r, double *T0, double *th0, double *T1,
                 double *th1)
{
    size_t n;
    const rg_sample *s = rgrun_samples(r, &n);
    size_t k0 = 0;
    while (k0 < n && !s[k0].measuring) k0++;
    *T0 = s[k0].o.T, *th0 = s[k0].o.theta;
    *T1 = s[n - 1].o.T, *th1 = s[n - 1].o.theta;
}

/* mu 0.1: most contacts slide; theta/T grows by orders of magnitude (the
 * translational energy decays, the rotational hardly); the run reports no
 * converged ratio. */
static void t_cooling_small_mu(void)
{
    rg_result res;
    rg_run *r = cooling_run(0.1, &res);
    if (!r) return;
    double T0, th0, T1, th1;
    ends(r, &T0, &th0, &T1, &th1);
    fprintf(stderr,
            "  mu 0.1: theta/T %.4g -> %.4g over the measurement; T fell "
            "by %.3g, theta by %.3g; %.3f slid; state \"%s\", drift %.3g\n",
            th0 / T0, th1 / T1, T0 / T1, th0 / th1, res.sliding_fraction,
            res.state, res.theta_over_T_drift);
    CHECK(th1 / T1 > 10.0 * (th0 / T0), "theta/T only %g -> %g", th0 / T0,
          th1 / T1);
    /* Herbst et al.: the rotational energy outlives the translational */
    CHECK(th0 / th1 < 0.1 * (T0 / T1),
          "theta fell by %g, T by %g: rotation does not outlive translation",
          th0 / th1, T0 / T1);
    CHECK(res.steady == 0, "reported steady");
    CHECK(strcmp(res.state, "free cooling, theta/T not settled") == 0,
          "state \"%s\"", res.state);
    CHECK(res.theta_over_T_drift > 0.05, "theta/T drift %g",
          res.theta_over_T_drift);
    CHECK(res.sliding_fraction > 0.5 && res.sliding_fraction <= 1.0,
          "sliding fraction %g", res.sliding_fraction);
    /* the split of the dissipation adds up */
    CHECK(fabs(res.dissipation_normal + res.dissipation_tangential -
               res.dissipation_rate) <= 1e-12 * fabs(res.dissipation_rate),
          "dissipation %g + %g != %g", res.dissipation_normal,
          res.dissipation_tangential, res.dissipation_rate);
    rgrun_destroy(r);
}

/* mu 5: contacts slide only at grazing incidence (|g_t| > 24 |g_n|); the
 * homogeneous cooling state of constant beta comes back: theta/T settles
 * at the value of mu = inf. */
static void t_cooling_large_mu(void)
{
    rg_result a, b;
    rg_run *ra = cooling_run(5.0, &a);
    rg_run *rb = cooling_run(HUGE_VAL, &b);
    if (!ra || !rb) {
        rgrun_destroy(ra);
        rgrun_destroy(rb);
        return;
    }
    double err = sqrt(a.theta_over_T.err * a.theta_over_T.err +
                      b.theta_over_T.err * b.theta_over_T.err);
    fprintf(stderr,
            "  theta/T: mu 5 %.4f +- %.4f (drift %.3g, %.4f slid), mu inf "
            "%.4f +- %.4f (drift %.3g)\n",
            a.theta_over_T.mean, a.theta_over_T.err, a.theta_over_T_drift,
            a.sliding_fraction, b.theta_over_T.mean, b.theta_over_T.err,
            b.theta_over_T_drift);
    CHECK(strcmp(a.state, "free cooling") == 0, "mu 5: state \"%s\"",
          a.state);
    CHECK(strcmp(b.state, "free cooling") == 0, "mu inf: state \"%s\"",
          b.state);
    CHECK(a.sliding_fraction < 0.02, "mu 5: %g slid", a.sliding_fraction);
    CHECK(b.sliding_fraction == 0.0, "mu inf: %g slid", b.sliding_fraction);
    CHECK(fabs(a.theta_over_T.mean - b.theta_over_T.mean) <
              3.0 * err + 0.02 * b.theta_over_T.mean,
          "theta/T %g (mu 5) vs %g (mu inf)", a.theta_over_T.mean,
          b.theta_over_T.mean);
    rgrun_destroy(ra);
    rgrun_destroy(rb);
}

/* mu = 0: smooth whatever beta0; every spin keeps its bits for a whole
 * sheared run and every collision counts as sliding. */
static void t_mu0_spins(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 500;
    p.phi = 0.05;
    p.beta = 0.7;
    p.mu = 0.0;
    p.seed = 3;
    rg_sim *s = NULL;
    char err[256];
    CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "create: %s", err);
    if (!s) return;
    rg_vec3 *w0 = malloc((size_t)p.N * sizeof *w0), *w1 = malloc((size_t)p.N * sizeof *w1);
    rgs_state(s, NULL, NULL, w0);
    while (rgs_collisions(s) < 20u * (uint64_t)p.N)
        if (rgs_step(s, NULL) != RG_OK) break;
    rgs_state(s, NULL, NULL, w1);
    CHECK(memcmp(w0, w1, (size_t)p.N * sizeof *w0) == 0,
          "a spin changed at mu = 0");
    CHECK(rgs_sliding(s) == rgs_collisions(s), "%llu of %llu slid",
          (unsigned long long)rgs_sliding(s),
          (unsigned long long)rgs_collisions(s));
    free(w0);
    free(w1);
    rgs_destroy(s);
}

/* A sheared run with friction saved mid-measurement and restored goes on
 * exactly as the original: the same state, sliding count and split
 * dissipation. */
static void t_raw_round_trip(void)
{
    rg_run_config c;
    rgrun_config_default(&c);
    c.p.N = 500;
    c.p.phi = 0.02;
    c.p.beta = 0.4;
    c.p.mu = 0.15;
    c.p.T0 = 40;
    c.warmup = 10;
    c.collisions = 30;
    rg_run *a = NULL, *b = NULL;
    char err[256];
    CHECK(rgrun_create(&c, &a, err, sizeof err) == RG_OK, "create: %s", err);
    if (!a) return;
    while (rgrun_cpp(a) < 25 && rgrun_advance(a, 1000) == RG_OK) {
    }
    size_t len = rgrun_raw_size(a);
    void *buf = malloc(len);
    rgrun_raw_write(a, buf);
    CHECK(rgrun_raw_read(buf, len, &b, err, sizeof err) == RG_OK, "read: %s",
          err);
    free(buf);
    if (!b) {
        rgrun_destroy(a);
        return;
    }
    CHECK(rgrun_config(b)->p.mu == 0.15, "mu %g restored",
          rgrun_config(b)->p.mu);
    while (rgrun_advance(a, 1u << 20) == RG_OK) {
    }
    while (rgrun_advance(b, 1u << 20) == RG_OK) {
    }
    rg_result ra, rb;
    rgrun_result(a, &ra);
    rgrun_result(b, &rb);
    CHECK(rgs_sliding(rgrun_sim(a)) == rgs_sliding(rgrun_sim(b)) &&
              rgs_sliding(rgrun_sim(a)) > 0,
          "sliding %llu vs %llu", (unsigned long long)rgs_sliding(rgrun_sim(a)),
          (unsigned long long)rgs_sliding(rgrun_sim(b)));
    CHECK(memcmp(&ra.dissipation_normal, &rb.dissipation_normal,
                 sizeof(double)) == 0 &&
              memcmp(&ra.dissipation_tangential, &rb.dissipation_tangential,
                     sizeof(double)) == 0 &&
              ra.sliding_fraction == rb.sliding_fraction &&
              ra.T.mean == rb.T.mean,
          "restored run differs: %.17g vs %.17g", ra.dissipation_tangential,
          rb.dissipation_tangential);
    rgrun_destroy(a);
    rgrun_destroy(b);
}

/* A checkpoint of an earlier format reads as a run whose state is that of
 * a fresh run (from the checkpoint's configuration) at the same event;
 * both go on alike. */
static void same_as_fresh(const char *path, const char *what)
{
    rg_run *old = NULL, *fresh = NULL;
    rgck_meta meta;
    char err[512];
    rg_status cs = rgck_read(path, &old, &meta, err, sizeof err);
    CHECK(cs == RG_OK, "read: %s", err);
    if (cs != RG_OK) return;
    const rg_run_config *c = rgrun_config(old);
    CHECK(c->p.mu == HUGE_VAL, "mu %g", c->p.mu);
    CHECK(rgs_sliding(rgrun_sim(old)) == 0, "sliding %llu",
          (unsigned long long)rgs_sliding(rgrun_sim(old)));
    CHECK(rgrun_create(c, &fresh, err, sizeof err) == RG_OK, "create: %s",
          err);
    if (!fresh) {
        rgrun_destroy(old);
        return;
    }
    const rg_sim *so = rgrun_sim(old), *sf = rgrun_sim(fresh);
    while (rgs_events(sf) < rgs_events(so) &&
           rgrun_advance(fresh, 1) == RG_OK) {
    }
    int N = c->p.N, same = 1;
    size_t bytes = 3 * (size_t)N * sizeof(rg_vec3);
    rg_vec3 *a = malloc(bytes), *b = malloc(bytes);
    for (int round = 0; round < 2 && same; round++) {
        if (round == 1) { /* and on alike */
            rgrun_advance(old, 20000);
            rgrun_advance(fresh, 20000);
        }
        double ta, tb;
        rgrun_state(old, a, a + N, a + 2 * N, &ta);
        rgrun_state(fresh, b, b + N, b + 2 * N, &tb);
        same = memcmp(a, b, bytes) == 0 && ta == tb &&
               rgs_events(so) == rgs_events(sf) &&
               rgs_collisions(so) == rgs_collisions(sf);
        CHECK(same, "round %d: the old checkpoint's run and a fresh one "
                    "differ (events %llu vs %llu)",
              round, (unsigned long long)rgs_events(so),
              (unsigned long long)rgs_events(sf));
    }
    fprintf(stderr, "  %s at %llu collisions read; %s\n", what,
            (unsigned long long)rgs_collisions(so),
            same ? "the same state and future as a fresh run" : "DIFFERENT");
    free(a);
    free(b);
    rgrun_destroy(old);
    rgrun_destroy(fresh);
}

/* tests/regress/checkpoint-v1-warmup.rgck: a checkpoint without friction
 * (checkpoint version 1, run blob 2, engine blob 2), SIGTERM in the
 * warm-up of `run --N 100 --phi 0.02 --beta 0.3 --warmup 1000000
 * --collisions 1000 --sample-every 1000`. It reads as a constant-beta
 * run whose state is that of a fresh run at the same event, and both go
 * on alike. */
static void t_v1_checkpoint(void)
{
    same_as_fresh("tests/regress/checkpoint-v1-warmup.rgck",
                  "version-1 checkpoint");
}

/* tests/regress/checkpoint-cells-dense.rgck: an engine blob without
 * neighbour-list state (963119d), SIGTERM in the warm-up of
 * `run --N 200 --phi 0.4 --shear 0 --e 1 --beta -1 --warmup 1000000
 * --collisions 1000 --sample-every 1000`, a system a fresh run would give
 * lists. It goes on with cells (rgs_raw_nlist), as its blob says. */
static void t_cells_checkpoint(void)
{
    same_as_fresh("tests/regress/checkpoint-cells-dense.rgck",
                  "a dense checkpoint from before neighbour lists");
    rg_run *r = NULL;
    rgck_meta meta;
    char err[512];
    if (rgck_read("tests/regress/checkpoint-cells-dense.rgck", &r, &meta, err,
                  sizeof err) != RG_OK)
        return;
    CHECK(rgs_nlist(rgrun_sim(r)) == 0, "resumed without lists");
    rg_run_config c = *rgrun_config(r);
    c.p.nlist = 0; /* as a new run: lists */
    rg_run *n = NULL;
    CHECK(rgrun_create(&c, &n, err, sizeof err) == RG_OK, "%s", err);
    if (n) CHECK(rgs_nlist(rgrun_sim(n)) == 1, "a new run of it has lists");
    rgrun_destroy(n);
    rgrun_destroy(r);
}

static const rgt_case cases[] = {
    {"rotational_balance", t_rotational_balance},
    {"cooling_small_mu", t_cooling_small_mu},
    {"cooling_large_mu", t_cooling_large_mu},
    {"mu0_spins", t_mu0_spins},
    {"raw_round_trip", t_raw_round_trip},
    {"v1_checkpoint", t_v1_checkpoint},
    {"cells_checkpoint", t_cells_checkpoint},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
