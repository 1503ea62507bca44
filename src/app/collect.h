/*
 * collect.h - the summaries of a sweep as one table (prefix rgcol_): every
 * DIR/<name>/summary.json as a row of TSV text, sorted by name (numbers
 * inside names by value: N1000 before N16000, e0.7 before e0.85), columns
 * point, the run's parameters found (the registry's rows, params.h, in its
 * order: N phi e beta mu kappa shear seed T0 ...; by their top-level key
 * in summary.json, collisions_per_particle for collisions, else under
 * "parameters" and named as the option), then every other key in the
 * order of the files ("parameters" not again). Numbers as written in the JSON,
 * booleans true/false, null and missing keys NA; tabs and newlines inside
 * strings become spaces.
 */
#ifndef RG_COLLECT_H
#define RG_COLLECT_H

#include <stddef.h>

#include "sbuf.h"
#include "status.h"

typedef struct {
    size_t rows;      /* points in the table */
    size_t skipped;   /* malformed or unreadable summaries (left out) */
    size_t incomplete; /* directories without summary.json */
} rgcol_result;

/* The table of dir into *table; RG_OK (with res counting what was left
 * out), RG_ERR_MISSING when there is nothing to collect, RG_ERR_IO when
 * dir cannot be read, RG_ERR_NOMEM. Every file left out and the directories
 * without a summary go to *notes as lines (without the program's name). */
rg_status rgcol_collect(const char *dir, sbuf *table, sbuf *notes,
                        rgcol_result *res, char *err, size_t len);

/* Order of point names: numbers inside them compare by value, the rest
 * bytewise. */
int rgcol_name_cmp(const char *a, const char *b);

#endif
