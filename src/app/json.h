/*
 * json.h - a reader of JSON objects (prefix jv_), such as a run's
 * summary.json: string keys to numbers, strings, booleans and null. A
 * nested object's members are flattened into the outer object under
 * dotted keys: {"species": {"big": {"T": 2}}} reads as "species.big.T"
 * (up to 4 levels; arrays are refused).
 *
 * Invariant: a jv_object holds every member of the object in the order of
 * the file; a parse that fails leaves it empty.
 */
#ifndef RG_JSON_H
#define RG_JSON_H

#include <stddef.h>

#include "status.h"

typedef enum { JV_NUMBER, JV_STRING, JV_TRUE, JV_FALSE, JV_NULL } jv_kind;

typedef struct {
    char *key;    /* decoded */
    char *text;   /* the number as written, or the decoded string */
    jv_kind kind;
} jv_pair;

typedef struct {
    jv_pair *pair; /* in the order of the file */
    size_t n, cap;
} jv_object;

/* Parse text as one flat object into *o (empty on failure): RG_OK, or
 * RG_ERR_FORMAT with the problem (and its line) in err. */
rg_status jv_parse(const char *text, size_t len, jv_object *o, char *err,
                   size_t errlen);
/* The member named key, or NULL. */
const jv_pair *jv_get(const jv_object *o, const char *key);
void jv_free(jv_object *o);

#endif
