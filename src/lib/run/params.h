/*
 * params.h - the registry of a run's parameters (prefix rg_param_, with
 * rg_set and rg_get).
 *
 * One row per scalar parameter of rg_run_config: its name (the option of
 * `roughgas run`, its INI key, its key in summary.json's "parameters" and in
 * the checkpoint's configuration records), type, default, range, unit, one
 * line of help, whether it changes the trajectory, and the field it lives
 * in. The command line, config files, --help, summary.json, the XYZ comment
 * line, `roughgas collect`, a sweep's conflict check, checkpoints, the C API
 * and Python all read this table, so a new scalar parameter is one row here
 * plus the code that uses it (docs/design.md, "The parameter registry").
 *
 * Invariant: every row's default is rgrun_config_default's value of its
 * field, and a value that passes rg_param_check passes the row's part of
 * rgrun_config_check (which also checks what involves several fields).
 */
#ifndef RG_PARAMS_H
#define RG_PARAMS_H

#include <stddef.h>

#include "runtypes.h"
#include "status.h"
#include "rgdecl.h"

RG_BEGIN_DECLS

typedef enum {
    RG_PARAM_INT = 0, /* int */
    RG_PARAM_U64,     /* uint64_t (the seed), 0 .. 2^64-1 */
    RG_PARAM_DOUBLE,  /* double */
    RG_PARAM_BOOL     /* int, 0 or 1 */
} rg_param_type;

/* Range flags (rg_param.range). */
#define RG_PARAM_MIN_OPEN 1u /* value > min (else >= min) */
#define RG_PARAM_MAX_OPEN 2u /* value < max (else <= max) */
#define RG_PARAM_ZERO 4u     /* 0 is also accepted; `zero` says what it means */
#define RG_PARAM_INF 8u      /* +inf is also accepted, written "inf" */
#define RG_PARAM_UNSET 16u   /* NaN is also accepted, written "same": the
                                value is taken from elsewhere, as `zero`
                                says (a row has this flag or _ZERO) */

/* What a parameter is to a run (rg_param.flags). */
#define RG_PARAM_TRAJECTORY 1u /* changes the event stream */
#define RG_PARAM_MEASURE 2u    /* changes what is measured of the same
                                  events (how long, how often, how binned) */
#define RG_PARAM_SESSION 4u    /* neither: free to change on a resume */
#define RG_PARAM_START 8u      /* shapes the start only: a resumed run
                                  keeps its own and refuses another */

typedef struct {
    const char *name;   /* option, INI key, summary.json "parameters" key */
    const char *key;    /* its top-level summary.json key as well, NULL:
                           only under "parameters" */
    rg_param_type type;
    size_t offset;      /* of its field in rg_run_config */
    double def;         /* default (rgrun_config_default's) */
    double min, max;    /* range; max HUGE_VAL: none above */
    unsigned range;     /* RG_PARAM_MIN_OPEN | _MAX_OPEN | _ZERO | _INF */
    const char *zero;   /* with RG_PARAM_ZERO: what 0 means ("off") */
    const char *unit;   /* "1" for pure numbers and counts */
    const char *help;   /* one line: what it is, without range or default */
    unsigned flags;     /* RG_PARAM_TRAJECTORY, _MEASURE, _SESSION, _START */
    const char *names;  /* RG_PARAM_INT rows of named values, NULL or
                           "none|flat|thermal": value k is the k-th name,
                           which the text forms also accept */
} rg_param;

/* The table, in the order of `roughgas run --help`. */
size_t rg_param_count(void);
const rg_param *rg_param_at(size_t k);        /* NULL past the end */
const rg_param *rg_param_find(const char *name); /* NULL: no such name */

/* A row's value in c as a double (the seed rounded above 2^53), and
 * storing x into c (integers truncated; no check). */
double rg_param_value(const rg_param *p, const rg_run_config *c);
void rg_param_store(const rg_param *p, rg_run_config *c, double x);

/* Parse text as the row's type into c ("inf" where RG_PARAM_INF; booleans
 * 1/0, true/false, yes/no): RG_OK, or RG_ERR_PARAM with a message naming
 * the parameter (no range check: rg_param_check). */
rg_status rg_param_parse(const rg_param *p, const char *text,
                         rg_run_config *c, char *err, size_t len);

/* The row's value in c as the shortest text that reads back the same
 * ("inf" for infinity, the seed in full). */
void rg_param_format(const rg_param *p, const rg_run_config *c, char *buf,
                     size_t len);

/* 1 when a and b hold the same value of the row (NaN never equal). */
int rg_param_same(const rg_param *p, const rg_run_config *a,
                  const rg_run_config *b);

/* 1 when x is in the row's range (the seed's: always). */
int rg_param_in_range(const rg_param *p, double x);

/* The row's range check on c: RG_OK, or RG_ERR_PARAM "NAME = V is out of
 * range: need ...". */
rg_status rg_param_check(const rg_param *p, const rg_run_config *c,
                         char *err, size_t len);

/* The range as text ("0 < phi < 0.74", "0 (off) or 10 <= ... <= 1e12"),
 * and one line of help: what it is, its range, its default. */
void rg_param_range_text(const rg_param *p, char *buf, size_t len);
void rg_param_help(const rg_param *p, char *buf, size_t len);

/* A number as short text: 0.74, 1e6 (not 1e+06), 2/3 for a fraction six
 * digits would not give back, "inf". */
void rg_param_number_text(double x, char *buf, size_t len);

/* By name: set from a number or from text (type and range checked, the
 * rest of c untouched on failure), and get as a number or as text.
 * RG_ERR_PARAM with a message for an unknown name or a bad value. */
rg_status rg_set(rg_run_config *c, const char *name, double value, char *err,
                 size_t len);
rg_status rg_set_text(rg_run_config *c, const char *name, const char *text,
                      char *err, size_t len);
rg_status rg_get(const rg_run_config *c, const char *name, double *value,
                 char *err, size_t len);
rg_status rg_get_text(const rg_run_config *c, const char *name, char *buf,
                      size_t buflen, char *err, size_t len);

RG_END_DECLS

#endif
