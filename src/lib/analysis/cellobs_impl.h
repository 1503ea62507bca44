/*
 * cellobs_impl.h - the inside of the cell-wise observer (cellobs.h): the
 * interface every observable implements, what they share, and the helpers
 * more than one of them uses. Only the cellobs*.c files include it.
 *
 * The observer (struct rgco, cellobs.c) is a list of observables, one per
 * row of its table. Per configuration it computes the cell means once and
 * hands every observable the same frame; each observable owns its
 * accumulators, saves them as one tagged record of its own, gives its part
 * of rgco_summary and writes its own files.
 *
 * Invariant: an observable reads the shared context (rgco_ctx) and the
 * frame only; it never sees another observable's state, so the order of
 * the table changes neither a result nor a file.
 *
 * Include it after cellobs.h (the public types it builds on): the module
 * cellobs includes this header, so this one does not include cellobs.h
 * back (tools/layers.sh forbids the cycle).
 */
#ifndef RG_CELLOBS_IMPL_H
#define RG_CELLOBS_IMPL_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cells.h"
#include "hist.h"
#include "vdf.h"

#define RGCO_MAXBLOCK 64 /* most VDF blocks (rgco_config.blocks) */

/* What every observable may read: the settings, the box and, for a
 * mixture, every particle's species, m, I and d^3. Owned by the list. */
typedef struct {
    rgco_config c;
    int N;
    double box[3];         /* box sides LX, LY, LZ */
    double shear, kappa;
    size_t expected;       /* configurations announced (at least 1) */
    size_t cap;            /* entries of the per-configuration series */
    size_t n;              /* configurations added before this one */
    int ns;                /* species (0: one species, m = 1) */
    int sized;             /* 1: masses of their own (rgco_set_sizes) */
    int *spec;             /* [N] species of each particle (ns > 0) */
    double *pm, *pI, *pd3; /* [N] each particle's m, I and d^3 (ns > 0) */
    double sm[RGCO_SPECIES_MAX], sI[RGCO_SPECIES_MAX]; /* each species' */
    double skap[RGCO_SPECIES_MAX]; /* each species' kappa */
} rgco_ctx;

/* One configuration as the observables see it (rgco_add). */
typedef struct {
    const rg_vec3 *r, *v, *w; /* [N] public positions, lab velocities, spins */
    double delta, t;          /* shear offset and time */
    const rg_vec3 *C, *Om;    /* [N] cell-wise peculiar velocities, spins */
    const rga_cells *cells;   /* the grid with this configuration's cells */
    size_t block;             /* VDF block of this configuration */
} rgco_frame;

/* One observable. self is its own state; the list calls create once,
 * feed per configuration, save/restore for checkpoints (restore reads
 * exactly the bytes save wrote, into a fresh one created with the same
 * context), results at the end (it fills its own fields of res), write to
 * put its files into dir (NULL: it has none), destroy (NULL is a no-op).
 * Errors: a status and a one-line message in err. */
typedef struct {
    const char *name;      /* in messages */
    uint64_t tag;          /* its record's tag in the saved state */
    int optional;          /* 1: a state may lack its record; then it is
                              dropped and gives no results */
    int (*wants)(const rgco_ctx *x); /* 1: this set-up has it (NULL: all) */
    rg_status (*create)(const rgco_ctx *x, void **self, char *err,
                        size_t len);
    rg_status (*feed)(void *self, const rgco_frame *f, char *err, size_t len);
    void (*save)(const void *self, rgw_out *w);
    rg_status (*restore)(void *self, rgw_in *in, char *err, size_t len);
    void (*results)(const void *self, rgco_summary *res);
    rg_status (*write)(const void *self, const char *dir, char *err,
                       size_t len);
    void (*destroy)(void *self);
} rgco_type;

/* Record tags: eight ASCII bytes read as a little-endian u64. The untagged
 * state (cellobs_untagged.c) knows these four; a new observable defines
 * its own tag in its file. */
#define RGCO_TAG_CELLS UINT64_C(0x534c4c4543424f31)   /* "1OBCELLS" */
#define RGCO_TAG_VDF UINT64_C(0x2046445642424f31)     /* "1OBBVDF " */
#define RGCO_TAG_CORR UINT64_C(0x2052524f43424f31)    /* "1OBCORR " */
#define RGCO_TAG_SPECIES UINT64_C(0x5345494345505331) /* "1SPECIES" */

/* The untagged state (no records, cellobs_untagged.c) rewritten as the framed
 * one that rgco_state_get reads: the header and one record per observable
 * it holds, into *out (malloc'd, caller frees). corr: the set-up has the
 * correlation pass; ns: its species. Consumes its bytes from in. */
rg_status rgco_untagged_frame(rgw_in *in, int corr, int ns, int blocks,
                              size_t cap, unsigned char **out,
                              size_t *outlen, char *err, size_t len);

#define RGCO_STATE_MAGIC UINT64_C(0x32534f4252475231) /* "1RGROBS2" */

/* ---- helpers shared by the observables (cellobs_util.c) ---- */

/* Standard deviation of each component of the finite vectors of X (1 for
 * a component without spread). */
rg_vec3 rgco_sigma(int N, const rg_vec3 *X);
/* X = Y scaled per component to the standard deviation ref: the VDFs
 * pool x = Y / sigma(t) with each configuration's own sigma(t), so that a
 * gas whose temperature drifts (heating at e = 1, beta = +-1) is not read
 * as a mixture of Gaussians of different widths. */
void rgco_standardise(int N, const rg_vec3 *Y, rg_vec3 ref, rg_vec3 *X);

/* A VDF in blocks: blocks accumulators of one scale. */
typedef struct {
    rg_vec3 scale;                   /* first-estimate sigmas */
    rga_vdf3 *blk[RGCO_MAXBLOCK];    /* NULL before the first configuration */
} rgco_vdfset;

/* Create the blocks at scale sc (RG_ERR_NOMEM with a message). */
rg_status rgco_vdfset_make(rgco_vdfset *s, const rgco_config *c, rg_vec3 sc,
                           char *err, size_t len);
void rgco_vdfset_free(rgco_vdfset *s, int blocks);
/* The blocks merged into one accumulator (caller destroys; NULL when there
 * are none or memory ran out). */
rga_vdf3 *rgco_vdfset_merged(const rgco_vdfset *s, const rgco_config *c);
/* The VDFs of C and Omega in blocks, saved together: both scales, then
 * the blocks of C and Omega in turn (block 0 of C, block 0 of Omega, ...);
 * restore makes the blocks at the saved scales and reads them
 * (RG_ERR_FORMAT or RG_ERR_NOMEM with a message). */
void rgco_vdfpair_save(const rgco_vdfset *C, const rgco_vdfset *O, int blocks,
                       rgw_out *w);
rg_status rgco_vdfpair_restore(rgco_vdfset *C, rgco_vdfset *O,
                               const rgco_config *c, rgw_in *in, char *err,
                               size_t len);

/* The tail of a VDF in blocks: alpha and gamma of the merged blocks'
 * pooled VDF, errors from the scatter of the blocks' own fits (successive
 * configurations are correlated, so the Fisher errors of one fit would be
 * too small), the blocks that fitted, and the flatness of x, y, z, pooled. */
typedef struct {
    double alpha, alpha_err, gamma, gamma_err;
    int nblk;
    double flat[4];
} rgco_tail;
void rgco_vdfset_tail(const rgco_vdfset *s, const rgco_config *c,
                      rgco_tail *t);

/* A counted block of doubles of an accumulator: rgco_put_doubles writes
 * the count and the values (0xff bytes when the copy's memory ran out);
 * rgco_take_doubles reads a block of exactly want doubles into a fresh
 * aligned copy (caller frees; NULL, and in->bad, when it does not fit). */
void rgco_put_doubles(rgw_out *w, const double *x, size_t n);
double *rgco_take_doubles(rgw_in *in, size_t want);
void rgco_put_vec(rgw_out *w, rg_vec3 a);
rg_vec3 rgco_get_vec(rgw_in *in);
int rgco_positive_vec(rg_vec3 a);

/* Save or restore one accumulator obj of a module with *_state_len,
 * *_state_get and *_state_set (hist, vdf3, corr); RGCO_GET jumps to the
 * caller's label bad when the bytes do not fit. */
#define RGCO_PUT(w, obj, lenf, getf)                                        \
    do {                                                                    \
        size_t n_ = lenf(obj);                                              \
        double *tmp_ = (w)->buf ? malloc(n_ * sizeof *tmp_ + 1) : NULL;     \
        if (tmp_) getf(obj, tmp_);                                          \
        rgco_put_doubles(w, tmp_, n_);                                      \
        free(tmp_);                                                         \
    } while (0)

#define RGCO_GET(in, obj, lenf, setf)                                       \
    do {                                                                    \
        double *p_ = rgco_take_doubles(in, lenf(obj));                      \
        if (!p_) goto bad;                                                  \
        setf(obj, p_);                                                      \
        free(p_);                                                           \
    } while (0)

/* Append a named result to res (results beyond RGCO_VALUES_MAX are
 * dropped; key must outlive res). */
void rgco_put_value(rgco_summary *res, const char *key, double value);

/* Write a histogram's file: bin centre, density, count. */
rg_status rgco_write_hist(const char *dir, const char *name, const char *what,
                          const rga_hist *h, char *err, size_t len);

#endif
