/*
 * grid.c - the points of a sweep (see grid.h).
 */
#include "grid.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void rggrid_argv_push(rggrid_argv *a, const char *s)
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

void rggrid_argv_free(rggrid_argv *a)
{
    for (int k = 0; k < a->n; k++) free(a->v[k]);
    free(a->v);
    memset(a, 0, sizeof *a);
}

void rggrid_init(rggrid *g, const rggrid_opt *opt, size_t nopt)
{
    memset(g, 0, sizeof *g);
    g->nopt = nopt < RGGRID_MAX_OPTS ? nopt : RGGRID_MAX_OPTS;
    memcpy(g->own, opt, g->nopt * sizeof *opt);
    g->opt = g->own;
    g->nrow = 1;
    for (size_t k = 0; k < RGGRID_MAX_OPTS; k++) g->tcol[k] = -1;
}

void rggrid_free(rggrid *g)
{
    for (size_t k = 0; k < RGGRID_MAX_OPTS; k++) {
        free(g->listbuf[k]);
        free(g->item[k]);
    }
    rgtsv_free(&g->table);
    if (g->name)
        for (size_t i = 0; i < g->npoint; i++) free(g->name[i]);
    free(g->name);
    memset(g, 0, sizeof *g);
}

size_t rggrid_opt_index(const rggrid *g, const char *name)
{
    for (size_t k = 0; k < g->nopt; k++)
        if (strcmp(g->opt[k].name, name) == 0) return k;
    return (size_t)-1;
}

size_t rggrid_add_opt(rggrid *g, const char *name, int newrun, char *err,
                      size_t len)
{
    size_t k = rggrid_opt_index(g, name);
    if (k != (size_t)-1) return k;
    if (g->nadded == RGGRID_MAX_ADDED || g->nopt == RGGRID_MAX_OPTS ||
        strlen(name) >= RGGRID_ADDED_NAME) {
        snprintf(err, len, "--%.100s: too many such options (at most %d) or "
                 "too long a name", name, RGGRID_MAX_ADDED);
        return (size_t)-1;
    }
    char *n = g->added[g->nadded++];
    snprintf(n, RGGRID_ADDED_NAME, "%s", name);
    g->own[g->nopt].name = n;
    g->own[g->nopt].newrun = newrun;
    return g->nopt++;
}

const char *rggrid_refused(const char *name)
{
    if (strcmp(name, "resume") == 0)
        return "--resume: a sweep resumes its interrupted points by itself "
               "(run the same sweep command again)";
    if (strcmp(name, "force") == 0)
        return "--force: a sweep skips complete points and reruns incomplete "
               "ones by itself; to redo a point, remove its directory";
    return NULL;
}

int rggrid_own(const char *name)
{
    return strcmp(name, "out") == 0 || strcmp(name, "quiet") == 0 ||
           strcmp(name, "progress-every") == 0;
}

static int varies(const rggrid *g, size_t k)
{
    return g->tcol[k] >= 0 || g->item[k] != NULL;
}

rg_status rggrid_name_by(rggrid *g, const char *list, char *err, size_t len)
{
    g->name_by = 1;
    const char *p = list;
    for (;;) {
        size_t n = strcspn(p, ",");
        char opt[64];
        if (n == 0 || n >= sizeof opt) {
            snprintf(err, len, "--name-by %.100s: need run option names "
                               "separated by commas (N,e,beta)",
                     list);
            return RG_ERR_PARAM;
        }
        memcpy(opt, p, n);
        opt[n] = '\0';
        size_t k = rggrid_opt_index(g, opt);
        if (k == (size_t)-1) {
            snprintf(err, len, "--name-by: '%s' is not a run option (see "
                               "roughgas run --help)",
                     opt);
            return RG_ERR_PARAM;
        }
        g->named[k] = 1;
        if (p[n] == '\0') return RG_OK;
        p += n + 1;
    }
}

rg_status rggrid_split_lists(rggrid *g, char *err, size_t len)
{
    for (size_t k = 0; k < g->nopt; k++) {
        const char *t = g->text[k];
        const char *name = g->opt[k].name;
        if (!t) continue;
        if (t[0] == '\0') {
            snprintf(err, len, "--%s: an empty value", name);
            return RG_ERR_PARAM;
        }
        if (!strchr(t, ',')) continue;
        size_t n = 1;
        for (const char *c = t; *c; c++) n += *c == ',';
        g->listbuf[k] = strdup(t);
        g->item[k] = malloc(n * sizeof(char *));
        if (!g->listbuf[k] || !g->item[k]) {
            snprintf(err, len, "out of memory");
            return RG_ERR_NOMEM;
        }
        char *s = g->listbuf[k];
        for (size_t j = 0; j < n; j++) {
            char *c = strchr(s, ',');
            if (c) *c = '\0';
            if (s[0] == '\0') {
                snprintf(err, len, "--%s %.200s: an empty item in the list "
                                   "(items are separated by single commas, "
                                   "without spaces)",
                         name, t);
                return RG_ERR_PARAM;
            }
            for (size_t q = 0; q < j; q++)
                if (strcmp(g->item[k][q], s) == 0) {
                    snprintf(err, len, "--%s %.200s: '%.100s' is listed twice",
                             name, t, s);
                    return RG_ERR_PARAM;
                }
            g->item[k][j] = s;
            s = c ? c + 1 : s;
        }
        g->nitem[k] = n;
    }
    return RG_OK;
}

rg_status rggrid_table(rggrid *g, const char *name, char *text, size_t n,
                       char *err, size_t len)
{
    if (memchr(text, '\0', n)) {
        free(text);
        snprintf(err, len, "--table %.1000s: not a text file (a NUL byte)",
                 name);
        return RG_ERR_FORMAT;
    }
    rgtsv *t = &g->table;
    rg_status st = rgtsv_parse(text, n, RGTSV_BLANKS, RGGRID_MAX_POINTS, t,
                               err, len);
    if (st != RG_OK) return st;
    if (t->head_line) {
        if (t->ncol > RGGRID_MAX_OPTS) {
            snprintf(err, len, "%.1000s:%zu: more columns than there are run "
                               "options",
                     name, t->head_line);
            return RG_ERR_FORMAT;
        }
        for (size_t c = 0; c < t->ncol; c++) {
            const char *h = t->head[c];
            if (h[0] == '-' && h[1] == '-') h += 2;
            char where[1100];
            snprintf(where, sizeof where, "%.1000s:%zu: column ", name,
                     t->head_line);
            size_t k = rggrid_opt_index(g, h);
            if (k == (size_t)-1 && g->extra && g->extra(h)) {
                k = rggrid_add_opt(g, h, 1, err, len);
                if (k == (size_t)-1) return RG_ERR_FORMAT;
            }
            if (k != (size_t)-1 && rggrid_own(h)) {
                snprintf(err, len, "%s'%s' is the sweep's own option, not a "
                                   "point's",
                         where, h);
                return RG_ERR_FORMAT;
            }
            if (k == (size_t)-1) {
                snprintf(err, len, "%s'%.100s' is not a run option (see "
                                   "roughgas run --help)",
                         where, t->head[c]);
                return RG_ERR_FORMAT;
            }
            const char *why = rggrid_refused(h);
            if (why) {
                snprintf(err, len, "%s%s", where, why);
                return RG_ERR_FORMAT;
            }
            if (g->tcol[k] >= 0) {
                snprintf(err, len, "%s'%s' appears twice", where, h);
                return RG_ERR_FORMAT;
            }
            if (g->text[k]) {
                snprintf(err, len, "%s'%s' is also given on the command line "
                                   "as --%s",
                         where, h, h);
                return RG_ERR_FORMAT;
            }
            g->tcol[k] = (int)c;
        }
    }
    if (t->bad_line && t->bad_rows) {
        snprintf(err, len, "%.1000s: more than %d rows", name,
                 RGGRID_MAX_POINTS);
        return RG_ERR_FORMAT;
    }
    if (t->bad_line) {
        /* fields past one more than the options are not counted */
        int too_many = t->bad_fields > RGGRID_MAX_OPTS + 1;
        size_t nf = too_many ? RGGRID_MAX_OPTS + 1 : t->bad_fields;
        snprintf(err, len, "%.1000s:%zu: %s%zu field%s, but the header names "
                           "%zu columns",
                 name, t->bad_line, too_many ? "more than " : "", nf,
                 nf == 1 ? "" : "s", t->ncol);
        return RG_ERR_FORMAT;
    }
    if (!t->head_line) {
        snprintf(err, len, "--table %.1000s: no header line (the names of run "
                           "options, e.g. 'N e beta seed')",
                 name);
        return RG_ERR_FORMAT;
    }
    if (t->nrow == 0) {
        snprintf(err, len, "--table %.1000s: no rows below the header", name);
        return RG_ERR_FORMAT;
    }
    g->nrow = t->nrow;
    return RG_OK;
}

rg_status rggrid_count(rggrid *g, char *err, size_t len)
{
    double n = (double)g->nrow;
    for (size_t k = 0; k < g->nopt; k++)
        if (g->item[k]) n *= (double)g->nitem[k];
    if (n > RGGRID_MAX_POINTS) {
        snprintf(err, len, "the sweep has %.0f points, more than %d", n,
                 RGGRID_MAX_POINTS);
        return RG_ERR_PARAM;
    }
    g->npoint = (size_t)n;
    size_t kN = rggrid_opt_index(g, "N"), kfrom = rggrid_opt_index(g, "from");
    int Nvar = kN != (size_t)-1 && (varies(g, kN) || g->text[kN]);
    g->with_N = !(kfrom != (size_t)-1 && (varies(g, kfrom) || g->text[kfrom]) &&
                  !Nvar);
    g->name = calloc(g->npoint + 1, sizeof *g->name);
    if (!g->name) {
        snprintf(err, len, "out of memory");
        return RG_ERR_NOMEM;
    }
    return RG_OK;
}

const char *rggrid_value(const rggrid *g, size_t i, size_t k)
{
    size_t rem = i, idx = 0;
    for (size_t j = g->nopt; j-- > 0;) {
        if (!g->item[j]) continue;
        if (j == k) idx = rem % g->nitem[j];
        rem /= g->nitem[j];
    }
    if (g->tcol[k] >= 0) return rgtsv_row(&g->table, rem)[g->tcol[k]];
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

char *rggrid_point_name(const rggrid *g, size_t i)
{
    sbuf b = {NULL, 0, 0, 0};
    size_t kN = rggrid_opt_index(g, "N");
    if (g->with_N && kN != (size_t)-1 && !varies(g, kN))
        name_part(&b, "N", g->text[kN] ? g->text[kN] : g->N_text);
    for (size_t k = 0; k < g->nopt; k++)
        if (varies(g, k) && (!g->name_by || g->named[k]))
            name_part(&b, g->opt[k].name, rggrid_value(g, i, k));
    if (b.n == 0) sb_puts(&b, "point");
    if (b.oom) {
        sb_free(&b);
        return NULL;
    }
    return b.s;
}

void rggrid_point_args(const rggrid *g, size_t i, int resume, rggrid_argv *av)
{
    if (g->config) rggrid_argv_push(av, g->config);
    for (size_t k = 0; k < g->nopt; k++) {
        const char *v = rggrid_value(g, i, k);
        if (!v || (resume && g->opt[k].newrun)) continue;
        sbuf b = {NULL, 0, 0, 0};
        sb_printf(&b, "--%s=%s", g->opt[k].name, v);
        if (b.oom) av->oom = 1;
        else rggrid_argv_push(av, b.s);
        sb_free(&b);
    }
}

static int cmp_name_ptr(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

rg_status rggrid_check_names(const rggrid *g, char *err, size_t len)
{
    for (size_t i = 0; i < g->npoint; i++) {
        if (strlen(g->name[i]) > RGGRID_MAX_NAME) {
            snprintf(err, len, "point name %.60s... is longer than %d bytes: "
                               "vary fewer options or use shorter values",
                     g->name[i], RGGRID_MAX_NAME);
            return RG_ERR_PARAM;
        }
    }
    char **sorted = malloc((g->npoint + 1) * sizeof *sorted);
    if (!sorted) {
        snprintf(err, len, "out of memory");
        return RG_ERR_NOMEM;
    }
    memcpy(sorted, g->name, g->npoint * sizeof *sorted);
    qsort(sorted, g->npoint, sizeof *sorted, cmp_name_ptr);
    for (size_t i = 1; i < g->npoint; i++)
        if (strcmp(sorted[i - 1], sorted[i]) == 0) {
            snprintf(err, len, "two points share the directory name %s (a "
                               "repeated table row, values that differ only "
                               "in characters a name cannot hold, or "
                               "--name-by leaving out an option that varies)",
                     sorted[i]);
            free(sorted);
            return RG_ERR_PARAM;
        }
    free(sorted);
    return RG_OK;
}

void rggrid_sweep_tsv(const rggrid *g, sbuf *b)
{
    size_t kN = rggrid_opt_index(g, "N");
    int col[RGGRID_MAX_OPTS];
    for (size_t k = 0; k < g->nopt; k++)
        col[k] = g->text[k] || varies(g, k) || (k == kN && g->with_N);
    sb_puts(b, "index\tname");
    for (size_t k = 0; k < g->nopt; k++)
        if (col[k]) sb_printf(b, "\t%s", g->opt[k].name);
    if (g->config) sb_puts(b, "\tconfig");
    sb_putc(b, '\n');
    for (size_t i = 0; i < g->npoint && !b->oom; i++) {
        sb_printf(b, "%zu\t%s", i, g->name[i]);
        for (size_t k = 0; k < g->nopt; k++) {
            if (!col[k]) continue;
            const char *v = rggrid_value(g, i, k);
            sb_putc(b, '\t');
            sb_puts(b, v ? v : g->N_text);
        }
        if (g->config) sb_printf(b, "\t%s", g->config);
        sb_putc(b, '\n');
    }
}
