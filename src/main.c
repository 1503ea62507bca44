/*
 * main.c - the roughgas command line: `roughgas run`, `roughgas bench`.
 *
 * Parses options (flags override an INI file given as a plain argument),
 * validates them all before any work starts, runs with progress on stderr,
 * and writes the run directory. Exit status: 0 success, 1 a failure while
 * running or writing, 2 bad input.
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#include <ini.h>

#include "cli.h"
#include "output.h"
#include "run.h"

/* ------------------------------------------------------------------ */
/* small helpers                                                       */

void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("roughgas: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

double cli_cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double cli_wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cli_parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(x)) return -1;
    *out = x;
    return 0;
}

int cli_parse_long(const char *s, long long *out)
{
    char *end;
    errno = 0;
    long long x = strtoll(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE) return -1;
    *out = x;
    return 0;
}

/* ------------------------------------------------------------------ */
/* run options                                                         */

typedef enum { OPT_INT, OPT_U64, OPT_DOUBLE, OPT_BOOL, OPT_STRING } opt_type;

typedef struct {
    rg_run_config c;
    const char *out; /* run directory, NULL: a fresh one under roughgas-runs */
    int force;       /* replace the files of an existing directory */
    int quiet;       /* no progress */
    int progress_every; /* seconds between plain progress lines */
    char out_buf[4096];
} run_opts;

typedef struct {
    const char *name;  /* flag without the dashes, also the INI key */
    opt_type type;
    size_t offset;     /* into run_opts */
    const char *help;  /* unit, range and default */
} opt_spec;

#define OFF(field) offsetof(run_opts, field)
static const opt_spec run_specs[] = {
    {"N", OPT_INT, OFF(c.p.N), "number of spheres, >= 2 (default 8000)"},
    {"phi", OPT_DOUBLE, OFF(c.p.phi),
     "volume fraction N (pi/6) d^3 / L^3, 0 < phi < 0.74 (default 0.01)"},
    {"e", OPT_DOUBLE, OFF(c.p.e),
     "normal restitution coefficient, 0..1 (default 0.9)"},
    {"beta", OPT_DOUBLE, OFF(c.p.beta),
     "tangential restitution, -1 smooth .. +1 perfectly rough (default 0)"},
    {"kappa", OPT_DOUBLE, OFF(c.p.kappa),
     "reduced moment of inertia 4 I / (m d^2), 0 < kappa <= 2/3 "
     "(default 0.4, a solid sphere)"},
    {"shear", OPT_DOUBLE, OFF(c.p.shear),
     "shear rate gamma_dot in the chosen time unit, >= 0; 0: periodic box, "
     "free cooling (default 1)"},
    {"seed", OPT_U64, OFF(c.p.seed),
     "random seed of the initial state, 0..2^64-1 (default 1)"},
    {"T0", OPT_DOUBLE, OFF(c.p.T0),
     "initial temperature (translational and rotational), in m (gamma_dot "
     "d)^2, > 0 (default 1)"},
    {"warmup", OPT_DOUBLE, OFF(c.warmup),
     "collisions per particle discarded before measuring, >= 0 (default "
     "200)"},
    {"collisions", OPT_DOUBLE, OFF(c.collisions),
     "collisions per particle measured, > 0 (default 1000)"},
    {"sample-every", OPT_DOUBLE, OFF(c.sample_every),
     "collisions per particle between samples, > 0 (default 1)"},
    {"rescale", OPT_BOOL, OFF(c.rescale),
     "free cooling only: rescale v, spins and clock when T < T0/4, 0 or 1 "
     "(default 1)"},
    {"cell", OPT_DOUBLE, OFF(c.p.cell),
     "minimum cell width in d, >= 1; 0 chooses from phi (default 0)"},
    {"profile-bins", OPT_INT, OFF(c.profile_bins),
     "slabs of y for the mean velocity profile, 2..10000 (default 10)"},
    {"out", OPT_STRING, OFF(out),
     "run directory (default: a new roughgas-runs/run-NNN)"},
    {"force", OPT_BOOL, OFF(force),
     "write into an existing run directory, 0 or 1 (default 0; --force "
     "alone means 1)"},
    {"quiet", OPT_BOOL, OFF(quiet), "no progress on stderr (default 0)"},
    {"progress-every", OPT_INT, OFF(progress_every),
     "seconds between progress lines when stderr is not a terminal, 1..3600 "
     "(default 5)"},
};
#define NSPEC (sizeof run_specs / sizeof run_specs[0])

static const opt_spec *find_spec(const char *name)
{
    for (size_t k = 0; k < NSPEC; k++)
        if (strcmp(run_specs[k].name, name) == 0) return &run_specs[k];
    return NULL;
}

/* Set one option from its text; 0, or -1 after printing the problem. */
static int set_option(run_opts *o, const opt_spec *sp, const char *val,
                      const char *where)
{
    char *base = (char *)o + sp->offset;
    double x;
    long long k;
    switch (sp->type) {
    case OPT_DOUBLE:
        if (cli_parse_double(val, &x) != 0) {
            cli_error("%s%s: '%s' is not a number (%s)", where, sp->name, val,
                      sp->help);
            return -1;
        }
        *(double *)base = x;
        return 0;
    case OPT_INT:
        if (cli_parse_long(val, &k) != 0 || k < -2147483647 || k > 2147483647) {
            cli_error("%s%s: '%s' is not an integer (%s)", where, sp->name, val,
                      sp->help);
            return -1;
        }
        *(int *)base = (int)k;
        return 0;
    case OPT_U64: {
        char *end;
        errno = 0;
        if (val[0] == '-' || val[0] == '\0') goto bad_u64;
        unsigned long long u = strtoull(val, &end, 10);
        if (*end != '\0' || errno == ERANGE) goto bad_u64;
        *(uint64_t *)base = (uint64_t)u;
        return 0;
    bad_u64:
        cli_error("%s%s: '%s' is not an integer in 0..2^64-1", where, sp->name,
                  val);
        return -1;
    }
    case OPT_BOOL:
        if (strcmp(val, "1") == 0 || strcmp(val, "true") == 0 ||
            strcmp(val, "yes") == 0)
            *(int *)base = 1;
        else if (strcmp(val, "0") == 0 || strcmp(val, "false") == 0 ||
                 strcmp(val, "no") == 0)
            *(int *)base = 0;
        else {
            cli_error("%s%s: '%s' is not 0 or 1", where, sp->name, val);
            return -1;
        }
        return 0;
    case OPT_STRING:
        if (val[0] == '\0') {
            cli_error("%s%s: empty value", where, sp->name);
            return -1;
        }
        *(const char **)base = val;
        return 0;
    }
    return -1;
}

typedef struct {
    run_opts *o;
    const char *file;
    int failed;
    char keep[64][4096]; /* string values must outlive the parser */
    int nkeep;
} ini_ctx;

static int config_handler(void *user, const char *section, const char *name,
                          const char *value)
{
    ini_ctx *ctx = user;
    char where[4200];
    snprintf(where, sizeof where, "%s: ", ctx->file);
    if (section[0] != '\0' && strcmp(section, "run") != 0) {
        cli_error("%sunknown section [%s] (only [run] is read)", where,
                  section);
        ctx->failed = 1;
        return 0;
    }
    const opt_spec *sp = find_spec(name);
    if (!sp) {
        cli_error("%sunknown key '%s' (see roughgas run --help)", where, name);
        ctx->failed = 1;
        return 0;
    }
    if (sp->type == OPT_STRING) {
        if (ctx->nkeep >= 64) return 0;
        snprintf(ctx->keep[ctx->nkeep], sizeof ctx->keep[0], "%s", value);
        value = ctx->keep[ctx->nkeep++];
    }
    if (set_option(ctx->o, sp, value, where) != 0) {
        ctx->failed = 1;
        return 0;
    }
    return 1;
}

static void run_help(FILE *f)
{
    fprintf(f,
            "usage: roughgas run [CONFIG.ini] [--option value ...]\n\n"
            "Simulates N rough inelastic hard spheres (d = m = 1) in uniform "
            "shear flow\n(Lees-Edwards boundaries; flow x, gradient y, "
            "vorticity z) or, with --shear 0,\nfree cooling in a periodic "
            "box. Collisions per particle count each collision\nfor both "
            "partners (2 x binary collisions / N). Options given as flags "
            "override\nthose of CONFIG.ini (keys as the flag names, in no "
            "section or in [run]).\n\noptions:\n");
    for (size_t k = 0; k < NSPEC; k++)
        fprintf(f, "  --%-15s %s\n", run_specs[k].name, run_specs[k].help);
    fprintf(f,
            "  --help            this text\n\n"
            "Writes into the run directory: summary.json (parameters, counts, "
            "times,\naverages with errors), timeseries.tsv, profile.tsv and "
            "final.xyz (extended\nXYZ). Progress goes to stderr.\n");
}

static void main_help(FILE *f)
{
    fprintf(f,
            "roughgas %s - event-driven simulation of rough inelastic hard "
            "spheres\n\n"
            "usage: roughgas COMMAND [options]\n\n"
            "commands:\n"
            "  run      a sheared (or freely cooling) run; roughgas run --help\n"
            "  bench    speed benchmark of fixed cases; roughgas bench --help\n"
            "  help     this text\n\n"
            "options:\n"
            "  --help      this text\n"
            "  --version   print the version\n",
            RG_VERSION);
}

/* Parse `run` arguments into o; returns 0, 1 for --help, -1 on bad input. */
static int parse_run(int argc, char **argv, run_opts *o, ini_ctx *ctx)
{
    memset(o, 0, sizeof *o);
    rgrun_config_default(&o->c);
    o->progress_every = 5;
    /* the INI file first, so that flags override it */
    const char *config = NULL;
    for (int a = 0; a < argc; a++) {
        if (strcmp(argv[a], "--help") == 0 || strcmp(argv[a], "-h") == 0)
            return 1;
        if (argv[a][0] == '-' && argv[a][1] == '-') {
            char name[64];
            const char *eq = strchr(argv[a] + 2, '=');
            size_t nlen = eq ? (size_t)(eq - argv[a] - 2) : strlen(argv[a] + 2);
            if (nlen >= sizeof name) nlen = sizeof name - 1;
            memcpy(name, argv[a] + 2, nlen);
            name[nlen] = '\0';
            const opt_spec *sp = find_spec(name);
            if (!sp) {
                cli_error("unknown option '--%s' (see roughgas run --help)",
                          name);
                return -1;
            }
            if (!eq && !(sp->type == OPT_BOOL &&
                         (a + 1 >= argc || argv[a + 1][0] == '-')))
                a++; /* skip its value */
            continue;
        }
        if (config) {
            cli_error("unexpected argument '%s' (one config file at most)",
                      argv[a]);
            return -1;
        }
        config = argv[a];
    }
    if (config) {
        memset(ctx, 0, sizeof *ctx);
        ctx->o = o;
        ctx->file = config;
        int rc = ini_parse(config, config_handler, ctx);
        if (rc < 0) {
            cli_error("cannot read config file %s: %s", config,
                      strerror(errno));
            return -1;
        }
        if (ctx->failed) return -1;
        if (rc > 0) {
            cli_error("%s:%d: malformed line", config, rc);
            return -1;
        }
    }
    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (!(arg[0] == '-' && arg[1] == '-')) {
            if (arg[0] == '-') {
                cli_error("unknown option '%s' (see roughgas run --help)", arg);
                return -1;
            }
            continue; /* the config file */
        }
        char name[64];
        const char *val = NULL, *eq = strchr(arg + 2, '=');
        size_t nlen = eq ? (size_t)(eq - arg - 2) : strlen(arg + 2);
        if (nlen >= sizeof name) nlen = sizeof name - 1;
        memcpy(name, arg + 2, nlen);
        name[nlen] = '\0';
        const opt_spec *sp = find_spec(name);
        if (!sp) {
            cli_error("unknown option '--%s' (see roughgas run --help)", name);
            return -1;
        }
        if (eq)
            val = eq + 1;
        else if (sp->type == OPT_BOOL &&
                 (a + 1 >= argc || argv[a + 1][0] == '-'))
            val = "1"; /* a bare switch */
        else if (a + 1 < argc)
            val = argv[++a];
        else {
            cli_error("option '--%s' needs a value (%s)", name, sp->help);
            return -1;
        }
        if (set_option(o, sp, val, "--") != 0) return -1;
    }
    if (o->progress_every < 1 || o->progress_every > 3600) {
        cli_error("progress-every = %d is out of range: need 1..3600",
                  o->progress_every);
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------ */
/* the run directory                                                   */

static int mkdir_p(const char *path)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
            *p = '/';
        }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
    return 0;
}

static int prepare_out(run_opts *o)
{
    if (!o->out) {
        if (mkdir_p("roughgas-runs") != 0) {
            cli_error("cannot create roughgas-runs: %s", strerror(errno));
            return -1;
        }
        for (int k = 1; k < 100000; k++) {
            snprintf(o->out_buf, sizeof o->out_buf, "roughgas-runs/run-%03d", k);
            if (mkdir(o->out_buf, 0777) == 0) {
                o->out = o->out_buf;
                return 0;
            }
            if (errno != EEXIST) break;
        }
        cli_error("cannot create a run directory under roughgas-runs: %s",
                  strerror(errno));
        return -1;
    }
    struct stat st;
    if (stat(o->out, &st) == 0) {
        if (!S_ISDIR(st.st_mode)) {
            cli_error("output %s exists and is not a directory", o->out);
            return -1;
        }
        if (!o->force) {
            cli_error("output directory %s exists: choose another --out or "
                      "pass --force to replace its files",
                      o->out);
            return -1;
        }
        if (access(o->out, W_OK) != 0) {
            cli_error("output directory %s is not writable", o->out);
            return -1;
        }
        return 0;
    }
    if (mkdir_p(o->out) != 0) {
        cli_error("cannot create output directory %s: %s", o->out,
                  strerror(errno));
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------ */
/* progress                                                            */

static void format_hms(double s, char *buf, size_t len)
{
    if (!isfinite(s) || s < 0) {
        snprintf(buf, len, "?");
        return;
    }
    long t = (long)(s + 0.5);
    if (t >= 3600)
        snprintf(buf, len, "%ldh%02ldm", t / 3600, (t / 60) % 60);
    else
        snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
}

static void show_progress(const rg_run *run, double t0_wall, double cpu0,
                          int tty, int final)
{
    size_t n;
    const rg_sample *s = rgrun_samples(run, &n);
    const rg_obs *o = &s[n - 1].o;
    double cpp = rgrun_cpp(run), total = rgrun_cpp_total(run);
    double wall = cli_wall_seconds() - t0_wall;
    double cpu = cli_cpu_seconds() - cpu0;
    double rate = cpu > 0 ? (double)rgs_collisions(rgrun_sim(run)) / cpu : 0;
    double frac = total > 0 ? cpp / total : 1;
    if (frac > 1) frac = 1;
    char eta[32];
    format_hms(frac > 0 ? wall * (1 - frac) / frac : (double)NAN, eta,
               sizeof eta);
    const char *stage = cpp < rgrun_config(run)->warmup ? "warm-up" : "measure";
    if (tty) {
        char bar[21];
        int fill = (int)(frac * 20);
        for (int k = 0; k < 20; k++) bar[k] = k < fill ? '#' : '.';
        bar[20] = '\0';
        fprintf(stderr,
                "\r[%s] %5.1f%% %s cpp %.0f/%.0f T %.4g theta %.4g Lambda "
                "%.3f %.3g coll/s left %s   ",
                bar, 100 * frac, stage, cpp, total, o->T, o->theta, o->Lambda,
                rate, eta);
        if (final) fputc('\n', stderr);
    } else {
        fprintf(stderr,
                "progress: %s cpp %.1f/%.0f (%.1f%%) T %.6g theta %.6g Lambda "
                "%.4f coll/s %.4g left %s\n",
                stage, cpp, total, 100 * frac, o->T, o->theta, o->Lambda, rate,
                eta);
    }
    fflush(stderr);
}

/* ------------------------------------------------------------------ */
/* roughgas run                                                        */

static int cmd_run(int argc, char **argv)
{
    static run_opts o;
    static ini_ctx ctx;
    char err[512];
    int rc = parse_run(argc, argv, &o, &ctx);
    if (rc == 1) {
        run_help(stdout);
        return 0;
    }
    if (rc != 0) return 2;
    if (rgrun_config_check(&o.c, err, sizeof err) != RG_OK) {
        cli_error("%s", err);
        return 2;
    }
    double t0 = cli_wall_seconds(), cpu0 = cli_cpu_seconds();
    rg_run *run = NULL;
    rg_status st = rgrun_create(&o.c, &run, err, sizeof err);
    if (st != RG_OK) {
        cli_error("%s", err);
        return st == RG_ERR_NOMEM ? 1 : 2;
    }
    if (prepare_out(&o) != 0) {
        rgrun_destroy(run);
        return 2;
    }
    const rg_params *p = &o.c.p;
    int tty = isatty(STDERR_FILENO);
    if (!o.quiet)
        fprintf(stderr,
                "roughgas %s: N %d phi %g e %g beta %g kappa %g shear %g seed "
                "%" PRIu64 " | L %.4g, %d^3 cells | warm-up %g + %g "
                "collisions per particle -> %s\n",
                RG_VERSION, p->N, p->phi, p->e, p->beta, p->kappa, p->shear,
                p->seed, rgs_L(rgrun_sim(run)),
                rgs_cells_per_side(rgrun_sim(run)), o.c.warmup, o.c.collisions,
                o.out);
    double last = cli_wall_seconds();
    double every = tty ? 0.25 : (double)o.progress_every;
    for (;;) {
        st = rgrun_advance(run, 1u << 16);
        if (st != RG_OK) break;
        double now = cli_wall_seconds();
        if (!o.quiet && now - last >= every) {
            show_progress(run, t0, cpu0, tty, 0);
            last = now;
        }
    }
    if (st != RG_END) {
        cli_error("the run failed: status %d", (int)st);
        rgrun_destroy(run);
        return 1;
    }
    if (!o.quiet) show_progress(run, t0, cpu0, tty, 1);
    rg_result res;
    rgrun_result(run, &res);
    rg_timing tm = {cli_wall_seconds() - t0, cli_cpu_seconds() - cpu0};
    int bad = rgout_timeseries(o.out, run, err, sizeof err) != 0 ||
              rgout_profile(o.out, run, err, sizeof err) != 0 ||
              rgout_xyz(o.out, "final.xyz", rgrun_sim(run), err, sizeof err) !=
                  0 ||
              rgout_summary(o.out, run, &res, &tm, err, sizeof err) != 0;
    if (bad) {
        cli_error("%s", err);
        rgrun_destroy(run);
        return 1;
    }
    const rg_sim *sim = rgrun_sim(run);
    printf("roughgas %s  N %d  phi %g  e %g  beta %g  kappa %g  shear %g  "
           "seed %" PRIu64 "\n",
           RG_VERSION, p->N, p->phi, p->e, p->beta, p->kappa, p->shear,
           p->seed);
    printf("  state          %s%s\n", res.state,
           res.steady ? " (steady)" : " (NOT steady)");
    printf("  why            %s\n", res.reason);
    printf("  T              %.6g +- %.2g\n", res.T.mean, res.T.err);
    printf("  theta          %.6g +- %.2g\n", res.theta.mean, res.theta.err);
    printf("  theta/T        %.5g +- %.2g   (theory %.5g)\n",
           res.theta_over_T.mean, res.theta_over_T.err,
           rgc_theta_over_T_theory(p->kappa, p->beta));
    printf("  Lambda         %.5g +- %.2g   (1/3 uncorrelated)\n",
           res.Lambda.mean, res.Lambda.err);
    printf("  T_xx T_yy T_zz %.5g %.5g %.5g   T_xy %.5g\n", res.Txx.mean,
           res.Tyy.mean, res.Tzz.mean, res.Txy.mean);
    printf("  P_xx P_yy P_zz %.5g %.5g %.5g   P_xy %.5g\n", res.P[0][0],
           res.P[1][1], res.P[2][2], 0.5 * (res.P[0][1] + res.P[1][0]));
    printf("  collision rate %.5g per particle per unit time\n",
           res.collision_rate);
    printf("  collisions     %" PRIu64 " (%" PRIu64 " events), %.3g s CPU, "
           "%.4g collisions per CPU second\n",
           rgs_collisions(sim), rgs_events(sim), tm.cpu_seconds,
           (double)rgs_collisions(sim) / tm.cpu_seconds);
    printf("  output         %s/{summary.json,timeseries.tsv,profile.tsv,"
           "final.xyz}\n",
           o.out);
    if (!res.steady && p->shear > 0)
        fprintf(stderr, "roughgas: warning: no steady state: %s\n", res.reason);
    rgrun_destroy(run);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        main_help(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 ||
        strcmp(cmd, "help") == 0) {
        main_help(stdout);
        return 0;
    }
    if (strcmp(cmd, "--version") == 0) {
        printf("roughgas %s\n", RG_VERSION);
        return 0;
    }
    if (strcmp(cmd, "run") == 0) return cmd_run(argc - 2, argv + 2);
    if (strcmp(cmd, "bench") == 0) return cli_bench(argc - 2, argv + 2);
    cli_error("unknown command '%s' (try roughgas --help)", cmd);
    return 2;
}
