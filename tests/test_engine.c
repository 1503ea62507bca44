/*
 * test_engine.c - the engine equals brute force.
 *
 * An independent all-pairs reference, written here from docs/physics.md alone,
 * finds the next binary collision of the engine's current state over every
 * pair and every periodic / Lees-Edwards image, and applies the collision
 * rule (rgc_collide with the partner's image velocity). Because hard-sphere
 * dynamics are chaotic, long independent runs part in the last bits; the
 * stepwise cases therefore re-synchronise on the engine's state before every
 * collision, and only a short run (about a hundred collisions) is compared
 * free-running. Further cases: bit-for-bit determinism, conservation laws,
 * the built-in invariant checker on dense and dilute systems, the sorts of
 * large systems (N 65536), the wide cells of large dilute ones (N 262144:
 * the same collisions as in narrow cells), round-off contacts, refused
 * states and refused parameters. All seeds are fixed.
 *
 * Conventions (docs/physics.md, sim.h): the image of j above the box sits at
 * r_j + (delta, L, 0) and moves with v_j + (shear L, 0, 0); the one below at
 * r_j - (delta, L, 0) with v_j - (shear L, 0, 0). A particle leaving through
 * y = +L/2 re-enters at the bottom with x -= delta and v_x -= shear L.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "collide.h"
#include "harness.h"
#include "sim.h"
#include "vec.h"

/* ------------------------------------------------------------------ */
/* The reference                                                       */

typedef struct {
    int N;        /* number of spheres */
    double L;     /* box side */
    double shear; /* shear rate */
    double delta; /* Lees-Edwards offset in [0, L) */
    double t;     /* time */
    rg_vec3 *r;   /* public positions, [-L/2, L/2)^3 */
    rg_vec3 *v;   /* lab-frame velocities */
    rg_vec3 *w;   /* spins */
} ref_state;

typedef struct {
    int i, j;  /* the pair */
    int k;     /* y image of j seen from i: -1, 0, +1 (at the snapshot) */
    double dx; /* x shift of that image beyond k delta (multiple of L) */
    double dz; /* z shift (multiple of L) */
    double t;  /* time from the snapshot to contact */
    rg_vec3 n; /* unit vector from j's image to i at contact */
} ref_hit;

static int ref_alloc(ref_state *s, int N)
{
    memset(s, 0, sizeof *s);
    s->N = N;
    s->r = calloc((size_t)N, sizeof *s->r);
    s->v = calloc((size_t)N, sizeof *s->v);
    s->w = calloc((size_t)N, sizeof *s->w);
    return s->r && s->v && s->w;
}

static void ref_free(ref_state *s)
{
    free(s->r);
    free(s->v);
    free(s->w);
    memset(s, 0, sizeof *s);
}

/* The reference takes over the engine's state, time and shear offset. */
static void ref_sync(ref_state *s, const rg_sim *sim)
{
    rgs_state(sim, s->r, s->v, s->w);
    s->L = rgs_L(sim);
    s->shear = rgs_params(sim)->shear;
    s->delta = rgs_shear_offset(sim);
    s->t = rgs_time(sim);
}

/* First contact time of |dr + dv t| = 1 for an approaching pair, or -1.
 * dr = r_i - r_j(image), dv = v_i - v_j(image). The smaller root of
 * dv^2 t^2 + 2 b t + c = 0 in the cancellation-free form c / (-b + sqrt D). */
static double ref_contact_time(rg_vec3 dr, rg_vec3 dv)
{
    double b = rgv_dot(dr, dv);
    if (b >= 0.0) return -1.0; /* receding: ignored */
    double c = rgv_norm2(dr) - 1.0;
    if (c <= 0.0) return 0.0; /* touching or overlapping, approaching */
    double a = rgv_norm2(dv);
    double D = b * b - a * c;
    if (D < 0.0) return -1.0; /* misses */
    return c / (-b + sqrt(D));
}

/* Earliest contact of the pair (i, j) over all images; 1 if there is one. */
static int ref_pair(const ref_state *s, int i, int j, ref_hit *h)
{
    const double L = s->L;
    int found = 0;
    for (int k = -1; k <= 1; k++) {
        /* j's image k boxes up: r_j + (k delta, k L, 0), v_j + k shear L x */
        rg_vec3 dr0 = rgv_sub(s->r[i], s->r[j]);
        dr0.x -= (double)k * s->delta;
        dr0.y -= (double)k * L;
        rg_vec3 dv = rgv_sub(s->v[i], s->v[j]);
        dv.x -= (double)k * s->shear * L;
        /* nearest x and z images, then one more either side */
        double sx0 = -L * round(dr0.x / L);
        double sz0 = -L * round(dr0.z / L);
        for (int a = -1; a <= 1; a++) {
            for (int c = -1; c <= 1; c++) {
                double sx = sx0 + (double)a * L, sz = sz0 + (double)c * L;
                rg_vec3 dr = rgv_make(dr0.x + sx, dr0.y, dr0.z + sz);
                double t = ref_contact_time(dr, dv);
                if (t < 0.0) continue;
                if (!found || t < h->t) {
                    found = 1;
                    h->i = i;
                    h->j = j;
                    h->k = k;
                    h->dx = sx;
                    h->dz = sz;
                    h->t = t;
                    rg_vec3 rc = rgv_axpy(dr, t, dv);
                    h->n = rgv_scale(rc, 1.0 / sqrt(rgv_norm2(rc)));
                }
            }
        }
    }
    return found;
}

/* The next binary collision over all pairs; 1 if there is one. */
static int ref_next(const ref_state *s, ref_hit *best)
{
    int found = 0;
    for (int i = 0; i < s->N; i++) {
        for (int j = i + 1; j < s->N; j++) {
            ref_hit h;
            if (ref_pair(s, i, j, &h) && (!found || h.t < best->t)) {
                *best = h;
                found = 1;
            }
        }
    }
    return found;
}

/* Free flight by dt without wrapping; the offset advances with it. */
static void ref_move(ref_state *s, double dt)
{
    for (int i = 0; i < s->N; i++) s->r[i] = rgv_axpy(s->r[i], dt, s->v[i]);
    s->t += dt;
    s->delta = fmod(s->delta + s->shear * s->L * dt, s->L);
    if (s->delta < 0.0) s->delta += s->L;
}

/* Wrap every particle into the box: through y with x -= delta,
 * v_x -= shear L (and the reverse), then x and z periodically. */
static void ref_wrap(ref_state *s)
{
    const double L = s->L, h = 0.5 * L;
    for (int i = 0; i < s->N; i++) {
        rg_vec3 *r = &s->r[i], *v = &s->v[i];
        while (r->y >= h) {
            r->y -= L;
            r->x -= s->delta;
            v->x -= s->shear * L;
        }
        while (r->y < -h) {
            r->y += L;
            r->x += s->delta;
            v->x += s->shear * L;
        }
        r->x -= L * floor((r->x + h) / L);
        r->z -= L * floor((r->z + h) / L);
        if (r->x >= h) r->x -= L;
        if (r->z >= h) r->z -= L;
    }
}

/* Apply the collision h after ref_move(h.t) and before ref_wrap: the
 * velocities are still those of the snapshot, so h.k names the image. */
static void ref_collide(ref_state *s, const rg_material *mat,
                        const ref_hit *h, rg_collision *out)
{
    double u = (double)h->k * s->shear * s->L;
    rg_vec3 vj = s->v[h->j];
    vj.x += u; /* image velocity */
    rgc_collide(mat, h->n, &s->v[h->i], &vj, &s->w[h->i], &s->w[h->j], out);
    vj.x -= u;
    s->v[h->j] = vj;
}

/* Largest difference between the engine's particle a (ra, va, wa) and the
 * reference's particle b, identifying Lees-Edwards / periodic images. */
static void le_diff(const ref_state *s, rg_vec3 ra, rg_vec3 va, rg_vec3 wa,
                    rg_vec3 rb, rg_vec3 vb, rg_vec3 wb, double *dpos,
                    double *dvel)
{
    const double L = s->L;
    rg_vec3 d = rgv_sub(ra, rb), dv = rgv_sub(va, vb);
    double k = round(d.y / L);
    d.y -= k * L;
    d.x -= k * s->delta;
    dv.x -= k * s->shear * L;
    d.x -= L * round(d.x / L);
    d.z -= L * round(d.z / L);
    double p = fmax(fabs(d.x), fmax(fabs(d.y), fabs(d.z)));
    double q = fmax(fabs(dv.x), fmax(fabs(dv.y), fabs(dv.z)));
    rg_vec3 dw = rgv_sub(wa, wb);
    q = fmax(q, fmax(fabs(dw.x), fmax(fabs(dw.y), fabs(dw.z))));
    *dpos = p;
    *dvel = q;
}

/* ------------------------------------------------------------------ */
/* Helpers                                                             */

static rg_params mkparams(int N, double phi, double e, double beta,
                          double kappa, double shear, uint64_t seed)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = N;
    p.phi = phi;
    p.e = e;
    p.beta = beta;
    p.kappa = kappa;
    p.shear = shear;
    p.T0 = 1.0;
    p.seed = seed;
    p.cell = 0.0;
    return p;
}

static rg_material mkmaterial(const rg_params *p)
{
    rg_material m = {p->e, p->beta, p->kappa, 1.0};
    return m;
}

static int tclose(double a, double b, double tol)
{
    return fabs(a - b) <= tol * fmax(1.0, fmax(fabs(a), fabs(b)));
}

static int same_pair(int a, int b, int c, int d)
{
    return (a == c && b == d) || (a == d && b == c);
}

/* Step until a binary collision; 1 if one came within max events. */
static int step_to_collision(rg_sim *s, rg_event *ev, long max,
                             rg_status *st)
{
    for (long n = 0; n < max; n++) {
        *st = rgs_step(s, ev);
        if (*st != RG_OK) return 0;
        if (ev->kind == RG_EV_COLLISION) return 1;
    }
    return 0;
}

static rg_sim *make_sim(const rg_params *p)
{
    rg_sim *s = NULL;
    char err[256] = "";
    rg_status st = rgs_create(p, &s, err, sizeof err);
    CHECK(st == RG_OK && s != NULL,
          "rgs_create(N %d, phi %g, seed %llu): status %d: %s", p->N, p->phi,
          (unsigned long long)p->seed, (int)st, err);
    return st == RG_OK ? s : NULL;
}

static double kinetic_energy(int N, const rg_vec3 *v, const rg_vec3 *w,
                             double kappa)
{
    /* m = 1, I = kappa / 4: E = sum v^2/2 + (kappa/8) w^2 */
    double E = 0.0;
    for (int i = 0; i < N; i++)
        E += 0.5 * rgv_norm2(v[i]) + 0.125 * kappa * rgv_norm2(w[i]);
    return E;
}

static rg_vec3 momentum(int N, const rg_vec3 *v)
{
    rg_vec3 P = rgv_make(0.0, 0.0, 0.0);
    for (int i = 0; i < N; i++) P = rgv_add(P, v[i]);
    return P;
}

/* ------------------------------------------------------------------ */
/* Stepwise verification                                               */

/* Before each of ncoll collisions: take the engine's state, let the
 * reference predict and perform the next collision, step the engine to its
 * next collision, and compare pair, time, event record and the whole state. */
static void stepwise_opt(const rg_params *p, int ncoll, int rebase_every,
                         int rescale_every);

static void stepwise(const rg_params *p, int ncoll)
{
    stepwise_opt(p, ncoll, 0, 0);
}

/* rgs_rebase must leave state, clock and offset as they are. */
static void check_rebase(rg_sim *s, ref_state *ref, rg_vec3 *r, rg_vec3 *v,
                         rg_vec3 *w, int c)
{
    ref_sync(ref, s);
    rgs_rebase(s);
    rgs_state(s, r, v, w);
    CHECK(tclose(rgs_time(s), ref->t, 1e-15), "collision %d: rebase moved "
          "the clock %.17g -> %.17g", c, ref->t, rgs_time(s));
    double dd = fabs(rgs_shear_offset(s) - ref->delta);
    CHECK(fmin(dd, ref->L - dd) <= 1e-12 * ref->L, "collision %d: rebase "
          "moved the offset %.17g -> %.17g", c, ref->delta,
          rgs_shear_offset(s));
    double wp = 0.0, wv = 0.0;
    for (int i = 0; i < ref->N; i++) {
        double dp, dv;
        le_diff(ref, r[i], v[i], w[i], ref->r[i], ref->v[i], ref->w[i], &dp,
                &dv);
        wp = fmax(wp, dp);
        wv = fmax(wv, dv);
    }
    CHECK(wp <= 1e-12 * ref->L && wv == 0.0, "collision %d: rebase changed "
          "the state: |dr| %.3g |dv| %.3g", c, wp, wv);
}

/* rgs_rescale(f): v and w times f with shear = 0; refused under shear. */
static void check_rescale(rg_sim *s, ref_state *ref, rg_vec3 *r, rg_vec3 *v,
                          rg_vec3 *w, int c, double f)
{
    ref_sync(ref, s);
    rg_status st = rgs_rescale(s, f);
    if (ref->shear > 0.0) {
        CHECK(st != RG_OK, "collision %d: rgs_rescale accepted under shear", c);
        return;
    }
    CHECK(st == RG_OK, "collision %d: rgs_rescale(%g): status %d", c, f,
          (int)st);
    rgs_state(s, r, v, w);
    double wp = 0.0, wv = 0.0;
    for (int i = 0; i < ref->N; i++) {
        double dp, dv;
        le_diff(ref, r[i], rgv_scale(v[i], 1.0 / f), rgv_scale(w[i], 1.0 / f),
                ref->r[i], ref->v[i], ref->w[i], &dp, &dv);
        wp = fmax(wp, dp);
        wv = fmax(wv, dv / (1.0 + sqrt(rgv_norm2(ref->v[i]))));
    }
    CHECK(wp <= 1e-12 * ref->L && wv <= 1e-14, "collision %d: rescale by %g: "
          "|dr| %.3g |dv/f - v| %.3g", c, f, wp, wv);
}

static void stepwise_opt(const rg_params *p, int ncoll, int rebase_every,
                         int rescale_every)
{
#ifdef RG_CHECK_EVERY
    /* the sanitizer build (rgs_check every 997 events as well): a third of
     * the collisions, enough to pass every code path; the optimised build
     * compares them all */
    ncoll /= 3;
#endif
    rg_sim *s = make_sim(p);
    if (!s) return;
    const int N = p->N;
    const rg_material mat = mkmaterial(p);
    ref_state ref;
    CHECK(ref_alloc(&ref, N), "out of memory");
    rg_vec3 *r = calloc((size_t)N, sizeof *r);
    rg_vec3 *v = calloc((size_t)N, sizeof *v);
    rg_vec3 *w = calloc((size_t)N, sizeof *w);
    char msg[256];
    int bad = 0, ties = 0, nacross = 0, ndone = 0;
    uint64_t nevents = 0;
    double last_t = rgs_time(s);

    fprintf(stderr, "  stepwise N %d phi %g e %g beta %g shear %g seed %llu\n",
            N, p->phi, p->e, p->beta, p->shear, (unsigned long long)p->seed);

    for (int c = 0; c < ncoll && !bad; c++) {
        ref_sync(&ref, s);
        const double t0 = ref.t;
        ref_hit h;
        if (!ref_next(&ref, &h)) {
            CHECK(0, "collision %d: the reference finds no collision", c);
            bad = 1;
            break;
        }
        rg_event ev;
        rg_status st;
        uint64_t ev0 = rgs_events(s);
        if (!step_to_collision(s, &ev, 1000000L, &st)) {
            CHECK(0, "collision %d: the engine found none (status %d)", c,
                  (int)st);
            bad = 1;
            break;
        }
        nevents += rgs_events(s) - ev0;
        if (ev.image != 0) nacross++;
        CHECK(ev.t >= last_t, "collision %d: time went back %.17g -> %.17g",
              c, last_t, ev.t);
        last_t = ev.t;
        const double tref = t0 + h.t;
        if (!same_pair(ev.i, ev.j, h.i, h.j)) {
            /* a tie to the tolerance is no error: take the engine's pair */
            ref_hit h2;
            if (ref_pair(&ref, ev.i, ev.j, &h2) &&
                tclose(t0 + h2.t, tref, 1e-9)) {
                h = h2;
                ties++;
            } else {
                CHECK(0,
                      "collision %d (event %llu): pair expected {%d,%d} at "
                      "t=%.17g, engine {%d,%d} at t=%.17g (its reference time "
                      "%.17g)",
                      c, (unsigned long long)rgs_events(s), h.i, h.j, tref,
                      ev.i, ev.j, ev.t,
                      ref_pair(&ref, ev.i, ev.j, &h2) ? t0 + h2.t : -1.0);
                bad = 1;
                break;
            }
        }
        if (!tclose(ev.t, t0 + h.t, 1e-9) ||
            !tclose(rgs_time(s), t0 + h.t, 1e-9)) {
            CHECK(0,
                  "collision %d (event %llu) pair {%d,%d}: time expected "
                  "%.17g, event %.17g, clock %.17g",
                  c, (unsigned long long)rgs_events(s), h.i, h.j, t0 + h.t,
                  ev.t, rgs_time(s));
            bad = 1;
            break;
        }

        /* the reference performs the same collision */
        rg_collision col;
        ref_move(&ref, h.t);
        ref_collide(&ref, &mat, &h, &col);
        ref_wrap(&ref);
        rgs_state(s, r, v, w);

        /* whole state */
        double vscale = 1.0 + p->shear * ref.L;
        for (int i = 0; i < N; i++) vscale = fmax(vscale, sqrt(rgv_norm2(v[i])));
        double worst_p = 0.0, worst_v = 0.0, worst = 0.0;
        int worst_i = 0;
        for (int i = 0; i < N; i++) {
            double dp, dv;
            le_diff(&ref, r[i], v[i], w[i], ref.r[i], ref.v[i], ref.w[i], &dp,
                    &dv);
            double m = fmax(dp / ref.L, dv / vscale);
            if (m > worst) {
                worst = m;
                worst_i = i;
            }
            worst_p = fmax(worst_p, dp);
            worst_v = fmax(worst_v, dv);
        }
        if (worst_p > 1e-9 * ref.L || worst_v > 1e-9 * vscale) {
            CHECK(0,
                  "collision %d (event %llu) pair {%d,%d}: state differs, "
                  "particle %d: |dr| %.3g, |dv|,|dw| %.3g (engine v %.17g "
                  "%.17g %.17g, reference %.17g %.17g %.17g)",
                  c, (unsigned long long)rgs_events(s), h.i, h.j, worst_i,
                  worst_p, worst_v, v[worst_i].x, v[worst_i].y, v[worst_i].z,
                  ref.v[worst_i].x, ref.v[worst_i].y, ref.v[worst_i].z);
            bad = 1;
        }

        /* shear offset */
        double dd = fabs(rgs_shear_offset(s) - ref.delta);
        dd = fmin(dd, ref.L - dd);
        CHECK(dd <= 1e-9 * ref.L, "collision %d: shear offset %.17g vs %.17g",
              c, rgs_shear_offset(s), ref.delta);
        double off = rgs_shear_offset(s);
        CHECK(off >= 0.0 && off < ref.L, "collision %d: offset %.17g not in "
              "[0, L)", c, off);

        /* the event record: |rij| = 1, image consistent with positions */
        double nr = sqrt(rgv_norm2(ev.rij));
        CHECK(fabs(nr - 1.0) <= 1e-9, "collision %d: |rij| = %.17g", c, nr);
        CHECK(ev.image >= -1 && ev.image <= 1, "collision %d: image %d", c,
              ev.image);
        {
            const double L = ref.L;
            rg_vec3 d = rgv_sub(r[ev.i], r[ev.j]);
            d.x -= (double)ev.image * rgs_shear_offset(s);
            d.y -= (double)ev.image * L;
            d = rgv_sub(d, ev.rij);
            d.x -= L * round(d.x / L);
            d.z -= L * round(d.z / L);
            double m = fmax(fabs(d.x), fmax(fabs(d.y), fabs(d.z)));
            if (m > 1e-9 * L) {
                CHECK(0,
                      "collision %d (event %llu) pair {%d,%d} image %d: "
                      "rij (%.17g %.17g %.17g) inconsistent with y_i - y_j = "
                      "%.17g (L %.17g)",
                      c, (unsigned long long)rgs_events(s), ev.i, ev.j,
                      ev.image, ev.rij.x, ev.rij.y, ev.rij.z,
                      r[ev.i].y - r[ev.j].y, L);
                bad = 1;
            }
        }
        /* rij, impulse, gn, dE against the reference (sign by ordering) */
        double sg = (ev.i == h.i) ? 1.0 : -1.0;
        rg_vec3 dn = rgv_sub(ev.rij, rgv_scale(h.n, sg));
        CHECK(sqrt(rgv_norm2(dn)) <= 1e-8, "collision %d: rij differs from "
              "the reference normal by %.3g", c, sqrt(rgv_norm2(dn)));
        rg_vec3 dj = rgv_sub(ev.impulse, rgv_scale(col.impulse, sg));
        CHECK(sqrt(rgv_norm2(dj)) <= 1e-9 * vscale,
              "collision %d: impulse (%.17g %.17g %.17g) vs (%.17g %.17g "
              "%.17g)",
              c, ev.impulse.x, ev.impulse.y, ev.impulse.z,
              sg * col.impulse.x, sg * col.impulse.y, sg * col.impulse.z);
        CHECK(ev.gn <= 0.0, "collision %d: gn %.17g", c, ev.gn);
        CHECK(fabs(ev.gn - col.gn) <= 1e-9 * vscale, "collision %d: gn %.17g "
              "vs %.17g", c, ev.gn, col.gn);
        CHECK(ev.dE <= 0.0 && fabs(ev.dE - col.dE) <= 1e-9 * vscale * vscale,
              "collision %d: dE %.17g vs %.17g", c, ev.dE, col.dE);

        ndone = c + 1;
        if (rebase_every > 0 && c % rebase_every == rebase_every - 1)
            check_rebase(s, &ref, r, v, w, c);
        if (rescale_every > 0 && c % rescale_every == rescale_every - 1)
            check_rescale(s, &ref, r, v, w, c,
                          (c / rescale_every) % 2 ? 0.625 : 1.875);
        if (c % 200 == 199) {
            msg[0] = '\0';
            int rc = rgs_check(s, msg, sizeof msg);
            CHECK(rc == 0, "collision %d: rgs_check: %s", c, msg);
            if (rc) bad = 1;
        }
    }
    msg[0] = '\0';
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "final rgs_check: %s", msg);
    CHECK(bad || rgs_collisions(s) >= (uint64_t)ncoll,
          "rgs_collisions %llu < %d", (unsigned long long)rgs_collisions(s),
          ncoll);
    fprintf(stderr, "    %d collisions (%d across the y boundary, %d ties) "
            "in %llu events\n",
            ndone, nacross, ties, (unsigned long long)nevents);
    /* the comparison covered pairs across the y boundary (with shear: the
     * moving, shifted Lees-Edwards image), each checked above like any
     * other. A collision with normal n has its partner across when the
     * centre lies within |n_y| d of the boundary: a fraction <|n_y|> d / L
     * = 1 / (2L); half of that is a bound some 4 standard errors below */
    CHECK(bad || nacross >= ndone / (int)(4.0 * ref.L),
          "only %d of %d collisions across the y boundary (L %.3g)", nacross,
          ndone, ref.L);
    CHECK(bad || nacross > 0, "no collision across the y boundary");
    free(r);
    free(v);
    free(w);
    ref_free(&ref);
    rgs_destroy(s);
}

static void t_stepwise_noshear(void)
{
    rg_params p = mkparams(64, 0.15, 0.9, 0.0, 0.4, 0.0, 11);
    stepwise(&p, 3000);
    p = mkparams(64, 0.2, 1.0, -1.0, 0.4, 0.0, 12);
    stepwise(&p, 3000);
}

static void t_stepwise_shear1(void)
{
    rg_params p = mkparams(64, 0.1, 1.0, -1.0, 0.4, 1.0, 21);
    stepwise(&p, 3000);
    p = mkparams(64, 0.15, 0.9, 0.0, 0.4, 1.0, 22);
    stepwise(&p, 3000);
}

static void t_stepwise_shear2385(void)
{
    rg_params p = mkparams(64, 0.2, 0.9, 0.6, 0.4, 2.385, 31);
    stepwise(&p, 3000);
    p = mkparams(64, 0.1, 1.0, 0.6, 0.4, 2.385, 32);
    stepwise(&p, 3000);
}

/* rgs_rebase every 250 collisions and rgs_rescale every 700: the engine
 * must go on matching the reference (rescale is refused under shear). */
static void t_stepwise_rebase_rescale(void)
{
    rg_params p = mkparams(64, 0.15, 0.9, 0.6, 0.4, 0.0, 71);
    stepwise_opt(&p, 3000, 250, 700);
    p = mkparams(64, 0.15, 0.9, 0.0, 0.4, 2.385, 72);
    stepwise_opt(&p, 2000, 250, 700);
}

/* Dilute: many cell crossings and window shifts between collisions. */
static void t_stepwise_dilute(void)
{
    rg_params p = mkparams(100, 0.01, 0.9, 0.0, 0.4, 2.385, 81);
    stepwise(&p, 2000);
    p = mkparams(100, 0.02, 1.0, -1.0, 0.4, 1.0, 82);
    stepwise(&p, 2000);
}

static void t_stepwise_dense(void)
{
    rg_params p = mkparams(108, 0.4, 0.9, 0.0, 0.4, 2.385, 41);
    stepwise(&p, 1500);
}

/* ------------------------------------------------------------------ */
/* A short independent run                                             */

/* The reference runs on its own from the initial state; the engine (and a
 * second engine made by rgs_create_state from that state) must produce the
 * same sequence of pairs and times. */
static void independent(const rg_params *p, int ncoll)
{
    rg_sim *s = make_sim(p);
    if (!s) return;
    const int N = p->N;
    const rg_material mat = mkmaterial(p);
    ref_state ref;
    CHECK(ref_alloc(&ref, N), "out of memory");
    ref_sync(&ref, s);
    CHECK(ref.t == 0.0 && ref.delta == 0.0, "initial time %g offset %g",
          ref.t, ref.delta);

    rg_sim *s2 = NULL;
    char err[256] = "";
    rg_status st = rgs_create_state(p, ref.r, ref.v, ref.w, &s2, err,
                                    sizeof err);
    CHECK(st == RG_OK && s2, "rgs_create_state of rgs_create's state: %d %s",
          (int)st, err);

    int ok1 = 1, ok2 = (s2 != NULL);
    for (int c = 0; c < ncoll; c++) {
        ref_hit h;
        if (!ref_next(&ref, &h)) {
            CHECK(0, "collision %d: reference finds none", c);
            break;
        }
        double tref = ref.t + h.t;
        rg_event ev;
        if (ok1) {
            int got = step_to_collision(s, &ev, 1000000L, &st);
            if (!got || !same_pair(ev.i, ev.j, h.i, h.j) ||
                !tclose(ev.t, tref, 1e-8)) {
                CHECK(0,
                      "N %d phi %g e %g beta %g shear %g seed %llu, collision "
                      "%d: expected {%d,%d} at %.17g, engine {%d,%d} at %.17g",
                      N, p->phi, p->e, p->beta, p->shear,
                      (unsigned long long)p->seed, c, h.i, h.j, tref,
                      got ? ev.i : -1, got ? ev.j : -1, got ? ev.t : -1.0);
                ok1 = 0;
            }
        }
        if (ok2) {
            int got = step_to_collision(s2, &ev, 1000000L, &st);
            if (!got || !same_pair(ev.i, ev.j, h.i, h.j) ||
                !tclose(ev.t, tref, 1e-8)) {
                CHECK(0,
                      "rgs_create_state engine, seed %llu, collision %d: "
                      "expected {%d,%d} at %.17g, engine {%d,%d} at %.17g",
                      (unsigned long long)p->seed, c, h.i, h.j, tref,
                      got ? ev.i : -1, got ? ev.j : -1, got ? ev.t : -1.0);
                ok2 = 0;
            }
        }
        ref_move(&ref, h.t);
        ref_collide(&ref, &mat, &h, NULL);
        ref_wrap(&ref);
    }
    if (ok1) {
        /* the final states agree loosely (chaos has had ~100 collisions) */
        rg_vec3 *r = calloc((size_t)N, sizeof *r);
        rg_vec3 *v = calloc((size_t)N, sizeof *v);
        rg_vec3 *w = calloc((size_t)N, sizeof *w);
        rgs_state(s, r, v, w);
        double wp = 0.0, wv = 0.0;
        for (int i = 0; i < N; i++) {
            double dp, dv;
            le_diff(&ref, r[i], v[i], w[i], ref.r[i], ref.v[i], ref.w[i], &dp,
                    &dv);
            wp = fmax(wp, dp);
            wv = fmax(wv, dv);
        }
        CHECK(wp <= 1e-6 && wv <= 1e-6 * (1.0 + p->shear * ref.L),
              "final state differs: |dr| %.3g |dv| %.3g", wp, wv);
        free(r);
        free(v);
        free(w);
    }
    char msg[256] = "";
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "rgs_check: %s", msg);
    if (s2) {
        msg[0] = '\0';
        CHECK(rgs_check(s2, msg, sizeof msg) == 0, "rgs_check (2): %s", msg);
    }
    ref_free(&ref);
    rgs_destroy(s);
    rgs_destroy(s2);
}

static void t_independent(void)
{
    rg_params p = mkparams(64, 0.15, 0.9, 0.0, 0.4, 0.0, 101);
    independent(&p, 100);
    p = mkparams(64, 0.1, 1.0, -1.0, 0.4, 1.0, 102);
    independent(&p, 100);
    p = mkparams(64, 0.2, 0.9, 0.6, 0.4, 2.385, 103);
    independent(&p, 100);
}

/* ------------------------------------------------------------------ */
/* Determinism                                                         */

static void run_events(rg_sim *s, long n)
{
    rg_event ev;
    for (long k = 0; k < n; k++)
        if (rgs_step(s, &ev) != RG_OK) break;
}

static void t_determinism(void)
{
    rg_params p = mkparams(256, 0.2, 0.9, 0.6, 0.4, 2.385, 7);
    rg_sim *a = make_sim(&p), *b = make_sim(&p);
    p.seed = 8;
    rg_sim *c = make_sim(&p);
    if (!a || !b || !c) {
        rgs_destroy(a);
        rgs_destroy(b);
        rgs_destroy(c);
        return;
    }
    const int N = p.N;
    size_t bytes = (size_t)N * sizeof(rg_vec3);
    rg_vec3 *ra = malloc(bytes), *va = malloc(bytes), *wa = malloc(bytes);
    rg_vec3 *rb = malloc(bytes), *vb = malloc(bytes), *wb = malloc(bytes);

    /* the initial states already agree bit for bit, and differ by seed */
    rgs_state(a, ra, va, wa);
    rgs_state(b, rb, vb, wb);
    CHECK(memcmp(ra, rb, bytes) == 0 && memcmp(va, vb, bytes) == 0 &&
              memcmp(wa, wb, bytes) == 0,
          "initial states of equal seeds differ");

    run_events(a, 20000);
    run_events(b, 20000);
    run_events(c, 20000);
    rgs_state(a, ra, va, wa);
    rgs_state(b, rb, vb, wb);
    CHECK(rgs_events(a) == 20000 && rgs_events(b) == 20000,
          "events %llu %llu", (unsigned long long)rgs_events(a),
          (unsigned long long)rgs_events(b));
    CHECK(rgs_collisions(a) > 1000, "only %llu collisions",
          (unsigned long long)rgs_collisions(a));
    CHECK(memcmp(ra, rb, bytes) == 0, "positions differ for equal seeds");
    CHECK(memcmp(va, vb, bytes) == 0, "velocities differ for equal seeds");
    CHECK(memcmp(wa, wb, bytes) == 0, "spins differ for equal seeds");
    CHECK(memcmp(&(double){rgs_time(a)}, &(double){rgs_time(b)},
                 sizeof(double)) == 0,
          "times differ: %.17g %.17g", rgs_time(a), rgs_time(b));
    CHECK(rgs_collisions(a) == rgs_collisions(b), "collision counts differ");

    rgs_state(c, rb, vb, wb);
    CHECK(memcmp(ra, rb, bytes) != 0 && memcmp(va, vb, bytes) != 0,
          "seeds 7 and 8 give the same state");

    free(ra);
    free(va);
    free(wa);
    free(rb);
    free(vb);
    free(wb);
    rgs_destroy(a);
    rgs_destroy(b);
    rgs_destroy(c);
}

/* The SIMD pair-test kernel and the one-by-one tests choose the same
 * events, bit for bit: dense and dilute, with and without shear (cells
 * seen through shifted images), up to phi 0.52 (about 27 candidates a full
 * scan), and wide cells whose scans overflow a batch of CAND_MAX. */
static void t_simd_same_bits(void)
{
    const double sys[][5] = {
        /* phi, e, beta, shear, N */
        {0.45, 1.0, -1.0, 0.0, 2000}, {0.3, 0.9, 0.0, 1.0, 2000},
        {0.52, 0.95, 0.3, 2.0, 2048}, {0.02, 0.9, 0.0, 1.0, 1000},
        {0.2, 0.7, 0.5, 0.0, 300}, {0.45, 1.0, -1.0, 0.0, 4000},
        {0.3, 0.9, 0.0, 1.0, 4000}};
#ifdef RG_CHECK_EVERY
    /* the sanitizer build (which also runs rgs_check every 997 events):
     * a tenth of the events; test_golden compares longer streams too */
    const long nev = 10000;
#else
    const long nev = 100000;
#endif
    int simd_missing = 0;
    for (size_t k = 0; k < sizeof sys / sizeof sys[0]; k++) {
        rg_params p = mkparams((int)sys[k][4], sys[k][0], sys[k][1],
                               sys[k][2], 0.4, sys[k][3], 11);
        /* the last two: cells of 3 d, so that a full scan gathers more
         * candidates than one batch holds */
        if (k >= 5) p.cell = 3.0;
        rg_sim *a = make_sim(&p), *b = make_sim(&p);
        if (!a || !b) {
            rgs_destroy(a);
            rgs_destroy(b);
            return;
        }
        CHECK(rgs_set_simd(a, 0) == 0, "kernel 0 refused");
        int simd = rgs_set_simd(b, 1);
        CHECK(rgs_simd(a) == 0, "system %zu: kernel %d in use, not 0", k,
              rgs_simd(a));
#ifdef __SSE2__
        /* this build has the SSE2 kernel: the comparison must use it */
        CHECK(simd == 1 && rgs_simd(b) == 1,
              "system %zu: the SIMD kernel was not taken (%d)", k, simd);
#else
        simd_missing = 1;
#endif
        int differ = 0;
        long n = 0;
        for (; n < nev && !differ; n++) {
            rg_event ea, eb;
            if (rgs_step(a, &ea) != RG_OK || rgs_step(b, &eb) != RG_OK) break;
            differ = ea.kind != eb.kind || ea.i != eb.i || ea.j != eb.j ||
                     memcmp(&ea.t, &eb.t, sizeof ea.t) != 0 ||
                     (ea.kind == RG_EV_COLLISION &&
                      memcmp(&ea.impulse, &eb.impulse, sizeof ea.impulse));
        }
        CHECK(n == nev && !differ,
              "system %zu (kernel %d): streams part at event %ld", k, simd, n);
        rgs_destroy(a);
        rgs_destroy(b);
    }
    if (simd_missing) SKIP("no SIMD pair-test kernel in this build");
}

/* A sheared state taken at some time, with its shear offset, continues as
 * the run it was taken from: the same collisions (public ids) at the same
 * times to round-off. Dilute and dense, offsets in all of [0, L). */
static void t_create_at_offset(void)
{
    const double sys[][4] = {{0.05, 0.9, 0.0, 1.0}, {0.3, 0.8, 0.5, 2.385}};
    for (size_t k = 0; k < 2; k++) {
        rg_params p = mkparams(1000, sys[k][0], sys[k][1], sys[k][2], 0.4,
                               sys[k][3], 5);
        rg_sim *a = make_sim(&p);
        if (!a) return;
        const int N = p.N;
        size_t bytes = (size_t)N * sizeof(rg_vec3);
        rg_vec3 *r = malloc(bytes), *v = malloc(bytes), *w = malloc(bytes);
        for (int round = 0; round < 3; round++) {
            run_events(a, 30000 + 7919 * round);
            double t0 = rgs_time(a), d0 = rgs_shear_offset(a);
            rgs_state(a, r, v, w);
            rg_sim *b = NULL;
            char err[256];
            rg_status st =
                rgs_create_state_at(&p, d0, r, v, w, &b, err, sizeof err);
            CHECK(st == RG_OK, "system %zu: %s", k, err);
            if (st != RG_OK) break;
            CHECK_NEAR(rgs_shear_offset(b), d0, 1e-12 * rgs_L(b), "offset");
            int same = 1, n = 0;
            double tmax = 0.0;
            while (n < 2000 && same) {
                rg_event ea, eb;
                rg_status sa, sb;
                if (!step_to_collision(a, &ea, 100000, &sa) ||
                    !step_to_collision(b, &eb, 100000, &sb))
                    break;
                same = same_pair(ea.i, ea.j, eb.i, eb.j) &&
                       tclose(ea.t - t0, eb.t, 1e-8);
                if (ea.t - t0 > tmax) tmax = ea.t - t0;
                if (!same)
                    CHECK(0, "system %zu round %d collision %d: %d-%d at "
                             "%.12g, restarted: %d-%d at %.12g",
                          k, round, n, ea.i, ea.j, ea.t - t0, eb.i, eb.j,
                          eb.t);
                n++;
            }
            CHECK(n == 2000, "system %zu: only %d collisions compared", k, n);
            char msg[256];
            CHECK(rgs_check(b, msg, sizeof msg) == 0, "restarted: %s", msg);
            /* the offsets still agree: same clock, same shear */
            double da = rgs_shear_offset(a), db = rgs_shear_offset(b);
            double dd = fabs(da - db);
            if (dd > 0.5 * rgs_L(a)) dd = rgs_L(a) - dd;
            CHECK(dd <= 1e-8 * rgs_L(a), "offsets part: %.17g vs %.17g", da,
                  db);
            rgs_destroy(b);
        }
        free(r);
        free(v);
        free(w);
        rgs_destroy(a);
    }
    /* refused: an offset outside [0, L), or one without shear */
    rg_params p = mkparams(200, 0.1, 0.9, 0.0, 0.4, 1.0, 3);
    rg_sim *a = make_sim(&p);
    if (!a) return;
    rg_vec3 *r = malloc(200 * sizeof *r), *v = malloc(200 * sizeof *v),
            *w = malloc(200 * sizeof *w);
    rgs_state(a, r, v, w);
    char err[256];
    rg_sim *b = NULL;
    double bad[] = {-0.1, rgs_L(a), NAN, INFINITY};
    for (int k = 0; k < 4; k++)
        CHECK(rgs_create_state_at(&p, bad[k], r, v, w, &b, err, sizeof err) ==
                      RG_ERR_PARAM &&
                  strstr(err, "shear offset"),
              "offset %g accepted or wrong message: %s", bad[k], err);
    p.shear = 0.0;
    CHECK(rgs_create_state_at(&p, 1.0, r, v, w, &b, err, sizeof err) ==
              RG_ERR_PARAM,
          "an offset without shear accepted");
    free(r);
    free(v);
    free(w);
    rgs_destroy(a);
}

/* ------------------------------------------------------------------ */
/* Invariants                                                          */

/* e = 1, beta = -1, shear = 0: energy and momentum to 1e-12 over 1e5
 * collisions; every event record has dE = 0. */
static void t_conservation_elastic(void)
{
    rg_params p = mkparams(128, 0.2, 1.0, -1.0, 0.4, 0.0, 51);
    rg_sim *s = make_sim(&p);
    if (!s) return;
    const int N = p.N;
    rg_vec3 *v = calloc((size_t)N, sizeof *v);
    rg_vec3 *w = calloc((size_t)N, sizeof *w);
    rgs_state(s, NULL, v, w);
    const double E0 = kinetic_energy(N, v, w, p.kappa);
    const rg_vec3 P0 = momentum(N, v);
    double pscale = 0.0;
    for (int i = 0; i < N; i++) pscale += sqrt(rgv_norm2(v[i]));
    char msg[256];
    rg_event ev;
    double worst_dE = 0.0, last_t = 0.0;
    int checks_ok = 1;
    while (rgs_collisions(s) < 100000) {
        if (rgs_step(s, &ev) != RG_OK) {
            CHECK(0, "rgs_step stopped after %llu collisions",
                  (unsigned long long)rgs_collisions(s));
            break;
        }
        CHECK(ev.t >= last_t, "time went back");
        last_t = ev.t;
        if (ev.kind == RG_EV_COLLISION) worst_dE = fmax(worst_dE, fabs(ev.dE));
        if (checks_ok && rgs_events(s) % 5000 == 0) {
            msg[0] = '\0';
            if (rgs_check(s, msg, sizeof msg) != 0) {
                CHECK(0, "rgs_check at event %llu: %s",
                      (unsigned long long)rgs_events(s), msg);
                checks_ok = 0;
            }
        }
    }
    rgs_state(s, NULL, v, w);
    const double E1 = kinetic_energy(N, v, w, p.kappa);
    const rg_vec3 P1 = momentum(N, v);
    CHECK(fabs(E1 - E0) <= 1e-12 * E0, "energy %.17g -> %.17g (rel %.3g)", E0,
          E1, (E1 - E0) / E0);
    rg_vec3 dP = rgv_sub(P1, P0);
    CHECK(sqrt(rgv_norm2(dP)) <= 1e-12 * pscale,
          "momentum drift (%.3g %.3g %.3g), scale %g", dP.x, dP.y, dP.z,
          pscale);
    CHECK(worst_dE == 0.0, "elastic smooth collision with dE %.3g", worst_dE);
    msg[0] = '\0';
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "final rgs_check: %s", msg);
    free(v);
    free(w);
    rgs_destroy(s);
}

/* shear = 0, e < 1, beta != +-1: the energy lost equals the sum of the
 * event records' dE; momentum is still conserved. With shear > 0, P_y and
 * P_z are conserved (the Lees-Edwards wrap changes only v_x). */
static void t_energy_balance(void)
{
    rg_params p = mkparams(128, 0.15, 0.9, 0.6, 0.4, 0.0, 52);
    rg_sim *s = make_sim(&p);
    if (!s) return;
    const int N = p.N;
    rg_vec3 *v = calloc((size_t)N, sizeof *v);
    rg_vec3 *w = calloc((size_t)N, sizeof *w);
    rgs_state(s, NULL, v, w);
    const double E0 = kinetic_energy(N, v, w, p.kappa);
    const rg_vec3 P0 = momentum(N, v);
    double pscale = 0.0;
    for (int i = 0; i < N; i++) pscale += sqrt(rgv_norm2(v[i]));
    double sum_dE = 0.0;
    rg_event ev;
    while (rgs_collisions(s) < 20000) {
        if (rgs_step(s, &ev) != RG_OK) break;
        if (ev.kind == RG_EV_COLLISION) {
            CHECK(ev.dE <= 0.0, "dE %.3g > 0", ev.dE);
            sum_dE += ev.dE;
        }
    }
    rgs_state(s, NULL, v, w);
    const double E1 = kinetic_energy(N, v, w, p.kappa);
    rg_vec3 dP = rgv_sub(momentum(N, v), P0);
    CHECK(E1 < 0.5 * E0, "the gas did not cool: %g -> %g", E0, E1);
    CHECK(fabs((E1 - E0) - sum_dE) <= 1e-10 * E0,
          "energy change %.17g, sum of dE %.17g", E1 - E0, sum_dE);
    CHECK(sqrt(rgv_norm2(dP)) <= 1e-12 * pscale, "momentum drift %.3g",
          sqrt(rgv_norm2(dP)));
    rgs_destroy(s);

    p = mkparams(128, 0.15, 0.9, 0.6, 0.4, 2.385, 53);
    s = make_sim(&p);
    if (!s) {
        free(v);
        free(w);
        return;
    }
    rgs_state(s, NULL, v, w);
    rg_vec3 Q0 = momentum(N, v);
    double qscale = 0.0;
    for (int i = 0; i < N; i++) qscale += sqrt(rgv_norm2(v[i]));
    while (rgs_collisions(s) < 20000)
        if (rgs_step(s, &ev) != RG_OK) break;
    rgs_state(s, NULL, v, w);
    rg_vec3 Q1 = momentum(N, v);
    double qscale1 = 0.0;
    for (int i = 0; i < N; i++) qscale1 += sqrt(rgv_norm2(v[i]));
    qscale = fmax(qscale, qscale1);
    CHECK(fabs(Q1.y - Q0.y) <= 1e-12 * qscale &&
              fabs(Q1.z - Q0.z) <= 1e-12 * qscale,
          "sheared: P_y %.17g -> %.17g, P_z %.17g -> %.17g", Q0.y, Q1.y, Q0.z,
          Q1.z);
    char msg[256] = "";
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "rgs_check: %s", msg);
    free(v);
    free(w);
    rgs_destroy(s);
}

/* The energy balance of uniform shear, exactly: with C = v - shear y x_hat,
 * the peculiar energy E = sum C^2/2 + (kappa/8) sum w^2 changes between
 * events by -shear sum C_x C_y dt (dC_x/dt = -shear C_y, so that sum is
 * linear in time with slope -shear sum C_y^2), and at a collision by
 * dE - shear rij_y J_x (rij from j's image: the same C whichever image).
 * Summed, E(t) - E(0) = -shear V t P_yx - dissipation, P_yx the kinetic
 * plus collisional flux of x momentum across y: the identity behind
 * test_physics' shear_theta energy balance, here to round-off, per
 * collision and over the run, Lees-Edwards crossings and collisions
 * across the boundary included. */
static double pec_sums(int N, const rg_vec3 *r, const rg_vec3 *v,
                       const rg_vec3 *w, double shear, double kappa,
                       double *S, double *Y)
{
    double E = 0.0, sxy = 0.0, syy = 0.0;
    for (int i = 0; i < N; i++) {
        rg_vec3 C = v[i];
        C.x -= shear * r[i].y;
        E += 0.5 * rgv_norm2(C) + 0.125 * kappa * rgv_norm2(w[i]);
        sxy += C.x * C.y;
        syy += C.y * C.y;
    }
    *S = sxy;
    *Y = syy;
    return E;
}

static void t_shear_energy_identity(void)
{
    rg_params p = mkparams(200, 0.1, 0.9, 0.3, 0.4, 1.5, 95);
    rg_sim *s = make_sim(&p);
    if (!s) return;
    const int N = p.N;
    const double g = p.shear;
    size_t bytes = (size_t)N * sizeof(rg_vec3);
    rg_vec3 *r = malloc(bytes), *v = malloc(bytes), *w = malloc(bytes);
    double S, Y;
    rgs_state(s, r, v, w);
    const double E0 = pec_sums(N, r, v, w, g, p.kappa, &S, &Y);
    double E = E0, t = rgs_time(s), flow = 0.0, coll = 0.0, worst = 0.0;
    long ncoll = 0, nacross = 0, nwrap = 0;
    while (ncoll < 20000) {
        rg_event ev;
        if (rgs_step(s, &ev) != RG_OK) {
            CHECK(0, "rgs_step stopped: %s", rgs_error(s));
            break;
        }
        double dt = ev.t - t;
        /* the streaming part over [t, ev.t]: integral of -g S(t') dt' */
        double dflow = -g * (S * dt - 0.5 * g * Y * dt * dt);
        t = ev.t;
        rgs_state(s, r, v, w);
        double S1, Y1;
        double E1 = pec_sums(N, r, v, w, g, p.kappa, &S1, &Y1);
        double dcoll = 0.0;
        if (ev.kind == RG_EV_COLLISION) {
            ncoll++;
            nacross += ev.image != 0;
            dcoll = ev.dE - g * ev.rij.y * ev.impulse.x;
        }
        if (ev.kind == RG_EV_CELL) nwrap++;
        double miss = fabs((E1 - E) - dflow - dcoll) / E0;
        worst = fmax(worst, miss);
        if (miss > 1e-11) {
            CHECK(0, "event %llu (kind %d, image %d): peculiar energy changed "
                  "by %.17g, streaming %.17g + collision %.17g",
                  (unsigned long long)rgs_events(s), (int)ev.kind, ev.image,
                  E1 - E, dflow, dcoll);
            break;
        }
        flow += dflow;
        coll += dcoll;
        E = E1;
        S = S1;
        Y = Y1;
    }
    double total = fabs((E - E0) - flow - coll) / E0;
    fprintf(stderr, "  %ld collisions (%ld across the boundary), %ld cell "
            "events: E %.6g -> %.6g, shear work %.6g, collisions %.6g; worst "
            "event %.2g, over the run %.2g (relative to E0)\n",
            ncoll, nacross, nwrap, E0, E, flow, coll, worst, total);
    CHECK(total <= 1e-9, "over the run: E changed by %.17g, work + "
          "collisions %.17g", E - E0, flow + coll);
    CHECK(nacross > 0, "no collision across the boundary");
    /* the shear heats and the collisions cool: both terms matter */
    CHECK(flow > 0.1 * E0 && coll < -0.1 * E0, "work %g, collisions %g",
          flow, coll);
    free(r);
    free(v);
    free(w);
    rgs_destroy(s);
}

/* The TC model (sim.h, Luding & McNamara 1998): a collision within tc of
 * either partner's previous one is elastic and frictionless. The test tells
 * such collisions from the event times alone (its own record of each
 * particle's last collision) and checks, from the states before and after
 * each event: the pair's energy is unchanged and its spins are untouched,
 * bit for bit; every other collision loses energy, as much as its record
 * says; both kinds happen often, and each is counted as a collision. The
 * velocities are rescaled every 400 collisions, as a cooling run does: the
 * clock then runs f times faster, and a time elapsed before the rescale
 * counts 1/f as much against tc. */
static void t_tc_model(void)
{
    rg_params p = mkparams(300, 0.25, 0.8, 0.5, 0.4, 0.0, 91);
    p.tc = 0.02;
    rg_sim *s = make_sim(&p);
    if (!s) return;
    const int N = p.N;
    size_t bytes = (size_t)N * sizeof(rg_vec3);
    rg_vec3 *v0 = malloc(bytes), *w0 = malloc(bytes), *v1 = malloc(bytes),
            *w1 = malloc(bytes);
    double *last = malloc((size_t)N * sizeof *last);
    for (int i = 0; i < N; i++) last[i] = -HUGE_VAL;
    rgs_state(s, NULL, v0, w0);
    long ntc = 0, nother = 0, ncoll = 0, bad = 0;
    double worst_tc = 0.0, worst_de = 0.0;
    while (ncoll < 3000 && !bad) {
        rg_event ev;
        if (rgs_step(s, &ev) != RG_OK) {
            CHECK(0, "rgs_step stopped: %s", rgs_error(s));
            break;
        }
        if (ev.kind != RG_EV_COLLISION) continue;
        ncoll++;
        rgs_state(s, NULL, v1, w1);
        const int i = ev.i, j = ev.j;
        int tc = ev.t - last[i] < p.tc || ev.t - last[j] < p.tc;
        last[i] = last[j] = ev.t;
        double e0 = 0.5 * (rgv_norm2(v0[i]) + rgv_norm2(v0[j])) +
                    0.125 * p.kappa * (rgv_norm2(w0[i]) + rgv_norm2(w0[j]));
        double e1 = 0.5 * (rgv_norm2(v1[i]) + rgv_norm2(v1[j])) +
                    0.125 * p.kappa * (rgv_norm2(w1[i]) + rgv_norm2(w1[j]));
        if (tc) {
            ntc++;
            worst_tc = fmax(worst_tc, fabs(e1 - e0) / e0);
            if (memcmp(&w0[i], &w1[i], sizeof w0[i]) != 0 ||
                memcmp(&w0[j], &w1[j], sizeof w0[j]) != 0) {
                CHECK(0, "collision %ld of %d and %d at %.17g (inside tc): "
                      "spins changed", ncoll, i, j, ev.t);
                bad = 1;
            }
            if (fabs(e1 - e0) > 1e-12 * e0) {
                CHECK(0, "collision %ld inside tc: pair energy %.17g -> %.17g",
                      ncoll, e0, e1);
                bad = 1;
            }
        } else {
            nother++;
            worst_de = fmax(worst_de, fabs((e1 - e0) - ev.dE) / e0);
            if (!(e1 < e0) || fabs((e1 - e0) - ev.dE) > 1e-10 * e0) {
                CHECK(0, "collision %ld outside tc: pair energy %.17g -> "
                      "%.17g, record dE %.17g", ncoll, e0, e1, ev.dE);
                bad = 1;
            }
        }
        memcpy(v0, v1, bytes);
        memcpy(w0, w1, bytes);
        /* a cooling run's rescale: the clock runs f times faster, so a time
         * elapsed before it counts 1/f as much against tc after it */
        if (ncoll % 400 == 0) {
            double f = ncoll % 800 == 0 ? 0.5 : 4.0, t = rgs_time(s);
            if (rgs_rescale(s, f) != RG_OK) {
                CHECK(0, "collision %ld: rgs_rescale(%g) refused", ncoll, f);
                break;
            }
            for (int k = 0; k < N; k++) last[k] = t - (t - last[k]) / f;
            rgs_state(s, NULL, v0, w0);
        }
    }
    fprintf(stderr, "  tc %g: %ld collisions inside tc (worst |dE|/E %.2g), "
            "%ld outside (worst |dE - record| / E %.2g)\n",
            p.tc, ntc, worst_tc, nother, worst_de);
    CHECK(ntc >= ncoll / 20 && nother >= ncoll / 20,
          "%ld of %ld collisions inside tc: the test wants both kinds", ntc,
          ncoll);
    CHECK(rgs_collisions(s) == (uint64_t)ncoll,
          "rgs_collisions %llu, collision events %ld",
          (unsigned long long)rgs_collisions(s), ncoll);
    char msg[256] = "";
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "rgs_check: %s", msg);
    free(v0);
    free(w0);
    free(v1);
    free(w1);
    free(last);
    rgs_destroy(s);
}

/* rgs_check every few hundred events, monotone time, offset in [0, L). */
static void checked_run(const rg_params *p, long nev, long every)
{
    rg_sim *s = make_sim(p);
    if (!s) return;
    char msg[256] = "";
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "initial rgs_check: %s", msg);
    rg_event ev;
    double last = rgs_time(s);
    const double L = rgs_L(s);
    for (long k = 1; k <= nev; k++) {
        rg_status st = rgs_step(s, &ev);
        if (st != RG_OK) {
            CHECK(0, "N %d phi %g: rgs_step status %d at event %ld", p->N,
                  p->phi, (int)st, k);
            break;
        }
        if (ev.t < last) {
            CHECK(0, "event %ld: time %.17g < %.17g", k, ev.t, last);
            break;
        }
        last = ev.t;
        double off = rgs_shear_offset(s);
        if (!(off >= 0.0 && off < L)) {
            CHECK(0, "event %ld: offset %.17g outside [0, %g)", k, off, L);
            break;
        }
        if (k % every == 0) {
            msg[0] = '\0';
            if (rgs_check(s, msg, sizeof msg) != 0) {
                CHECK(0, "N %d phi %g shear %g seed %llu: rgs_check at event "
                      "%ld: %s",
                      p->N, p->phi, p->shear, (unsigned long long)p->seed, k,
                      msg);
                break;
            }
        }
    }
    CHECK(rgs_collisions(s) > 0, "no collisions");
    msg[0] = '\0';
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "final rgs_check: %s", msg);
    rgs_destroy(s);
}

static void t_check_dense(void)
{
    rg_params p = mkparams(108, 0.4, 0.9, 0.0, 0.4, 2.385, 61);
    checked_run(&p, 60000, 300);
    p = mkparams(108, 0.4, 1.0, -1.0, 0.4, 0.0, 62);
    checked_run(&p, 60000, 300);
}

static void t_check_dilute(void)
{
    rg_params p = mkparams(500, 0.01, 0.9, 0.6, 0.4, 1.0, 63);
    checked_run(&p, 60000, 300);
    p = mkparams(500, 0.01, 0.9, 0.0, 0.4, 2.385, 64);
    checked_run(&p, 60000, 300);
}

/* ------------------------------------------------------------------ */
/* Robustness                                                          */

static rg_sim *make_state(const rg_params *p, const rg_vec3 *r,
                          const rg_vec3 *v, const rg_vec3 *w)
{
    rg_sim *s = NULL;
    char err[256] = "";
    rg_status st = rgs_create_state(p, r, v, w, &s, err, sizeof err);
    CHECK(st == RG_OK && s, "rgs_create_state: status %d: %s", (int)st, err);
    return st == RG_OK ? s : NULL;
}

/* Touching (|rij| = 1 exactly) and approaching: collides at once. */
static void t_touching(void)
{
    rg_params p = mkparams(2, 0.001, 1.0, -1.0, 0.4, 0.0, 1);
    p.cell = 1.0; /* explicit: the automatic width needs N >= 20 */
    rg_vec3 r[2] = {{-0.5, 0.0, 0.0}, {0.5, 0.0, 0.0}};
    rg_vec3 v[2] = {{1.0, 0.0, 0.3}, {-1.0, 0.0, 0.3}};
    rg_vec3 w[2] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    rg_sim *s = make_state(&p, r, v, w);
    if (!s) return;
    const double L = rgs_L(s);
    rg_event ev;
    rg_status st;
    int got = step_to_collision(s, &ev, 1000, &st);
    CHECK(got && ev.t <= 1e-12 && same_pair(ev.i, ev.j, 0, 1),
          "touching pair: got %d at t %.17g pair {%d,%d}", got, ev.t, ev.i,
          ev.j);
    rg_vec3 vv[2];
    rgs_state(s, NULL, vv, NULL);
    CHECK(fabs(vv[0].x + 1.0) <= 1e-12 && fabs(vv[1].x - 1.0) <= 1e-12 &&
              fabs(vv[0].z - 0.3) <= 1e-12 && fabs(vv[0].y) <= 1e-12,
          "after: v0 (%g %g %g) v1 (%g %g %g)", vv[0].x, vv[0].y, vv[0].z,
          vv[1].x, vv[1].y, vv[1].z);
    /* next they meet across the periodic x boundary: gap L - 2, speed 2 */
    got = step_to_collision(s, &ev, 1000, &st);
    CHECK(got && tclose(ev.t, 0.5 * (L - 2.0), 1e-12) &&
              same_pair(ev.i, ev.j, 0, 1),
          "second collision at %.17g, expected %.17g", ev.t, 0.5 * (L - 2.0));
    char msg[256] = "";
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "rgs_check: %s", msg);
    rgs_destroy(s);
}

/* Touching across the Lees-Edwards boundary: j's image above, rough and
 * inelastic; the velocities after the collision follow rgc_collide with the
 * image velocity. */
static void t_touching_le(void)
{
    rg_params p = mkparams(2, 0.001, 0.9, 0.6, 0.4, 2.385, 1);
    p.cell = 1.0;
    const double L = rgs_box_side(2, 0.001);
    rg_vec3 r[2] = {{0.3, 0.5 * L - 0.4, 0.1}, {-0.3, -0.5 * L + 0.4, 0.1}};
    rg_vec3 v[2] = {{0.0, 1.0, 0.0}, {0.0, -1.0, 0.0}};
    rg_vec3 w[2] = {{0.5, -0.25, 1.0}, {-0.75, 0.125, 0.5}};
    rg_sim *s = make_state(&p, r, v, w);
    if (!s) return;
    CHECK(rgs_shear_offset(s) == 0.0, "initial offset %g",
          rgs_shear_offset(s));
    rg_event ev;
    rg_status st;
    int got = step_to_collision(s, &ev, 1000, &st);
    CHECK(got && ev.t <= 1e-12 && same_pair(ev.i, ev.j, 0, 1),
          "LE touching pair: got %d at t %.17g pair {%d,%d}", got, ev.t, ev.i,
          ev.j);
    if (got) {
        int i0 = (ev.i == 0);
        CHECK(ev.image == (i0 ? 1 : -1), "image %d for pair (%d,%d)",
              ev.image, ev.i, ev.j);
        /* expected: rij = r_0 - (r_1 + (0, L, 0)), collide with v_1 + shear L */
        rg_vec3 rij = rgv_sub(r[0], rgv_make(r[1].x, r[1].y + L, r[1].z));
        rg_vec3 n = rgv_scale(rij, 1.0 / sqrt(rgv_norm2(rij)));
        rg_vec3 v0 = v[0], v1 = v[1], w0 = w[0], w1 = w[1];
        v1.x += p.shear * L;
        rg_material mat = mkmaterial(&p);
        rgc_collide(&mat, n, &v0, &v1, &w0, &w1, NULL);
        v1.x -= p.shear * L;
        rg_vec3 vv[2], ww[2];
        rgs_state(s, NULL, vv, ww);
        double dv = fmax(sqrt(rgv_norm2(rgv_sub(vv[0], v0))),
                         sqrt(rgv_norm2(rgv_sub(vv[1], v1))));
        double dw = fmax(sqrt(rgv_norm2(rgv_sub(ww[0], w0))),
                         sqrt(rgv_norm2(rgv_sub(ww[1], w1))));
        CHECK(dv <= 1e-9 * p.shear * L && dw <= 1e-9 * p.shear * L,
              "post-collision |dv| %.3g |dw| %.3g: v0 (%.17g %.17g %.17g) "
              "expected (%.17g %.17g %.17g)",
              dv, dw, vv[0].x, vv[0].y, vv[0].z, v0.x, v0.y, v0.z);
        rg_vec3 dn = rgv_sub(ev.rij, rgv_scale(rij, i0 ? 1.0 : -1.0));
        CHECK(sqrt(rgv_norm2(dn)) <= 1e-9, "rij (%g %g %g)", ev.rij.x,
              ev.rij.y, ev.rij.z);
    }
    run_events(s, 500);
    char msg[256] = "";
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "rgs_check: %s", msg);
    rgs_destroy(s);
}

/* Two spheres at distance dist < 1 on the x axis, receding (sign = -1) or
 * approaching (sign = +1). Receding: ignored; the run proceeds and the pair
 * meets next across the periodic boundary. Approaching: collides at once.
 * must_accept = 0: the state may instead be refused as an overlap beyond
 * round-off (RG_ERR_STATE with a message). */
static void overlap_run(double dist, double sign, int must_accept)
{
    rg_params p = mkparams(2, 0.001, 1.0, -1.0, 0.4, 0.0, 1);
    p.cell = 1.0; /* explicit: the automatic width needs N >= 20 */
    rg_vec3 r[2] = {{-0.5 * dist, 0.0, 0.0}, {0.5 * dist, 0.0, 0.0}};
    rg_vec3 v[2] = {{sign, 0.0, 0.0}, {-sign, 0.0, 0.0}};
    rg_vec3 w[2] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    rg_sim *s = NULL;
    char err[256] = "";
    rg_status st = rgs_create_state(&p, r, v, w, &s, err, sizeof err);
    if (st != RG_OK) {
        CHECK(!must_accept, "distance %.12g: refused: status %d: %s", dist,
              (int)st, err);
        CHECK(st == RG_ERR_STATE && err[0] != '\0',
              "distance %.12g: status %d \"%s\"", dist, (int)st, err);
        fprintf(stderr, "  note: distance %.12g refused as an overlap: \"%s\"\n",
                dist, err);
        return;
    }
    const double L = rgs_L(s);
    const double d0 = r[1].x - r[0].x;
    rg_event ev;
    int got = step_to_collision(s, &ev, 10000, &st);
    if (sign < 0.0) {
        double texp = 0.5 * (L - d0 - 1.0);
        CHECK(got && tclose(ev.t, texp, 1e-12) && same_pair(ev.i, ev.j, 0, 1),
              "receding overlap %.12g: first collision %d at %.17g, expected "
              "%.17g (status %d)",
              dist, got, got ? ev.t : -1.0, texp, (int)st);
    } else {
        CHECK(got && ev.t == 0.0 && same_pair(ev.i, ev.j, 0, 1),
              "approaching overlap %.12g: first collision %d at %.17g", dist,
              got, got ? ev.t : -1.0);
        rg_vec3 vv[2];
        rgs_state(s, NULL, vv, NULL);
        CHECK(vv[0].x < 0.0 && vv[1].x > 0.0, "not reflected: %g %g", vv[0].x,
              vv[1].x);
    }
    double t1 = rgs_time(s);
    run_events(s, 200);
    CHECK(rgs_time(s) > t1, "the run did not proceed: t = %g", rgs_time(s));
    char msg[256] = "";
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "rgs_check: %s", msg);
    rgs_destroy(s);
}

static void t_overlap_roundoff(void)
{
    overlap_run(1.0 - 1e-9, -1.0, 1); /* round-off: receding, ignored */
    overlap_run(1.0 - 1e-9, +1.0, 1); /* round-off: approaching, at once */
    overlap_run(0.999999, -1.0, 0);   /* 1e-6: ignored, or refused */
}

/* Nothing moves: no event will ever happen, and that is a result. */
static void t_at_rest(void)
{
    rg_params p = mkparams(2, 0.001, 0.9, 0.0, 0.4, 0.0, 1);
    p.cell = 1.0;
    rg_vec3 r[2] = {{-1.0, 0.0, 0.0}, {1.0, 0.0, 0.0}};
    rg_vec3 z[2] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    rg_sim *s = make_state(&p, r, z, z);
    if (!s) return;
    rg_event ev;
    CHECK(rgs_step(s, &ev) == RG_END, "a state at rest has an event");
    CHECK(rgs_step(s, NULL) == RG_END, "a state at rest has an event (2)");
    CHECK(rgs_collisions(s) == 0 && rgs_time(s) == 0.0, "%llu collisions, "
          "t %g", (unsigned long long)rgs_collisions(s), rgs_time(s));
    char msg[256] = "";
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "rgs_check: %s", msg);
    rgs_destroy(s);
    rgs_destroy(NULL);
}

static void refuse(const char *what, const rg_params *p, const rg_vec3 *r,
                   const rg_vec3 *v, const rg_vec3 *w)
{
    rg_sim *s = NULL;
    char err[256] = "";
    rg_status st = rgs_create_state(p, r, v, w, &s, err, sizeof err);
    CHECK(st != RG_OK, "%s accepted", what);
    CHECK(st == RG_OK || st == RG_ERR_STATE, "%s: status %d, not RG_ERR_STATE",
          what, (int)st);
    CHECK(st == RG_OK || err[0] != '\0', "%s: empty message", what);
    if (st != RG_OK) fprintf(stderr, "  %s -> \"%s\"\n", what, err);
    rgs_destroy(s);
}

static void t_refused_states(void)
{
    rg_params p = mkparams(2, 0.001, 0.9, 0.0, 0.4, 1.0, 1);
    p.cell = 1.0;
    const double L = rgs_box_side(2, 0.001);
    rg_vec3 r[2] = {{-1.0, 0.0, 0.0}, {1.0, 0.0, 0.0}};
    rg_vec3 v[2] = {{0.1, 0.2, 0.3}, {-0.3, 0.1, 0.2}};
    rg_vec3 w[2] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    rg_vec3 r2[2], v2[2], w2[2];

    memcpy(r2, r, sizeof r);
    r2[0].y = NAN;
    refuse("NaN position", &p, r2, v, w);
    memcpy(v2, v, sizeof v);
    v2[1].x = NAN;
    refuse("NaN velocity", &p, r, v2, w);
    memcpy(w2, w, sizeof w);
    w2[0].z = NAN;
    refuse("NaN spin", &p, r, v, w2);
    memcpy(r2, r, sizeof r);
    r2[1].x = 0.75 * L;
    refuse("particle outside the box", &p, r2, v, w);
    memcpy(r2, r, sizeof r);
    r2[0].x = -0.45;
    r2[1].x = 0.45;
    refuse("overlap 0.9", &p, r2, v, w);
    memcpy(r2, r, sizeof r);
    r2[0] = rgv_make(0.0, 0.5 * L - 0.2, 0.0);
    r2[1] = rgv_make(0.0, -0.5 * L + 0.2, 0.0);
    refuse("overlap 0.4 across the y boundary", &p, r2, v, w);

    /* and the good state is accepted */
    rg_sim *s = make_state(&p, r, v, w);
    rgs_destroy(s);
}

/* ------------------------------------------------------------------ */
/* Parameters                                                          */

/* name occurs in msg as a word (not inside a longer identifier) */
static int names_field(const char *msg, const char *name)
{
    size_t n = strlen(name);
    for (const char *q = strstr(msg, name); q; q = strstr(q + 1, name)) {
        int before = (q == msg) ||
                     !(q[-1] == '_' || (q[-1] >= 'a' && q[-1] <= 'z') ||
                       (q[-1] >= 'A' && q[-1] <= 'Z') ||
                       (q[-1] >= '0' && q[-1] <= '9'));
        char a = q[n];
        int after = !(a == '_' || (a >= 'a' && a <= 'z') ||
                      (a >= 'A' && a <= 'Z') || (a >= '0' && a <= '9'));
        if (before && after) return 1;
    }
    return 0;
}

static void bad_param(const char *field, const rg_params *p)
{
    char err[256] = "";
    rg_status st = rgs_params_check(p, err, sizeof err);
    CHECK(st == RG_ERR_PARAM, "%s: status %d", field, (int)st);
    CHECK(names_field(err, field), "%s: message \"%s\" does not name it",
          field, err);
    fprintf(stderr, "  %s -> \"%s\"\n", field, err);
    rg_sim *s = NULL;
    err[0] = '\0';
    st = rgs_create(p, &s, err, sizeof err);
    CHECK(st == RG_ERR_PARAM && err[0] != '\0',
          "%s: rgs_create status %d \"%s\"", field, (int)st, err);
    if (st != RG_OK) CHECK(s == NULL, "%s: *out set on failure", field);
    if (st == RG_OK) rgs_destroy(s);
}

static void t_params(void)
{
    rg_params d;
    rgs_params_default(&d);
    char err[256] = "";
    CHECK(rgs_params_check(&d, err, sizeof err) == RG_OK, "defaults: %s",
          err);
    CHECK(d.N == 8000 && d.phi == 0.01 && d.e == 0.9 && d.beta == 0.0 &&
              d.kappa == 0.4 && d.shear == 1.0 && d.T0 == 1.0 &&
              d.seed == 1 && d.cell == 0.0,
          "defaults differ from sim.h");
    rg_params p;
    p = d, p.e = 1.1;
    bad_param("e", &p);
    p = d, p.beta = -1.5;
    bad_param("beta", &p);
    p = d, p.kappa = 0.7;
    bad_param("kappa", &p);
    p = d, p.phi = 0.8;
    bad_param("phi", &p);
    p = d, p.N = 1;
    bad_param("N", &p);
    p = d, p.shear = -1.0;
    bad_param("shear", &p);

    /* edges that are allowed */
    p = d, p.e = 1.0, p.beta = 1.0, p.kappa = 2.0 / 3.0, p.shear = 0.0;
    err[0] = '\0';
    CHECK(rgs_params_check(&p, err, sizeof err) == RG_OK, "edges: %s", err);

    double L = rgs_box_side(64, 0.15);
    CHECK_NEAR(L, cbrt(64.0 * 3.14159265358979323846 / 6.0 / 0.15), 1e-12, "rgs_box_side");
}

/* Large N (from 65536 on, the engine sorts the particles at the start and
 * re-sorts them along a Morton curve, with and without neighbour lists):
 * a state made elsewhere comes back as given, by public id, after the
 * sort at the start; the checker holds after the sort and the re-sorts
 * (every 32768 collisions here); energy and momentum of the elastic gas
 * are conserved across them. */
static void large_n_run(rg_params *p, long ncoll)
{
#ifdef RG_CHECK_EVERY
    /* the sanitizer build: the sort at the start alone (its rgs_check
     * every 997 events is O(N) each; the optimised build re-sorts) */
    ncoll = 2000;
#endif
    rg_sim *s0 = make_sim(p);
    if (!s0) return;
    const int N = p->N;
    rg_vec3 *r = calloc((size_t)N, sizeof *r), *v = calloc((size_t)N, sizeof *v),
            *w = calloc((size_t)N, sizeof *w), *r1 = calloc((size_t)N, sizeof *r1),
            *v1 = calloc((size_t)N, sizeof *v1), *w1 = calloc((size_t)N, sizeof *w1);
    CHECK(r && v && w && r1 && v1 && w1, "out of memory");
    rgs_state(s0, r, v, w);
    rgs_destroy(s0);
    /* the same state given again in reverse order: a creation order the
     * sort must undo */
    for (int i = 0; i < N / 2; i++) {
        rg_vec3 t = r[i]; r[i] = r[N - 1 - i]; r[N - 1 - i] = t;
        t = v[i]; v[i] = v[N - 1 - i]; v[N - 1 - i] = t;
        t = w[i]; w[i] = w[N - 1 - i]; w[N - 1 - i] = t;
    }
    rg_sim *s = make_state(p, r, v, w);
    if (!s) goto out;
    rgs_state(s, r1, v1, w1);
    int moved = 0;
    for (int i = 0; i < N; i++)
        moved += memcmp(&r[i], &r1[i], sizeof r[i]) != 0 ||
                 memcmp(&v[i], &v1[i], sizeof v[i]) != 0 ||
                 memcmp(&w[i], &w1[i], sizeof w[i]) != 0;
    CHECK(moved == 0, "N %d: %d particles not as given after the first sort",
          N, moved);
    char msg[256] = "";
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "N %d: rgs_check after the "
          "first sort: %s", N, msg);
    const double E0 = kinetic_energy(N, v, w, p->kappa);
    const rg_vec3 P0 = momentum(N, v);
    double pscale = 0.0;
    for (int i = 0; i < N; i++) pscale += sqrt(rgv_norm2(v[i]));
    long next_check = 32768 + 1000;
    while ((long)rgs_collisions(s) < ncoll) {
        rg_status st = rgs_step(s, NULL);
        if (st != RG_OK) {
            CHECK(0, "N %d: rgs_step status %d after %llu collisions", N,
                  (int)st, (unsigned long long)rgs_collisions(s));
            break;
        }
        if ((long)rgs_collisions(s) == next_check) { /* past a re-sort */
            msg[0] = '\0';
            CHECK(rgs_check(s, msg, sizeof msg) == 0,
                  "N %d: rgs_check at %ld collisions: %s", N, next_check, msg);
            next_check += 32768;
        }
    }
    rgs_state(s, NULL, v1, w1);
    const double E1 = kinetic_energy(N, v1, w1, p->kappa);
    rg_vec3 dP = rgv_sub(momentum(N, v1), P0);
    CHECK(fabs(E1 - E0) <= 1e-11 * E0, "N %d: energy %.17g -> %.17g", N, E0,
          E1);
    CHECK(sqrt(rgv_norm2(dP)) <= 1e-12 * pscale,
          "N %d: momentum drift (%.3g %.3g %.3g)", N, dP.x, dP.y, dP.z);
    msg[0] = '\0';
    CHECK(rgs_check(s, msg, sizeof msg) == 0, "N %d: final rgs_check: %s", N,
          msg);
    rgs_destroy(s);
out:
    free(r), free(v), free(w), free(r1), free(v1), free(w1);
}

static void t_large_n_sorted(void)
{
    /* cells: dilute, re-sorted every collision per particle */
    rg_params p = mkparams(65536, 0.01, 1.0, -1.0, 0.4, 0.0, 71);
    large_n_run(&p, 3 * 32768 + 2000);
    /* neighbour lists (on without shear), re-sorted as often */
    p = mkparams(65536, 0.05, 1.0, -1.0, 0.4, 0.0, 72);
    p.nlist = 1;
    large_n_run(&p, 3 * 32768 + 2000);
}

/* The first k collisions of a and b: the same pairs, by public ids, at the
 * same times and with the same impulses to tol (relative); returns 0 when
 * they agree. shifts counts a's window advances. */
static int same_collisions(rg_sim *a, rg_sim *b, int k, double tol,
                           int *shifts)
{
    for (int c = 0; c < k; c++) {
        rg_event ea, eb;
        do {
            if (rgs_step(a, &ea) != RG_OK) return -1;
            *shifts += ea.kind == RG_EV_SHIFT;
        } while (ea.kind != RG_EV_COLLISION);
        do {
            if (rgs_step(b, &eb) != RG_OK) return -1;
        } while (eb.kind != RG_EV_COLLISION);
        int same = (ea.i == eb.i && ea.j == eb.j) ||
                   (ea.i == eb.j && ea.j == eb.i);
        rg_vec3 dJ = rgv_sub(ea.impulse,
                             rgv_scale(eb.impulse, ea.i == eb.i ? 1.0 : -1.0));
        if (!same || fabs(ea.t - eb.t) > tol * (1.0 + ea.t) ||
            sqrt(rgv_norm2(dJ)) > tol * (1.0 + sqrt(rgv_norm2(ea.impulse)))) {
            CHECK(0, "collision %d: %d-%d at %.17g against %d-%d at %.17g", c,
                  ea.i, ea.j, ea.t, eb.i, eb.j, eb.t);
            return -1;
        }
    }
    return 0;
}

/* From N 262144 on, a dilute gas's automatic cells are half as wide again
 * (3.4 d at phi 0.01 instead of 2.2 d; sim.c, RG_WIDE_N); dense gases keep
 * 1 d. The cells decide only which pairs are tested, never the dynamics:
 * the paper's sheared rough gas (at shear 10, where the Lees-Edwards
 * windows advance every 4,000 collisions or so) gives the same collisions,
 * by public ids, at the same times and with the same impulses, in cells of
 * 3.4 d as in cells of 2.2 d: at N 262144 (automatic against 2.2 asked)
 * for its first 10,000 collisions, and at N 8000 (both asked, shear 1) for
 * 2 collisions per particle, long enough that each particle has been
 * predicted again from its own scans, not only its partners' (dropping
 * the cells a y crossing adds, or the last candidate of a batch, fails
 * there; at N 262144, 10,000 collisions are too few to tell). Round-off
 * differs (crossings bring particles up to date at other times), so the
 * times agree to a tolerance (1e-9; 1e-6 at N 8000, where the runs part
 * after about 2.5 collisions per particle), not in every bit. */
static void t_wide_cells(void)
{
#ifdef RG_CHECK_EVERY
    /* the sanitizer build checks the whole state every few hundred events:
     * at N 262144 the widths and a few collisions alone */
    const int kbig = 300;
#else
    const int kbig = 10000;
#endif
    rg_params p = mkparams(262144, 0.01, 0.9, 0.0, 0.4, 10.0, 73);
    rg_params q = p;
    q.cell = 2.2;
    rg_sim *a = make_sim(&p), *b = make_sim(&q);
    if (a && b) {
        double wa = rgs_L(a) / rgs_cells_per_side(a);
        double wb = rgs_L(b) / rgs_cells_per_side(b);
        CHECK(wa > 3.3 && wa < 3.5 && wb > 2.2 && wb < 2.3,
              "cell widths %.4g (automatic) and %.4g (2.2 asked)", wa, wb);
        int shifts = 0;
        CHECK(same_collisions(a, b, kbig, 1e-9, &shifts) == 0,
              "N 262144: wide cells change the collisions");
        CHECK(shifts >= 2 || kbig < 10000, "%d window advances (t %g)",
              shifts, rgs_time(a));
        char msg[256] = "";
        CHECK(rgs_check(a, msg, sizeof msg) == 0, "rgs_check: %s", msg);
    }
    rgs_destroy(a);
    rgs_destroy(b);
    /* a dense gas keeps cells of 1 d at large N */
    rg_params d = mkparams(262144, 0.3, 0.9, 0.0, 0.4, 1.0, 74);
    rg_sim *sd = make_sim(&d);
    if (sd)
        CHECK(rgs_L(sd) / rgs_cells_per_side(sd) < 1.01,
              "phi 0.3: cells %.4g wide", rgs_L(sd) / rgs_cells_per_side(sd));
    rgs_destroy(sd);
    p.N = q.N = 8000;
    p.shear = q.shear = 1.0;
    p.cell = 3.4;
    a = make_sim(&p), b = make_sim(&q);
    if (a && b) {
        int shifts = 0;
        CHECK(same_collisions(a, b, 2 * 4000, 1e-6, &shifts) == 0,
              "N 8000: cells of 3.4 d change the collisions");
    }
    rgs_destroy(a);
    rgs_destroy(b);
}

/* Parameters that rgs_params_check accepts must not make rgs_create fail
 * when the box holds three unit cells: with cell = 0 (automatic) a small N
 * at any phi, e.g. N = 8 at phi = 0.01 (L = 7.49), must still work. */
static void t_small_N_auto_cell(void)
{
    int Ns[3] = {2, 8, 16};
    for (int k = 0; k < 3; k++) {
        rg_params p = mkparams(Ns[k], 0.01, 0.9, 0.0, 0.4, 1.0, 3);
        char err[256] = "";
        CHECK(rgs_params_check(&p, err, sizeof err) == RG_OK, "check: %s",
              err);
        rg_sim *s = NULL;
        err[0] = '\0';
        rg_status st = rgs_create(&p, &s, err, sizeof err);
        CHECK(st == RG_OK, "N %d phi 0.01 cell 0 (L = %.4g): status %d: %s",
              p.N, rgs_box_side(p.N, p.phi), (int)st, err);
        if (s) {
            run_events(s, 1000);
            err[0] = '\0';
            CHECK(rgs_check(s, err, sizeof err) == 0, "rgs_check: %s", err);
        }
        rgs_destroy(s);
    }
}

/* ------------------------------------------------------------------ */

static const rgt_case cases[] = {
    {"params", t_params},
    {"refused_states", t_refused_states},
    {"touching", t_touching},
    {"touching_le", t_touching_le},
    {"overlap_roundoff", t_overlap_roundoff},
    {"at_rest", t_at_rest},
    {"stepwise_noshear", t_stepwise_noshear},
    {"stepwise_shear1", t_stepwise_shear1},
    {"stepwise_shear2385", t_stepwise_shear2385},
    {"stepwise_dense", t_stepwise_dense},
    {"stepwise_dilute", t_stepwise_dilute},
    {"stepwise_rebase_rescale", t_stepwise_rebase_rescale},
    {"independent", t_independent},
    {"determinism", t_determinism},
    {"simd_same_bits", t_simd_same_bits},
    {"create_at_offset", t_create_at_offset},
    {"conservation_elastic", t_conservation_elastic},
    {"energy_balance", t_energy_balance},
    {"tc_model", t_tc_model},
    {"shear_energy_identity", t_shear_energy_identity},
    {"check_dense", t_check_dense},
    {"check_dilute", t_check_dilute},
    {"small_N_auto_cell", t_small_N_auto_cell},
    {"large_n_sorted", t_large_n_sorted},
    {"wide_cells", t_wide_cells},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
