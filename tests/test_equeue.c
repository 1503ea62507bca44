/*
 * test_equeue.c - unit tests of the event queue (rgq_).
 *
 * The queue is driven by long random sequences of rgq_set (INFINITY, equal
 * times, decreasing and increasing keys, no-op updates) and compared after
 * every update with a brute-force linear scan: the minimum is the least
 * time, ties going to the smaller id. rgq_check must report a sound heap
 * throughout. rgq_affine is checked for order and for the transformed times;
 * draining the queue must give the (time, id) order; rgq_peek (id and time
 * in one call) must agree with the scan when it is the only call between
 * updates; rgq_permute must move the times with the ids; the ids
 * rgq_ahead names must come up within a few pops; rgq_destroy(NULL) is a
 * no-op.
 */
#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>

#include "equeue.h"
#include "harness.h"
#include "rng.h"

#define EPS 2.220446049250313e-16
/* INFINITY is a float; cast once so -Wdouble-promotion stays quiet */
#define INF ((double)INFINITY)

/* The reference: least time, ties to the smaller id (all INFINITY -> 0). */
static int brute_min(const double *t, int n)
{
    int best = 0;
    for (int id = 1; id < n; id++)
        if (t[id] < t[best]) best = id;
    return best;
}

static int rand_int(rg_rng *g, int n)
{
    return (int)(rgrng_uniform(g) * n);
}

/* A new time for id drawn from a mix that produces many ties, INFINITY,
 * and both decreasing and increasing keys. */
static double rand_time(rg_rng *g, const double *t, int n, int id)
{
    double u = rgrng_uniform(g);
    double old = t[id];
    if (u < 0.10) return INF;
    if (u < 0.25) return t[rand_int(g, n)];             /* tie with another */
    if (u < 0.30) return t[brute_min(t, n)];            /* tie with the min */
    if (u < 0.35) return old;                           /* no change */
    if (u < 0.50) return floor(8.0 * rgrng_uniform(g)) * 0.375; /* coarse */
    if (u < 0.65 && isfinite(old))
        return old - 2.385 * rgrng_uniform(g);          /* decrease key */
    if (u < 0.80 && isfinite(old))
        return old + 2.385 * rgrng_uniform(g);          /* increase key */
    if (u < 0.83) return -7.31 * rgrng_uniform(g);      /* negative times */
    return 100.0 * rgrng_uniform(g);
}

static int check_queue(const rg_equeue *q, const char *what, int step)
{
    char msg[128] = "";
    int r = rgq_check(q, msg, sizeof msg);
    CHECK(r == 0, "%s, step %d: rgq_check: %s", what, step, msg);
    return r == 0;
}

/* Random updates against the linear scan, for several sizes. */
static void run_random(int n, int nstep, uint64_t seed)
{
    rg_rng g;
    rgrng_seed(&g, seed);
    rg_equeue *q = rgq_create(n);
    CHECK(q != NULL, "rgq_create(%d) failed", n);
    if (!q) return;
    double *t = malloc((size_t)n * sizeof *t);
    for (int id = 0; id < n; id++) t[id] = INF;
    CHECK(rgq_min(q) == 0 && isinf(rgq_min_time(q)), "fresh queue, n=%d", n);
    int bad = 0;
    for (int s = 0; s < nstep && bad < 5; s++) {
        int id = rand_int(&g, n);
        double tn = rand_time(&g, t, n, id);
        t[id] = tn;
        rgq_set(q, id, tn);
        int m = brute_min(t, n);
        if (rgq_min(q) != m || rgq_min_time(q) != t[m] ||
            rgq_time(q, id) != tn) {
            fprintf(stderr,
                    "  n=%d step %d: set(%d, %g): min %d (t %g), want %d (t %g)"
                    "\n",
                    n, s, id, tn, rgq_min(q), rgq_min_time(q), m, t[m]);
            bad++;
        }
        if (!check_queue(q, "random", s)) bad++;
    }
    for (int id = 0; id < n; id++)
        if (rgq_time(q, id) != t[id]) bad++;
    CHECK(bad == 0, "n=%d: %d mismatches", n, bad);
    free(t);
    rgq_destroy(q);
}

static void t_random_small(void)
{
    run_random(1, 200, 0xe0e0001u);
    run_random(2, 2000, 0xe0e0002u);
    run_random(3, 2000, 0xe0e0003u);
    run_random(7, 5000, 0xe0e0004u);
}

static void t_random_large(void)
{
    run_random(257, 20000, 0xe0e0005u);
    run_random(1000, 10000, 0xe0e0006u);
}

/* Draining: take the minimum and push it to +INFINITY until only INFINITY
 * is left. The ids must come out in (time, id) order, each once. */
static void t_drain_order(void)
{
    rg_rng g;
    rgrng_seed(&g, 0xe0e0007u);
    const int n = 613;
    rg_equeue *q = rgq_create(n);
    CHECK(q != NULL, "create");
    if (!q) return;
    int nfinite = 0;
    for (int id = 0; id < n; id++) {
        /* many exact ties: 40 distinct values */
        double tv = floor(40.0 * rgrng_uniform(&g)) * 0.1375;
        if (id % 17 == 0) tv = INF;
        else nfinite++;
        rgq_set(q, id, tv);
    }
    double prev_t = -INF;
    int prev_id = -1, bad = 0, seen = 0;
    char *out = calloc((size_t)n, 1);
    while (isfinite(rgq_min_time(q))) {
        int id = rgq_min(q);
        double tv = rgq_min_time(q);
        if (id < 0 || id >= n || out[id]) {
            bad++;
            break;
        }
        out[id] = 1;
        seen++;
        if (tv < prev_t || (tv == prev_t && id < prev_id)) bad++;
        prev_t = tv;
        prev_id = id;
        rgq_set(q, id, INF);
    }
    CHECK(bad == 0 && seen == nfinite, "drain order broken (%d bad, %d of %d)",
          bad, seen, nfinite);
    CHECK(rgq_min(q) == 0, "all infinite again: min %d", rgq_min(q));
    check_queue(q, "after drain", 0);
    free(out);
    rgq_destroy(q);
}

/* The engine's use: pop the earliest event, reschedule that id later (and
 * some random other id anywhere). Popped times never decrease. */
static void t_event_loop(void)
{
    rg_rng g;
    rgrng_seed(&g, 0xe0e0008u);
    const int n = 500;
    rg_equeue *q = rgq_create(n);
    double *t = malloc((size_t)n * sizeof *t);
    CHECK(q != NULL && t != NULL, "alloc");
    if (!q || !t) {
        free(t);
        rgq_destroy(q);
        return;
    }
    for (int id = 0; id < n; id++) {
        t[id] = 3.7 * rgrng_uniform(&g);
        rgq_set(q, id, t[id]);
    }
    double now = -INF;
    int bad = 0;
    for (int s = 0; s < 20000; s++) {
        int id = rgq_min(q);
        if (id != brute_min(t, n) || rgq_min_time(q) < now) bad++;
        now = rgq_min_time(q);
        /* next event of id: later, sometimes at exactly now (a tie) */
        t[id] = now + (s % 11 == 0 ? 0.0 : 0.731 * rgrng_uniform(&g));
        rgq_set(q, id, t[id]);
        int other = rand_int(&g, n);
        t[other] = now + 2.385 * rgrng_uniform(&g);
        rgq_set(q, other, t[other]);
        if (s % 97 == 0 && !check_queue(q, "event loop", s)) bad++;
    }
    CHECK(bad == 0, "%d event-loop mismatches", bad);
    check_queue(q, "event loop end", 0);
    free(t);
    rgq_destroy(q);
}

/* rgq_peek alone, as the engine calls it: no rgq_min or rgq_min_time
 * between the updates (they would advance the calendar first), so peek
 * must itself move the next bucket into the heap. Each step peeks, checks
 * id and time against the scan, reschedules the peeked id (later, often
 * past the current bucket; sometimes INFINITY, the same time, or earlier
 * ids), and now and then another id anywhere. */
static void run_peek(int n, int nstep, uint64_t seed)
{
    rg_rng g;
    rgrng_seed(&g, seed);
    rg_equeue *q = rgq_create(n);
    double *t = malloc((size_t)n * sizeof *t);
    CHECK(q != NULL && t != NULL, "alloc");
    if (!q || !t) {
        free(t);
        rgq_destroy(q);
        return;
    }
    double tp = 0.0;
    int idp = rgq_peek(q, &tp);
    CHECK(idp == 0 && isinf(tp) && tp > 0, "fresh peek: %d %g", idp, tp);
    for (int id = 0; id < n; id++) {
        t[id] = id % 5 == 4 ? INF : 3.7 * rgrng_uniform(&g);
        rgq_set(q, id, t[id]);
    }
    int bad = 0;
    for (int s = 0; s < nstep && bad < 5; s++) {
        double tv = -1.0;
        int id = rgq_peek(q, &tv);
        int m = brute_min(t, n);
        if (id != m || !(tv == t[m] || (isnan(tv) && isnan(t[m])))) {
            fprintf(stderr, "  n=%d step %d: peek %d (t %g), want %d (t %g)\n",
                    n, s, id, tv, m, t[m]);
            bad++;
            break;
        }
        double u = rgrng_uniform(&g);
        double now = isfinite(tv) ? tv : 0.0;
        if (u < 0.05)
            t[id] = INF;
        else if (u < 0.10)
            t[id] = now; /* a tie with itself: stays the minimum */
        else
            t[id] = now + 0.731 * rgrng_uniform(&g) * (u < 0.2 ? 40.0 : 1.0);
        rgq_set(q, id, t[id]);
        if (s % 3 == 0) {
            int other = rand_int(&g, n);
            t[other] = rand_time(&g, t, n, other);
            if (t[other] < now) t[other] = now; /* the clock never goes back */
            rgq_set(q, other, t[other]);
        }
        if (s % 101 == 0 && !check_queue(q, "peek loop", s)) bad++;
    }
    CHECK(bad == 0, "n=%d: %d peek mismatches", n, bad);
    /* everything to INFINITY: the peek says id 0 at +INFINITY */
    for (int id = 0; id < n; id++) rgq_set(q, id, INF);
    idp = rgq_peek(q, &tp);
    CHECK(idp == 0 && isinf(tp) && tp > 0, "all-infinite peek: %d %g", idp, tp);
    check_queue(q, "peek end", 0);
    free(t);
    rgq_destroy(q);
}

static void t_peek(void)
{
    run_peek(1, 500, 0xe0e000au);
    run_peek(2, 2000, 0xe0e000bu);
    run_peek(7, 5000, 0xe0e000cu);
    run_peek(500, 30000, 0xe0e000du);
    run_peek(4099, 30000, 0xe0e000eu);
}

/* A turn of the ring that meets both an overflow id now due (it joins the
 * heap) and a ring bucket with ids: the heap must keep both. A fresh queue
 * has origin 0, width 1, bucket 0 and 16 ring slots (n < 16), so time 16.5
 * (bucket 16) waits in the overflow list while the current bucket is 0,
 * and 16.25 goes to ring slot 0 once the current bucket is 1. */
static void t_wrap_overflow(void)
{
    rg_equeue *q = rgq_create(3);
    CHECK(q != NULL, "create");
    if (!q) return;
    double tv;
    rgq_set(q, 0, 16.5);  /* overflow */
    rgq_set(q, 1, 0.5);   /* heap */
    CHECK(rgq_peek(q, &tv) == 1 && tv == 0.5, "first %g", tv);
    rgq_set(q, 1, 1.5);   /* ring, bucket 1 */
    CHECK(rgq_peek(q, &tv) == 1 && tv == 1.5, "second %g", tv); /* bucket 1 */
    rgq_set(q, 2, 16.25); /* ring slot 0 (bucket 16) */
    rgq_set(q, 1, INF);
    check_queue(q, "before the turn", 0);
    int id = rgq_peek(q, &tv);
    CHECK(id == 2 && tv == 16.25, "after the turn: %d at %g, want 2 at 16.25",
          id, tv);
    check_queue(q, "after the turn", 0);
    rgq_set(q, 2, INF);
    id = rgq_peek(q, &tv);
    CHECK(id == 0 && tv == 16.5, "then %d at %g, want 0 at 16.5", id, tv);
    rgq_set(q, 0, INF);
    id = rgq_peek(q, &tv);
    CHECK(id == 0 && isinf(tv), "then %d at %g, want all infinite", id, tv);
    check_queue(q, "drained", 0);
    rgq_destroy(q);
}

/* rgq_permute: id k gets the time id perm[k] had, ids >= n keep theirs,
 * and the queue still agrees with the scan (several rounds, with
 * INFINITY and ties among the times). */
static void t_permute(void)
{
    rg_rng g;
    rgrng_seed(&g, 0xe0e000fu);
    const int nq = 301, n = 300; /* one extra id, as the engine's shear */
    rg_equeue *q = rgq_create(nq);
    double *t = malloc((size_t)nq * sizeof *t);
    double *old = malloc((size_t)nq * sizeof *old);
    int *perm = malloc((size_t)n * sizeof *perm);
    CHECK(q && t && old && perm, "alloc");
    if (!q || !t || !old || !perm) {
        free(t);
        free(old);
        free(perm);
        rgq_destroy(q);
        return;
    }
    for (int id = 0; id < nq; id++) t[id] = INF;
    int bad = 0;
    for (int round = 0; round < 6; round++) {
        for (int s = 0; s < 1500; s++) {
            int id = rand_int(&g, nq);
            t[id] = rand_time(&g, t, nq, id);
            rgq_set(q, id, t[id]);
        }
        (void)rgq_min(q); /* the calendar part-way through a bucket */
        for (int k = 0; k < n; k++) perm[k] = k;
        for (int k = n - 1; k > 0; k--) { /* Fisher-Yates */
            int j = rand_int(&g, k + 1), x = perm[k];
            perm[k] = perm[j];
            perm[j] = x;
        }
        for (int id = 0; id < nq; id++) old[id] = t[id];
        for (int k = 0; k < n; k++) t[k] = old[perm[k]];
        rgq_permute(q, perm, n);
        for (int id = 0; id < nq; id++)
            if (!(rgq_time(q, id) == t[id] ||
                  (isnan(rgq_time(q, id)) && isnan(t[id]))))
                bad++;
        int m = brute_min(t, nq);
        if (rgq_min(q) != m || rgq_min_time(q) != t[m]) bad++;
        if (!check_queue(q, "after permute", round)) bad++;
    }
    CHECK(bad == 0, "%d permute mismatches", bad);
    free(t);
    free(old);
    free(perm);
    rgq_destroy(q);
}

/* rgq_affine(a, b > 0): every finite time becomes a + b t, INFINITY stays,
 * the minimum (with ties to the smaller id) still agrees with the scan, and
 * the queue keeps working afterwards. The times are spread so that
 * a + b t creates no new ties (see affine_rounding_ties for that case). */
static void t_affine(void)
{
    rg_rng g;
    rgrng_seed(&g, 0xe0e0009u);
    const int n = 331;
    rg_equeue *q = rgq_create(n);
    double *t = malloc((size_t)n * sizeof *t);
    CHECK(q != NULL && t != NULL, "alloc");
    if (!q || !t) {
        free(t);
        rgq_destroy(q);
        return;
    }
    for (int id = 0; id < n; id++) t[id] = INF;
    const double as[5] = {-2.385, 0.0, 17.31, -0.125, 3.5};
    const double bs[5] = {1.0, 0.731, 1.0, 2.5, 0.0625};
    int bad = 0;
    for (int round = 0; round < 5; round++) {
        for (int s = 0; s < 2000; s++) {
            int id = rand_int(&g, n);
            t[id] = rand_time(&g, t, n, id);
            rgq_set(q, id, t[id]);
        }
        double a = as[round], b = bs[round];
        rgq_affine(q, a, b);
        for (int id = 0; id < n; id++) {
            double want = isfinite(t[id]) ? a + b * t[id] : t[id];
            double got = rgq_time(q, id);
            if (!(got == want ||
                  fabs(got - want) <= 4 * EPS * (fabs(a) + fabs(b * t[id]))))
                bad++;
            t[id] = got; /* continue from the queue's own values */
        }
        int m = brute_min(t, n);
        if (rgq_min(q) != m || rgq_min_time(q) != t[m]) {
            fprintf(stderr, "  affine(%g, %g): min %d, want %d\n", a, b,
                    rgq_min(q), m);
            bad++;
        }
        if (!check_queue(q, "after affine", round)) bad++;
    }
    CHECK(bad == 0, "%d affine mismatches", bad);
    /* the hand case: 2 ids, times 1.5 and 4.25 -> -2 + 2 t = 1, 6.5 */
    rg_equeue *p = rgq_create(2);
    CHECK(p != NULL, "create 2");
    if (p) {
        rgq_set(p, 0, 4.25);
        rgq_set(p, 1, 1.5);
        rgq_affine(p, -2.0, 2.0);
        CHECK(rgq_time(p, 0) == 6.5 && rgq_time(p, 1) == 1.0,
              "affine times %g %g", rgq_time(p, 0), rgq_time(p, 1));
        CHECK(rgq_min(p) == 1 && rgq_min_time(p) == 1.0, "affine min");
        rgq_destroy(p);
    }
    free(t);
    rgq_destroy(q);
}

/* Distinct times that a + b t rounds to the same value: the key (t, id)
 * then orders by id, so the smaller id must become the minimum and the heap
 * must still check. Times 1e-20 (id 1) and 3e-20 (id 0), re-based by
 * a = 1, b = 1: both become exactly 1.0. */
static void t_affine_rounding_ties(void)
{
    rg_equeue *q = rgq_create(2);
    CHECK(q != NULL, "create");
    if (!q) return;
    rgq_set(q, 1, 1e-20);
    rgq_set(q, 0, 3e-20);
    CHECK(rgq_min(q) == 1, "before: min %d", rgq_min(q));
    rgq_affine(q, 1.0, 1.0);
    CHECK(rgq_time(q, 0) == 1.0 && rgq_time(q, 1) == 1.0, "times %g %g",
          rgq_time(q, 0), rgq_time(q, 1));
    CHECK(rgq_min(q) == 0, "tie after affine: min %d, want the smaller id 0",
          rgq_min(q));
    check_queue(q, "after tie-making affine", 0);
    rgq_destroy(q);

    /* The same through a clock re-base as rgs_rebase does it, a = -now,
     * b = 1: with now = 0.75 + 2^-52, the adjacent doubles 3 and 3 + 2^-51
     * lie half an ulp either side of 2.25 after the shift and both round
     * (to even) to 2.25. */
    q = rgq_create(3);
    CHECK(q != NULL, "create");
    if (!q) return;
    const double now = 0.75 + 0x1p-52;
    rgq_set(q, 2, 5.125);
    rgq_set(q, 1, 3.0);
    rgq_set(q, 0, 3.0 + 0x1p-51);
    rgq_affine(q, -now, 1.0);
    CHECK(rgq_time(q, 0) == 2.25 && rgq_time(q, 1) == 2.25,
          "re-based times %.17g %.17g", rgq_time(q, 0), rgq_time(q, 1));
    CHECK(rgq_min(q) == 0, "tie after re-base: min %d, want 0", rgq_min(q));
    check_queue(q, "after re-base", 0);
    rgq_destroy(q);
}

static void t_create_destroy(void)
{
    rgq_destroy(NULL); /* must be a no-op */
    rg_equeue *q = rgq_create(5);
    CHECK(q != NULL, "create");
    if (!q) return;
    for (int id = 0; id < 5; id++)
        CHECK(isinf(rgq_time(q, id)) && rgq_time(q, id) > 0, "id %d not +inf",
              id);
    CHECK(rgq_min(q) == 0, "all-infinite min %d", rgq_min(q));
    CHECK(rgq_bytes(q) > 5 * sizeof(double), "bytes %zu", rgq_bytes(q));
    check_queue(q, "fresh", 0);
    /* everything set and reset to INFINITY: back to id 0 */
    for (int id = 4; id >= 0; id--) rgq_set(q, id, 2.385 * id);
    CHECK(rgq_min(q) == 0 && rgq_min_time(q) == 0.0, "min after set");
    for (int id = 0; id < 5; id++) rgq_set(q, id, INF);
    CHECK(rgq_min(q) == 0 && isinf(rgq_min_time(q)), "min after reset %d",
          rgq_min(q));
    check_queue(q, "reset", 0);
    rgq_destroy(q);
}

/* rgq_ahead: in the engine's use (pop, reschedule that id a random
 * time later; buckets of a few events after rgq_rebuild), the ids the last
 * refill fetched ahead are valid and come up soon: nearly all within the
 * next 16 pops. */
static void t_ahead(void)
{
    rg_rng g;
    rgrng_seed(&g, 0xe0e000au);
    const int n = 4096, npop = 200000, W = 16;
    rg_equeue *q = rgq_create(n);
    CHECK(q != NULL, "create");
    if (!q) return;
    for (int id = 0; id < n; id++) rgq_set(q, id, 5.0 * rgrng_uniform(&g));
    rgq_rebuild(q); /* buckets of a few events, as the engine has them */
    int pending[2 * W], npend = 0, due[2 * W], hinted = 0, met = 0, bad = 0;
    for (int k = 0; k < npop; k++) {
        double tv;
        int id = rgq_peek(q, &tv);
        /* a pending hint is met when its id pops in time */
        for (int p = 0; p < npend; p++)
            if (pending[p] == id) {
                met++;
                pending[p] = pending[--npend];
                due[p] = due[npend];
                p--;
            } else if (due[p] <= k) {
                pending[p] = pending[--npend];
                due[p] = due[npend];
                p--;
            }
        const int *ah = rgq_ahead(q);
        for (int a = 0; a < 2; a++) {
            if (ah[a] < -1 || ah[a] >= n) bad++;
            if (ah[a] < 0 || npend == 2 * W) continue;
            int dup = 0;
            for (int p = 0; p < npend; p++) dup |= pending[p] == ah[a];
            if (dup) continue;
            pending[npend] = ah[a];
            due[npend++] = k + W;
            hinted++;
        }
        rgq_set(q, id, tv + 5.0 * rgrng_uniform(&g));
    }
    CHECK(bad == 0, "rgq_ahead gave %d ids out of range", bad);
    CHECK(hinted > npop / 4 && met > 0.9 * hinted,
          "rgq_ahead: %d of %d hinted ids popped within %d pops (%d pops)",
          met, hinted, W, npop);
    printf("  %d of %d ids fetched ahead popped within %d pops\n", met,
           hinted, W);
    rgq_destroy(q);
}

static const rgt_case cases[] = {
    {"create_destroy", t_create_destroy},
    {"random_small", t_random_small},
    {"random_large", t_random_large},
    {"drain_order", t_drain_order},
    {"event_loop", t_event_loop},
    {"peek", t_peek},
    {"wrap_overflow", t_wrap_overflow},
    {"permute", t_permute},
    {"affine", t_affine},
    {"affine_rounding_ties", t_affine_rounding_ties},
    {"ahead", t_ahead},
};

int main(int argc, char **argv)
{
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
