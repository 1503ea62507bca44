/*
 * test_raw.c - the engine's raw state round trip (checkpoint foundation):
 * a restored engine has a bit-identical future; corrupt blobs are refused.
 */
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "sim.h"

static rg_params params(double shear)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 300;
    p.phi = 0.05;
    p.e = 0.83;
    p.beta = 0.27;
    p.shear = shear;
    p.seed = 97;
    return p;
}

static void steps(rg_sim *s, int n)
{
    for (int k = 0; k < n; k++)
        if (rgs_step(s, NULL) != RG_OK) break;
}

static int same_state(const rg_sim *a, const rg_sim *b)
{
    int N = rgs_N(a);
    size_t bytes = (size_t)N * sizeof(rg_vec3);
    rg_vec3 *x = malloc(3 * bytes), *y = malloc(3 * bytes);
    rgs_state(a, x, x + N, x + 2 * N);
    rgs_state(b, y, y + N, y + 2 * N);
    int same = memcmp(x, y, 3 * bytes) == 0 && rgs_time(a) == rgs_time(b) &&
               rgs_collisions(a) == rgs_collisions(b) &&
               rgs_events(a) == rgs_events(b);
    free(x);
    free(y);
    return same;
}

static void round_trip(double shear)
{
    rg_params p = params(shear);
    char err[256];
    rg_sim *a = NULL, *b = NULL;
    CHECK(rgs_create(&p, &a, err, sizeof err) == RG_OK, "%s", err);
    steps(a, 7919);
    rgs_rebase(a);
    steps(a, 1234);
    size_t n = rgs_raw_size(a);
    unsigned char *buf = malloc(n);
    rgs_raw_write(a, buf);
    p.seed = 5; /* the restored state must not depend on the seed */
    CHECK(rgs_create(&p, &b, err, sizeof err) == RG_OK, "%s", err);
    CHECK(rgs_raw_read(b, buf, n, err, sizeof err) == RG_OK, "%s", err);
    CHECK(same_state(a, b), "restored state differs");
    steps(a, 20011);
    steps(b, 20011);
    CHECK(same_state(a, b), "futures differ after 20011 events (shear %g)",
          shear);
    CHECK(rgs_check(b, err, sizeof err) == 0, "%s", err);
    free(buf);
    rgs_destroy(a);
    rgs_destroy(b);
}

static void raw_round_trip_shear(void) { round_trip(1.7); }
static void raw_round_trip_noshear(void) { round_trip(0.0); }

static void raw_refuses_corruption(void)
{
    rg_params p = params(1.0);
    char err[256];
    rg_sim *a = NULL;
    CHECK(rgs_create(&p, &a, err, sizeof err) == RG_OK, "%s", err);
    steps(a, 3000);
    size_t n = rgs_raw_size(a);
    unsigned char *buf = malloc(n), *bad = malloc(n);
    rgs_raw_write(a, buf);
    /* a truncated blob, a wrong magic, another system, a broken link */
    struct {
        size_t off;
        unsigned char val;
        size_t len;
        const char *what;
    } cases[] = {{0, 0, n - 1, "truncated"},
                 {0, 0x55, n, "magic"},
                 {8, 0x77, n, "particle count"},
                 {n - (size_t)(p.N + 1) * 8 - 3, 0x7f, n, "cell head"}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        memcpy(bad, buf, n);
        bad[cases[k].off] ^= cases[k].val;
        rg_sim *b = NULL;
        CHECK(rgs_create(&p, &b, err, sizeof err) == RG_OK, "%s", err);
        err[0] = '\0';
        rg_status st = rgs_raw_read(b, bad, cases[k].len, err, sizeof err);
        CHECK(st == RG_ERR_STATE && err[0] != '\0', "%s: accepted",
              cases[k].what);
        rgs_destroy(b);
    }
    free(buf);
    free(bad);
    rgs_destroy(a);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"raw_round_trip_shear", raw_round_trip_shear},
        {"raw_round_trip_noshear", raw_round_trip_noshear},
        {"raw_refuses_corruption", raw_refuses_corruption},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
