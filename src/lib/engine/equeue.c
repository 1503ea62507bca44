/*
 * equeue.c - the event calendar (see equeue.h).
 *
 * After Paul (J. Comput. Phys. 221, 615 (2007)) and Smallenburg's EDMD:
 * time is cut into buckets of width dt, numbered b(t) = trunc((t - origin)/dt).
 * The current bucket B and anything earlier live in the front, ordered by
 * (time, id): a short array sorted backwards, which becomes a binary heap
 * when it grows past SORTED_MAX ids; the next nb - 1 buckets are unsorted
 * lists in a ring; later events wait in an overflow list, which is sorted
 * into the ring once per turn of the ring; infinite times are kept nowhere.
 * Every id is in exactly one of these places (loc[id]); ring buckets are
 * singly linked (a bucket holds a few ids), the overflow list doubly.
 * Popping the minimum costs O(1) on average when dt holds a few events;
 * the order is exactly that of one binary heap over all ids, so runs do
 * not depend on dt (nor on the front's form).
 */
#include "equeue.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

/* where an id is: the front (LOC_HEAP), nowhere (infinite time), the
 * overflow list, or the ring slot (>= 0) */
enum { LOC_HEAP = -1, LOC_INF = -2, LOC_OVER = -3 };

/* What the queue keeps about one id, in one 16-byte record: an update
 * touches one cache line of it, not five arrays. An id is in one place at
 * a time, so its list link and its heap slot share a word (read the link
 * before the slot is written, and the other way round); the overflow
 * list's back links, needed only there, are an array of their own. */
typedef struct {
    double t;         /* scheduled time */
    int loc;          /* LOC_* or the ring slot holding the id */
    union {
        int next;     /* ring and overflow lists: the next id, or -1 */
        int hpos;     /* heap: the slot */
    };
} qrec;

/* A front entry holds a copy of its id's time, so that comparisons do not
 * go through the id's record. */
typedef struct {
    double t;
    int id;
} hent;

struct rg_equeue {
    int n;          /* number of ids */
    qrec *e;        /* [n] per-id records */
    int *prev;      /* [n] back links of the overflow list */
    hent *heap;     /* [n] the current bucket's (time, id): see "front" */
    int hn;         /* ids in the front */
    int heaped;     /* 0: heap[] sorted, first at hn - 1; 1: a binary heap */
    int nb;         /* ring slots */
    int *ring;      /* [nb] first id of each bucket list, -1 if empty */
    int nring;      /* ids in the ring */
    int over;       /* first id of the overflow list */
    int nover;      /* ids in the overflow list */
    double origin;  /* time at which bucket 0 starts */
    double dt;      /* bucket width */
    double inv_dt;  /* 1 / dt */
    long long B;    /* current bucket */
    int ahead[2];   /* ids whose records the last refill fetched ahead */
    /* the last push into the ring by rgq_set, not yet linked: its slot's
     * head is fetched then and read at the queue's next use (a random
     * cache miss at large N that the engine's next prediction hides);
     * id -1 when none. Counted in nring and placed in its record. */
    int pend_id, pend_slot;
};

/* ---------------- (time, id) order and the binary heap ---------------- */

/* (time, id) order. Heap times are never NaN (NaN is kept with the
 * infinite ones), so times are equal when neither is less: two plain
 * comparisons, without the parity test that == needs. */
static inline int before(hent a, hent b)
{
    return a.t < b.t || (!(b.t < a.t) && a.id < b.id);
}

/* Put x into the hole at slot k and move it up while it precedes its
 * parent. */
static inline void sift_up(rg_equeue *q, int k, hent x)
{
    hent *h = q->heap;
    while (k > 0) {
        int parent = (k - 1) >> 1;
        if (!before(x, h[parent])) break;
        h[k] = h[parent];
        q->e[h[k].id].hpos = k;
        k = parent;
    }
    h[k] = x;
    q->e[x.id].hpos = k;
}

/* Put x into the hole at slot k and move it down while a child precedes
 * it. */
static inline void sift_down(rg_equeue *q, int k, hent x)
{
    hent *h = q->heap;
    int n = q->hn;
    for (;;) {
        int c = 2 * k + 1;
        if (c >= n) break;
        if (c + 1 < n && before(h[c + 1], h[c])) c++;
        if (!before(h[c], x)) break;
        h[k] = h[c];
        q->e[h[k].id].hpos = k;
        k = c;
    }
    h[k] = x;
    q->e[x.id].hpos = k;
}

/* ---------------- the front: the current bucket ----------------
 *
 * A bucket holds a few ids, so the front starts as an array sorted
 * backwards (the first to pop at hn - 1): a pop is then hn-- with nothing
 * to move, and a bucket's ids come in by insertion. Past SORTED_MAX ids
 * (a badly tuned width, many equal times) it turns into a binary heap
 * (reversed, the array is one) until it has emptied: O(log n) again. */
enum { SORTED_MAX = 16 };

/* The slot of the first id (hn > 0). */
static inline int front_first(const rg_equeue *q)
{
    return q->heaped ? 0 : q->hn - 1;
}

/* The sorted array into a binary heap: reversed, it is one. */
static void front_to_heap(rg_equeue *q)
{
    hent *h = q->heap;
    for (int i = 0, j = q->hn - 1; i < j; i++, j--) {
        hent x = h[i];
        h[i] = h[j];
        h[j] = x;
    }
    for (int k = 0; k < q->hn; k++) q->e[h[k].id].hpos = k;
    q->heaped = 1;
}

/* Insert x into the sorted array of n entries at hole n (from the end,
 * past every entry that pops before it). */
static inline void sorted_insert(hent *h, qrec *e, int n, hent x)
{
    int k = n;
    while (k > 0 && before(h[k - 1], x)) {
        h[k] = h[k - 1];
        e[h[k].id].hpos = k;
        k--;
    }
    h[k] = x;
    e[x.id].hpos = k;
}

static __attribute__((noinline)) void front_push_slow(rg_equeue *q, hent x)
{
    if (!q->heaped) front_to_heap(q);
    sift_up(q, q->hn++, x);
}

static inline void front_push(rg_equeue *q, int id, double t)
{
    q->e[id].loc = LOC_HEAP;
    hent x = {t, id};
    if (!q->heaped && q->hn < SORTED_MAX) {
        sorted_insert(q->heap, q->e, q->hn++, x);
        return;
    }
    front_push_slow(q, x);
}

/* Close the hole at slot k left by a removal; q->hn is already one less,
 * and k != q->hn (the array's last entry, or the heap's, was not the one
 * removed). Out of line, so that rgq_set's common case saves no
 * registers. */
static __attribute__((noinline)) void front_fill(rg_equeue *q, int k)
{
    hent *h = q->heap;
    int n = q->hn;
    if (!q->heaped) {
        for (; k < n; k++) {
            h[k] = h[k + 1];
            q->e[h[k].id].hpos = k;
        }
        return;
    }
    hent x = h[n];
    if (k > 0 && before(x, h[(k - 1) >> 1]))
        sift_up(q, k, x);
    else
        sift_down(q, k, x);
}

/* Take id out of the front. */
static inline void front_remove(rg_equeue *q, int id)
{
    int k = q->e[id].hpos;
    if (k != --q->hn) front_fill(q, k);
}

/* ---------------- lists ---------------- */

static void list_push(rg_equeue *q, int *head, int id)
{
    q->prev[id] = -1;
    q->e[id].next = *head;
    if (*head >= 0) q->prev[*head] = id;
    *head = id;
}

static void list_remove(rg_equeue *q, int *head, int id)
{
    if (q->prev[id] >= 0)
        q->e[q->prev[id]].next = q->e[id].next;
    else
        *head = q->e[id].next;
    if (q->e[id].next >= 0) q->prev[q->e[id].next] = q->prev[id];
}

/* ---------------- placement ---------------- */

/* Link the pending push (see rg_equeue): before anything reads the ring. */
static inline void flush(rg_equeue *q)
{
    int id = q->pend_id;
    if (id < 0) return;
    q->e[id].next = q->ring[q->pend_slot];
    q->ring[q->pend_slot] = id;
    q->pend_id = -1;
}

static inline long long bucket_of(const rg_equeue *q, double t)
{
    double x = (t - q->origin) * q->inv_dt;
    /* clamped to +-4e18, so that the conversion is defined (NaN, and
     * +INFINITY, give the upper bound), then truncated rather than
     * floored: bucket 0 reaches back to -dt, and any non-decreasing map
     * from times to buckets gives the same order */
#ifdef __SSE2__
    /* without branches (gcc 12 branches on the plain C) */
    __m128d v = _mm_min_sd(_mm_set_sd(x), _mm_set_sd(4e18));
    v = _mm_max_sd(v, _mm_set_sd(-4e18));
    return _mm_cvttsd_si64(v);
#else
    x = x < 4e18 ? x : 4e18;
    x = x > -4e18 ? x : -4e18;
    return (long long)x;
#endif
}

/* File id, which is in no place, at time t (its record's t). */
static inline void place_at(rg_equeue *q, int id, double t)
{
    qrec *r = &q->e[id];
    if (!(t < HUGE_VAL)) { /* +inf (and NaN, which never pops) */
        r->loc = LOC_INF;
        return;
    }
    long long b = bucket_of(q, t);
    if (b <= q->B) {
        front_push(q, id, t);
    } else if (b < q->B + q->nb) {
        /* ring buckets are singly linked: pushing touches no other id's
         * record (at large N a random cache miss per event) */
        int slot = (int)(b & (q->nb - 1));
        r->loc = slot;
        r->next = q->ring[slot];
        q->ring[slot] = id;
        q->nring++;
    } else {
        r->loc = LOC_OVER;
        list_push(q, &q->over, id);
        q->nover++;
    }
}

static void place(rg_equeue *q, int id) { place_at(q, id, q->e[id].t); }

/* Take id out of the ring or the overflow list (loc l >= 0 or LOC_OVER;
 * LOC_INF is a no-op). */
static inline void unplace_list(rg_equeue *q, int id, int l)
{
    if (l >= 0) {
        /* a bucket holds a few ids: find the link to id */
        int *link = &q->ring[l];
        while (*link != id) link = &q->e[*link].next;
        *link = q->e[id].next;
        q->nring--;
    } else if (l == LOC_OVER) {
        list_remove(q, &q->over, id);
        q->nover--;
    }
}

/* Move overflow events that now fall inside the ring (or the front). */
static __attribute__((noinline)) void sort_overflow(rg_equeue *q)
{
    flush(q); /* its pushes into the ring come after the pending one */
    int id = q->over;
    q->over = -1;
    q->nover = 0;
    while (id >= 0) {
        int nx = q->e[id].next;
        place(q, id);
        id = nx;
    }
}

/* Choose dt from the scheduled times (about two events a bucket) and put
 * every id back in its place. */
static void rebuild(rg_equeue *q)
{
    double tmin = HUGE_VAL, sum = 0.0;
    int nfin = 0;
    for (int id = 0; id < q->n; id++)
        if (q->e[id].t < HUGE_VAL) {
            if (q->e[id].t < tmin) tmin = q->e[id].t;
            nfin++;
        }
    for (int id = 0; id < q->n; id++)
        if (q->e[id].t < HUGE_VAL) sum += q->e[id].t - tmin;
    double mean = nfin > 0 ? sum / nfin : 0.0;
    double dt = nfin > 1 && mean > 0.0 ? 4.0 * mean / nfin : 1.0;
    if (!(dt > 0.0) || !isfinite(dt)) dt = 1.0;
    q->dt = dt;
    q->inv_dt = 1.0 / dt;
    q->origin = nfin > 0 ? tmin : 0.0;
    q->B = 0;
    q->hn = 0;
    q->heaped = 0;
    q->nring = 0;
    q->over = -1;
    q->nover = 0;
    q->ahead[0] = q->ahead[1] = -1; /* named before the ids moved */
    q->pend_id = -1; /* every id is placed again below */
    for (int s = 0; s < q->nb; s++) q->ring[s] = -1;
    for (int id = 0; id < q->n; id++) place(q, id);
}

/* The ring is empty: jump to the first overflow event's bucket. */
static __attribute__((noinline)) void overflow_jump(rg_equeue *q)
{
    double tmin = HUGE_VAL;
    for (int id = q->over; id >= 0; id = q->e[id].next)
        if (q->e[id].t < tmin) tmin = q->e[id].t;
    q->B = bucket_of(q, tmin);
    sort_overflow(q);
    if (q->nover > q->n / 2) rebuild(q);
}

/* Make the front hold the earliest events: advance B past empty buckets. */
static void refill(rg_equeue *q)
{
    if (q->hn == 0) q->heaped = 0; /* an empty front starts sorted again */
    while (q->hn == 0) {
        if (q->nring == 0) {
            if (q->nover == 0) return; /* all infinite */
            overflow_jump(q);
            continue;
        }
        q->B++;
        int slot = (int)(q->B & (q->nb - 1));
        if (slot == 0 && q->nover > 0) sort_overflow(q);
        /* the pending push only when its bucket comes: its slot's head
         * has mostly arrived by then (at once it had not, a at N 1e6) */
        if (slot == q->pend_slot) flush(q);
        int id = q->ring[slot];
        if (id < 0) continue;
        q->ring[slot] = -1;
        /* the bucket's ids into the front (empty, unless a turn of the
         * ring has just brought due overflow ids): inserted into the
         * sorted array while it is short (below SORTED_MAX it is still
         * sorted, as nothing leaves during a refill), then heaped; the
         * count in a local, as the records' stores might alias q->hn */
        qrec *e = q->e;
        hent *h = q->heap;
        int n0 = q->hn, n = n0;
        do {
            qrec *r = &e[id];
            int nx = r->next;
            hent x = {r->t, id};
            r->loc = LOC_HEAP;
            if (n < SORTED_MAX) {
                sorted_insert(h, e, n++, x);
            } else {
                q->hn = n;
                front_push_slow(q, x);
                n = q->hn;
            }
            id = nx;
        } while (id >= 0);
        q->hn = n;
        q->nring -= n - n0;
        /* the next buckets' records fetched ahead, so that their refills
         * do not wait on one list link after another (a cache miss each at
         * large N: docs/bench.md): bucket B + 2's
         * first id and B + 1's second (its first came with the last
         * refill, or has just been pushed) */
        int mask = q->nb - 1;
        int h2 = q->ring[(q->B + 2) & mask], h1 = q->ring[(q->B + 1) & mask];
        if (h2 >= 0) __builtin_prefetch(&e[h2]);
        q->ahead[0] = h2;
        q->ahead[1] = -1;
        if (h1 >= 0) {
            int nx = e[h1].next;
            if (nx >= 0) __builtin_prefetch(&e[nx]);
            q->ahead[1] = nx;
        }
    }
}

/* ---------------- interface ---------------- */

rg_equeue *rgq_create(int n)
{
    rg_equeue *q = calloc(1, sizeof *q);
    if (!q) return NULL;
    q->n = n;
    q->nb = 16;
    while (q->nb < n) q->nb *= 2; /* a power of two: slots by mask */
    q->e = malloc((size_t)n * sizeof *q->e);
    q->heap = malloc((size_t)n * sizeof *q->heap);
    q->prev = malloc((size_t)n * sizeof *q->prev);
    q->ring = malloc((size_t)q->nb * sizeof *q->ring);
    if (!q->e || !q->heap || !q->prev || !q->ring) {
        rgq_destroy(q);
        return NULL;
    }
    for (int id = 0; id < n; id++) {
        q->e[id].t = HUGE_VAL;
        q->e[id].loc = LOC_INF;
    }
    for (int s = 0; s < q->nb; s++) q->ring[s] = -1;
    q->over = -1;
    q->ahead[0] = q->ahead[1] = -1;
    q->pend_id = -1;
    q->dt = 1.0;
    q->inv_dt = 1.0;
    return q;
}

void rgq_destroy(rg_equeue *q)
{
    if (!q) return;
    free(q->e);
    free(q->heap);
    free(q->prev);
    free(q->ring);
    free(q);
}

/* rgq_set for all but its common case. */
static __attribute__((noinline)) void set_general(rg_equeue *q, int id,
                                                  double t)
{
    qrec *r = &q->e[id];
    int l = r->loc;
    r->t = t;
    if (l != LOC_HEAP) {
        unplace_list(q, id, l);
        place_at(q, id, t);
        return;
    }
    front_remove(q, id);
    place_at(q, id, t); /* back into the front if still due */
}

void rgq_set(rg_equeue *q, int id, double t)
{
    flush(q);
    /* the engine's usual case: an id of the front (the first, just
     * popped) gets a later time in the ring */
    qrec *r = &q->e[id];
    if (r->loc == LOC_HEAP) {
        /* +INFINITY and NaN map to the last bucket, past the ring */
        long long b = bucket_of(q, t);
        /* B < b < B + nb, in one unsigned comparison */
        if ((unsigned long long)b - (unsigned long long)q->B - 1u <
            (unsigned long long)q->nb - 1u) {
            int k = r->hpos; /* before the link overwrites it */
            r->t = t;
            int slot = (int)(b & (q->nb - 1));
            r->loc = slot;
            __builtin_prefetch(&q->ring[slot], 1);
            q->pend_id = id; /* linked at the next use: flush */
            q->pend_slot = slot;
            q->nring++;
            /* the front's hole closed (a tail call); none when id was the
             * first of a sorted front, the engine's usual case */
            if (k != --q->hn) front_fill(q, k);
            return;
        }
    }
    set_general(q, id, t);
}

double rgq_time(const rg_equeue *q, int id) { return q->e[id].t; }

/* rgq_peek when the front is empty, out of line: the common case then
 * saves no registers. refill's one caller. */
static __attribute__((noinline)) int peek_refill(rg_equeue *q, double *t)
{
    refill(q);
    if (q->hn == 0) {
        *t = HUGE_VAL;
        return 0;
    }
    hent x = q->heap[front_first(q)];
    *t = x.t;
    return x.id;
}

int rgq_peek(rg_equeue *q, double *t)
{
    if (q->hn == 0) return peek_refill(q, t);
    hent x = q->heap[front_first(q)];
    *t = x.t;
    return x.id;
}

int rgq_min(rg_equeue *q)
{
    double t;
    return rgq_peek(q, &t);
}

double rgq_min_time(rg_equeue *q)
{
    double t;
    rgq_peek(q, &t);
    return t;
}

const int *rgq_ahead(const rg_equeue *q) { return q->ahead; }

void rgq_prefetch(const rg_equeue *q, int id) { __builtin_prefetch(&q->e[id]); }

void rgq_prefetch_place(const rg_equeue *q, int id)
{
    int l = q->e[id].loc;
    if (l >= 0) __builtin_prefetch(&q->ring[l]);
}

void rgq_prefetch_link(const rg_equeue *q, int id)
{
    int l = q->e[id].loc;
    if (l < 0) return;
    int h = q->ring[l];
    if (h >= 0 && h != id) __builtin_prefetch(&q->e[h]);
}

int rgq_hint_next(const rg_equeue *q)
{
    if (!q->heaped && q->hn >= 2) return q->heap[q->hn - 2].id;
    if (q->hn > 2)
        return before(q->heap[1], q->heap[2]) ? q->heap[1].id : q->heap[2].id;
    if (q->hn == 2) return q->heap[1].id;
    return q->ring[(q->B + 1) & (q->nb - 1)];
}

int rgq_hint_after(const rg_equeue *q)
{
    return !q->heaped && q->hn >= 3 ? q->heap[q->hn - 3].id : -1;
}

void rgq_affine(rg_equeue *q, double a, double b)
{
    for (int id = 0; id < q->n; id++)
        if (q->e[id].t < HUGE_VAL) q->e[id].t = a + b * q->e[id].t;
    rebuild(q);
}

void rgq_rebuild(rg_equeue *q) { rebuild(q); }

void rgq_permute(rg_equeue *q, const int *perm, int n)
{
    /* new t[k] = old t[perm[k]], through the front's array (n entries;
     * every id is re-filed afterwards, so it serves as scratch) */
    hent *h = q->heap;
    for (int k = 0; k < n; k++) h[k].t = q->e[perm[k]].t;
    for (int k = 0; k < n; k++) q->e[k].t = h[k].t;
    rebuild(q);
}

rg_status rgq_check(const rg_equeue *q, char *msg, size_t len)
{
    int nheap = 0, nring = 0, nover = 0;
    for (int id = 0; id < q->n; id++) {
        int l = q->e[id].loc;
        double t = q->e[id].t;
        if (l == LOC_INF) {
            if (t < HUGE_VAL) {
                snprintf(msg, len, "event queue lost id %d (time %.17g)", id, t);
                return RG_ERR_STATE;
            }
            continue;
        }
        long long b = bucket_of(q, t);
        if (l == LOC_HEAP) {
            nheap++;
            if (q->e[id].hpos < 0 || q->e[id].hpos >= q->hn ||
                q->heap[q->e[id].hpos].id != id ||
                q->heap[q->e[id].hpos].t != t || b > q->B) {
                snprintf(msg, len, "event queue heap broken at id %d", id);
                return RG_ERR_STATE;
            }
        } else if (l == LOC_OVER) {
            nover++;
            if (b <= q->B) {
                snprintf(msg, len, "event queue overflow holds a due id %d", id);
                return RG_ERR_STATE;
            }
        } else {
            nring++;
            if (l >= q->nb || b <= q->B || b >= q->B + q->nb ||
                (int)(b & (q->nb - 1)) != l) {
                snprintf(msg, len, "event queue ring misplaces id %d", id);
                return RG_ERR_STATE;
            }
        }
    }
    if (nheap != q->hn || nring != q->nring || nover != q->nover) {
        snprintf(msg, len, "event queue counts broken");
        return RG_ERR_STATE;
    }
    /* every ring bucket's list holds exactly its ids */
    int linked = 0;
    for (int slot = 0; slot < q->nb; slot++)
        for (int id = q->ring[slot]; id >= 0; id = q->e[id].next) {
            if (id >= q->n || q->e[id].loc != slot || ++linked > nring) {
                snprintf(msg, len, "event queue bucket %d broken", slot);
                return RG_ERR_STATE;
            }
        }
    if (q->pend_id >= 0) { /* the pending push: placed, not yet linked */
        if (q->pend_id >= q->n || q->e[q->pend_id].loc != q->pend_slot) {
            snprintf(msg, len, "event queue pending id %d misplaced",
                     q->pend_id);
            return RG_ERR_STATE;
        }
        linked++;
    }
    if (linked != nring) {
        snprintf(msg, len, "event queue buckets hold %d of %d ids", linked,
                 nring);
        return RG_ERR_STATE;
    }
    for (int k = 1; k < q->hn; k++)
        if (q->heaped ? before(q->heap[k], q->heap[(k - 1) >> 1])
                      : before(q->heap[k - 1], q->heap[k])) {
            snprintf(msg, len, "event queue order broken at slot %d", k);
            return RG_ERR_STATE;
        }
    return RG_OK;
}

size_t rgq_bytes(const rg_equeue *q)
{
    return sizeof *q +
           (size_t)q->n * (sizeof *q->e + sizeof *q->heap + sizeof *q->prev) +
           (size_t)q->nb * sizeof(int);
}
