/*
 * cmd_sweep.c - `roughgas sweep`: a grid of runs (grid.h, sweep.h), with
 * the run command's own parser and checks handed to the library as hooks
 * (also used by `roughgas paper`).
 */

#include "cli_sweep.h"

#include <ctype.h>
#include <errno.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_opts.h"
#include "durable.h"
#include "grid.h"
#include "init.h"
#include "json.h"
#include "run.h"
#include "sweep.h"

#define MAX_TABLE ((size_t)64 << 20) /* bytes of a table file */

int cli_sweep_default_jobs(void) { return cli_cores(); }

/* ------------------------------------------------------------------ */
/* the hooks: points checked by the run command's parser               */

static rggrid_opt OPTS[CLI_MAX_OPTS];

const rggrid_opt *cli_sweep_options(size_t *n)
{
    size_t m = cli_nspecs();
    if (m > CLI_MAX_OPTS) m = CLI_MAX_OPTS;
    for (size_t k = 0; k < m; k++) {
        OPTS[k].name = cli_spec_at(k)->name;
        OPTS[k].newrun = cli_spec_at(k)->cls == CLI_NEWRUN;
    }
    *n = m;
    return OPTS;
}

/* A number of summary.json ("inf" for mu), NaN when absent. */
static double summary_number(const jv_object *js, const char *key)
{
    const jv_pair *pr = jv_get(js, key);
    if (!pr) return NAN;
    if (pr->kind == JV_STRING && strcmp(pr->text, "inf") == 0) return HUGE_VAL;
    return pr->kind == JV_NUMBER ? strtod(pr->text, NULL) : (double)NAN;
}

/* The species table of the point (o) against the summary's "species" and
 * "pairs": 1 when they agree, else 0 with the first difference. */
static int species_agree(const jv_object *js, const cli_run_opts *o,
                         char *why, size_t len)
{
    const rg_run_config *c = &o->c;
    int nsum = 0;
    for (size_t k = 0; k < js->n; k++) {
        const char *key = js->pair[k].key, *dot;
        if (strncmp(key, "species.", 8) == 0 && (dot = strrchr(key, '.')) &&
            strcmp(dot, ".index") == 0)
            nsum++;
    }
    if (nsum != c->nspecies) {
        snprintf(why, len, "its summary.json has %d species, the point %d",
                 nsum, c->nspecies);
        return 0;
    }
    if (c->nspecies == 0) return 1;
    int counts[RG_SPECIES_MAX];
    char err[300];
    if (rgs_mixture_counts(&c->mix, c->p.N, counts, err, sizeof err) != 0)
        return 1; /* the run's checks say why */
    for (int a = 0; a < c->nspecies; a++) {
        const rg_species *sp = &c->mix.sp[a];
        const char *keys[] = {"N", "diameter", "mass", "kappa"};
        double want[] = {counts[a], sp->diameter, sp->mass, sp->kappa};
        for (int k = 0; k < 4; k++) {
            char key[128];
            snprintf(key, sizeof key, "species.%s.%s", c->species_name[a],
                     keys[k]);
            double have = summary_number(js, key);
            if (have == want[k]) continue;
            snprintf(why, len, "its summary.json has %s = %.17g, the point "
                     "%.17g", key, have, want[k]);
            return 0;
        }
        for (int b = a; b < c->nspecies; b++) {
            const rg_contact *ct = &c->mix.pair[a][b];
            const char *pk[] = {"e", "beta", "mu"};
            double pw[] = {ct->e, ct->beta, ct->mu};
            for (int k = 0; k < 3; k++) {
                char key[160];
                snprintf(key, sizeof key, "pairs.%s-%s.%s", c->species_name[a],
                         c->species_name[b], pk[k]);
                double have = summary_number(js, key);
                if (have == pw[k]) continue;
                snprintf(why, len, "its summary.json has %s = %.17g, the "
                         "point %.17g", key, have, pw[k]);
                return 0;
            }
        }
    }
    return 1;
}

/* The value summary.json records of registry row p as text: its
 * "parameters" entry, else (a summary written before that object) its
 * top-level key, mu without one being inf; NULL when it records none. */
static const char *summary_value(const jv_object *js, const rg_param *p)
{
    char key[96];
    snprintf(key, sizeof key, "parameters.%s", p->name);
    const jv_pair *pr = jv_get(js, key);
    if (!pr && p->key) pr = jv_get(js, p->key);
    if (!pr) return strcmp(p->name, "mu") == 0 && !jv_get(js, "parameters.N")
                        ? "inf"
                        : NULL;
    if (pr->kind == JV_NUMBER) return pr->text;
    return pr->kind == JV_STRING && (strcmp(pr->text, "inf") == 0 ||
                                     strcmp(pr->text, "same") == 0)
               ? pr->text
               : NULL;
}

/* The point (o) against a complete point's summary: every registry row
 * that changes the trajectory or the measurement, and the species table.
 * 1 when they agree, else 0 with the first difference. */
static int summary_agrees(const jv_object *js, const cli_run_opts *o,
                          char *why, size_t len)
{
    /* with --from, the species come from the file too */
    if (!o->from && !species_agree(js, o, why, len)) return 0;
    for (size_t k = 0; k < rg_param_count(); k++) {
        const rg_param *p = rg_param_at(k);
        if (!(p->flags & (RG_PARAM_TRAJECTORY | RG_PARAM_MEASURE))) continue;
        /* with --from, N, phi and T0 come from the file */
        if (o->from && (strcmp(p->name, "N") == 0 ||
                        strcmp(p->name, "phi") == 0 ||
                        strcmp(p->name, "T0") == 0))
            continue;
        const char *have = summary_value(js, p);
        if (!have) continue; /* not recorded: nothing to compare */
        char want[64];
        rg_param_format(p, &o->c, want, sizeof want);
        if (strcmp(want, have) == 0) continue;
        char *ew, *eh; /* the same number written two ways */
        if (p->type == RG_PARAM_DOUBLE && strtod(want, &ew) == strtod(have, &eh) &&
            ew != want && *ew == '\0' && eh != have && *eh == '\0')
            continue;
        snprintf(why, len, "its summary.json has %s = %s, the sweep asks "
                 "--%s %s", p->name, have, p->name, want);
        return 0;
    }
    return 1;
}

static rg_status hook_parse(void *ctx, int argc, char **argv, int *N,
                            char *err, size_t len)
{
    cli_run_opts *o = ctx;
    err[0] = '\0';
    rg_status st = cli_opts_parse_point(argc, argv, o, err, len);
    if (st != RG_OK) return st;
    *N = o->c.p.N;
    return RG_OK;
}

/* What rgrun_create would find only after allocating N spheres, and the
 * run's own checks, on the point parsed last. */
static rg_status hook_check(void *ctx, const char *name, char *err,
                            size_t len)
{
    cli_run_opts *o = ctx;
    char why[600];
    if (rgrun_config_check(&o->c, why, sizeof why) != RG_OK) {
        snprintf(err, len, "point %s: %s", name, why);
        return RG_ERR_PARAM;
    }
    if (!o->from && o->c.p.phi > rgi_phi_max(o->c.p.N) * (1.0 + 1e-9)) {
        snprintf(err, len,
                 "point %s: phi = %g is above what the initialiser reaches "
                 "for N = %d (at most %.4f)",
                 name, o->c.p.phi, o->c.p.N, rgi_phi_max(o->c.p.N));
        return RG_ERR_PARAM;
    }
    if (o->from && access(o->from, R_OK) != 0) {
        snprintf(err, len, "point %s: --from %.1000s: %s", name, o->from,
                 strerror(errno));
        return RG_ERR_PARAM;
    }
    return RG_OK;
}

static int hook_agrees(void *ctx, int argc, char **argv,
                       const jv_object *js, char *why, size_t len)
{
    cli_run_opts *o = ctx;
    /* the point parsed before (the checks); the comparison is skipped
     * quietly should it not parse here */
    char err[8800];
    if (cli_opts_parse_point(argc, argv, o, err, sizeof err) != RG_OK ||
        o->help)
        return 1;
    return summary_agrees(js, o, why, len);
}

static void hook_note(void *ctx, const char *text)
{
    (void)ctx;
    fprintf(stderr, "roughgas sweep: %s\n", text);
}

static void hook_plan(void *ctx, size_t index, const char *name,
                      const char *state)
{
    (void)ctx;
    if (!name) printf("index\tname\tstate\n");
    else printf("%zu\t%s\t%s\n", index, name, state);
}

int cli_sweep_hooks(rgsw_hooks *h)
{
    memset(h, 0, sizeof *h);
    cli_run_opts *o = malloc(sizeof *o);
    if (!o) return -1;
    h->ctx = o;
    h->parse = hook_parse;
    h->check = hook_check;
    h->agrees = hook_agrees;
    h->lock = cli_lock_file;
    h->wall = cli_wall_seconds;
    h->note = hook_note;
    h->plan = hook_plan;
    return 0;
}

void cli_sweep_hooks_free(rgsw_hooks *h)
{
    free(h->ctx);
    h->ctx = NULL;
}

/* ------------------------------------------------------------------ */
/* roughgas sweep                                                      */

static void sweep_help(FILE *f)
{
    fprintf(f,
            "usage: roughgas sweep [CONFIG.ini] --out DIR [--table FILE]\n"
            "                      [--OPTION V1,V2,...]... [--jobs J] "
            "[--shard K/M]\n"
            "                      [--progress-every S] [--quiet] "
            "[--dry-run]\n\n"
            "Runs `roughgas run` once per point of a grid, J points at a time, "
            "each in its\nown directory DIR/<name>. The points: the rows of "
            "the table FILE times the\nCartesian product of the run options "
            "given as comma-separated lists\n(--e 0.9,0.7 --beta 0,0.5); every "
            "other run option (and CONFIG.ini) goes to\nevery point "
            "unchanged. A point's name is N and each option that varies with "
            "its\nvalue, e.g. N8000_e0.9_beta0.5_seed2 (characters other than "
            "letters, digits and\n. + - become '-'). One species' or pair's "
            "parameter is an axis too:\n--species.big.mass 1,2,4,8 or "
            "--pair.small-big.e 0.8,0.9 over the species table\nof --species "
            "(with '/' between species) or CONFIG.ini (docs/sweep.md).\n\n"
            "Complete points (DIR/<name>/summary.json) are skipped, so after "
            "a kill or a stop\nthe same command runs only what is missing: an "
            "interrupted point continues from\nits checkpoint, one without a "
            "checkpoint runs again. DIR/sweep.tsv lists every\npoint and its "
            "parameters; each point's stdout and stderr are kept in "
            "run.out\nand run.err. Progress goes to stderr.\n\n"
            "options:\n"
            "  --out DIR           the sweep's directory (required)\n"
            "  --table FILE        points from a table: a header line of run "
            "option names\n"
            "                      (N e beta seed ...), then one row of values "
            "per point;\n"
            "                      blanks or tabs between fields, '#' lines "
            "ignored\n"
            "  --OPTION V1,V2,...  any run option (roughgas run --help) as a "
            "list\n"
            "  --name-by A,B,...   only these options name a point (default: "
            "every option\n"
            "                      that varies); the names must stay "
            "distinct\n"
            "  --jobs J            points at a time, 1..4096 (default: the "
            "CPUs available, %d)\n"
            "  --shard K/M         run only the points i (0-based, in "
            "DIR/sweep.tsv order)\n"
            "                      with i %% M = K - 1, 1 <= K <= M; e.g. "
            "one Slurm array task\n"
            "  --progress-every S  seconds between progress lines, 1..3600 "
            "(default 10)\n"
            "  --quiet             on stderr only failures and stops (no "
            "progress)\n"
            "  --dry-run           list this shard's points and their states "
            "on stdout\n"
            "                      (new, rerun, resume, complete, conflict); "
            "run nothing\n"
            "  --help              this text\n\n"
            "Not accepted: --resume and --force (the sweep decides). A point "
            "that is complete\nbut was run with other parameters is a "
            "conflict: reported as failed, left alone.\nSIGINT or SIGTERM "
            "stops the running points cleanly (checkpoints) and starts no\n"
            "more. Exit status: 0 every point complete, 1 some point failed, "
            "2 bad input\n(nothing run), 128 + signal when stopped. See "
            "docs/sweep.md.\n",
            cli_sweep_default_jobs());
}

static const char *opt_value(int argc, char **argv, int *a, const char *eq,
                             const char *name)
{
    if (eq) return eq + 1;
    if (*a + 1 >= argc || strncmp(argv[*a + 1], "--", 2) == 0) {
        cli_error("option '--%s' needs a value (see roughgas sweep --help)",
                  name);
        return NULL;
    }
    return argv[++*a];
}
static int all_digits(const char *s, size_t n)
{
    if (n == 0 || n > 9) return 0;
    for (size_t k = 0; k < n; k++)
        if (!isdigit((unsigned char)s[k])) return 0;
    return 1;
}
static int parse_shard(const char *s, long *k, long *m)
{
    const char *slash = strchr(s, '/');
    if (!slash || !all_digits(s, (size_t)(slash - s)) ||
        !all_digits(slash + 1, strlen(slash + 1)))
        return -1;
    *k = strtol(s, NULL, 10);
    *m = strtol(slash + 1, NULL, 10);
    return *k >= 1 && *k <= *m ? 0 : -1;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* The --species.NAME.KEY and --pair.A-B.KEY options of argv as grid
 * options after the run's, sorted by name (so that the points' order and
 * names do not depend on the order of the command's options); 0, or 2
 * after printing. */
static int add_set_options(rggrid *g, int argc, char **argv)
{
    char *names[RGGRID_MAX_ADDED + 1];
    int n = 0;
    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (strncmp(arg, "--", 2) != 0) continue;
        char name[RGGRID_ADDED_NAME];
        const char *eq = strchr(arg + 2, '=');
        size_t nl = eq ? (size_t)(eq - arg - 2) : strlen(arg + 2);
        if (nl >= sizeof name) continue; /* refused later as unknown */
        memcpy(name, arg + 2, nl);
        name[nl] = '\0';
        if (!cli_is_set_option(name)) continue;
        if (n == RGGRID_MAX_ADDED) {
            cli_error("--%s: at most %d --species.NAME.KEY and --pair.A-B.KEY "
                      "options", name, RGGRID_MAX_ADDED);
            for (int k = 0; k < n; k++) free(names[k]);
            return 2;
        }
        if (!(names[n++] = strdup(name))) {
            cli_error("out of memory");
            for (int k = 0; k < n - 1; k++) free(names[k]);
            return 2;
        }
    }
    qsort(names, (size_t)n, sizeof *names, cmp_str);
    int rc = 0;
    char err[300];
    for (int k = 0; k < n; k++) {
        if (!rc && rggrid_add_opt(g, names[k], 1, err, sizeof err) ==
                       (size_t)-1) {
            cli_error("%s", err);
            rc = 2;
        }
        free(names[k]);
    }
    g->extra = cli_is_set_option;
    return rc;
}

/* A run option's list (--e 0.9,0.7) into g; 0, or 2 after printing. */
static int run_option(rggrid *g, int argc, char **argv, int *a,
                      const char *name, const char *eq)
{
    const char *v;
    size_t k = rggrid_opt_index(g, name);
    if (k == (size_t)-1) {
        cli_error("unknown option '--%s' (neither a sweep option nor "
                  "a run option: see roughgas sweep --help)",
                  name);
        return 2;
    }
    if (rggrid_refused(name)) {
        cli_error("%s", rggrid_refused(name));
        return 2;
    }
    const cli_spec *sp = k < cli_nspecs() ? cli_spec_at(k) : NULL;
    if (eq)
        v = eq + 1;
    else if (sp && sp->type == CLI_BOOL &&
             (*a + 1 >= argc || argv[*a + 1][0] == '-'))
        v = "1"; /* a bare switch, as in roughgas run */
    else if (!(v = opt_value(argc, argv, a, eq, name)))
        return 2;
    if (g->text[k]) {
        cli_error("option '--%s' is given twice (give one list: "
                  "--%s A,B)",
                  name, name);
        return 2;
    }
    g->text[k] = v;
    return 0;
}

/* What `roughgas sweep` was given besides the grid. */
typedef struct {
    const char *dir, *table;
    long jobs, shard_k, shard_m;
    long long every;
    int quiet, dry;
} sweep_args;

/* One option --name (eq: its "=value", or NULL) at argv[*a]: a sweep
 * option into w, else a run option's list into g; 0, or 2 after
 * printing. */
static int sweep_option(rggrid *g, sweep_args *w, int argc, char **argv,
                        int *a, const char *name, const char *eq)
{
    char err[2048];
    const char *v;
    if (strcmp(name, "quiet") == 0 || strcmp(name, "dry-run") == 0) {
        if (eq) {
            cli_error("option '--%s' takes no value", name);
            return 2;
        }
        if (name[0] == 'q') w->quiet = 1;
        else w->dry = 1;
    } else if (strcmp(name, "out") == 0) {
        if (!(v = opt_value(argc, argv, a, eq, name))) return 2;
        if (!v[0]) {
            cli_error("--out: an empty directory name");
            return 2;
        }
        w->dir = v;
    } else if (strcmp(name, "table") == 0) {
        if (!(v = opt_value(argc, argv, a, eq, name))) return 2;
        w->table = v;
    } else if (strcmp(name, "name-by") == 0) {
        if (!(v = opt_value(argc, argv, a, eq, name))) return 2;
        if (rggrid_name_by(g, v, err, sizeof err) != RG_OK) {
            cli_error("%s", err);
            return 2;
        }
    } else if (strcmp(name, "jobs") == 0) {
        long long j;
        if (!(v = opt_value(argc, argv, a, eq, name))) return 2;
        if (cli_parse_long(v, &j) != 0 || j < 1 || j > 4096) {
            cli_error("--jobs %.100s: need an integer in 1..4096", v);
            return 2;
        }
        w->jobs = (long)j;
    } else if (strcmp(name, "progress-every") == 0) {
        if (!(v = opt_value(argc, argv, a, eq, name))) return 2;
        if (cli_parse_long(v, &w->every) != 0 || w->every < 1 ||
            w->every > 3600) {
            cli_error("--progress-every %.100s: need seconds in 1..3600", v);
            return 2;
        }
    } else if (strcmp(name, "shard") == 0) {
        if (!(v = opt_value(argc, argv, a, eq, name))) return 2;
        if (parse_shard(v, &w->shard_k, &w->shard_m) != 0) {
            cli_error("--shard %.100s: need K/M with integers 1 <= K <= M "
                      "(this is part K of M, e.g. --shard 1/4)",
                      v);
            return 2;
        }
    } else {
        return run_option(g, argc, argv, a, name, eq);
    }
    return 0;
}

int cli_sweep(int argc, char **argv)
{
    size_t nopt;
    const rggrid_opt *opts = cli_sweep_options(&nopt);
    rggrid g;
    rggrid_init(&g, opts, nopt);
    if (add_set_options(&g, argc, argv) != 0) return 2;
    sweep_args w = {NULL, NULL, 0, 1, 1, 10, 0, 0};
    char err[2048];

    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            sweep_help(stdout);
            return 0;
        }
        if (arg[0] != '-' || arg[1] == '\0') {
            if (g.config || access(arg, R_OK) != 0) {
                cli_error("unexpected argument '%.200s': %s (list items are "
                          "separated by commas, without spaces: --e 0.9,0.7)",
                          arg,
                          g.config ? "a second config file"
                                   : "not a readable config file");
                return 2;
            }
            g.config = arg;
            continue;
        }
        if (arg[1] != '-') {
            cli_error("unknown option '%.100s' (see roughgas sweep --help)",
                      arg);
            return 2;
        }
        char name[64];
        const char *eq = strchr(arg + 2, '=');
        size_t nlen = eq ? (size_t)(eq - arg - 2) : strlen(arg + 2);
        if (nlen >= sizeof name) nlen = sizeof name - 1;
        memcpy(name, arg + 2, nlen);
        name[nlen] = '\0';
        if (sweep_option(&g, &w, argc, argv, &a, name, eq) != 0) return 2;
    }
    if (!w.dir) {
        cli_error("sweep: --out DIR is required (each point runs in "
                  "DIR/<name>)");
        return 2;
    }
    int rc = 2;
    rg_status st = rggrid_split_lists(&g, err, sizeof err);
    if (st == RG_OK && w.table) {
        char *text = NULL;
        size_t n = 0;
        st = rgd_read(w.table, MAX_TABLE, &text, &n, err, sizeof err);
        if (st == RG_OK)
            st = rggrid_table(&g, w.table, text, n, err, sizeof err);
        else if (st != RG_ERR_NOMEM) {
            char why[sizeof err];
            snprintf(why, sizeof why, "%s", err);
            snprintf(err, sizeof err, "--table: %.2000s", why);
        }
    }
    if (st != RG_OK) {
        cli_error("%s", err);
        rc = st == RG_ERR_NOMEM ? 1 : 2;
    } else {
        rc = cli_sweep_run(&g, w.dir,
                           w.jobs > 0 ? (int)w.jobs : cli_sweep_default_jobs(),
                           w.shard_k, w.shard_m, (double)w.every, w.quiet,
                           w.dry);
    }
    rggrid_free(&g);
    return rc;
}

int cli_sweep_run(rggrid *g, const char *dir, int jobs, long shard_k,
                  long shard_m, double every, int quiet, int dry)
{
    char err[2048] = "";
    rgsw_hooks h;
    if (cli_sweep_hooks(&h) != 0) {
        cli_error("out of memory");
        return 1;
    }
    rgsw_spec s = {g, dir, "/proc/self/exe", jobs, shard_k, shard_m,
                   every, quiet, dry};
    rgsw_result res;
    rg_status st = rgsw_run(&s, &h, &res, err, sizeof err);
    cli_sweep_hooks_free(&h);
    if (st != RG_OK && err[0]) cli_error("%s", err);
    if (st == RG_OK && dry) return fflush(stdout) == 0 ? 0 : 1;
    if (st == RG_ERR_NOMEM) return 1;
    return rgsw_exit_status(st, &res);
}
