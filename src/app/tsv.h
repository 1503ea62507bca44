/*
 * tsv.h - the one reader of tables (prefix rgtsv_): a header line of column
 * names, then one row per line. Two field separators: a tab (TSV: table.tsv
 * of `roughgas collect`, where a cell may hold blanks) and runs of blanks or
 * tabs (a sweep's --table, written by hand).
 *
 * Invariant: head and every non-NULL cell point into text, which the table
 * owns. Lines that are empty or start with '#' are skipped (with blanks as
 * separators, also lines of blanks and '#' after leading blanks).
 */
#ifndef RG_TSV_H
#define RG_TSV_H

#include <stddef.h>

#include "status.h"

typedef enum {
    RGTSV_TABS,  /* one tab between fields; a short row has NULL cells */
    RGTSV_BLANKS /* runs of blanks, tabs and CRs between fields; every row
                    must have as many fields as the header */
} rgtsv_sep;

typedef struct {
    char *text;       /* the file, cut into fields in place */
    size_t ncol, nrow;
    char **head;      /* [ncol] column names */
    char **cell;      /* [nrow * ncol]; NULL where a row is short */
    size_t head_line; /* line number of the header (1-based), 0: none */
    /* RGTSV_BLANKS: the first row whose field count differs from the
     * header's (reading stops there), or the row beyond max_rows */
    size_t bad_line;  /* its line number, 0: every row is well formed */
    size_t bad_fields; /* its number of fields */
    int bad_rows;     /* 1: bad_line is a row beyond max_rows */
} rgtsv;

/* Cut text (NUL-terminated, n bytes; the table takes it over, also on
 * failure) into a table. RG_OK even when no header is found (head_line 0,
 * for the caller to word the message); RG_ERR_NOMEM. max_rows: rows read
 * at most with blanks (0: no limit). */
rg_status rgtsv_parse(char *text, size_t n, rgtsv_sep sep, size_t max_rows,
                      rgtsv *t, char *err, size_t len);

/* The file at path (at most max bytes) through rgd_read, then rgtsv_parse;
 * RGTSV_TABS tables without a header are refused ("PATH: empty"). */
rg_status rgtsv_read(const char *path, size_t max, rgtsv_sep sep, rgtsv *t,
                     char *err, size_t len);

/* Column named name, or -1. */
int rgtsv_col(const rgtsv *t, const char *name);

/* Row r (0-based), or NULL past the end. */
char **rgtsv_row(const rgtsv *t, size_t r);

/* The cell in column key of the row whose first cell is first; NULL when
 * either is missing. */
const char *rgtsv_lookup(const rgtsv *t, const char *first, const char *key);

/* A cell as a number: the whole text a finite double, else NaN (also for
 * NULL). */
double rgtsv_num(const char *s);

void rgtsv_free(rgtsv *t); /* back to empty; NULL-safe on an empty table */

#endif
