/*
 * equeue.h - the event queue (prefix rgq_).
 *
 * Holds exactly one future event time per id (particles 0..n-1 and any extra
 * ids the caller reserves), so stale events never pile up: scheduling an id
 * again replaces its time. Invariant: rgq_min() is an id of least time;
 * ties are broken by the smaller id so that runs are reproducible.
 * Implementation: an event calendar of time buckets whose current bucket is
 * a short sorted array, or a binary heap when it grows (O(1) per update on
 * average; see equeue.c).
 */
#ifndef RG_EQUEUE_H
#define RG_EQUEUE_H

#include <stddef.h>

#include "status.h"

typedef struct rg_equeue rg_equeue;

/* All n ids start at time +INFINITY. Returns NULL when out of memory. */
rg_equeue *rgq_create(int n);
void rgq_destroy(rg_equeue *q); /* NULL is a no-op */

void rgq_set(rg_equeue *q, int id, double t);
double rgq_time(const rg_equeue *q, int id);
/* The id of least time (any id, with time +INFINITY, when all are
 * infinite) and that time. Not const: the calendar advances lazily. */
int rgq_min(rg_equeue *q);
double rgq_min_time(rg_equeue *q);
/* Both at once: returns rgq_min() and stores rgq_min_time() in *t (the
 * engine's pop; the id stays scheduled until rgq_set gives it a new time). */
int rgq_peek(rg_equeue *q, double *t);

/* A hint for prefetching, after rgq_min(): an id likely to be the minimum
 * after this one (the current bucket's second, else the first id of the
 * next bucket), or -1. Changes nothing. */
int rgq_hint_next(const rg_equeue *q);
/* Two ids (or -1) whose records the last refill fetched ahead: the first of
 * the bucket after next and the second of the next one, due a few events
 * on; for prefetching what the caller keeps about them. Changes nothing. */
const int *rgq_ahead(const rg_equeue *q);
/* The id likely after rgq_hint_next's (the sorted front's third), or -1. */
int rgq_hint_after(const rg_equeue *q);

/* Prefetching before an rgq_set of id that is not the last popped: first
 * its record, then, once that is at hand, the head of the bucket list it
 * is in (which the set walks), then, once that is at hand too, the head's
 * record (the walk's first step when id is not the head). Change
 * nothing. */
void rgq_prefetch(const rg_equeue *q, int id);
void rgq_prefetch_place(const rg_equeue *q, int id);
void rgq_prefetch_link(const rg_equeue *q, int id);

/* Replace every time t by a + b t (b > 0) and restore the heap order, which
 * rounding may have changed among near-equal times; used when the clock is
 * re-based. */
void rgq_affine(rg_equeue *q, double a, double b);

/* Re-tune the bucket width to the scheduled times and re-file every id;
 * call after many times have changed scale (O(n)). */
void rgq_rebuild(rg_equeue *q);

/* Renumber ids 0..n-1: id k gets the time id perm[k] had (perm a
 * permutation of 0..n-1; ids >= n keep theirs). O(n). */
void rgq_permute(rg_equeue *q, const int *perm, int n);

/* RG_OK when the heap order and index hold; otherwise RG_ERR_STATE and a
 * message. */
rg_status rgq_check(const rg_equeue *q, char *msg, size_t len);

size_t rgq_bytes(const rg_equeue *q);

#endif
