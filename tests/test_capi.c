/*
 * test_capi.c - the flat interface (capi.h) that Python's ctypes calls: its
 * event stream is the bare engine's bit for bit (rgs_create + rgs_step),
 * stepping to a time views the gas in free flight and changes no bit of the
 * stream, a state in and out of flat arrays, a checkpoint round trip with a
 * bit-identical future, and errors as status + message (no crash, nothing
 * leaked: run it under AddressSanitizer).
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "harness.h"
#include "capi.h"
#include "params.h"
#include "checkpoint.h"
#include "sim.h"
#include "status.h"

/* the hash rgapi_hash documents, computed on the engine itself */
static uint64_t engine_hash(const rg_sim *s)
{
    size_t n = (size_t)rgs_N(s);
    rg_vec3 *r = malloc(3 * n * sizeof *r);
    rgs_state(s, r, r + n, r + 2 * n);
    double t = rgs_time(s);
    uint64_t h = rgck_fnv1a(r, 3 * n * sizeof *r, RGCK_FNV_OFFSET);
    free(r);
    return rgck_fnv1a(&t, sizeof t, h);
}

static void t_same_stream(void)
{
    const double shear[2] = {1.3, 0.0};
    for (int k = 0; k < 2; k++) {
        rg_params p;
        rgs_params_default(&p);
        p.N = 300;
        p.phi = 0.08;
        p.e = 0.85;
        p.beta = 0.385;
        p.shear = shear[k];
        p.seed = 2385;
        char err[256];
        rg_sim *s = NULL;
        rgapi_sim *a = NULL;
        CHECK(rgs_create(&p, &s, err, sizeof err) == RG_OK, "%s", err);
        CHECK(rgapi_create(p.N, p.phi, p.e, p.beta, p.kappa, p.shear, p.T0,
                           p.seed, 0, 0, &a, err, sizeof err) == RG_OK,
              "%s", err);
        if (!s || !a) return;
        for (int i = 0; i < 20000; i++) rgs_step(s, NULL);
        CHECK(rgapi_step(a, 20000, err, sizeof err) == RG_OK, "%s", err);
        CHECK(rgapi_events(a) == 20000, "%llu events",
              (unsigned long long)rgapi_events(a));
        CHECK(rgapi_collisions(a) == rgs_collisions(s), "collisions");
        CHECK(rgapi_hash(a) == engine_hash(s), "shear %g: another stream",
              shear[k]);
        rgs_destroy(s);
        rgapi_destroy(a);
    }
}

static void t_advance_to(void)
{
    char err[256];
    rgapi_sim *a = NULL, *b = NULL;
    CHECK(rgapi_create(200, 0.05, 0.9, 0, 0.4, 1, 1, 5, 0, 0, &a, err,
                       sizeof err) == RG_OK, "%s", err);
    CHECK(rgapi_create(200, 0.05, 0.9, 0, 0.4, 1, 1, 5, 0, 0, &b, err,
                       sizeof err) == RG_OK, "%s", err);
    if (!a || !b) return;
    rgapi_step(a, 1000, err, sizeof err);
    double t0 = rgapi_event_time(a), t1 = rgapi_next_time(a);
    CHECK(t1 > t0, "next %g after last %g", t1, t0);
    double t = t0 + 0.385 * (t1 - t0);
    double *r0 = malloc(2 * 600 * sizeof *r0), *r = malloc(600 * sizeof *r);
    rgapi_state(a, r0, r0 + 600, NULL);
    CHECK(rgapi_advance_to(a, t, err, sizeof err) == RG_OK, "%s", err);
    CHECK(rgapi_events(a) == 1000, "an event before the next one");
    CHECK(rgapi_time(a) == t, "viewed at %.17g, not %.17g", rgapi_time(a), t);
    rgapi_state(a, r, NULL, NULL);
    double worst = 0;
    for (int i = 0; i < 600; i++)
        worst = fmax(worst, fabs(r[i] - (r0[i] + (t - t0) * r0[600 + i])));
    CHECK(worst < 1e-12, "free flight off by %g", worst);
    CHECK(rgapi_advance_to(a, t + 2.5, err, sizeof err) == RG_OK, "%s", err);
    CHECK(rgapi_event_time(a) <= t + 2.5 && rgapi_next_time(a) > t + 2.5,
          "events up to the time, none after");
    rgapi_step(b, rgapi_events(a), err, sizeof err);
    CHECK(rgapi_hash(a) == rgapi_hash(b), "looking ahead changed the stream");
    double o[8];
    rgapi_observe(a, o);
    CHECK(o[0] > 0 && o[1] > 0 && o[1] < o[0], "T %g theta %g", o[0], o[1]);
    CHECK(rgapi_check(a, err, sizeof err) == 0, "%s", err);
    /* backwards is refused with a message */
    err[0] = '\0';
    CHECK(rgapi_advance_to(a, t, err, sizeof err) == RG_ERR_PARAM, "back");
    CHECK(strstr(err, "out of range") != NULL, "message '%s'", err);
    free(r0);
    free(r);
    rgapi_destroy(a);
    rgapi_destroy(b);
}

static void t_arrays_and_checkpoint(void)
{
    char err[256];
    rgapi_sim *a = NULL, *b = NULL, *c = NULL;
    CHECK(rgapi_create(250, 0.1, 0.8, -0.3, 0.4, 0.0, 1, 9, 0, 0, &a, err,
                       sizeof err) == RG_OK, "%s", err);
    if (!a) return;
    double *st = malloc(3 * 750 * sizeof *st), *st2 = malloc(750 * sizeof *st2);
    rgapi_state(a, st, st + 750, st + 1500);
    CHECK(rgapi_create_state(250, 0.1, 0.8, -0.3, 0.4, 0.0, 1, 0, 0, 0, st,
                             st + 750, st + 1500, &b, err, sizeof err) == RG_OK,
          "%s", err);
    if (b) {
        rgapi_state(b, st2, NULL, NULL);
        CHECK(memcmp(st, st2, 750 * sizeof *st) == 0, "positions in and out");
        CHECK(rgapi_step(b, 5000, err, sizeof err) == RG_OK, "%s", err);
    }
    rgapi_step(a, 5000, err, sizeof err);
    char dir[] = "/tmp/rg-test-capi.XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    CHECK(rgapi_checkpoint_write(a, dir, err, sizeof err) == RG_OK, "%s", err);
    char path[64];
    snprintf(path, sizeof path, "%s/%s", dir, RGCK_FILE);
    CHECK(rgapi_checkpoint_read(path, &c, err, sizeof err) == RG_OK, "%s", err);
    if (c) {
        CHECK(rgapi_hash(c) == rgapi_hash(a), "the state read back");
        rgapi_step(a, 5000, err, sizeof err);
        rgapi_step(c, 5000, err, sizeof err);
        CHECK(rgapi_hash(c) == rgapi_hash(a), "the future read back");
        CHECK(rgapi_seed(c) == 9, "seed %llu", (unsigned long long)rgapi_seed(c));
    }
    unlink(path);
    rmdir(dir);
    free(st);
    free(st2);
    rgapi_destroy(a);
    rgapi_destroy(b);
    rgapi_destroy(c);
}

static void t_errors(void)
{
    char err[256];
    rgapi_sim *a = (rgapi_sim *)&err; /* must be reset to NULL */
    err[0] = '\0';
    CHECK(rgapi_create(100, 0.9, 0.9, 0, 0.4, 1, 1, 1, 0, 0, &a, err,
                       sizeof err) == RG_ERR_PARAM, "phi 0.9");
    CHECK(a == NULL && strstr(err, "phi") != NULL, "message '%s'", err);
    CHECK(rgapi_checkpoint_read("/nonexistent/.checkpoint", &a, err,
                                sizeof err) == RG_ERR_MISSING, "missing");
    CHECK(strstr(err, "/nonexistent") != NULL, "message '%s'", err);
    double z[30] = {0};
    CHECK(rgapi_create_state(10, 0.01, 0.9, 0, 0.4, 0, 1, 0, 0, 0, z, z, z, &a,
                             err, sizeof err) >= RG_ERR_PARAM, "overlap");
    CHECK(a == NULL && err[0] != '\0', "message '%s'", err);
    CHECK(strcmp(rgapi_status_string(RG_ERR_PARAM),
                 rg_status_string(RG_ERR_PARAM)) == 0, "status text");
    rgapi_destroy(NULL);
}

/* The registry through the flat interface: a sim made from names and
 * values is the one of the positional call (the same stream), its values
 * read back by name, bad names and values refused. */
static void t_params(void)
{
    char err[256], buf[64];
    CHECK(rgapi_param_count() == (int)rg_param_count(), "%d rows",
          rgapi_param_count());
    const char *name = NULL;
    int type = -1;
    double def = 0;
    CHECK(rgapi_param_info(0, &name, &type, &def, NULL, NULL, NULL, NULL,
                           NULL, NULL) == 0 && strcmp(name, "N") == 0 &&
              type == RG_PARAM_INT && def == 8000,
          "row 0: %s", name ? name : "(none)");
    CHECK(rgapi_param_info(rgapi_param_count(), &name, NULL, NULL, NULL,
                           NULL, NULL, NULL, NULL, NULL) == -1, "past the end");
    const char *names[] = {"N", "phi", "seed", "tc"};
    const char *vals[] = {"200", "0.05", "5", "0.25"};
    rgapi_sim *a = NULL, *b = NULL;
    CHECK(rgapi_create_params(4, names, vals, &a, err, sizeof err) == RG_OK,
          "%s", err);
    CHECK(rgapi_create(200, 0.05, 0.9, 0, 0.4, 1, 1, 5, 0, 0.25, &b, err,
                       sizeof err) == RG_OK, "%s", err);
    if (a && b) {
        CHECK(rgapi_step(a, 3000, err, sizeof err) == RG_OK, "%s", err);
        CHECK(rgapi_step(b, 3000, err, sizeof err) == RG_OK, "%s", err);
        CHECK(rgapi_hash(a) == rgapi_hash(b), "the same stream");
        CHECK(rgapi_get_param(a, "tc", buf, sizeof buf, err, sizeof err) ==
                  RG_OK && strcmp(buf, "0.25") == 0, "tc '%s'", buf);
        CHECK(rgapi_get_param(a, "mu", buf, sizeof buf, err, sizeof err) ==
                  RG_OK && strcmp(buf, "inf") == 0, "mu '%s'", buf);
        CHECK(rgapi_get_param(a, "warmup", buf, sizeof buf, err, sizeof err) ==
                  RG_OK && strcmp(buf, "0") == 0, "the quiet run's warmup '%s'",
              buf);
        CHECK(rgapi_get_param(a, "nope", buf, sizeof buf, err, sizeof err) ==
                  RG_ERR_PARAM && strstr(err, "nope"), "unknown: '%s'", err);
    }
    rgapi_destroy(a);
    rgapi_destroy(b);
    const char *bad[] = {"e"}, *badv[] = {"1.5"};
    a = (rgapi_sim *)&err;
    CHECK(rgapi_create_params(1, bad, badv, &a, err, sizeof err) ==
              RG_ERR_PARAM && a == NULL && strstr(err, "e = 1.5"),
          "e 1.5: '%s'", err);
    const char *unk[] = {"gravity"}, *unkv[] = {"1"};
    CHECK(rgapi_create_params(1, unk, unkv, &a, err, sizeof err) ==
              RG_ERR_PARAM && strstr(err, "gravity"), "unknown: '%s'", err);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"same_stream", t_same_stream},
        {"advance_to", t_advance_to},
        {"arrays_and_checkpoint", t_arrays_and_checkpoint},
        {"errors", t_errors},
        {"params", t_params},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
