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
    row *rows = NULL;
    size_t nrow = 0, caprow = 0;
    int oom = 0;
    sbuf incomplete = {NULL, 0, 0, 0};
    struct dirent *de;
    while ((de = readdir(d)) != NULL && !oom) {
        if (de->d_name[0] == '.') continue;
        char pdir[RGD_PATH], path[RGD_PATH + 32], perr[600], *text;
        size_t n;
        if (snprintf(pdir, sizeof pdir, "%s/%s", dir, de->d_name) >=
            (int)sizeof pdir)
            continue;
        if (!is_dir(pdir)) continue;
        snprintf(path, sizeof path, "%s/summary.json", pdir);
        rg_status st = rgd_read(path, MAX_SUMMARY, &text, &n, perr, sizeof perr);
        if (st == RG_ERR_MISSING) {
            if (res->incomplete < 5) {
                if (incomplete.n) sb_puts(&incomplete, ", ");
                sb_puts(&incomplete, de->d_name);
            }
            res->incomplete++;
            continue;
        }
        if (st != RG_OK) {
            sb_printf(notes, "%s; skipped\n", perr);
            res->skipped++;
            continue;
        }
        jv_object js;
        st = jv_parse(text, n, &js, perr, sizeof perr);
        free(text);
        if (st != RG_OK) {
            sb_printf(notes, "%s is malformed: %s; skipped\n", path, perr);
            res->skipped++;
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
    rg_status rc = RG_OK;
    const char **cols = NULL;
    size_t ncol = 0, capcol = 0;
    if (oom) goto nomem;
    if (res->incomplete)
        sb_printf(notes,
                  "warning: %zu director%s without summary.json (not "
                  "complete): %s%s\n",
                  res->incomplete, res->incomplete == 1 ? "y" : "ies",
                  incomplete.s, res->incomplete > 5 ? ", ..." : "");
    if (nrow == 0) {
        snprintf(err, len, "collect: no %s/*/summary.json to collect", dir);
        rc = RG_ERR_MISSING;
        goto done;
    }
    qsort(rows, nrow, sizeof *rows, cmp_row);
    /* columns: the parameters found, then the other keys by first
     * appearance; a pair's position is a good first guess of its column */
    static const char *params[] = {"N",     "phi",   "e",    "beta",
                                   "mu",    "kappa", "shear", "seed"};
    size_t nparam = sizeof params / sizeof params[0];
    capcol = nparam + 64;
    cols = malloc(capcol * sizeof *cols);
    if (!cols) goto nomem;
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
                    const char **t = realloc(cols, 2 * capcol * sizeof *cols);
                    if (!t) goto nomem;
                    cols = t;
                    capcol *= 2;
                }
                cols[ncol++] = key;
            }
            rows[i].col[k] = c;
        }
    sb_puts(b, "point");
    for (size_t c = 0; c < ncol; c++) {
        sb_putc(b, '\t');
        for (const char *s = cols[c]; *s; s++)
            sb_putc(b, *s == '\t' || *s == '\n' || *s == '\r' ? ' ' : *s);
    }
    sb_putc(b, '\n');
    const jv_pair **cell = calloc(ncol, sizeof *cell);
    if (!cell) goto nomem;
    for (size_t i = 0; i < nrow && !b->oom; i++) {
        memset(cell, 0, ncol * sizeof *cell);
        for (size_t k = 0; k < rows[i].js.n; k++)
            cell[rows[i].col[k]] = &rows[i].js.pair[k];
        sb_puts(b, rows[i].name);
        for (size_t c = 0; c < ncol; c++) {
            sb_putc(b, '\t');
            put_cell(b, cell[c]);
        }
        sb_putc(b, '\n');
    }
    free(cell);
    if (b->oom) goto nomem;
    res->rows = nrow;
    goto done;
nomem:
    snprintf(err, len, "out of memory");
    rc = RG_ERR_NOMEM;
done:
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
