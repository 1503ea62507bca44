/*
 * tsv.h - tab-separated tables read whole (prefix rgtsv_): the one reader
 * of the TSV files roughgas writes (timeseries.tsv, table.tsv, ...).
 *
 * Lines that are empty or start with '#' are comments. With RGTSV_HEADER
 * the first other line names the columns; without, every other line is a
 * row and ncol is the widest row's field count. Fields are cut in place in
 * the file's text: nothing is copied, and every pointer lives until
 * rgtsv_free.
 */
#ifndef RG_TSV_H
#define RG_TSV_H

#include <stddef.h>

#include "status.h"

#define RGTSV_HEADER 1u /* the first non-comment line names the columns */

typedef struct {
    char *text;   /* the file, cut into fields in place */
    int ncol;     /* columns: the header's fields, or the widest row's */
    int nrow;     /* rows (header and comments not counted) */
    char **head;  /* [ncol] column names; NULL without RGTSV_HEADER */
    char **cell;  /* [nrow * ncol] row-major, NULL where a row is short */
    int *nfield;  /* [nrow] fields of each row (more than ncol: cut off) */
    int *line;    /* [nrow] 1-based line of each row in the file */
} rgtsv;

/* Read path (at most max bytes, rgd_read): RG_OK, or RG_ERR_MISSING,
 * RG_ERR_IO, RG_ERR_NOMEM, RG_ERR_FORMAT (too large; with RGTSV_HEADER, no
 * header line) with a message. */
rg_status rgtsv_read(const char *path, size_t max, unsigned flags, rgtsv *t,
                     char *err, size_t len);
void rgtsv_free(rgtsv *t); /* back to empty; NULL fields are fine */

/* The column named name (RGTSV_HEADER), or -1. */
int rgtsv_col(const rgtsv *t, const char *name);

/* Row r's field k, or NULL when the row is short. */
static inline const char *rgtsv_at(const rgtsv *t, int r, int k)
{
    return t->cell[(size_t)r * (size_t)t->ncol + (size_t)k];
}

#endif
