/*
 * test_species.c - the run layer of mixtures: the configuration
 * owning its species table, per-species observables (partial temperatures,
 * pressure shares, collisions per pair), equipartition of an elastic binary
 * through rgrun, and a mixture's checkpoint. Quick and deterministic.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "json.h"
#include "run.h"
#include "sim.h"

/* a 1:2 binary (masses 1:8) of number fraction x of small spheres */
static void binary_config(rg_run_config *c, int N, double phi, double x)
{
    rgrun_config_default(c);
    c->p.N = N;
    c->p.phi = phi;
    c->nspecies = 2;
    rgs_mixture_init(&c->mix, 2, &c->p);
    c->mix.sp[0].fraction = x;
    c->mix.sp[1].fraction = 1.0 - x;
    c->mix.sp[1].diameter = 2.0;
    c->mix.sp[1].mass = 8.0;
    snprintf(c->species_name[0], sizeof c->species_name[0], "small");
    snprintf(c->species_name[1], sizeof c->species_name[1], "big");
}

/* set e, beta, mu of every pair (the table was made before they were) */
static void all_pairs(rg_run_config *c, double e, double beta, double mu)
{
    for (int a = 0; a < c->nspecies; a++)
        for (int b = 0; b < c->nspecies; b++) {
            c->mix.pair[a][b].e = e;
            c->mix.pair[a][b].beta = beta;
            c->mix.pair[a][b].mu = mu;
        }
}

static rg_status run_all(rg_run *r)
{
    rg_status st;
    while ((st = rgrun_advance(r, 1u << 20)) == RG_OK) {}
    return st;
}

/* The configuration owns its table: a copy of it runs after the original
 * is overwritten; a table set on p.mix alone is adopted as s0, s1. */
static void t_config_owns_table(void)
{
    rg_run_config *c = malloc(sizeof *c), d;
    binary_config(c, 300, 0.1, 0.5);
    c->warmup = 0, c->collisions = 2;
    d = *c;
    memset(c, 0x5a, sizeof *c); /* the original gone */
    free(c);
    char err[400];
    rg_run *r = NULL;
    CHECK(rgrun_create(&d, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return;
    const rg_run_config *rc = rgrun_config(r);
    CHECK(rc->p.mix == &rc->mix, "the run's p.mix points at its own table");
    CHECK(rgs_mixture(rgrun_sim(r)) != NULL, "the engine has the table");
    CHECK(rgs_diameter(rgrun_sim(r), 299) == 2.0, "the last id is big");
    rgrun_destroy(r);

    rg_run_config e;
    rgrun_config_default(&e);
    e.p.N = 300, e.p.phi = 0.1, e.warmup = 0, e.collisions = 2;
    rg_mixture m;
    rgs_mixture_init(&m, 2, &e.p);
    m.sp[1].mass = 3.0;
    e.p.mix = &m;
    CHECK(rgrun_create(&e, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return;
    rc = rgrun_config(r);
    CHECK(rc->nspecies == 2 && strcmp(rc->species_name[1], "s1") == 0,
          "adopted as %d species, '%s'", rc->nspecies, rc->species_name[1]);
    CHECK(rc->mix.sp[1].mass == 3.0, "the adopted table's mass");
    rgrun_destroy(r);

    binary_config(&e, 300, 0.1, 0.5);
    snprintf(e.species_name[1], sizeof e.species_name[1], "small");
    CHECK(rgrun_config_check(&e, err, sizeof err) == RG_ERR_PARAM,
          "a name twice is refused");
    snprintf(e.species_name[1], sizeof e.species_name[1], "a b");
    CHECK(rgrun_config_check(&e, err, sizeof err) == RG_ERR_PARAM,
          "a name with a blank is refused");
}

/* Elastic and smooth, the big spheres started four times hotter: the
 * partial temperatures meet (equipartition, exact in equilibrium). */
static void t_equipartition_run(void)
{
    rg_run_config c;
    binary_config(&c, 1000, 0.2, 0.5);
    c.p.shear = 0.0;
    c.p.seed = 41;
    all_pairs(&c, 1.0, -1.0, HUGE_VAL);
    c.warmup = 30, c.collisions = 300, c.sample_every = 0.5;
    char err[400];
    rg_run *r0 = NULL;
    CHECK(rgrun_create(&c, &r0, err, sizeof err) == RG_OK, "%s", err);
    if (!r0) return;
    int N = c.p.N;
    rg_vec3 *x = calloc((size_t)N, sizeof *x), *v = calloc((size_t)N, sizeof *v),
            *w = calloc((size_t)N, sizeof *w);
    rgrun_state(r0, x, v, w, NULL);
    const rg_sim *s0 = rgrun_sim(r0);
    rg_vec3 P = {0, 0, 0};
    double M = 0.0;
    for (int i = 0; i < N; i++) {
        if (rgs_species(s0, i) == 1) v[i] = rgv_scale(v[i], 2.0);
        P = rgv_axpy(P, rgs_mass(s0, i), v[i]);
        M += rgs_mass(s0, i);
    }
    for (int i = 0; i < N; i++) v[i] = rgv_axpy(v[i], -1.0 / M, P);
    rgrun_destroy(r0);
    rg_run *r = NULL;
    CHECK(rgrun_create_state(&c, x, v, w, &r, err, sizeof err) == RG_OK, "%s",
          err);
    free(x), free(v), free(w);
    if (!r) return;
    CHECK(run_all(r) == RG_END, "%s", rgrun_error(r));
    rg_result res;
    CHECK(rgrun_result(r, &res) == RG_OK, "result");
    CHECK(res.nspecies == 2, "two species");
    const rg_species_result *a = &res.species[0], *b = &res.species[1];
    fprintf(stderr, "  T_small %.4f +- %.4f, T_big %.4f +- %.4f, ratio %.4f "
                    "+- %.4f\n",
            a->T.mean, a->T.err, b->T.mean, b->T.err, b->T_ratio.mean,
            b->T_ratio.err);
    CHECK_SIGMA(b->T_ratio.mean, 1.0, 4.0, b->T_ratio.err, 0.02,
                "T_big / T_small");
    CHECK(fabs(b->T_ratio.mean - 1.0) < 0.02, "T ratio %.4f", b->T_ratio.mean);
    /* the global T is the number-weighted mean of the partial ones */
    CHECK_NEAR(res.T.mean, 0.5 * (a->T.mean + b->T.mean), 1e-10 * res.T.mean,
               "T = (T_small + T_big) / 2");
    rgrun_destroy(r);
}

/* A sheared, inelastic, rough binary with friction on the unequal pair:
 * counts, pressure shares and collisions per pair add up. */
static rg_run *sheared_binary(rg_run_config *c, double collisions)
{
    binary_config(c, 600, 0.25, 0.7);
    c->p.seed = 43;
    all_pairs(c, 0.85, 0.3, HUGE_VAL);
    c->mix.pair[0][1].mu = c->mix.pair[1][0].mu = 0.2;
    c->mix.sp[1].kappa = 0.3;
    c->warmup = 0, c->collisions = collisions, c->sample_every = 1;
    char err[400];
    rg_run *r = NULL;
    CHECK(rgrun_create(c, &r, err, sizeof err) == RG_OK, "%s", err);
    return r;
}

static void t_sums(void)
{
    rg_run_config c;
    rg_run *r = sheared_binary(&c, 60);
    if (!r) return;
    CHECK(run_all(r) == RG_END, "%s", rgrun_error(r));
    rg_result res;
    CHECK(rgrun_result(r, &res) == RG_OK, "result");
    const rg_sim *s = rgrun_sim(r);
    int n[2] = {0, 0};
    for (int i = 0; i < rgs_N(s); i++) n[rgs_species(s, i)]++;
    CHECK(n[0] + n[1] == c.p.N && n[0] == 420, "N per species %d + %d", n[0],
          n[1]);
    uint64_t sum = res.pair_collisions[0][0] + res.pair_collisions[0][1] +
                   res.pair_collisions[1][1];
    CHECK(sum == rgs_collisions(s), "pair counts %llu, all %llu",
          (unsigned long long)sum, (unsigned long long)rgs_collisions(s));
    CHECK(res.pair_collisions[0][1] == res.pair_collisions[1][0], "symmetric");
    CHECK(res.pair_collisions[0][0] > 0 && res.pair_collisions[0][1] > 0 &&
              res.pair_collisions[1][1] > 0,
          "every pair collides");
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double tot = res.species[0].P[i][j] + res.species[1].P[i][j];
            CHECK_NEAR(tot, res.P[i][j], 1e-12 * fabs(res.Pmean.mean),
                       "the pressure shares add up");
            double kin = res.species[0].P_kin[i][j] + res.species[1].P_kin[i][j];
            CHECK_NEAR(kin, res.P_kin[i][j], 1e-12 * fabs(res.Pmean.mean),
                       "the kinetic shares add up");
        }
    CHECK_NEAR(res.species[0].Pmean + res.species[1].Pmean, res.Pmean.mean,
               1e-12 * res.Pmean.mean, "P shares");
    /* T = sum N_s T_s / N, theta alike (mass-weighted sums) */
    double T = (n[0] * res.species[0].T.mean + n[1] * res.species[1].T.mean) /
               c.p.N;
    double th = (n[0] * res.species[0].theta.mean +
                 n[1] * res.species[1].theta.mean) / c.p.N;
    CHECK_NEAR(T, res.T.mean, 1e-10 * T, "T from the species");
    CHECK_NEAR(th, res.theta.mean, 1e-10 * th, "theta from the species");
    CHECK(res.species[0].T_ratio.mean == 1.0, "T_0 / T_0 is 1");
    CHECK(res.sliding_fraction > 0.0, "the unequal pair slides sometimes");
    rgrun_destroy(r);
}

/* A mixture's checkpoint mid-run: the restored run ends with the same
 * bits, its per-species results included. */
static void t_checkpoint(void)
{
    rg_run_config c;
    rg_run *r = sheared_binary(&c, 40);
    if (!r) return;
    while (rgrun_cpp(r) < 20 && rgrun_advance(r, 5000) == RG_OK) {}
    size_t len = rgrun_raw_size(r);
    unsigned char *buf = malloc(len);
    rgrun_raw_write(r, buf);
    char err[400];
    rg_run *q = NULL;
    CHECK(rgrun_raw_read(buf, len, &q, err, sizeof err) == RG_OK, "%s", err);
    if (q) {
        CHECK(rgrun_config(q)->nspecies == 2 &&
                  strcmp(rgrun_config(q)->species_name[1], "big") == 0 &&
                  rgrun_config(q)->mix.pair[0][1].mu == 0.2,
              "the table comes back");
        CHECK(run_all(r) == RG_END && run_all(q) == RG_END, "both end");
        rg_result a, b;
        rgrun_result(r, &a);
        rgrun_result(q, &b);
        CHECK(memcmp(&a.species, &b.species, sizeof a.species) == 0 &&
                  memcmp(a.pair_collisions, b.pair_collisions,
                         sizeof a.pair_collisions) == 0 &&
                  a.T.mean == b.T.mean && a.P[0][1] == b.P[0][1],
              "the same results, bit for bit");
        rgrun_destroy(q);
    }
    /* truncations never crash and are refused */
    for (size_t cut = 8; cut < len; cut += len / 37 + 1) {
        q = NULL;
        CHECK(rgrun_raw_read(buf, cut, &q, err, sizeof err) != RG_OK,
              "a blob cut at %zu read", cut);
        rgrun_destroy(q);
    }
    free(buf);
    rgrun_destroy(r);
}

/* summary.json's species and pairs objects read flattened, dotted keys */
static void t_json_nested(void)
{
    const char *t = "{\"N\": 3, \"species\": {\"big\": {\"T\": 2.5, "
                    "\"name\": \"x\"}, \"e\": {}}, \"pairs\": {\"a-b\": "
                    "{\"collisions\": 7}}, \"z\": null}";
    jv_object o;
    char err[200];
    CHECK(jv_parse(t, strlen(t), &o, err, sizeof err) == RG_OK, "%s", err);
    const jv_pair *p = jv_get(&o, "species.big.T");
    CHECK(p && p->kind == JV_NUMBER && strcmp(p->text, "2.5") == 0,
          "species.big.T");
    p = jv_get(&o, "pairs.a-b.collisions");
    CHECK(p && strcmp(p->text, "7") == 0, "pairs.a-b.collisions");
    CHECK(o.n == 5 && jv_get(&o, "z") && !jv_get(&o, "species"),
          "%zu keys", o.n);
    jv_free(&o);
    const char *bad[] = {"{\"a\": [1]}", "{\"a\": {\"b\": 1}, \"a.b\": 2}",
                         "{\"a\": {\"b\": {\"c\": {\"d\": {\"e\": {\"f\": 1}}}}}}",
                         "{\"a\": {\"b\": 1}"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++)
        CHECK(jv_parse(bad[k], strlen(bad[k]), &o, err, sizeof err) != RG_OK &&
                  o.n == 0,
              "accepted: %s", bad[k]);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"config_owns_table", t_config_owns_table},
        {"equipartition_run", t_equipartition_run},
        {"sums", t_sums},
        {"checkpoint", t_checkpoint},
        {"json_nested", t_json_nested},
    };
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
