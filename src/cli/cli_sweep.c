/*
 * cli_sweep.c - `roughgas sweep`: a grid of runs, and `roughgas collect`:
 * their summaries as one table.
 *
 * A sweep is a list of points, each a full set of `roughgas run` options:
 * the rows of a table file times the Cartesian product of the options given
 * as comma-separated lists; every other option goes to every point as it
 * is. Points are numbered in a fixed order (table rows outermost, then the
 * list options in the order of `roughgas run --help`, the last fastest) and
 * named after the values that vary, so the same command always yields the
 * same points under the same names.
 *
 * Invariant: a point is complete exactly when DIR/<name>/summary.json is a
 * flat JSON object holding "N" (roughgas writes it last, atomically). The
 * sweep never touches a complete point, so after a kill or a stop the same
 * command runs only what is missing: an interrupted point with a checkpoint
 * is resumed from it (run --resume), one without is run again (--force).
 *
 * Every point runs as its own process (/proc/self/exe run ... --quiet,
 * stdout and stderr into DIR/<name>/run.out and run.err), --jobs at a time.
 * The sweep waits for signals with sigtimedwait (SIGCHLD, SIGINT, SIGTERM
 * blocked), so nothing happens in a signal handler; every child is reaped.
 */
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */

#include "cli_sweep.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <sched.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include "checkpoint.h"
#include "cli.h"
#include "cli_opts.h"
#include "json.h"
#include "sbuf.h"
#include "init.h"
#include "run.h"

#define MAX_POINTS 1000000     /* points in one sweep */
#define MAX_NAME 200           /* bytes of a point's directory name */
#define MAX_PATH 4096          /* bytes of any path built here */
#define MAX_TABLE (64u << 20)  /* bytes of a table file */
#define MAX_SUMMARY (16u << 20) /* bytes of a summary.json */


/* ------------------------------------------------------------------ */
/* files                                                               */

/* The whole file into *text (NUL-terminated, the caller frees it) and
 * *len; 0, or -1 with errno set (EFBIG: longer than max bytes). */
static int slurp(const char *path, size_t max, char **text, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    sbuf b = {NULL, 0, 0, 0};
    char chunk[65536];
    size_t got;
    while ((got = fread(chunk, 1, sizeof chunk, f)) > 0) {
        if (b.n + got > max) {
            fclose(f);
            sb_free(&b);
            errno = EFBIG;
            return -1;
        }
        sb_add(&b, chunk, got);
    }
    int bad = ferror(f);
    fclose(f);
    if (!bad && !b.oom && !b.s) sb_add(&b, "", 0);
    if (bad || b.oom) {
        sb_free(&b);
        errno = bad ? EIO : ENOMEM;
        return -1;
    }
    *text = b.s;
    *len = b.n;
    return 0;
}

/* data into path, through a temporary file in the same directory (named
 * after host and pid: shards sharing a directory do not collide), fsync
 * and rename; 0, or -1 after printing why. */
static int write_atomic(const char *path, const char *data, size_t n)
{
    char host[64] = "host", tmp[MAX_PATH + 128];
    if (gethostname(host, sizeof host) != 0) strcpy(host, "host");
    host[sizeof host - 1] = '\0';
    for (char *h = host; *h; h++)
        if (*h == '/') *h = '-';
    const char *slash = strrchr(path, '/');
    int dl = slash ? (int)(slash - path + 1) : 0;
    int k = snprintf(tmp, sizeof tmp, "%.*s.%s.%s.%ld.tmp", dl, path,
                     slash ? slash + 1 : path, host, (long)getpid());
    if (k < 0 || (size_t)k >= sizeof tmp) {
        cli_error("path too long: %.200s", path);
        return -1;
    }
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        cli_error("cannot write %s: %s", tmp, strerror(errno));
        return -1;
    }
    size_t off = 0;
    while (off < n) {
        ssize_t w = write(fd, data + off, n - off);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) goto bad;
        off += (size_t)w;
    }
    if (fsync(fd) != 0) goto bad;
    if (close(fd) != 0) {
        fd = -1;
        goto bad;
    }
    fd = -1;
    if (rename(tmp, path) != 0) goto bad;
    return 0;
bad : {
    int saved = errno;
    if (fd >= 0) close(fd);
    unlink(tmp);
    cli_error("cannot write %s: %s", path, strerror(saved));
    return -1;
}
}

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int mkdir_p(const char *path)
{
    char buf[MAX_PATH];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) {
        errno = ENAMETOOLONG;
        return -1;
    }
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
            *p = '/';
        }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
    return is_dir(buf) ? 0 : (errno = ENOTDIR, -1);
}

/* The last non-empty line of a file (at most its last 4 KiB), or "". */
static void last_line(const char *path, char *out, size_t len)
{
    out[0] = '\0';
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    char buf[4097];
    off_t size = lseek(fd, 0, SEEK_END);
    off_t from = size > 4096 ? size - 4096 : 0;
    ssize_t got = size > 0 ? pread(fd, buf, (size_t)(size - from), from) : 0;
    close(fd);
    if (got <= 0) return;
    size_t n = (size_t)got;
    while (n > 0 && (buf[n - 1] == '\n' || buf[n - 1] == '\r' ||
                     buf[n - 1] == ' '))
        n--;
    buf[n] = '\0';
    size_t s = n;
    while (s > 0 && buf[s - 1] != '\n') s--;
    size_t n_out = n - s < len - 1 ? n - s : len - 1;
    memcpy(out, buf + s, n_out);
    out[n_out] = '\0';
}

/* ------------------------------------------------------------------ */
/* names                                                               */

static int num_start(const char *p)
{
    return isdigit((unsigned char)p[0]) ||
           (p[0] == '-' && isdigit((unsigned char)p[1]));
}

/* Order of point names: numbers inside them compare by value (N1000 before
 * N16000, e0.7 before e0.85, beta-0.5 before beta0), the rest bytewise. */
static int name_cmp(const char *a, const char *b)
{
    const char *p = a, *q = b;
    while (*p && *q) {
        if (num_start(p) && num_start(q)) {
            char *ep, *eq;
            double x = strtod(p, &ep), y = strtod(q, &eq);
            if (ep > p && eq > q) {
                if (x != y) return x < y ? -1 : 1;
                p = ep;
                q = eq;
                continue;
            }
        }
        if (*p != *q) return (unsigned char)*p < (unsigned char)*q ? -1 : 1;
        p++;
        q++;
    }
    if (*p || *q) return *p ? 1 : -1;
    return strcmp(a, b);
}

/* ------------------------------------------------------------------ */
/* the grid                                                            */

typedef struct {
    size_t nspec;                   /* run options (cli_opts' table) */
    const char *text[CLI_MAX_OPTS]; /* value given on the command line */
    char *listbuf[CLI_MAX_OPTS];    /* a list's text, cut into items */
    char **item[CLI_MAX_OPTS];      /* a list's items; NULL: not a list */
    size_t nitem[CLI_MAX_OPTS];
    const char *config;             /* CONFIG.ini for every point, or NULL */
    const char *table;              /* the table file, or NULL */
    char *tabtext;                  /* its text, cut into cells in place */
    int tcol[CLI_MAX_OPTS];         /* option's column in the table, -1 */
    size_t ncol, nrow;              /* 0 and 1 without a table */
    char **cell;                    /* nrow x ncol */
    size_t npoint;
    char **name;                    /* each point's directory name */
    int with_N;                     /* names start with N<N_text> */
    int name_by;                    /* 1: only options in named[] name */
    unsigned char named[CLI_MAX_OPTS]; /* --name-by: option k names */
    char N_text[32];                /* N when no value gives it */
} grid;

static void grid_free(grid *g)
{
    for (size_t k = 0; k < CLI_MAX_OPTS; k++) {
        free(g->listbuf[k]);
        free(g->item[k]);
    }
    free(g->tabtext);
    free(g->cell);
    if (g->name)
        for (size_t i = 0; i < g->npoint; i++) free(g->name[i]);
    free(g->name);
}

static size_t spec_index(const char *name)
{
    const cli_spec *sp = cli_find_spec(name);
    return sp ? (size_t)(sp - cli_spec_at(0)) : (size_t)-1;
}

static int varies(const grid *g, size_t k)
{
    return g->tcol[k] >= 0 || g->item[k] != NULL;
}

/* Option k's value at point i, or NULL (the run's default). */
static const char *point_value(const grid *g, size_t i, size_t k)
{
    size_t rem = i, idx = 0;
    for (size_t j = g->nspec; j-- > 0;) {
        if (!g->item[j]) continue;
        if (j == k) idx = rem % g->nitem[j];
        rem /= g->nitem[j];
    }
    if (g->tcol[k] >= 0) return g->cell[rem * g->ncol + (size_t)g->tcol[k]];
    if (g->item[k]) return g->item[k][idx];
    return g->text[k];
}

static void name_part(sbuf *b, const char *opt, const char *val)
{
    if (b->n) sb_putc(b, '_');
    sb_puts(b, opt);
    for (const char *v = val; *v; v++) {
        char c = *v;
        sb_putc(b, isalnum((unsigned char)c) || c == '.' || c == '+' ||
                           c == '-'
                       ? c
                       : '-');
    }
}

/* Point i's name: N, then every option that varies (in the option
 * table's order; with --name-by only those listed), each as name and
 * value, joined by '_'. */
static char *point_name(const grid *g, size_t i)
{
    sbuf b = {NULL, 0, 0, 0};
    size_t kN = spec_index("N");
    if (g->with_N && !varies(g, kN))
        name_part(&b, "N", g->text[kN] ? g->text[kN] : g->N_text);
    for (size_t k = 0; k < g->nspec; k++)
        if (varies(g, k) && (!g->name_by || g->named[k]))
            name_part(&b, cli_spec_at(k)->name, point_value(g, i, k));
    if (b.n == 0) sb_puts(&b, "point");
    if (b.oom) {
        sb_free(&b);
        return NULL;
    }
    return b.s;
}

/* An argument vector under construction, NULL-terminated. */
typedef struct {
    char **v;   /* the strings, each owned */
    int n, cap; /* used, allocated (one more for the NULL) */
    int oom;    /* 1: an allocation failed, v is incomplete */
} argvec;

static void av_push(argvec *a, const char *s)
{
    if (a->oom) return;
    if (a->n + 2 > a->cap) {
        int cap = a->cap ? 2 * a->cap : 32;
        char **t = realloc(a->v, (size_t)cap * sizeof *t);
        if (!t) {
            a->oom = 1;
            return;
        }
        a->v = t;
        a->cap = cap;
    }
    char *c = strdup(s);
    if (!c) {
        a->oom = 1;
        return;
    }
    a->v[a->n++] = c;
    a->v[a->n] = NULL;
}

static void av_free(argvec *a)
{
    for (int k = 0; k < a->n; k++) free(a->v[k]);
    free(a->v);
    memset(a, 0, sizeof *a);
}

/* Point i's arguments for `roughgas run` (without those two words), each
 * option as --name=value, onto av; resume: only what --resume accepts (no
 * new-run options). */
static void point_args(const grid *g, size_t i, int resume, argvec *av)
{
    if (g->config) av_push(av, g->config);
    for (size_t k = 0; k < g->nspec; k++) {
        const char *v = point_value(g, i, k);
        const cli_spec *sp = cli_spec_at(k);
        if (!v || (resume && sp->cls == CLI_NEWRUN)) continue;
        sbuf b = {NULL, 0, 0, 0};
        sb_printf(&b, "--%s=%s", sp->name, v);
        if (b.oom) av->oom = 1;
        else av_push(av, b.s);
        sb_free(&b);
    }
}

/* Run options that the sweep takes as its own (--out DIR is the sweep's
 * directory, --quiet and --progress-every its own progress). */
static int own_run_option(const char *name)
{
    return strcmp(name, "out") == 0 || strcmp(name, "quiet") == 0 ||
           strcmp(name, "progress-every") == 0;
}

static int refused_run_option(const char *name, const char *where)
{
    if (strcmp(name, "resume") == 0) {
        cli_error("%s--resume: a sweep resumes its interrupted points by "
                  "itself (run the same sweep command again)",
                  where);
        return 1;
    }
    if (strcmp(name, "force") == 0) {
        cli_error("%s--force: a sweep skips complete points and reruns "
                  "incomplete ones by itself; to redo a point, remove its "
                  "directory",
                  where);
        return 1;
    }
    return 0;
}

/* Cut the command-line values that hold a comma into lists. */
static int split_lists(grid *g)
{
    for (size_t k = 0; k < g->nspec; k++) {
        const char *t = g->text[k];
        const char *name = cli_spec_at(k)->name;
        if (!t) continue;
        if (t[0] == '\0') {
            cli_error("--%s: an empty value", name);
            return -1;
        }
        if (!strchr(t, ',')) continue;
        size_t n = 1;
        for (const char *c = t; *c; c++) n += *c == ',';
        g->listbuf[k] = strdup(t);
        g->item[k] = malloc(n * sizeof(char *));
        if (!g->listbuf[k] || !g->item[k]) {
            cli_error("out of memory");
            return -1;
        }
        char *s = g->listbuf[k];
        for (size_t j = 0; j < n; j++) {
            char *c = strchr(s, ',');
            if (c) *c = '\0';
            if (s[0] == '\0') {
                cli_error("--%s %.200s: an empty item in the list (items are "
                          "separated by single commas, without spaces)",
                          name, t);
                return -1;
            }
            for (size_t q = 0; q < j; q++)
                if (strcmp(g->item[k][q], s) == 0) {
                    cli_error("--%s %.200s: '%.100s' is listed twice", name,
                              t, s);
                    return -1;
                }
            g->item[k][j] = s;
            s = c ? c + 1 : s;
        }
        g->nitem[k] = n;
    }
    return 0;
}

/* Read the table file: a header of run option names, one row per point,
 * fields separated by blanks or tabs; '#' lines and blank lines skipped. */
static int read_table(grid *g)
{
    size_t len;
    if (slurp(g->table, MAX_TABLE, &g->tabtext, &len) != 0) {
        cli_error("--table %.1000s: %s", g->table,
                  errno == EFBIG ? "larger than 64 MiB" : strerror(errno));
        return -1;
    }
    if (memchr(g->tabtext, '\0', len)) {
        cli_error("--table %.1000s: not a text file (a NUL byte)", g->table);
        return -1;
    }
    size_t cap = 0, lineno = 0;
    int header = 1;
    g->nrow = 0;
    char *line = g->tabtext;
    while (line && *line) {
        char *nl = strchr(line, '\n');
        if (nl) *nl = '\0';
        lineno++;
        char *fields[CLI_MAX_OPTS + 1];
        size_t nf = 0;
        int too_many = 0;
        char *p = line;
        for (;;) {
            while (*p == ' ' || *p == '\t' || *p == '\r') p++;
            if (*p == '\0' || (nf == 0 && *p == '#')) break;
            char *f = p;
            while (*p && *p != ' ' && *p != '\t' && *p != '\r') p++;
            if (*p) *p++ = '\0';
            if (nf < CLI_MAX_OPTS + 1)
                fields[nf++] = f;
            else
                too_many = 1;
        }
        line = nl ? nl + 1 : NULL;
        if (nf == 0) continue;
        if (header) {
            header = 0;
            if (too_many || nf > CLI_MAX_OPTS) {
                cli_error("%.1000s:%zu: more columns than there are run "
                          "options",
                          g->table, lineno);
                return -1;
            }
            for (size_t c = 0; c < nf; c++) {
                const char *h = fields[c];
                if (h[0] == '-' && h[1] == '-') h += 2;
                char where[1100];
                snprintf(where, sizeof where, "%.1000s:%zu: column ",
                         g->table, lineno);
                size_t k = spec_index(h);
                if (k != (size_t)-1 && own_run_option(h)) {
                    cli_error("%s'%s' is the sweep's own option, not a "
                              "point's",
                              where, h);
                    return -1;
                }
                if (k == (size_t)-1) {
                    cli_error("%s'%.100s' is not a run option (see roughgas "
                              "run --help)",
                              where, fields[c]);
                    return -1;
                }
                if (refused_run_option(h, where)) return -1;
                if (g->tcol[k] >= 0) {
                    cli_error("%s'%s' appears twice", where, h);
                    return -1;
                }
                if (g->text[k]) {
                    cli_error("%s'%s' is also given on the command line as "
                              "--%s",
                              where, h, h);
                    return -1;
                }
                g->tcol[k] = (int)c;
            }
            g->ncol = nf;
            continue;
        }
        if (nf != g->ncol || too_many) {
            cli_error("%.1000s:%zu: %s%zu field%s, but the header names %zu "
                      "columns",
                      g->table, lineno, too_many ? "more than " : "", nf,
                      nf == 1 ? "" : "s", g->ncol);
            return -1;
        }
        if (g->nrow >= MAX_POINTS) {
            cli_error("%.1000s: more than %d rows", g->table, MAX_POINTS);
            return -1;
        }
        if ((g->nrow + 1) * g->ncol > cap) {
            cap = cap ? 2 * cap : 64 * g->ncol;
            char **t = realloc(g->cell, cap * sizeof *t);
            if (!t) {
                cli_error("out of memory");
                return -1;
            }
            g->cell = t;
        }
        memcpy(g->cell + g->nrow * g->ncol, fields, nf * sizeof *fields);
        g->nrow++;
    }
    if (header) {
        cli_error("--table %.1000s: no header line (the names of run options, "
                  "e.g. 'N e beta seed')",
                  g->table);
        return -1;
    }
    if (g->nrow == 0) {
        cli_error("--table %.1000s: no rows below the header", g->table);
        return -1;
    }
    return 0;
}

static int cmp_name_ptr(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Count the points, name them, and check every point with the run
 * command's own parser and checks: 0, or -1 after printing one line. */
static int build_points(grid *g, cli_run_opts *o)
{
    double n = (double)g->nrow;
    for (size_t k = 0; k < g->nspec; k++)
        if (g->item[k]) n *= (double)g->nitem[k];
    if (n > MAX_POINTS) {
        cli_error("the sweep has %.0f points, more than %d", n, MAX_POINTS);
        return -1;
    }
    g->npoint = (size_t)n;
    size_t kN = spec_index("N"), kfrom = spec_index("from");
    g->with_N = !(kfrom != (size_t)-1 && (varies(g, kfrom) || g->text[kfrom]) &&
                  !varies(g, kN) && !g->text[kN]);
    g->name = calloc(g->npoint, sizeof *g->name);
    if (!g->name) {
        cli_error("out of memory");
        return -1;
    }
    char err[600];
    for (size_t i = 0; i < g->npoint; i++) {
        argvec av = {NULL, 0, 0, 0};
        point_args(g, i, 0, &av);
        if (av.oom) {
            av_free(&av);
            cli_error("out of memory");
            return -1;
        }
        /* o's strings point into av: it lives until the checks are done */
        int rc = cli_run_parse(av.n, av.v, o);
        if (rc == 0 && i == 0)
            snprintf(g->N_text, sizeof g->N_text, "%d", o->c.p.N);
        if (rc == 0 && !(g->name[i] = point_name(g, i))) {
            cli_error("out of memory");
            rc = -1;
        }
        if (rc == 0 && rgrun_config_check(&o->c, err, sizeof err) != RG_OK) {
            cli_error("point %s: %s", g->name[i], err);
            rc = -1;
        }
        /* what rgrun_create would find only after allocating N spheres */
        if (rc == 0 && !o->from &&
            o->c.p.phi > rgi_phi_max(o->c.p.N) * (1.0 + 1e-9)) {
            cli_error("point %s: phi = %g is above what the initialiser "
                      "reaches for N = %d (at most %.4f)",
                      g->name[i], o->c.p.phi, o->c.p.N,
                      rgi_phi_max(o->c.p.N));
            rc = -1;
        }
        if (rc == 0 && o->from && access(o->from, R_OK) != 0) {
            cli_error("point %s: --from %.1000s: %s", g->name[i], o->from,
                      strerror(errno));
            rc = -1;
        }
        av_free(&av);
        if (rc != 0) return -1; /* said why */
    }
    for (size_t i = 0; i < g->npoint; i++) {
        if (strlen(g->name[i]) > MAX_NAME) {
            cli_error("point name %.60s... is longer than %d bytes: vary "
                      "fewer options or use shorter values",
                      g->name[i], MAX_NAME);
            return -1;
        }
    }
    char **sorted = malloc(g->npoint * sizeof *sorted);
    if (!sorted) {
        cli_error("out of memory");
        return -1;
    }
    memcpy(sorted, g->name, g->npoint * sizeof *sorted);
    qsort(sorted, g->npoint, sizeof *sorted, cmp_name_ptr);
    for (size_t i = 1; i < g->npoint; i++)
        if (strcmp(sorted[i - 1], sorted[i]) == 0) {
            cli_error("two points share the directory name %s (a repeated "
                      "table row, values that differ only in characters "
                      "a name cannot hold, or --name-by leaving out an "
                      "option that varies)",
                      sorted[i]);
            free(sorted);
            return -1;
        }
    free(sorted);
    return 0;
}

/* ------------------------------------------------------------------ */
/* the state of a point on disk                                        */

typedef enum {
    PT_NEW,      /* no directory yet */
    PT_RERUN,    /* a directory without a result or checkpoint: --force */
    PT_RESUME,   /* a directory with a checkpoint: run --resume */
    PT_DONE,     /* complete: summary.json with "N" */
    PT_CONFLICT  /* complete, but with other parameters than the point's */
} pt_state;

static const char *state_word(pt_state s)
{
    switch (s) {
    case PT_NEW: return "new";
    case PT_RERUN: return "rerun";
    case PT_RESUME: return "resume";
    case PT_DONE: return "complete";
    case PT_CONFLICT: return "conflict";
    }
    return "?";
}

/* Summary keys that echo a run option, compared when a point is found
 * complete, so that a changed sweep does not silently keep old results. */
static const struct {
    const char *opt, *key;
} echoed[] = {
    {"N", "N"},         {"phi", "phi"},
    {"e", "e"},         {"beta", "beta"},
    {"kappa", "kappa"}, {"shear", "shear"},
    {"seed", "seed"},   {"T0", "T0"},
    {"warmup", "warmup"}, {"collisions", "collisions_per_particle"},
    {"sample-every", "sample_every"},
};

/* Does summary.json of a complete point agree with the point's options
 * o? 1, or 0 with the first difference in why. */
static int summary_agrees(const jv_object *js, const cli_run_opts *o,
                          char *why, size_t len)
{
    for (size_t k = 0; k < sizeof echoed / sizeof echoed[0]; k++) {
        const cli_spec *sp = cli_find_spec(echoed[k].opt);
        const jv_pair *pr = jv_get(js, echoed[k].key);
        if (!sp || !pr || pr->kind != JV_NUMBER) continue;
        /* with --from, N, phi and T0 come from the file */
        if (o->from && (strcmp(sp->name, "N") == 0 ||
                        strcmp(sp->name, "phi") == 0 ||
                        strcmp(sp->name, "T0") == 0))
            continue;
        char want[64];
        cli_format_value(sp, o, want, sizeof want);
        if (strcmp(want, pr->text) == 0) continue;
        if (sp->type == CLI_DOUBLE &&
            strtod(want, NULL) == strtod(pr->text, NULL))
            continue;
        snprintf(why, len, "its summary.json has %s = %s, the sweep asks "
                 "--%s %s", echoed[k].key, pr->text, sp->name, want);
        return 0;
    }
    return 1;
}

/* Read DIR/<name>/summary.json: 1 and *js when it is a flat object with a
 * number "N", else 0. */
static int read_summary(const char *pdir, jv_object *js)
{
    char path[MAX_PATH + 32], err[200], *text;
    size_t len;
    snprintf(path, sizeof path, "%s/summary.json", pdir);
    if (slurp(path, MAX_SUMMARY, &text, &len) != 0) return 0;
    int rc = jv_parse(text, len, js, err, sizeof err);
    free(text);
    if (rc != 0) return 0;
    const jv_pair *n = jv_get(js, "N");
    if (!n || n->kind != JV_NUMBER) {
        jv_free(js);
        return 0;
    }
    return 1;
}

/* The state of point i; *wall its wall time when complete (else NaN). */
static pt_state classify(const grid *g, size_t i, const char *dir,
                         cli_run_opts *o, double *wall, char *why, size_t len)
{
    char pdir[MAX_PATH + 32], path[MAX_PATH + 64];
    snprintf(pdir, sizeof pdir, "%s/%s", dir, g->name[i]);
    *wall = (double)NAN;
    why[0] = '\0';
    jv_object js;
    if (read_summary(pdir, &js)) {
        argvec av = {NULL, 0, 0, 0};
        point_args(g, i, 0, &av);
        int agree = 1;
        /* the point parsed before (build_points); quietly skip the check
         * should it not now */
        if (!av.oom && cli_run_parse(av.n, av.v, o) == 0)
            agree = summary_agrees(&js, o, why, len);
        av_free(&av);
        const jv_pair *w = jv_get(&js, "wall_seconds");
        if (w && w->kind == JV_NUMBER) *wall = strtod(w->text, NULL);
        jv_free(&js);
        return agree ? PT_DONE : PT_CONFLICT;
    }
    if (!is_dir(pdir)) return PT_NEW;
    snprintf(path, sizeof path, "%s/%s", pdir, RGCK_FILE);
    return access(path, F_OK) == 0 ? PT_RESUME : PT_RERUN;
}

/* ------------------------------------------------------------------ */
/* running the points                                                  */

typedef struct {
    pid_t pid;      /* 0: free */
    size_t point;   /* index into the grid */
    pt_state how;   /* PT_NEW, PT_RERUN or PT_RESUME */
    double t0;      /* wall clock at its start */
} slot;

typedef struct {
    const grid *g;
    const char *dir;
    int quiet;
    int jobs;
    slot *slots;
    size_t total;        /* points of this shard */
    size_t before;       /* complete before this sweep started */
    size_t done;         /* completed by this sweep */
    size_t failed;       /* failed (conflicts included) */
    size_t stopped;      /* interrupted by a stop */
    size_t waiting;      /* not started yet */
    int running;
    double sum_wall;     /* wall seconds of complete points (for the ETA) */
    size_t n_wall;
    double t_start;
    sbuf failures;       /* names of failed points, ", "-separated */
    size_t n_fail_names;
} runner;

/* Wall time left: the mean time of the complete points for every point
 * waiting or running (less what the running ones have had), spread over
 * the job slots. */
static double time_left(const runner *r, double now)
{
    size_t todo = r->waiting + (size_t)r->running;
    if (todo == 0) return 0;
    if (r->n_wall == 0) return (double)NAN;
    double mean = r->sum_wall / (double)r->n_wall;
    double work = mean * (double)todo;
    for (int s = 0; s < r->jobs; s++)
        if (r->slots[s].pid > 0) work -= fmin(now - r->slots[s].t0, mean);
    size_t lanes = todo < (size_t)r->jobs ? todo : (size_t)r->jobs;
    return fmax(work, 0.0) / (double)lanes;
}

static void progress(const runner *r, const char *head)
{
    double now = cli_wall_seconds();
    char el[32], left[32];
    cli_format_hms(now - r->t_start, el, sizeof el);
    cli_format_hms(time_left(r, now), left, sizeof left);
    fprintf(stderr,
            "roughgas sweep: %s%zu/%zu complete, %d running, %zu failed, %zu "
            "waiting; %s elapsed, %s left\n",
            head, r->before + r->done, r->total, r->running, r->failed,
            r->waiting, el, left);
}

static void note_failure(runner *r, size_t point)
{
    r->failed++;
    if (r->n_fail_names < 20) {
        if (r->failures.n) sb_puts(&r->failures, ", ");
        sb_puts(&r->failures, r->g->name[point]);
    }
    r->n_fail_names++;
}

/* The pid of another process that holds the run lock of directory pdir
 * (roughgas run's DIR/.lock), or 0. */
static long busy_pid(const char *pdir)
{
    char path[MAX_PATH + 64];
    snprintf(path, sizeof path, "%s/.lock", pdir);
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return 0;
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    long pid = 0;
    if (fcntl(fd, F_GETLK, &fl) == 0 && fl.l_type != F_UNLCK)
        pid = fl.l_pid > 0 ? (long)fl.l_pid : -1;
    close(fd);
    return pid;
}

/* Lock DIR/.sweep-K-of-M.lock for this process (fcntl, released when the
 * process ends); the descriptor, or -1 with a message when another sweep
 * holds it or it cannot be made. Shards of one sweep lock files of their
 * own, so that they can share a directory. */
static int shard_lock(const char *dir, long k, long m)
{
    char path[MAX_PATH + 64];
    long pid;
    snprintf(path, sizeof path, "%s/.sweep-%ld-of-%ld.lock", dir, k, m);
    int fd = cli_lock_file(path, &pid);
    if (fd >= 0) return fd;
    if (pid > 0)
        cli_error("%s is in use by another sweep (pid %ld) of the same shard "
                  "%ld/%ld: wait for it, or stop it",
                  dir, pid, k, m);
    else
        cli_error("%s: cannot lock %s: %s", dir, path, strerror(errno));
    return -1;
}

/* Start point i in a free slot; 0, or -1 when it could not be started
 * (counted as failed, reported). */
static int start_point(runner *r, slot *sl, size_t i, pt_state how,
                       const sigset_t *child_mask)
{
    const grid *g = r->g;
    char pdir[MAX_PATH + 32], out[MAX_PATH + 64], errp[MAX_PATH + 64];
    snprintf(pdir, sizeof pdir, "%s/%s", r->dir, g->name[i]);
    snprintf(out, sizeof out, "%s/run.out", pdir);
    snprintf(errp, sizeof errp, "%s/run.err", pdir);
    if (how == PT_NEW && mkdir(pdir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "roughgas sweep: FAILED %s: cannot create %s: %s\n",
                g->name[i], pdir, strerror(errno));
        note_failure(r, i);
        return -1;
    }
    long other = busy_pid(pdir);
    if (other != 0) {
        /* another sweep (or run) is at it: leave its logs alone */
        fprintf(stderr,
                "roughgas sweep: FAILED %s: its directory is in use by "
                "another roughgas process (pid %ld)\n",
                g->name[i], other);
        note_failure(r, i);
        return -1;
    }
    char ferr[MAX_PATH + 128] = "";
    int fo = open(out, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fo < 0)
        snprintf(ferr, sizeof ferr, "cannot open %s: %s", out,
                 strerror(errno));
    int fe = open(errp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fe < 0 && !ferr[0])
        snprintf(ferr, sizeof ferr, "cannot open %s: %s", errp,
                 strerror(errno));
    argvec av = {NULL, 0, 0, 0};
    av_push(&av, "roughgas");
    av_push(&av, "run");
    if (how == PT_RESUME) {
        sbuf b = {NULL, 0, 0, 0};
        sb_printf(&b, "--resume=%s", pdir);
        if (b.oom) av.oom = 1;
        else av_push(&av, b.s);
        sb_free(&b);
        point_args(g, i, 1, &av);
    } else {
        point_args(g, i, 0, &av);
        sbuf b = {NULL, 0, 0, 0};
        sb_printf(&b, "--out=%s", pdir);
        if (b.oom) av.oom = 1;
        else av_push(&av, b.s);
        sb_free(&b);
        av_push(&av, "--force"); /* the directory is the sweep's */
    }
    av_push(&av, "--quiet");
    const char *why = ferr[0] ? ferr : av.oom ? "out of memory" : NULL;
    pid_t pid = -1;
    if (!why) {
        pid_t parent = getpid();
        fflush(NULL);
        pid = fork();
        if (pid == 0) {
            /* the child: run.out, run.err, the signal mask it had */
            sigprocmask(SIG_SETMASK, child_mask, NULL);
#ifdef __linux__
            /* should the sweep die, its points stop cleanly */
            prctl(PR_SET_PDEATHSIG, SIGTERM);
            if (getppid() != parent) _exit(1);
#else
            (void)parent;
#endif
            int null = open("/dev/null", O_RDONLY | O_CLOEXEC);
            if (null >= 0) dup2(null, STDIN_FILENO);
            dup2(fo, STDOUT_FILENO);
            dup2(fe, STDERR_FILENO);
            execv("/proc/self/exe", av.v);
            char msg[200];
            int n = snprintf(msg, sizeof msg,
                             "roughgas sweep: cannot execute /proc/self/exe: "
                             "%s\n",
                             strerror(errno));
            if (n > 0 && write(STDERR_FILENO, msg, (size_t)n) < 0) _exit(127);
            _exit(127);
        }
        if (pid < 0) why = strerror(errno);
    }
    if (fo >= 0) close(fo);
    if (fe >= 0) close(fe);
    av_free(&av);
    if (why) {
        fprintf(stderr, "roughgas sweep: FAILED %s: cannot start it: %s\n",
                g->name[i], why);
        note_failure(r, i);
        return -1;
    }
    sl->pid = pid;
    sl->point = i;
    sl->how = how;
    sl->t0 = cli_wall_seconds();
    r->running++;
    if (!r->quiet)
        fprintf(stderr, "roughgas sweep: %-6s %s%s\n",
                how == PT_RESUME  ? "resume"
                : how == PT_RERUN ? "rerun"
                                  : "start",
                g->name[i],
                how == PT_RESUME  ? " (from its checkpoint)"
                : how == PT_RERUN ? " (incomplete: run again with --force)"
                                  : "");
    return 0;
}

static const char *signal_name(int sig)
{
    switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGKILL: return "SIGKILL";
    case SIGSEGV: return "SIGSEGV";
    case SIGABRT: return "SIGABRT";
    case SIGBUS: return "SIGBUS";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
    }
}

/* A point's process has ended with status st. */
static void finish_point(runner *r, slot *sl, int st, int stopping)
{
    const grid *g = r->g;
    size_t i = sl->point;
    double wall = cli_wall_seconds() - sl->t0;
    char pdir[MAX_PATH + 32], errp[MAX_PATH + 64], msg[600];
    snprintf(pdir, sizeof pdir, "%s/%s", r->dir, g->name[i]);
    snprintf(errp, sizeof errp, "%s/run.err", pdir);
    sl->pid = 0;
    r->running--;
    int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    int sig = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
    jv_object js;
    if (code == 0 && read_summary(pdir, &js)) {
        /* the whole run's wall time (a resumed point's earlier sessions
         * included) is the better guess of what a point takes */
        const jv_pair *w = jv_get(&js, "wall_seconds");
        double whole = w && w->kind == JV_NUMBER ? strtod(w->text, NULL) : wall;
        jv_free(&js);
        r->done++;
        r->sum_wall += isfinite(whole) && whole >= wall ? whole : wall;
        r->n_wall++;
        if (!r->quiet) {
            char head[300], t[32];
            if (wall < 60)
                snprintf(t, sizeof t, "%.2g s", wall);
            else
                cli_format_hms(wall, t, sizeof t);
            snprintf(head, sizeof head, "done   %s in %s | ", g->name[i], t);
            progress(r, head);
        }
        return;
    }
    if (stopping && (code == 128 + SIGINT || code == 128 + SIGTERM || sig)) {
        r->stopped++;
        fprintf(stderr, "roughgas sweep: stopped %s%s\n", g->name[i],
                sig ? " (killed: it continues from its last checkpoint, if "
                      "any)"
                    : " (checkpoint written)");
        return;
    }
    last_line(errp, msg, sizeof msg);
    char how[64];
    if (sig)
        snprintf(how, sizeof how, "killed by %s", signal_name(sig));
    else if (code == 0)
        snprintf(how, sizeof how, "exit status 0 but no summary.json");
    else
        snprintf(how, sizeof how, "exit status %d", code);
    note_failure(r, i);
    fprintf(stderr, "roughgas sweep: FAILED %s (%s): %s\n", g->name[i], how,
            msg[0] ? msg : "(nothing on its stderr)");
}

/* The number of CPUs this process may use. */
static int default_jobs(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
#ifdef CPU_COUNT
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) {
        long a = CPU_COUNT(&set);
        if (a > 0 && (n < 1 || a < n)) n = a;
    }
#endif
    return n < 1 ? 1 : n > 4096 ? 4096 : (int)n;
}

/* Run the points todo[0..ntodo) (states how[]); the exit status. */
static int run_points(runner *r, const size_t *todo, const pt_state *how,
                      size_t ntodo, double every)
{
    sigset_t block, old;
    sigemptyset(&block);
    sigaddset(&block, SIGCHLD);
    /* a stop signal ignored from the start (a background job of a
     * script, nohup-like launchers) stays ignored by the sweep */
    static const int stops[] = {SIGINT, SIGTERM};
    for (int k = 0; k < 2; k++) {
        struct sigaction sa;
        if (sigaction(stops[k], NULL, &sa) == 0 && sa.sa_handler == SIG_IGN)
            continue;
        sigaddset(&block, stops[k]);
    }
    sigprocmask(SIG_BLOCK, &block, &old);
    size_t next = 0;
    int stopping = 0;
    double last = cli_wall_seconds();
    r->waiting = ntodo;
    for (;;) {
        sigset_t pend;
        if (sigpending(&pend) == 0 &&
            (sigismember(&pend, SIGINT) == 1 ||
             sigismember(&pend, SIGTERM) == 1))
            goto idle; /* a stop is on its way: start nothing more */
        while (!stopping && next < ntodo && r->running < r->jobs) {
            slot *sl = NULL;
            for (int s = 0; s < r->jobs && !sl; s++)
                if (r->slots[s].pid == 0) sl = &r->slots[s];
            r->waiting--;
            start_point(r, sl, todo[next], how[next], &old);
            next++;
        }
        if (r->running == 0) break;
    idle:;
        /* sleep until a point ends, a stop signal, or the next progress
         * line; at most 1 s */
        double now = cli_wall_seconds();
        double nap = every - (now - last);
        if (nap < 0.05) nap = 0.05;
        if (nap > 1.0) nap = 1.0;
        struct timespec ts;
        ts.tv_sec = (time_t)nap;
        ts.tv_nsec = (long)((nap - (double)ts.tv_sec) * 1e9);
        int sig = sigtimedwait(&block, NULL, &ts);
        if (sig == SIGINT || sig == SIGTERM) {
            if (!stopping)
                fprintf(stderr,
                        "roughgas sweep: %s: stopping %d running point(s) "
                        "(each writes a checkpoint), starting no more\n",
                        signal_name(sig), r->running);
            stopping = sig;
            /* the other one of the two: a point that got this signal too
             * (from the terminal, or from Slurm) stops once, cleanly, where
             * the same signal twice would kill it */
            int fwd = sig == SIGINT ? SIGTERM : SIGINT;
            for (int s = 0; s < r->jobs; s++)
                if (r->slots[s].pid > 0) kill(r->slots[s].pid, fwd);
        }
        int st;
        pid_t pid;
        while ((pid = waitpid(-1, &st, WNOHANG)) > 0)
            for (int s = 0; s < r->jobs; s++)
                if (r->slots[s].pid == pid) {
                    finish_point(r, &r->slots[s], st, stopping);
                    last = cli_wall_seconds();
                }
        now = cli_wall_seconds();
        if (!r->quiet && now - last >= every && r->running > 0) {
            progress(r, "");
            last = now;
        }
    }
    /* leave SIGCHLD, SIGINT and SIGTERM blocked: a signal now, after the
     * last point, is not lost but has nothing left to stop */
    size_t left = r->waiting + r->stopped;
    char el[32];
    cli_format_hms(cli_wall_seconds() - r->t_start, el, sizeof el);
    if (stopping) {
        fprintf(stderr,
                "roughgas sweep: stopped by %s after %s: %zu/%zu complete, "
                "%zu failed, %zu not finished; run the same command again to "
                "continue\n",
                signal_name(stopping), el, r->before + r->done, r->total,
                r->failed, left);
        return 128 + stopping;
    }
    if (r->failed) {
        fprintf(stderr,
                "roughgas sweep: finished in %s with %zu failed point(s): "
                "%zu/%zu complete; failed: %s%s (see %s/<point>/run.err)\n",
                el, r->failed, r->before + r->done, r->total,
                r->failures.s ? r->failures.s : "",
                r->n_fail_names > 20 ? ", ..." : "", r->dir);
        return 1;
    }
    if (!r->quiet)
        fprintf(stderr,
                "roughgas sweep: finished in %s: %zu/%zu complete (%zu run "
                "now, %zu before); roughgas collect %s gathers them\n",
                el, r->before + r->done, r->total, r->done, r->before, r->dir);
    return 0;
}

/* ------------------------------------------------------------------ */
/* roughgas sweep                                                      */

/* --name-by N,e,beta: the run options that name a point. */
static int parse_name_by(grid *g, const char *list)
{
    g->name_by = 1;
    const char *p = list;
    while (1) {
        size_t n = strcspn(p, ",");
        char opt[64];
        if (n == 0 || n >= sizeof opt) {
            cli_error("--name-by %.100s: need run option names separated by "
                      "commas (N,e,beta)",
                      list);
            return -1;
        }
        memcpy(opt, p, n);
        opt[n] = '\0';
        size_t k = spec_index(opt);
        if (k == (size_t)-1) {
            cli_error("--name-by: '%s' is not a run option (see roughgas run "
                      "--help)",
                      opt);
            return -1;
        }
        g->named[k] = 1;
        if (p[n] == '\0') return 0;
        p += n + 1;
    }
}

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
            "letters, digits and\n. + - become '-').\n\n"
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
            default_jobs());
}

/* The value of a sweep option at argv[*a]; NULL after printing why. */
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

/* DIR/sweep.tsv: index, name, N and every option with a value. */
static int write_sweep_tsv(const grid *g, const char *dir)
{
    size_t kN = spec_index("N");
    int col[CLI_MAX_OPTS];
    for (size_t k = 0; k < g->nspec; k++)
        col[k] = g->text[k] || varies(g, k) || (k == kN && g->with_N);
    sbuf b = {NULL, 0, 0, 0};
    sb_puts(&b, "index\tname");
    for (size_t k = 0; k < g->nspec; k++)
        if (col[k]) sb_printf(&b, "\t%s", cli_spec_at(k)->name);
    if (g->config) sb_puts(&b, "\tconfig");
    sb_putc(&b, '\n');
    for (size_t i = 0; i < g->npoint && !b.oom; i++) {
        sb_printf(&b, "%zu\t%s", i, g->name[i]);
        for (size_t k = 0; k < g->nspec; k++) {
            if (!col[k]) continue;
            const char *v = point_value(g, i, k);
            sb_putc(&b, '\t');
            sb_puts(&b, v ? v : g->N_text);
        }
        if (g->config) sb_printf(&b, "\t%s", g->config);
        sb_putc(&b, '\n');
    }
    if (b.oom) {
        sb_free(&b);
        cli_error("out of memory");
        return -1;
    }
    char path[MAX_PATH + 32];
    snprintf(path, sizeof path, "%s/sweep.tsv", dir);
    int rc = write_atomic(path, b.s, b.n);
    sb_free(&b);
    return rc;
}

int cli_sweep(int argc, char **argv)
{
    grid g;
    memset(&g, 0, sizeof g);
    g.nspec = cli_nspecs();
    g.nrow = 1;
    for (size_t k = 0; k < CLI_MAX_OPTS; k++) g.tcol[k] = -1;
    const char *dir = NULL;
    long jobs = 0, shard_k = 1, shard_m = 1;
    long long every = 10;
    int quiet = 0, dry = 0, rc = 2, lockfd = -1;
    cli_run_opts *o = NULL;
    size_t *todo = NULL;
    pt_state *how = NULL;
    runner r;
    memset(&r, 0, sizeof r);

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
        const char *v;
        if (strcmp(name, "quiet") == 0 || strcmp(name, "dry-run") == 0) {
            if (eq) {
                cli_error("option '--%s' takes no value", name);
                return 2;
            }
            if (name[0] == 'q') quiet = 1;
            else dry = 1;
        } else if (strcmp(name, "out") == 0) {
            if (!(v = opt_value(argc, argv, &a, eq, name))) return 2;
            if (!v[0]) {
                cli_error("--out: an empty directory name");
                return 2;
            }
            dir = v;
        } else if (strcmp(name, "table") == 0) {
            if (!(v = opt_value(argc, argv, &a, eq, name))) return 2;
            g.table = v;
        } else if (strcmp(name, "name-by") == 0) {
            if (!(v = opt_value(argc, argv, &a, eq, name))) return 2;
            if (parse_name_by(&g, v) != 0) return 2;
        } else if (strcmp(name, "jobs") == 0) {
            long long j;
            if (!(v = opt_value(argc, argv, &a, eq, name))) return 2;
            if (cli_parse_long(v, &j) != 0 || j < 1 || j > 4096) {
                cli_error("--jobs %.100s: need an integer in 1..4096", v);
                return 2;
            }
            jobs = (long)j;
        } else if (strcmp(name, "progress-every") == 0) {
            if (!(v = opt_value(argc, argv, &a, eq, name))) return 2;
            if (cli_parse_long(v, &every) != 0 || every < 1 || every > 3600) {
                cli_error("--progress-every %.100s: need seconds in 1..3600",
                          v);
                return 2;
            }
        } else if (strcmp(name, "shard") == 0) {
            if (!(v = opt_value(argc, argv, &a, eq, name))) return 2;
            if (parse_shard(v, &shard_k, &shard_m) != 0) {
                cli_error("--shard %.100s: need K/M with integers 1 <= K <= M "
                          "(this is part K of M, e.g. --shard 1/4)",
                          v);
                return 2;
            }
        } else {
            size_t k = spec_index(name);
            if (k == (size_t)-1) {
                cli_error("unknown option '--%s' (neither a sweep option nor "
                          "a run option: see roughgas sweep --help)",
                          name);
                return 2;
            }
            if (refused_run_option(name, "")) return 2;
            const cli_spec *sp = cli_spec_at(k);
            if (eq)
                v = eq + 1;
            else if (sp->type == CLI_BOOL &&
                     (a + 1 >= argc || argv[a + 1][0] == '-'))
                v = "1"; /* a bare switch, as in roughgas run */
            else if (!(v = opt_value(argc, argv, &a, eq, name)))
                return 2;
            if (g.text[k]) {
                cli_error("option '--%s' is given twice (give one list: "
                          "--%s A,B)",
                          name, name);
                return 2;
            }
            g.text[k] = v;
        }
    }
    if (!dir) {
        cli_error("sweep: --out DIR is required (each point runs in "
                  "DIR/<name>)");
        return 2;
    }
    o = malloc(sizeof *o);
    if (!o) {
        cli_error("out of memory");
        return 1;
    }
    if (split_lists(&g) != 0 || (g.table && read_table(&g) != 0) ||
        build_points(&g, o) != 0)
        goto out;
    if (is_dir(dir) == 0 && access(dir, F_OK) == 0) {
        cli_error("--out %s exists and is not a directory", dir);
        goto out;
    }

    /* the points of this shard and their states */
    r.g = &g;
    r.dir = dir;
    r.quiet = quiet;
    r.jobs = jobs > 0 ? (int)jobs : default_jobs();
    r.t_start = cli_wall_seconds();
    todo = malloc((g.npoint + 1) * sizeof *todo);
    how = malloc((g.npoint + 1) * sizeof *how);
    r.slots = calloc((size_t)r.jobs, sizeof *r.slots);
    if (!todo || !how || !r.slots) {
        cli_error("out of memory");
        rc = 1;
        goto out;
    }
    if (!dry && mkdir_p(dir) != 0) {
        cli_error("cannot create the sweep directory %s: %s", dir,
                  strerror(errno));
        goto out;
    }
    /* one sweep process per shard of a directory: a second one would start
     * the same points and fail on their run locks */
    if (!dry && (lockfd = shard_lock(dir, shard_k, shard_m)) < 0) goto out;
    rc = 1;
    if (!dry && write_sweep_tsv(&g, dir) != 0) goto out;
    if (dry) printf("index\tname\tstate\n");
    size_t ntodo = 0;
    for (size_t i = (size_t)(shard_k - 1); i < g.npoint; i += (size_t)shard_m) {
        double wall;
        char why[400];
        pt_state s = classify(&g, i, dir, o, &wall, why, sizeof why);
        r.total++;
        if (dry) {
            printf("%zu\t%s\t%s\n", i, g.name[i], state_word(s));
            continue;
        }
        if (s == PT_DONE) {
            r.before++;
            if (isfinite(wall) && wall >= 0) {
                r.sum_wall += wall;
                r.n_wall++;
            }
        } else if (s == PT_CONFLICT) {
            fprintf(stderr,
                    "roughgas sweep: FAILED %s (conflict): %s; remove %s/%s "
                    "to run it again, or use another --out\n",
                    g.name[i], why, dir, g.name[i]);
            note_failure(&r, i);
        } else {
            todo[ntodo] = i;
            how[ntodo++] = s;
        }
    }
    if (dry) {
        rc = fflush(stdout) == 0 ? 0 : 1;
        goto out;
    }
    if (!quiet) {
        char sh[64] = "";
        if (shard_m > 1)
            snprintf(sh, sizeof sh, ", shard %ld/%ld: %zu of them", shard_k,
                     shard_m, r.total);
        fprintf(stderr,
                "roughgas sweep: %zu point%s%s -> %s: %zu complete, %zu to "
                "run, %d at a time\n",
                g.npoint, g.npoint == 1 ? "" : "s", sh, dir, r.before, ntodo,
                r.jobs);
    }
    rc = run_points(&r, todo, how, ntodo, (double)every);
out:
    if (lockfd >= 0) close(lockfd);
    sb_free(&r.failures);
    free(r.slots);
    free(todo);
    free(how);
    free(o);
    grid_free(&g);
    return rc;
}

/* ------------------------------------------------------------------ */
/* roughgas collect                                                    */

typedef struct {
    char *name;     /* the point's directory name */
    jv_object js;   /* its summary */
    size_t *col;    /* column of each pair */
} row;

static int cmp_row(const void *a, const void *b)
{
    return name_cmp(((const row *)a)->name, ((const row *)b)->name);
}

static void collect_help(FILE *f)
{
    fprintf(f,
            "usage: roughgas collect DIR [--out FILE]\n\n"
            "Gathers every DIR/*/summary.json (the points of a sweep, or any "
            "run directories)\ninto one TSV table: a header line, then one "
            "row per point sorted by name\n(numbers inside names by value). "
            "Columns: point (the directory name), the\nparameters N phi e "
            "beta kappa shear seed, then every other key in the order\nof "
            "the files. Numbers as written in the JSON, booleans true/false, "
            "null and\nmissing keys NA; tabs and newlines inside strings "
            "become spaces.\n\n"
            "options:\n"
            "  --out FILE  write the table to FILE (atomically) instead of "
            "stdout\n"
            "  --help      this text\n\n"
            "A malformed summary.json is reported with its file name and "
            "skipped; exit\nstatus 0, 1 when a file was skipped or nothing "
            "was found, 2 bad usage.\n");
}

/* Cell text of a value: tabs and line breaks become spaces. */
static void put_cell(sbuf *b, const jv_pair *pr)
{
    if (!pr) {
        sb_puts(b, "NA");
        return;
    }
    switch (pr->kind) {
    case JV_NULL: sb_puts(b, "NA"); break;
    case JV_TRUE: sb_puts(b, "true"); break;
    case JV_FALSE: sb_puts(b, "false"); break;
    case JV_NUMBER: sb_puts(b, pr->text); break;
    case JV_STRING:
        for (const char *c = pr->text; *c; c++)
            sb_putc(b, *c == '\t' || *c == '\n' || *c == '\r' ? ' ' : *c);
        break;
    }
}

int cli_collect(int argc, char **argv)
{
    const char *dir = NULL, *out = NULL;
    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            collect_help(stdout);
            return 0;
        }
        if (strcmp(arg, "--out") == 0 || strncmp(arg, "--out=", 6) == 0) {
            const char *v = arg[5] == '=' ? arg + 6
                            : a + 1 < argc ? argv[++a]
                                           : NULL;
            if (!v || !v[0]) {
                cli_error("collect: option '--out' needs a file name");
                return 2;
            }
            out = v;
        } else if (arg[0] == '-' && arg[1] != '\0') {
            cli_error("unknown collect option '%.100s' (see roughgas collect "
                      "--help)",
                      arg);
            return 2;
        } else if (dir) {
            cli_error("collect: one directory only ('%.200s' and '%.200s')",
                      dir, arg);
            return 2;
        } else {
            dir = arg;
        }
    }
    if (!dir) {
        cli_error("collect: which directory? usage: roughgas collect DIR "
                  "[--out FILE]");
        return 2;
    }
    DIR *d = opendir(dir);
    if (!d) {
        cli_error("collect: cannot read the directory %s: %s", dir,
                  strerror(errno));
        return 2;
    }
    row *rows = NULL;
    size_t nrow = 0, caprow = 0, nincomplete = 0;
    int bad = 0, oom = 0;
    sbuf incomplete = {NULL, 0, 0, 0};
    struct dirent *de;
    while ((de = readdir(d)) != NULL && !oom) {
        if (de->d_name[0] == '.') continue;
        char pdir[MAX_PATH], path[MAX_PATH + 32], err[200], *text;
        size_t len;
        if (snprintf(pdir, sizeof pdir, "%s/%s", dir, de->d_name) >=
            (int)sizeof pdir)
            continue;
        if (!is_dir(pdir)) continue;
        snprintf(path, sizeof path, "%s/summary.json", pdir);
        if (slurp(path, MAX_SUMMARY, &text, &len) != 0) {
            if (errno == ENOENT) {
                if (nincomplete < 5) {
                    if (incomplete.n) sb_puts(&incomplete, ", ");
                    sb_puts(&incomplete, de->d_name);
                }
                nincomplete++;
            } else {
                fprintf(stderr, "roughgas collect: %s: %s; skipped\n", path,
                        errno == EFBIG ? "larger than 16 MiB"
                                       : strerror(errno));
                bad = 1;
            }
            continue;
        }
        jv_object js;
        int prc = jv_parse(text, len, &js, err, sizeof err);
        free(text);
        if (prc != 0) {
            fprintf(stderr, "roughgas collect: %s is malformed: %s; skipped\n",
                    path, err);
            bad = 1;
            continue;
        }
        if (nrow == caprow) {
            size_t cap = caprow ? 2 * caprow : 64;
            row *t = realloc(rows, cap * sizeof *t);
            if (!t) {
                jv_free(&js);
                oom = 1;
                break;
            }
            rows = t;
            caprow = cap;
        }
        rows[nrow].name = strdup(de->d_name);
        rows[nrow].js = js;
        rows[nrow].col = malloc((js.n + 1) * sizeof(size_t));
        nrow++;
        if (!rows[nrow - 1].name || !rows[nrow - 1].col) oom = 1;
    }
    closedir(d);
    int rc = 0;
    sbuf b = {NULL, 0, 0, 0};
    const char **cols = NULL;
    size_t ncol = 0, capcol = 0;
    if (oom) {
        cli_error("out of memory");
        rc = 1;
        goto done;
    }
    if (nincomplete)
        fprintf(stderr,
                "roughgas collect: warning: %zu director%s without "
                "summary.json (not complete): %s%s\n",
                nincomplete, nincomplete == 1 ? "y" : "ies", incomplete.s,
                nincomplete > 5 ? ", ..." : "");
    if (nrow == 0) {
        cli_error("collect: no %s/*/summary.json to collect", dir);
        rc = 1;
        goto done;
    }
    qsort(rows, nrow, sizeof *rows, cmp_row);
    /* columns: the parameters found, then the other keys by first
     * appearance; a pair's position is a good first guess of its column */
    static const char *params[] = {"N",     "phi",   "e",   "beta",
                                   "kappa", "shear", "seed"};
    size_t nparam = sizeof params / sizeof params[0];
    capcol = nparam + 64;
    cols = malloc(capcol * sizeof *cols);
    if (!cols) {
        cli_error("out of memory");
        rc = 1;
        goto done;
    }
    for (size_t p = 0; p < nparam; p++)
        for (size_t i = 0; i < nrow; i++)
            if (jv_get(&rows[i].js, params[p])) {
                cols[ncol++] = params[p];
                break;
            }
    for (size_t i = 0; i < nrow; i++)
        for (size_t k = 0; k < rows[i].js.n; k++) {
            const char *key = rows[i].js.pair[k].key;
            size_t c = ncol;
            if (k < ncol && strcmp(cols[k], key) == 0)
                c = k;
            else
                for (size_t q = 0; q < ncol; q++)
                    if (strcmp(cols[q], key) == 0) {
                        c = q;
                        break;
                    }
            if (c == ncol) {
                if (ncol == capcol) {
                    const char **t =
                        realloc(cols, 2 * capcol * sizeof *cols);
                    if (!t) {
                        cli_error("out of memory");
                        rc = 1;
                        goto done;
                    }
                    cols = t;
                    capcol *= 2;
                }
                cols[ncol++] = key;
            }
            rows[i].col[k] = c;
        }
    sb_puts(&b, "point");
    for (size_t c = 0; c < ncol; c++) {
        sb_putc(&b, '\t');
        for (const char *s = cols[c]; *s; s++)
            sb_putc(&b, *s == '\t' || *s == '\n' || *s == '\r' ? ' ' : *s);
    }
    sb_putc(&b, '\n');
    const jv_pair **cell = calloc(ncol, sizeof *cell);
    if (!cell) {
        cli_error("out of memory");
        rc = 1;
        goto done;
    }
    for (size_t i = 0; i < nrow && !b.oom; i++) {
        memset(cell, 0, ncol * sizeof *cell);
        for (size_t k = 0; k < rows[i].js.n; k++)
            cell[rows[i].col[k]] = &rows[i].js.pair[k];
        sb_puts(&b, rows[i].name);
        for (size_t c = 0; c < ncol; c++) {
            sb_putc(&b, '\t');
            put_cell(&b, cell[c]);
        }
        sb_putc(&b, '\n');
    }
    free(cell);
    if (b.oom) {
        cli_error("out of memory");
        rc = 1;
        goto done;
    }
    if (out) {
        if (write_atomic(out, b.s, b.n) != 0) rc = 1;
    } else if (fwrite(b.s, 1, b.n, stdout) != b.n || fflush(stdout) != 0) {
        cli_error("collect: cannot write the table: %s", strerror(errno));
        rc = 1;
    }
    if (bad) rc = 1;
done:
    sb_free(&b);
    sb_free(&incomplete);
    free(cols);
    for (size_t i = 0; i < nrow; i++) {
        free(rows[i].name);
        free(rows[i].col);
        jv_free(&rows[i].js);
    }
    free(rows);
    return rc;
}
