/*
 * tsv.c - tab-separated tables (see tsv.h). Two passes over the text: count
 * the rows and the widest one, then cut the fields in place.
 */
#include "tsv.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "durable.h"

void rgtsv_free(rgtsv *t)
{
    free(t->text);
    free(t->head);
    free(t->cell);
    free(t->nfield);
    free(t->line);
    memset(t, 0, sizeof *t);
}

int rgtsv_col(const rgtsv *t, const char *name)
{
    for (int k = 0; t->head && k < t->ncol; k++)
        if (strcmp(t->head[k], name) == 0) return k;
    return -1;
}

static int is_comment(const char *p) { return *p == '\0' || *p == '#'; }

static int fields(const char *p)
{
    int n = 1;
    for (; *p; p++) n += *p == '\t';
    return n;
}

rg_status rgtsv_read(const char *path, size_t max, unsigned flags, rgtsv *t,
                     char *err, size_t len)
{
    memset(t, 0, sizeof *t);
    size_t n;
    rg_status st = rgd_read(path, max, &t->text, &n, err, len);
    if (st != RG_OK) return st;
    /* pass 1: lines, rows, the widest row, the header */
    int header = (flags & RGTSV_HEADER) != 0, nrow = 0, wide = 0;
    char *head = NULL;
    for (char *p = t->text; *p;) {
        char *e = strchr(p, '\n');
        if (e) *e = '\0';
        if (!is_comment(p)) {
            int f = fields(p);
            if (header && !head) {
                head = p;
                t->ncol = f;
            } else {
                nrow++;
                if (f > wide) wide = f;
            }
        }
        if (!e) break;
        *e = '\n'; /* restored: pass 2 cuts again */
        p = e + 1;
    }
    if (header && !head) {
        snprintf(err, len, "%.300s: no header line", path);
        rgtsv_free(t);
        return RG_ERR_FORMAT;
    }
    if (!header) t->ncol = wide > 0 ? wide : 1;
    t->nrow = nrow;
    t->cell = calloc((size_t)nrow * (size_t)t->ncol + 1, sizeof *t->cell);
    t->nfield = calloc((size_t)nrow + 1, sizeof *t->nfield);
    t->line = calloc((size_t)nrow + 1, sizeof *t->line);
    if (header) t->head = calloc((size_t)t->ncol, sizeof *t->head);
    if (!t->cell || !t->nfield || !t->line || (header && !t->head)) {
        snprintf(err, len, "%.300s: out of memory", path);
        rgtsv_free(t);
        return RG_ERR_NOMEM;
    }
    /* pass 2: cut the fields */
    int r = 0, ln = 0, seen_head = 0;
    for (char *p = t->text; *p;) {
        char *e = strchr(p, '\n');
        if (e) *e = '\0';
        ln++;
        if (!is_comment(p)) {
            char **dst;
            if (header && !seen_head) {
                dst = t->head;
                seen_head = 1;
            } else {
                dst = t->cell + (size_t)r * (size_t)t->ncol;
                t->nfield[r] = fields(p);
                t->line[r] = ln;
                r++;
            }
            char *q = p;
            for (int k = 0; k < t->ncol && q; k++) {
                dst[k] = q;
                q = strchr(q, '\t');
                if (q) *q++ = '\0';
            }
        }
        if (!e) break;
        p = e + 1;
    }
    return RG_OK;
}
