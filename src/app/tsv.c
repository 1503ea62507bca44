/*
 * tsv.c - the one reader of tables (see tsv.h).
 */
#include "tsv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "durable.h"

void rgtsv_free(rgtsv *t)
{
    free(t->text);
    free(t->head);
    free(t->cell);
    memset(t, 0, sizeof *t);
}

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/* Cut one line into fields (at most max, counting all in *nf); with tabs
 * every tab ends a field, with blanks runs of them do. */
static size_t cut_fields(char *p, rgtsv_sep sep, char **dst, size_t max)
{
    size_t nf = 0;
    if (sep == RGTSV_TABS) {
        while (p) {
            if (nf < max) dst[nf] = p;
            nf++;
            p = strchr(p, '\t');
            if (p) *p++ = '\0';
        }
        return nf;
    }
    for (;;) {
        while (is_blank(*p)) p++;
        if (*p == '\0' || (nf == 0 && *p == '#')) break;
        char *f = p;
        while (*p && !is_blank(*p)) p++;
        if (*p) *p++ = '\0';
        if (nf < max) dst[nf] = f;
        nf++;
    }
    return nf;
}

/* Fields of a line before cutting it (the header's count). */
static size_t count_fields(const char *p, rgtsv_sep sep)
{
    size_t nf = 0;
    if (sep == RGTSV_TABS) {
        nf = 1;
        for (; *p; p++) nf += *p == '\t';
        return nf;
    }
    for (;;) {
        while (is_blank(*p)) p++;
        if (*p == '\0' || (nf == 0 && *p == '#')) break;
        while (*p && !is_blank(*p)) p++;
        nf++;
    }
    return nf;
}

rg_status rgtsv_parse(char *text, size_t n, rgtsv_sep sep, size_t max_rows,
                      rgtsv *t, char *err, size_t len)
{
    memset(t, 0, sizeof *t);
    t->text = text;
    size_t cap = 0, lineno = 0;
    char *line = text;
    (void)n; /* the text ends at its NUL */
    while (line && *line) {
        char *nl = strchr(line, '\n');
        if (nl) *nl = '\0';
        lineno++;
        char *p = line;
        line = nl ? nl + 1 : NULL;
        if (sep == RGTSV_TABS && (*p == '\0' || *p == '#')) continue;
        if (!t->head) {
            size_t nf = count_fields(p, sep);
            if (nf == 0) continue;
            t->head = calloc(nf, sizeof *t->head);
            if (!t->head) goto oom;
            t->ncol = cut_fields(p, sep, t->head, nf);
            t->head_line = lineno;
            continue;
        }
        if ((t->nrow + 1) * t->ncol > cap) {
            size_t nc = cap ? 2 * cap : 64 * t->ncol;
            char **c = realloc(t->cell, (nc + 1) * sizeof *c);
            if (!c) goto oom;
            t->cell = c;
            cap = nc;
        }
        char **dst = t->cell + t->nrow * t->ncol;
        memset(dst, 0, t->ncol * sizeof *dst);
        size_t nf = cut_fields(p, sep, dst, t->ncol);
        if (sep == RGTSV_BLANKS) {
            if (nf == 0) continue;
            if (nf != t->ncol) {
                t->bad_line = lineno;
                t->bad_fields = nf;
                break;
            }
            if (max_rows && t->nrow >= max_rows) {
                t->bad_line = lineno;
                t->bad_rows = 1;
                break;
            }
        }
        t->nrow++;
    }
    return RG_OK;
oom:
    rgtsv_free(t);
    snprintf(err, len, "out of memory");
    return RG_ERR_NOMEM;
}

rg_status rgtsv_read(const char *path, size_t max, rgtsv_sep sep, rgtsv *t,
                     char *err, size_t len)
{
    char *text = NULL;
    size_t n = 0;
    memset(t, 0, sizeof *t);
    rg_status st = rgd_read(path, max, &text, &n, err, len);
    if (st != RG_OK) return st;
    st = rgtsv_parse(text, n, sep, 0, t, err, len);
    if (st != RG_OK) return st;
    if (sep == RGTSV_TABS && !t->head) {
        rgtsv_free(t);
        snprintf(err, len, "%.300s: empty", path);
        return RG_ERR_FORMAT;
    }
    return RG_OK;
}

int rgtsv_col(const rgtsv *t, const char *name)
{
    for (size_t k = 0; k < t->ncol; k++)
        if (t->head[k] && strcmp(t->head[k], name) == 0) return (int)k;
    return -1;
}

char **rgtsv_row(const rgtsv *t, size_t r)
{
    return r < t->nrow ? t->cell + r * t->ncol : NULL;
}

const char *rgtsv_lookup(const rgtsv *t, const char *first, const char *key)
{
    int k = rgtsv_col(t, key);
    if (k < 0) return NULL;
    for (size_t r = 0; r < t->nrow; r++) {
        char **row = rgtsv_row(t, r);
        if (row[0] && strcmp(row[0], first) == 0) return row[k];
    }
    return NULL;
}

double rgtsv_num(const char *s)
{
    if (!s) return NAN;
    char *end;
    /* errno as the caller left it: a write error waiting to be reported
     * (rgd_commit) must not turn into "Success" */
    int saved = errno;
    errno = 0;
    double x = strtod(s, &end);
    int range = errno == ERANGE;
    errno = saved;
    if (end == s || *end != '\0' || range || !isfinite(x)) return NAN;
    return x;
}
