/*
 * status.h - the library's one error convention (prefix RG_).
 *
 * A library function that can fail returns an rg_status and, where it says
 * why, writes a one-line message into a caller's buffer (char *err, size_t
 * len). The library never prints and never exits; the caller decides what
 * to show. "No further event" is a result (RG_END), not an error.
 */
#ifndef RG_STATUS_H
#define RG_STATUS_H

#include "rgdecl.h"

RG_BEGIN_DECLS

typedef enum {
    RG_OK = 0,       /* success */
    RG_END,          /* no further event exists (not an error) */
    RG_ERR_PARAM,    /* a parameter out of range */
    RG_ERR_DENSITY,  /* the initialiser cannot reach this volume fraction */
    RG_ERR_STATE,    /* an inconsistent state (overlap, NaN, outside the box) */
    RG_ERR_NOMEM,    /* out of memory */
    RG_ERR_IO,       /* a file cannot be read or written */
    RG_ERR_MISSING,  /* no such file */
    RG_ERR_FORMAT,   /* a file is truncated, corrupt, of another version */
    RG_ERR_DATA,     /* too few data for an estimate (empty histogram, fewer
                        usable bins or points than a fit needs) */
    RG_ERR_FIT       /* a fit is degenerate (singular normal matrix) or did
                        not converge */
} rg_status;

/* A one-line description of a status ("out of memory", ...). */
const char *rg_status_string(rg_status s);

RG_END_DECLS

#endif
