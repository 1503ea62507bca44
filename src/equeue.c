/*
 * equeue.c - indexed binary min-heap of event times (see equeue.h).
 *
 * heap[k] holds an id, pos[id] its slot; key(a) < key(b) orders by time, then
 * by id, so equal times pop in a reproducible order.
 */
#include "equeue.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

struct rg_equeue {
    int n;       /* number of ids, all always present */
    int *heap;   /* heap[k]: id at slot k; heap[0] has the least time */
    int *pos;    /* pos[id]: slot of id */
    double *t;   /* t[id]: scheduled time of id */
};

static inline int before(const rg_equeue *q, int a, int b)
{
    return q->t[a] < q->t[b] || (q->t[a] == q->t[b] && a < b);
}

static void sift_up(rg_equeue *q, int k)
{
    int id = q->heap[k];
    while (k > 0) {
        int parent = (k - 1) >> 1;
        int pid = q->heap[parent];
        if (!before(q, id, pid)) break;
        q->heap[k] = pid;
        q->pos[pid] = k;
        k = parent;
    }
    q->heap[k] = id;
    q->pos[id] = k;
}

static void sift_down(rg_equeue *q, int k)
{
    int id = q->heap[k];
    int n = q->n;
    for (;;) {
        int c = 2 * k + 1;
        if (c >= n) break;
        if (c + 1 < n && before(q, q->heap[c + 1], q->heap[c])) c++;
        int cid = q->heap[c];
        if (!before(q, cid, id)) break;
        q->heap[k] = cid;
        q->pos[cid] = k;
        k = c;
    }
    q->heap[k] = id;
    q->pos[id] = k;
}

rg_equeue *rgq_create(int n)
{
    rg_equeue *q = calloc(1, sizeof *q);
    if (!q) return NULL;
    q->n = n;
    q->heap = malloc((size_t)n * sizeof *q->heap);
    q->pos = malloc((size_t)n * sizeof *q->pos);
    q->t = malloc((size_t)n * sizeof *q->t);
    if (!q->heap || !q->pos || !q->t) {
        rgq_destroy(q);
        return NULL;
    }
    for (int k = 0; k < n; k++) {
        q->heap[k] = k;
        q->pos[k] = k;
        q->t[k] = INFINITY;
    }
    return q;
}

void rgq_destroy(rg_equeue *q)
{
    if (!q) return;
    free(q->heap);
    free(q->pos);
    free(q->t);
    free(q);
}

void rgq_set(rg_equeue *q, int id, double t)
{
    double old = q->t[id];
    q->t[id] = t;
    if (t < old)
        sift_up(q, q->pos[id]);
    else
        sift_down(q, q->pos[id]);
}

double rgq_time(const rg_equeue *q, int id) { return q->t[id]; }
int rgq_min(const rg_equeue *q) { return q->heap[0]; }
double rgq_min_time(const rg_equeue *q) { return q->t[q->heap[0]]; }

void rgq_affine(rg_equeue *q, double a, double b)
{
    for (int id = 0; id < q->n; id++)
        if (isfinite(q->t[id])) q->t[id] = a + b * q->t[id];
    /* rounding can make distinct times equal, and equal times are ordered
     * by id: rebuild the heap (O(n)) */
    for (int k = q->n / 2 - 1; k >= 0; k--) sift_down(q, k);
}

int rgq_check(const rg_equeue *q, char *msg, size_t len)
{
    for (int k = 0; k < q->n; k++) {
        int id = q->heap[k];
        if (id < 0 || id >= q->n || q->pos[id] != k) {
            snprintf(msg, len, "event queue index broken at slot %d", k);
            return 1;
        }
        if (k > 0 && before(q, id, q->heap[(k - 1) >> 1])) {
            snprintf(msg, len, "event queue order broken at slot %d", k);
            return 1;
        }
    }
    return 0;
}

size_t rgq_bytes(const rg_equeue *q)
{
    return sizeof *q + (size_t)q->n * (2 * sizeof(int) + sizeof(double));
}
