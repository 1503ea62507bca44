/*
 * collect.c - the summaries of a sweep as one table (see collect.h).
 */
#include "collect.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "durable.h"
#include "json.h"
#include "params.h"

#define MAX_SUMMARY ((size_t)16 << 20) /* bytes of a summary.json */

static int num_start(const char *p)
{
    return isdigit((unsigned char)p[0]) ||
           (p[0] == '-' && isdigit((unsigned char)p[1]));
}

int rgcol_name_cmp(const char *a, const char *b)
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

typedef struct {
    char *name;     /* the point's directory name */
    jv_object js;   /* its summary */
    size_t *col;    /* column of each pair */
} row;

static int cmp_row(const void *a, const void *b)
{
    return rgcol_name_cmp(((const row *)a)->name, ((const row *)b)->name);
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

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* What was read of dir: the rows, and what was left out. */
typedef struct {
    row *rows;
    size_t n, cap;
    sbuf incomplete; /* the first few directories without a summary */
    int oom;
} reading;

/* One directory's summary as a row (or a note why not). */
static void read_one(const char *dir, const char *name, reading *rd,
                     sbuf *notes, rgcol_result *res)
{
    char pdir[RGD_PATH], path[RGD_PATH + 32], perr[600], *text;
    size_t n;
    if (snprintf(pdir, sizeof pdir, "%s/%s", dir, name) >= (int)sizeof pdir)
        return;
    if (!is_dir(pdir)) return;
    snprintf(path, sizeof path, "%s/summary.json", pdir);
    rg_status st = rgd_read(path, MAX_SUMMARY, &text, &n, perr, sizeof perr);
    if (st == RG_ERR_MISSING) {
        if (res->incomplete < 5) {
            if (rd->incomplete.n) sb_puts(&rd->incomplete, ", ");
            sb_puts(&rd->incomplete, name);
        }
        res->incomplete++;
        return;
    }
    if (st != RG_OK) {
        sb_printf(notes, "%s; skipped\n", perr);
        res->skipped++;
        return;
    }
    jv_object js;
    st = jv_parse(text, n, &js, perr, sizeof perr);
    free(text);
    if (st != RG_OK) {
        sb_printf(notes, "%s is malformed: %s; skipped\n", path, perr);
        res->skipped++;
        return;
    }
    if (rd->n == rd->cap) {
        size_t cap = rd->cap ? 2 * rd->cap : 64;
        row *t = realloc(rd->rows, cap * sizeof *t);
        if (!t) {
            jv_free(&js);
            rd->oom = 1;
            return;
        }
        rd->rows = t;
        rd->cap = cap;
    }
    row *r = &rd->rows[rd->n++];
    r->name = strdup(name);
    r->js = js;
    r->col = malloc((js.n + 1) * sizeof(size_t));
    if (!r->name || !r->col) rd->oom = 1;
}

/* The columns: first the registry's parameters some row has (by their
 * top-level key, else under "parameters"), named by that key or their
 * name; then every other key by first appearance, the "parameters"
 * entries excepted. */
typedef struct {
    const char **name;
    const rg_param **param; /* [n] the registry's row, NULL: another key */
    size_t n, cap;
} columns;

static const jv_pair *param_pair(const jv_object *js, const rg_param *p)
{
    char key[96];
    const jv_pair *pr = p->key ? jv_get(js, p->key) : NULL;
    if (pr) return pr;
    snprintf(key, sizeof key, "parameters.%s", p->name);
    return jv_get(js, key);
}

static int add_column(columns *cs, const char *name, const rg_param *p)
{
    if (cs->n == cs->cap) {
        size_t cap = cs->cap ? 2 * cs->cap : 128;
        const char **a = realloc(cs->name, cap * sizeof *a);
        if (a) cs->name = a;
        const rg_param **b = realloc(cs->param, cap * sizeof *b);
        if (b) cs->param = b;
        if (!a || !b) return -1;
        cs->cap = cap;
    }
    cs->name[cs->n] = name;
    cs->param[cs->n++] = p;
    return 0;
}

/* 1 when key is a leading column's own (a parameter) */
static int param_key(const char *key)
{
    if (strncmp(key, "parameters.", 11) == 0) return 1;
    for (size_t k = 0; k < rg_param_count(); k++) {
        const rg_param *p = rg_param_at(k);
        if (p->key && strcmp(p->key, key) == 0) return 1;
    }
    return 0;
}

static int make_columns(row *rows, size_t nrow, columns *cs)
{
    for (size_t k = 0; k < rg_param_count(); k++) {
        const rg_param *p = rg_param_at(k);
        for (size_t i = 0; i < nrow; i++)
            if (param_pair(&rows[i].js, p)) {
                if (add_column(cs, p->key ? p->key : p->name, p) != 0)
                    return -1;
                break;
            }
    }
    size_t nlead = cs->n;
    /* a pair's position is a good first guess of its column */
    for (size_t i = 0; i < nrow; i++)
        for (size_t k = 0; k < rows[i].js.n; k++) {
            const char *key = rows[i].js.pair[k].key;
            size_t c = cs->n;
            rows[i].col[k] = (size_t)-1;
            if (param_key(key)) continue;
            if (k + nlead < cs->n && strcmp(cs->name[k + nlead], key) == 0)
                c = k + nlead;
            else
                for (size_t q = nlead; q < cs->n; q++)
                    if (strcmp(cs->name[q], key) == 0) {
                        c = q;
                        break;
                    }
            if (c == cs->n && add_column(cs, key, NULL) != 0) return -1;
            rows[i].col[k] = c;
        }
    return 0;
}

static void put_name(sbuf *b, const char *s)
{
    for (; *s; s++) sb_putc(b, *s == '\t' || *s == '\n' || *s == '\r' ? ' ' : *s);
}

/* The header and one line per row; -1 when out of memory. */
static int write_table(sbuf *b, row *rows, size_t nrow, const columns *cs)
{
    sb_puts(b, "point");
    for (size_t c = 0; c < cs->n; c++) {
        sb_putc(b, '\t');
        put_name(b, cs->name[c]);
    }
    sb_putc(b, '\n');
    const jv_pair **cell = calloc(cs->n + 1, sizeof *cell);
    if (!cell) return -1;
    for (size_t i = 0; i < nrow && !b->oom; i++) {
        memset(cell, 0, cs->n * sizeof *cell);
        for (size_t c = 0; c < cs->n && cs->param[c]; c++)
            cell[c] = param_pair(&rows[i].js, cs->param[c]);
        for (size_t k = 0; k < rows[i].js.n; k++)
            if (rows[i].col[k] != (size_t)-1)
                cell[rows[i].col[k]] = &rows[i].js.pair[k];
        sb_puts(b, rows[i].name);
        for (size_t c = 0; c < cs->n; c++) {
            sb_putc(b, '\t');
            put_cell(b, cell[c]);
        }
        sb_putc(b, '\n');
    }
    free(cell);
    return b->oom ? -1 : 0;
}

rg_status rgcol_collect(const char *dir, sbuf *b, sbuf *notes,
                        rgcol_result *res, char *err, size_t len)
{
    memset(res, 0, sizeof *res);
    DIR *d = opendir(dir);
    if (!d) {
        snprintf(err, len, "cannot read the directory %s: %s", dir,
                 strerror(errno));
        return RG_ERR_IO;
    }
    reading rd = {NULL, 0, 0, {NULL, 0, 0, 0}, 0};
    struct dirent *de;
    while ((de = readdir(d)) != NULL && !rd.oom)
        if (de->d_name[0] != '.') read_one(dir, de->d_name, &rd, notes, res);
    closedir(d);
    rg_status rc = RG_OK;
    columns cs = {NULL, NULL, 0, 0};
    if (rd.oom) goto nomem;
    if (res->incomplete)
        sb_printf(notes,
                  "warning: %zu director%s without summary.json (not "
                  "complete): %s%s\n",
                  res->incomplete, res->incomplete == 1 ? "y" : "ies",
                  rd.incomplete.s, res->incomplete > 5 ? ", ..." : "");
    if (rd.n == 0) {
        snprintf(err, len, "collect: no %s/*/summary.json to collect", dir);
        rc = RG_ERR_MISSING;
        goto done;
    }
    qsort(rd.rows, rd.n, sizeof *rd.rows, cmp_row);
    if (make_columns(rd.rows, rd.n, &cs) != 0 ||
        write_table(b, rd.rows, rd.n, &cs) != 0)
        goto nomem;
    res->rows = rd.n;
    goto done;
nomem:
    snprintf(err, len, "out of memory");
    rc = RG_ERR_NOMEM;
done:
    sb_free(&rd.incomplete);
    free(cs.name);
    free(cs.param);
    for (size_t i = 0; i < rd.n; i++) {
        free(rd.rows[i].name);
        free(rd.rows[i].col);
        jv_free(&rd.rows[i].js);
    }
    free(rd.rows);
    return rc;
}
