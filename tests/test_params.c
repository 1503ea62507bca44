/*
 * test_params.c - the parameter registry (params.h) and everything that
 * reads it: every row's default is the library's, rg_set / rg_get keep
 * values and refuse bad ones, and for every row a tiny run with a value
 * other than the default records it in summary.json's "parameters"; a
 * sweep's conflict check (the hooks of cmd_sweep.c, on that summary)
 * refuses the point asked with another value exactly for the rows that
 * change the trajectory or the measurement. The man page names every
 * option of `roughgas run`. Links the option parsers and the sweep's hooks.
 */
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "harness.h"

#include "cli_opts.h"
#include "cli_sweep.h"
#include "durable.h"
#include "json.h"
#include "output.h"
#include "params.h"
#include "ptstate.h"
#include "run.h"
#include "sweep.h"

/* the tiny run every row's value is tried on */
static const char *const base_args[] = {"--N", "40", "--phi", "0.05",
                                        "--warmup", "2", "--collisions", "4"};
#define NBASE (sizeof base_args / sizeof base_args[0])
#define NCOMP 16 /* the most companion arguments of a row */

/* Rows that only act with others set: those others, as "--k v" pairs
 * ending in NULL (walls need --shear 0; the walls' own rows, gravity and
 * the floor's vibration need walls; the driving's rows need driving). */
static const char *const *companions(const char *name)
{
    /* (and more collisions: a walled box of 40 has fewer events a
     * collision than trajectory_flags' count) */
#define LONGER "--collisions", "20"
    static const char *const walls[] = {"--shear", "0", LONGER, NULL};
    static const char *const flat[] = {"--shear", "0", "--walls", "flat",
                                       "--e", "0.8", LONGER, NULL};
    static const char *const grav[] = {"--shear", "0", "--walls", "thermal",
                                       "--e", "0.8", LONGER, NULL};
    static const char *const thermal[] = {"--shear", "0", "--walls", "thermal",
                                          "--e", "0.8", LONGER, NULL};
    static const char *const vib[] = {"--shear", "0", "--walls", "thermal",
                                      "--e", "0.8", "--gravity", "1",
                                      "--vibrate-F", "1", LONGER, NULL};
    static const char *const vibf[] = {"--shear", "0", "--walls", "thermal",
                                       "--e", "0.8", "--gravity", "1",
                                       "--vibrate-A", "0.5", "--vibrate-F",
                                       "1", LONGER, NULL};
    static const char *const gaxis[] = {"--shear", "0", "--walls", "thermal",
                                        "--e", "0.8", "--gravity", "1",
                                        LONGER, NULL};
    static const char *const drive[] = {"--shear", "0", "--drive-white", "1",
                                        LONGER, NULL};
    static const char *const box[] = {"--shear", "0", "--box-x", "6",
                                      "--box-y", "6", "--box-z", "6", NULL};
#undef LONGER
    static const char *const none[] = {NULL};
    if (!strcmp(name, "walls") || !strcmp(name, "drive-white")) return walls;
    if (!strcmp(name, "wall-T") || !strcmp(name, "wall-T-top")) return thermal;
    if (!strcmp(name, "gravity")) return grav;
    if (!strcmp(name, "gravity-axis")) return gaxis;
    if (!strncmp(name, "wall-", 5)) return flat;
    if (!strcmp(name, "vibrate-A") || !strcmp(name, "vibrate-kind")) return vib;
    if (!strcmp(name, "vibrate-F")) return vibf;
    if (!strncmp(name, "drive-", 6)) return drive;
    if (!strncmp(name, "box-", 4)) return box;
    return none;
}

/* A given box's phi: the spheres' share of it, as the command line makes
 * it from N (the library takes a box with a phi that matches) */
static void box_phi(rg_run_config *c)
{
    if (rgs_box_given(&c->p)) c->p.phi = rgs_box_phi(&c->p);
}

/* c with row name's companions set */
static void with_companions(rg_run_config *c, const char *name)
{
    char err[300];
    const char *const *x = companions(name);
    for (size_t k = 0; x[k]; k += 2)
        CHECK(rg_set_text(c, x[k] + 2, x[k + 1], err, sizeof err) == RG_OK,
              "%s", err);
    box_phi(c);
}

static void base_config(rg_run_config *c)
{
    char err[300];
    rgrun_config_default(c);
    for (size_t k = 0; k < NBASE; k += 2)
        CHECK(rg_set_text(c, base_args[k] + 2, base_args[k + 1], err,
                          sizeof err) == RG_OK,
              "%s", err);
}

/* A value of row p other than its default and than the base run's, in
 * range, that the run's checks accept; 0, or -1 if none is found. */
static int other_value(const rg_param *p, const rg_run_config *base,
                       double *x)
{
    double d = p->def, b = rg_param_value(p, base);
    double cand[] = {d * 1.25, d + 0.5, d - 0.5, p->min * 1.5, 0.5, 1.5,
                     b * 1.25};
    if (p->type == RG_PARAM_BOOL) cand[0] = d == 0.0 ? 1.0 : 0.0;
    if (isnan(d)) cand[0] = 0.5; /* unset by default: a middle value */
    for (size_t k = 0; k < sizeof cand / sizeof cand[0]; k++) {
        double y = p->type == RG_PARAM_DOUBLE ? cand[k] : round(cand[k]);
        if (p->type == RG_PARAM_BOOL && k > 0) break;
        if (!isfinite(y) || y == d || y == b || !rg_param_in_range(p, y))
            continue;
        rg_run_config c = *base;
        char err[300];
        rg_param_store(p, &c, y);
        box_phi(&c);
        if (rgrun_config_check(&c, err, sizeof err) != RG_OK) continue;
        *x = y;
        return 0;
    }
    return -1;
}

static void defaults(void)
{
    rg_run_config c;
    rgrun_config_default(&c);
    CHECK(rg_param_count() >= 19, "%zu rows", rg_param_count());
    for (size_t k = 0; k < rg_param_count(); k++) {
        const rg_param *p = rg_param_at(k);
        CHECK(rg_param_find(p->name) == p, "%s: found by name", p->name);
        double v = rg_param_value(p, &c);
        CHECK(v == p->def || (isinf(v) && isinf(p->def)) ||
                  (isnan(v) && isnan(p->def)),
              "%s: the library's default %.17g, the row's %.17g", p->name, v,
              p->def);
        CHECK(p->help && p->help[0] && !strchr(p->help, '\n'),
              "%s: one line of help", p->name);
        CHECK(p->unit && p->unit[0], "%s: a unit", p->name);
        CHECK(rg_param_in_range(p, p->def), "%s: its default in range",
              p->name);
        /* a name of the command line: letters, digits, '-' */
        for (const char *s = p->name; *s; s++)
            CHECK((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') ||
                      (*s >= '0' && *s <= '9') || *s == '-',
                  "%s: a name the command line takes", p->name);
        for (size_t j = 0; j < k; j++)
            CHECK(strcmp(rg_param_at(j)->name, p->name) != 0,
                  "%s: named twice", p->name);
    }
    CHECK(rg_param_find("no-such") == NULL, "an unknown name");
    CHECK(rg_param_at(rg_param_count()) == NULL, "past the end");
}

static void set_get(void)
{
    rg_run_config c, before;
    char err[300], buf[64];
    double x = 0;
    rgrun_config_default(&c);
    CHECK(rg_set(&c, "tc", 0.125, err, sizeof err) == RG_OK, "%s", err);
    CHECK(c.p.tc == 0.125, "tc %g", c.p.tc);
    CHECK(rg_get(&c, "tc", &x, err, sizeof err) == RG_OK && x == 0.125,
          "tc read back %g", x);
    CHECK(rg_set_text(&c, "seed", "18446744073709551615", err, sizeof err) ==
              RG_OK && c.p.seed == UINT64_MAX,
          "the largest seed: %s", err);
    CHECK(rg_get_text(&c, "seed", buf, sizeof buf, err, sizeof err) ==
              RG_OK && strcmp(buf, "18446744073709551615") == 0,
          "seed as text '%s'", buf);
    CHECK(rg_set_text(&c, "mu", "inf", err, sizeof err) == RG_OK &&
              isinf(c.p.mu),
          "mu inf: %s", err);
    CHECK(rg_get_text(&c, "mu", buf, sizeof buf, err, sizeof err) == RG_OK &&
              strcmp(buf, "inf") == 0,
          "mu as text '%s'", buf);
    CHECK(rg_set_text(&c, "theta0", "0.7", err, sizeof err) == RG_OK &&
              c.theta0 == 0.7,
          "theta0: %s", err);
    before = c;
    CHECK(rg_set(&c, "phi", 0.8, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "phi = 0.8 is out of range"),
          "phi 0.8 refused: '%s'", err);
    CHECK(rg_set(&c, "N", 40.5, err, sizeof err) == RG_ERR_PARAM,
          "N 40.5 refused");
    CHECK(rg_set_text(&c, "e", "0.5x", err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "not a number"),
          "e 0.5x refused: '%s'", err);
    CHECK(rg_set_text(&c, "tc", "inf", err, sizeof err) == RG_ERR_PARAM,
          "tc inf refused");
    CHECK(rg_set(&c, "nope", 1, err, sizeof err) == RG_ERR_PARAM &&
              strstr(err, "unknown parameter"),
          "an unknown name: '%s'", err);
    CHECK(memcmp(&before, &c, sizeof c) == 0, "refused values change nothing");
}

/* Run c to its end and write its summary.json into dir. */
static int run_summary(const rg_run_config *c, const char *dir)
{
    char err[600];
    rg_run *r = NULL;
    rg_status st = rgrun_create(c, &r, err, sizeof err);
    CHECK(st == RG_OK, "create: %s", err);
    if (st != RG_OK) return -1;
    while ((st = rgrun_advance(r, 1u << 20)) == RG_OK) {}
    CHECK(st == RG_END, "advance: %s", rgrun_error(r));
    rg_result res;
    rg_timing tm = {0, 0};
    int rc = -1;
    if (st == RG_END && rgrun_result(r, &res) == RG_OK) {
        st = rgout_summary(dir, r, &res, &tm, err, sizeof err);
        CHECK(st == RG_OK, "summary: %s", err);
        rc = st == RG_OK ? 0 : -1;
    }
    rgrun_destroy(r);
    return rc;
}

/* The point's arguments: the base run's but name's, and (v non-NULL)
 * --name v. */
static int point_args(char **argv, const char *name, const char *v,
                      char *flag, size_t len)
{
    int n = 0;
    for (size_t k = 0; k < NBASE; k++) {
        /* the row's own, and phi where a box takes it from N */
        if (name && k % 2 == 0 &&
            (strcmp(base_args[k] + 2, name) == 0 ||
             (!strncmp(name, "box-", 4) && !strcmp(base_args[k], "--phi")))) {
            k++;
            continue;
        }
        argv[n++] = (char *)base_args[k];
    }
    const char *const *x = companions(name ? name : "");
    for (size_t k = 0; x[k]; k++) argv[n++] = (char *)x[k];
    if (v) {
        snprintf(flag, len, "--%s", name);
        argv[n++] = flag;
        argv[n++] = (char *)v;
    }
    return n;
}

/* The engine's state after `events` events of a run of c (positions,
 * velocities, spins, clock), FNV-1a hashed; 0 when the run ends before. */
static uint64_t state_at(const rg_run_config *c, uint64_t events)
{
    char err[600];
    rg_run *r = NULL;
    if (rgrun_create(c, &r, err, sizeof err) != RG_OK) {
        CHECK(0, "create: %s", err);
        return 0;
    }
    const rg_sim *sim = rgrun_sim(r);
    while (rgs_events(sim) < events &&
           rgrun_advance(r, events - rgs_events(sim)) == RG_OK) {}
    uint64_t h = 0;
    if (rgs_events(sim) == events) {
        size_t n = (size_t)rgs_N(sim);
        rg_vec3 *x = malloc(3 * n * sizeof *x);
        if (x) {
            rgs_state(sim, x, x + n, x + 2 * n);
            double t = rgs_time(sim);
            h = 0xcbf29ce484222325ULL;
            const unsigned char *b = (const unsigned char *)x;
            for (size_t k = 0; k < 3 * n * sizeof *x; k++)
                h = (h ^ b[k]) * 0x100000001b3ULL;
            b = (const unsigned char *)&t;
            for (size_t k = 0; k < sizeof t; k++)
                h = (h ^ b[k]) * 0x100000001b3ULL;
            free(x);
        }
    }
    CHECK(h != 0, "the run ended at event %llu before %llu",
          (unsigned long long)rgs_events(sim), (unsigned long long)events);
    rgrun_destroy(r);
    return h;
}

/* Every row whose value changes the event stream, of a sheared run or of
 * a freely cooling one that rescales, is flagged RG_PARAM_TRAJECTORY (so
 * that resumes and sweeps compare it). */
static void trajectory_flags(void)
{
    rg_run_config bases[2];
    char err[300];
    base_config(&bases[0]);
    base_config(&bases[1]);
    const char *cool[][2] = {{"shear", "0"}, {"e", "0.2"}, {"phi", "0.2"},
                             {"collisions", "20"}};
    for (size_t k = 0; k < 4; k++)
        CHECK(rg_set_text(&bases[1], cool[k][0], cool[k][1], err,
                          sizeof err) == RG_OK,
              "%s", err);
    const uint64_t E = 250;
    size_t changed = 0;
    for (size_t k = 0; k < rg_param_count(); k++) {
        const rg_param *p = rg_param_at(k);
        int differs = 0;
        for (int b = 0; b < 2; b++) {
            double x;
            rg_run_config rb = bases[b];
            with_companions(&rb, p->name);
            if (other_value(p, &rb, &x) != 0) continue;
            rg_run_config c = rb;
            rg_param_store(p, &c, x);
            box_phi(&c);
            uint64_t ha = state_at(&c, E), hb = state_at(&rb, E);
            if (getenv("RGT_VERBOSE"))
                fprintf(stderr, "  %s base %d: %s\n", p->name, b,
                        ha != hb ? "changes" : "same");
            differs |= ha != hb;
        }
        CHECK(!differs || (p->flags & RG_PARAM_TRAJECTORY),
              "%s changes the event stream but is not flagged so", p->name);
        changed += (size_t)differs;
    }
    CHECK(changed >= 12, "only %zu rows change the event stream", changed);
}

static void walk(void)
{
    char tmpl[] = "/tmp/test_params.XXXXXX";
    const char *dir = mkdtemp(tmpl);
    CHECK(dir != NULL, "a temporary directory");
    if (!dir) return;
    rgsw_hooks h;
    CHECK(cli_sweep_hooks(&h) == 0, "the sweep's hooks");
    rg_run_config base;
    base_config(&base);
    size_t conflicts = 0;
    for (size_t k = 0; k < rg_param_count(); k++) {
        const rg_param *p = rg_param_at(k);
        double x;
        int changes = (p->flags & (RG_PARAM_TRAJECTORY | RG_PARAM_MEASURE)) != 0;
        rg_run_config rb = base;
        with_companions(&rb, p->name);
        if (other_value(p, &rb, &x) != 0) {
            CHECK(0, "%s: no other value to try", p->name);
            continue;
        }
        rg_run_config c = rb;
        rg_param_store(p, &c, x);
        box_phi(&c);
        char want[64], pdir[RGD_PATH], key[96], flag[80], why[600];
        rg_param_format(p, &c, want, sizeof want);
        snprintf(pdir, sizeof pdir, "%s/%s", dir, p->name);
        CHECK(mkdir(pdir, 0700) == 0, "mkdir %s", pdir);
        if (getenv("RGT_VERBOSE")) fprintf(stderr, "  walk %s = %s\n", p->name, want);
        if (run_summary(&c, pdir) != 0) continue;
        jv_object js;
        if (!rgpt_read_summary(pdir, &js)) {
            CHECK(0, "%s: no summary", p->name);
            continue;
        }
        /* every row is recorded, this one with its value */
        for (size_t j = 0; j < rg_param_count(); j++) {
            snprintf(key, sizeof key, "parameters.%s", rg_param_at(j)->name);
            CHECK(jv_get(&js, key) != NULL, "%s: no %s", p->name, key);
        }
        snprintf(key, sizeof key, "parameters.%s", p->name);
        const jv_pair *pr = jv_get(&js, key);
        CHECK(pr && strcmp(pr->text, want) == 0, "%s: recorded '%s', ran %s",
              p->name, pr ? pr->text : "(none)", want);
        if (p->key)
            CHECK(jv_get(&js, p->key) != NULL, "%s: the key %s stays",
                  p->name, p->key);
        char *argv[NBASE + NCOMP + 2];
        /* the same value agrees; another (the base run's) is a conflict
         * exactly when the row changes the run */
        int n = point_args(argv, p->name, want, flag, sizeof flag);
        why[0] = '\0';
        CHECK(h.agrees(h.ctx, n, argv, &js, why, sizeof why) == 1,
              "%s %s: refused its own point: %s", p->name, want, why);
        n = point_args(argv, p->name, NULL, flag, sizeof flag);
        why[0] = '\0';
        int agree = h.agrees(h.ctx, n, argv, &js, why, sizeof why);
        CHECK(agree == !changes, "%s: asked without %s, %s (%s)", p->name,
              want, agree ? "accepted" : "a conflict", why);
        /* (a box's side changes the phi that follows from it, the first
         * row that differs) */
        CHECK(agree || strstr(why, p->name) ||
                  (!strncmp(p->name, "box-", 4) && strstr(why, "phi")),
              "%s: the conflict names it: %s", p->name, why);
        conflicts += !agree;
        jv_free(&js);
    }
    CHECK(conflicts >= 15, "%zu rows change the run", conflicts);
    cli_sweep_hooks_free(&h);
    char cmd[RGD_PATH + 16];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK(system(cmd) == 0, "%s", cmd);
}

/* The checkpoint's configuration records (run_raw.c, format 6): every
 * row under its name; a missing record reads as the default, an unknown
 * one is refused, a row's value comes back. */
static void checkpoint_records(void)
{
    rg_run_config c;
    char err[600];
    base_config(&c);
    CHECK(rg_set(&c, "tc", 0.125, err, sizeof err) == RG_OK, "%s", err);
    rg_run *r = NULL;
    CHECK(rgrun_create(&c, &r, err, sizeof err) == RG_OK, "%s", err);
    if (!r) return;
    size_t len = rgrun_raw_size(r);
    unsigned char *blob = malloc(len), *cut = malloc(len);
    rgrun_raw_write(r, blob);
    /* the records: count at 8, then key length, key, value length, value */
    uint64_t nrec, kl, vl;
    memcpy(&nrec, blob + 8, 8);
    CHECK(nrec == rg_param_count() + 2, "%llu records",
          (unsigned long long)nrec);
    size_t at = 16, tc_at = 0, tc_end = 0;
    for (uint64_t k = 0; k < nrec; k++) {
        memcpy(&kl, blob + at, 8);
        memcpy(&vl, blob + at + 8 + kl, 8);
        if (kl == 2 && memcmp(blob + at + 8, "tc", 2) == 0)
            tc_at = at, tc_end = at + 8 + kl + 8 + vl;
        at += 8 + kl + 8 + vl;
    }
    CHECK(tc_at > 0, "no tc record");
    rg_run *b = NULL;
    CHECK(rgrun_raw_read(blob, len, &b, err, sizeof err) == RG_OK, "%s", err);
    CHECK(b && rgrun_config(b)->p.tc == 0.125, "tc read back");
    rgrun_destroy(b);
    b = NULL;
    /* without the tc record: tc takes its default */
    size_t n = 0;
    memcpy(cut, blob, tc_at);
    n = tc_at;
    memcpy(cut + n, blob + tc_end, len - tc_end);
    n += len - tc_end;
    uint64_t fewer = nrec - 1;
    memcpy(cut + 8, &fewer, 8);
    CHECK(rgrun_raw_read(cut, n, &b, err, sizeof err) == RG_OK, "%s", err);
    CHECK(b && rgrun_config(b)->p.tc == 0.0, "a missing tc is the default");
    rgrun_destroy(b);
    b = NULL;
    /* a key it does not know */
    memcpy(cut, blob, len);
    cut[tc_at + 8 + 1] = 'X';
    CHECK(rgrun_raw_read(cut, len, &b, err, sizeof err) != RG_OK &&
              strstr(err, "unknown parameter 'tX'"),
          "an unknown record: '%s'", err);
    /* the same record twice */
    memcpy(cut, blob, len);
    cut[16 + 8] = 'e';        /* the first record, "N", becomes "e" */
    CHECK(rgrun_raw_read(cut, len, &b, err, sizeof err) != RG_OK &&
              strstr(err, "twice"),
          "a record twice: '%s'", err);
    free(blob);
    free(cut);
    rgrun_destroy(r);
}

/* Every option of `roughgas run` (the registry's and the command line's
 * own) has an entry ".BI \-\-NAME ..." or ".BR \-\-NAME ..." in the man
 * page. */
static void man_page(void)
{
    char *text = NULL, err[300];
    size_t n;
    if (rgd_read("man/roughgas.1", 1 << 22, &text, &n, err, sizeof err) !=
        RG_OK)
        SKIP("%s (run from the source tree)", err);
    for (size_t k = 0; k < cli_nspecs(); k++) {
        const char *name = cli_spec_at(k)->name;
        char opt[96] = "\\-\\-", *q = opt + strlen(opt);
        for (const char *s = name; *s && q < opt + sizeof opt - 3; s++) {
            if (*s == '-') *q++ = '\\';
            *q++ = *s;
        }
        *q = '\0';
        char bi[120], br[120];
        snprintf(bi, sizeof bi, "\n.BI %s ", opt);
        snprintf(br, sizeof br, "\n.BR %s ", opt);
        CHECK(strstr(text, bi) || strstr(text, br),
              "man/roughgas.1 has no entry '.BI %s' for --%s", opt, name);
    }
    free(text);
}

/* The sweep's table takes every run option and the options a sweep adds
 * (--set): a registry grown past it would lose options from every sweep
 * without a word (rggrid_init keeps the first RGGRID_MAX_OPTS). */
static void sweep_room(void)
{
    size_t n = 0;
    const rggrid_opt *o = cli_sweep_options(&n);
    CHECK(o != NULL && n > 0, "no run options");
    CHECK(n + RGGRID_MAX_ADDED <= RGGRID_MAX_OPTS,
          "%zu run options and %d added do not fit the sweep's table of %d "
          "(raise RGGRID_MAX_OPTS in src/app/grid.h)", n, RGGRID_MAX_ADDED,
          RGGRID_MAX_OPTS);
    fprintf(stderr, "  %zu run options, room for %d\n", n, RGGRID_MAX_OPTS);
}

int main(int argc, char **argv)
{
    static const rgt_case cases[] = {
        {"defaults", defaults},
        {"sweep_room", sweep_room},
        {"set_get", set_get},
        {"walk", walk},
        {"trajectory_flags", trajectory_flags},
        {"checkpoint_records", checkpoint_records},
        {"man_page", man_page},
    };
    return rgt_main_long(argc, argv, cases, sizeof cases / sizeof cases[0],
                         NULL, 0);
}
