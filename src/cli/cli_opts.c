/*
 * cli_opts.c - the options of `roughgas run` and their parsers (see
 * cli_opts.h), plus the number parsers and the error printer every command
 * shares (cli.h).
 */
#include "cli_opts.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <ini.h>

#include "checkpoint.h"
#include "cli.h"

/* ------------------------------------------------------------------ */
/* shared helpers (cli.h)                                              */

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

int cli_lock_file(const char *path, long *holder)
{
    *holder = 0;
    int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return -1;
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    if (fcntl(fd, F_SETLK, &fl) == 0) return fd;
    int e = errno;
    struct flock who = fl;
    if (fcntl(fd, F_GETLK, &who) == 0 && who.l_type != F_UNLCK)
        *holder = (long)who.l_pid;
    close(fd);
    errno = e;
    return -1;
}

void cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("roughgas: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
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

void cli_format_hms(double s, char *buf, size_t len)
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
/* the table                                                           */

#define OFF(field) offsetof(cli_run_opts, field)
static const cli_spec specs[] = {
    {"N", CLI_INT, OFF(c.p.N), CLI_PHYSICS, 1,
     "number of spheres, >= 2 (default 8000)"},
    {"phi", CLI_DOUBLE, OFF(c.p.phi), CLI_PHYSICS, 1,
     "volume fraction N (pi/6) d^3 / L^3, 0 < phi < 0.74 (default 0.01)"},
    {"e", CLI_DOUBLE, OFF(c.p.e), CLI_PHYSICS, 1,
     "normal restitution coefficient, 0..1 (default 0.9)"},
    {"beta", CLI_DOUBLE, OFF(c.p.beta), CLI_PHYSICS, 1,
     "tangential restitution, -1 smooth .. +1 perfectly rough (default 0); "
     "with a finite --mu, beta0: that of a sticking contact"},
    {"mu", CLI_DOUBLE, OFF(c.p.mu), CLI_PHYSICS, 1,
     "Coulomb friction coefficient (Walton's rule: a contact slides when "
     "the sticking impulse exceeds mu times the normal one), >= 0 or inf; "
     "inf: constant beta, 0: smooth (default inf)"},
    {"kappa", CLI_DOUBLE, OFF(c.p.kappa), CLI_PHYSICS, 1,
     "reduced moment of inertia 4 I / (m d^2), 0 < kappa <= 2/3 "
     "(default 0.4, a solid sphere)"},
    {"shear", CLI_DOUBLE, OFF(c.p.shear), CLI_PHYSICS, 1,
     "shear rate gamma_dot in the chosen time unit, >= 0; 0: periodic box, "
     "free cooling (default 1)"},
    {"seed", CLI_U64, OFF(c.p.seed), CLI_PHYSICS, 1,
     "random seed of the initial state, 0..2^64-1 (default 1)"},
    {"T0", CLI_DOUBLE, OFF(c.p.T0), CLI_PHYSICS, 1,
     "initial temperature (translational and rotational), in m (gamma_dot "
     "d)^2, 0 < T0 < 1e12 (default 1; with --from, the file's T)"},
    {"warmup", CLI_DOUBLE, OFF(c.warmup), CLI_PHYSICS, 1,
     "collisions per particle discarded before measuring, 0..1e9 (default "
     "200)"},
    {"collisions", CLI_DOUBLE, OFF(c.collisions), CLI_PHYSICS, 1,
     "collisions per particle measured, 0 < collisions <= 1e9 (default "
     "1000)"},
    {"sample-every", CLI_DOUBLE, OFF(c.sample_every), CLI_PHYSICS, 1,
     "collisions per particle between samples, 0 < value <= collisions "
     "(default 1)"},
    {"rescale", CLI_BOOL, OFF(c.rescale), CLI_PHYSICS, 1,
     "free cooling only: rescale v, spins and clock when T < T0/4, 0 or 1 "
     "(default 1)"},
    {"cell", CLI_DOUBLE, OFF(c.p.cell), CLI_PHYSICS, 1,
     "minimum cell width in d, 1 <= cell < 1e6; 0 chooses from phi (default "
     "0)"},
    {"profile-bins", CLI_INT, OFF(c.profile_bins), CLI_PHYSICS, 1,
     "slabs of y for the mean velocity profile, 2..10000 (default 10)"},
    {"snapshot-every", CLI_INT, OFF(c.snapshot_every), CLI_PHYSICS, 1,
     "measured samples between saved configurations, written as "
     "snapshots/snap-NNNNNN.xyz for roughgas analyse, 0..1e8; 0 none "
     "(default 0)"},
    {"tc", CLI_DOUBLE, OFF(c.p.tc), CLI_PHYSICS, 1,
     "TC model against inelastic collapse: a collision within tc time units "
     "of either partner's previous one is elastic and frictionless, "
     "0 <= tc < 1e6, 0 off (default 0)"},
    {"collapse-factor", CLI_DOUBLE, OFF(c.collapse_factor), CLI_SESSION, 1,
     "stop as inelastic collapse when N/2 collisions take this many times "
     "less time than the slowest of the 8 windows before, 10..1e12, 0 off "
     "(default 1000)"},
    {"from", CLI_STRING, OFF(from), CLI_NEWRUN, 1,
     "start from this configuration, extended XYZ (a run's final.xyz); N "
     "and phi come from the file (default: a random start from the seed)"},
    {"out", CLI_STRING, OFF(out), CLI_NEWRUN, 1,
     "run directory (default: a new roughgas-runs/run-NNN)"},
    {"force", CLI_BOOL, OFF(force), CLI_NEWRUN, 1,
     "write into an existing run directory, 0 or 1 (default 0; --force "
     "alone means 1)"},
    {"resume", CLI_STRING, OFF(resume), CLI_SESSION, 0,
     "continue the run in this directory from its checkpoint, with the "
     "checkpoint's parameters (default: a new run)"},
    {"checkpoint-every", CLI_DOUBLE, OFF(checkpoint_every), CLI_SESSION, 1,
     "minutes of wall time between checkpoints, 0.001..1e6; 0: only on "
     "SIGINT/SIGTERM and at the end (default 10)"},
    {"quiet", CLI_BOOL, OFF(quiet), CLI_SESSION, 1,
     "no progress on stderr, 0 or 1 (default 0)"},
    {"progress-every", CLI_INT, OFF(progress_every), CLI_SESSION, 1,
     "seconds between progress lines when stderr is not a terminal, 1..3600 "
     "(default 5)"},
};
#define NSPEC (sizeof specs / sizeof specs[0])
_Static_assert(NSPEC <= CLI_MAX_OPTS, "CLI_MAX_OPTS too small");

size_t cli_nspecs(void) { return NSPEC; }
const cli_spec *cli_spec_at(size_t k) { return k < NSPEC ? &specs[k] : NULL; }

const cli_spec *cli_find_spec(const char *name)
{
    for (size_t k = 0; k < NSPEC; k++)
        if (strcmp(specs[k].name, name) == 0) return &specs[k];
    return NULL;
}

void cli_run_defaults(cli_run_opts *o)
{
    memset(o, 0, offsetof(cli_run_opts, strings));
    rgrun_config_default(&o->c);
    o->progress_every = 5;
    o->checkpoint_every = 10;
}

/* Set one option from its text; 0, or -1 after printing the problem. */
static int set_option(cli_run_opts *o, const cli_spec *sp, const char *val,
                      const char *where)
{
    char *base = (char *)o + sp->offset;
    double x;
    long long k;
    switch (sp->type) {
    case CLI_DOUBLE:
        if (sp->offset == OFF(c.p.mu) &&
            (strcmp(val, "inf") == 0 || strcmp(val, "infinity") == 0)) {
            *(double *)base = HUGE_VAL; /* the only option that takes inf */
            break;
        }
        if (cli_parse_double(val, &x) != 0) {
            cli_error("%s%s: '%.200s' is not a number (%s)", where, sp->name,
                      val, sp->help);
            return -1;
        }
        *(double *)base = x;
        break;
    case CLI_INT:
        if (cli_parse_long(val, &k) != 0 || k < -2147483647 || k > 2147483647) {
            cli_error("%s%s: '%.200s' is not an integer (%s)", where, sp->name,
                      val, sp->help);
            return -1;
        }
        *(int *)base = (int)k;
        break;
    case CLI_U64: {
        char *end;
        errno = 0;
        if (val[0] == '-' || val[0] == '\0') goto bad_u64;
        unsigned long long u = strtoull(val, &end, 10);
        if (*end != '\0' || errno == ERANGE) goto bad_u64;
        *(uint64_t *)base = (uint64_t)u;
        break;
    bad_u64:
        cli_error("%s%s: '%.200s' is not an integer in 0..2^64-1", where,
                  sp->name, val);
        return -1;
    }
    case CLI_BOOL:
        if (strcmp(val, "1") == 0 || strcmp(val, "true") == 0 ||
            strcmp(val, "yes") == 0)
            *(int *)base = 1;
        else if (strcmp(val, "0") == 0 || strcmp(val, "false") == 0 ||
                 strcmp(val, "no") == 0)
            *(int *)base = 0;
        else {
            cli_error("%s%s: '%.200s' is not 0 or 1", where, sp->name, val);
            return -1;
        }
        break;
    case CLI_STRING:
        if (val[0] == '\0') {
            cli_error("%s%s: empty value", where, sp->name);
            return -1;
        }
        *(const char **)base = val;
        break;
    }
    o->given[sp - specs] = 1;
    return 0;
}

/* ------------------------------------------------------------------ */
/* config files                                                        */

typedef struct {
    cli_run_opts *o;
    const char *file;
    int failed;
} ini_ctx;

static int config_handler(void *user, const char *section, const char *name,
                          const char *value)
{
    ini_ctx *ctx = user;
    char where[4200];
    snprintf(where, sizeof where, "%.4000s: ", ctx->file);
    if (ctx->failed) return 0;
    if (section[0] != '\0' && strcmp(section, "run") != 0) {
        cli_error("%sunknown section [%.100s] (only [run] is read)", where,
                  section);
        ctx->failed = 1;
        return 0;
    }
    const cli_spec *sp = cli_find_spec(name);
    if (!sp) {
        cli_error("%sunknown key '%.100s' (see roughgas run --help)", where,
                  name);
        ctx->failed = 1;
        return 0;
    }
    if (!sp->ini) {
        cli_error("%s%s is a command-line option only, not a config key",
                  where, sp->name);
        ctx->failed = 1;
        return 0;
    }
    if (sp->type == CLI_STRING) {
        /* string values must outlive the parser */
        char *keep = ctx->o->strings[sp - specs];
        snprintf(keep, CLI_MAX_STRING, "%s", value);
        value = keep;
    }
    if (set_option(ctx->o, sp, value, where) != 0) {
        ctx->failed = 1;
        return 0;
    }
    return 1;
}

int cli_run_ini(const char *text, const char *name, cli_run_opts *o)
{
    ini_ctx ctx = {o, name, 0};
    int rc = ini_parse_string(text, config_handler, &ctx);
    if (ctx.failed) return -1;
    if (rc != 0) {
        cli_error("%.4000s:%d: malformed line", name, rc);
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------ */
/* the command line                                                    */

/* The option named by arg ("--name" or "--name=value"); NULL after
 * printing the problem. */
static const cli_spec *flag_spec(const char *arg, const char **eq)
{
    char name[64];
    *eq = strchr(arg + 2, '=');
    size_t nlen = *eq ? (size_t)(*eq - arg - 2) : strlen(arg + 2);
    if (nlen >= sizeof name) nlen = sizeof name - 1;
    memcpy(name, arg + 2, nlen);
    name[nlen] = '\0';
    const cli_spec *sp = cli_find_spec(name);
    if (!sp) cli_error("unknown option '--%s' (see roughgas run --help)", name);
    return sp;
}

static int takes_next(const cli_spec *sp, int a, int argc, char **argv)
{
    return !(sp->type == CLI_BOOL && (a + 1 >= argc || argv[a + 1][0] == '-'));
}

int cli_run_parse(int argc, char **argv, cli_run_opts *o)
{
    cli_run_defaults(o);
    /* first pass: --help, unknown options, the config file */
    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) return 1;
        if (arg[0] == '-' && arg[1] == '-') {
            const char *eq;
            const cli_spec *sp = flag_spec(arg, &eq);
            if (!sp) return -1;
            if (!eq && takes_next(sp, a, argc, argv)) a++; /* its value */
            continue;
        }
        if (arg[0] == '-' && arg[1] != '\0') {
            cli_error("unknown option '%.100s' (see roughgas run --help)", arg);
            return -1;
        }
        if (o->config) {
            cli_error("unexpected argument '%.200s' (one config file at most)",
                      arg);
            return -1;
        }
        o->config = arg;
    }
    if (o->config) {
        char *text = NULL, err[4400];
        size_t len;
        if (rgck_slurp(o->config, 1 << 20, &text, &len, err, sizeof err) !=
            RGCK_OK) {
            cli_error("config file: %s", err);
            return -1;
        }
        if (memchr(text, '\0', len)) {
            cli_error("config file %.4000s is not text (a NUL byte)",
                      o->config);
            free(text);
            return -1;
        }
        int rc = cli_run_ini(text, o->config, o);
        free(text);
        if (rc != 0) return -1;
    }
    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (!(arg[0] == '-' && arg[1] == '-')) continue; /* the config file */
        const char *eq, *val;
        const cli_spec *sp = flag_spec(arg, &eq);
        if (!sp) return -1;
        if (eq)
            val = eq + 1;
        else if (!takes_next(sp, a, argc, argv))
            val = "1"; /* a bare switch */
        else if (a + 1 < argc)
            val = argv[++a];
        else {
            cli_error("option '--%s' needs a value (%s)", sp->name, sp->help);
            return -1;
        }
        if (set_option(o, sp, val, "--") != 0) return -1;
    }
    if (o->progress_every < 1 || o->progress_every > 3600) {
        cli_error("progress-every = %d is out of range: need 1 <= "
                  "progress-every <= 3600",
                  o->progress_every);
        return -1;
    }
    if (!(o->checkpoint_every == 0 ||
          (o->checkpoint_every >= 0.001 && o->checkpoint_every <= 1e6))) {
        cli_error("checkpoint-every = %g is out of range: need 0 (periodic "
                  "checkpoints off) or 0.001 <= minutes <= 1e6",
                  o->checkpoint_every);
        return -1;
    }
    return 0;
}

void cli_run_help(FILE *f)
{
    fprintf(f,
            "usage: roughgas run [CONFIG.ini] [--option value ...]\n"
            "       roughgas run --resume DIR\n\n"
            "Simulates N rough inelastic hard spheres (d = m = 1) in uniform "
            "shear flow\n(Lees-Edwards boundaries; flow x, gradient y, "
            "vorticity z) or, with --shear 0,\nfree cooling in a periodic "
            "box. Collisions per particle count each collision\nfor both "
            "partners (2 x binary collisions / N). Options given as flags "
            "override\nthose of CONFIG.ini (keys as the flag names, in no "
            "section or in [run]).\n\noptions:\n");
    for (size_t k = 0; k < NSPEC; k++)
        fprintf(f, "  --%-17s %s\n", specs[k].name, specs[k].help);
    fprintf(f,
            "  --help              this text\n\n"
            "Writes into the run directory: summary.json (parameters, counts, "
            "times,\naverages with errors), timeseries.tsv, profile.tsv and "
            "final.xyz (extended\nXYZ), and a checkpoint (.checkpoint) every "
            "--checkpoint-every minutes, on\nSIGINT or SIGTERM and at the end; "
            "with --snapshot-every K, every K-th measured\nsample's "
            "configuration as snapshots/snap-NNNNNN.xyz (roughgas analyse DIR "
            "reads\nthem). "
            "Progress goes to stderr. Exit status: 0 done,\n1 a failure while "
            "running or writing, 2 bad input, 130 / 143 stopped by\nSIGINT / "
            "SIGTERM after writing a checkpoint (roughgas run --resume "
            "DIR).\n");
}

void cli_format_value(const cli_spec *sp, const cli_run_opts *o, char *buf,
                      size_t len)
{
    const char *base = (const char *)o + sp->offset;
    switch (sp->type) {
    case CLI_DOUBLE: { /* the shortest text that reads back the same */
        double x = *(const double *)base;
        for (int prec = 6; prec <= 17; prec++) {
            snprintf(buf, len, "%.*g", prec, x);
            if (strtod(buf, NULL) == x) break;
        }
        break;
    }
    case CLI_INT:
    case CLI_BOOL: snprintf(buf, len, "%d", *(const int *)base); break;
    case CLI_U64:
        snprintf(buf, len, "%llu", (unsigned long long)*(const uint64_t *)base);
        break;
    case CLI_STRING: {
        const char *s = *(const char *const *)base;
        snprintf(buf, len, "%s", s ? s : "(none)");
        break;
    }
    }
}

int cli_same_value(const cli_spec *sp, const cli_run_opts *a,
                   const cli_run_opts *b)
{
    const char *x = (const char *)a + sp->offset, *y = (const char *)b + sp->offset;
    switch (sp->type) {
    case CLI_DOUBLE: return *(const double *)x == *(const double *)y;
    case CLI_INT:
    case CLI_BOOL: return *(const int *)x == *(const int *)y;
    case CLI_U64: return *(const uint64_t *)x == *(const uint64_t *)y;
    case CLI_STRING: {
        const char *s = *(const char *const *)x, *t = *(const char *const *)y;
        return (!s && !t) || (s && t && strcmp(s, t) == 0);
    }
    }
    return 0;
}
