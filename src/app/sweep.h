/*
 * sweep.h - a grid of runs, run or resumed (prefix rgsw_): every point of a
 * grid (grid.h) runs as its own `roughgas run` process in DIR/<name>
 * (stdout and stderr into run.out and run.err), J at a time (pool.h);
 * complete points are skipped, interrupted ones resumed from their
 * checkpoint or run again (ptstate.h). `roughgas sweep` and `roughgas
 * paper` both call rgsw_run.
 *
 * The library does not know the run command's options: the caller hands
 * over its parser and checks (rgsw_hooks), its clock and its lock, and
 * receives every line for the user as text (note) to print as it likes.
 */
#ifndef RG_SWEEP_H
#define RG_SWEEP_H

#include <stddef.h>

#include "grid.h"
#include "json.h"
#include "status.h"

typedef struct {
    void *ctx; /* passed to parse, check, agrees, note and plan */
    /* Parse a point's `run` arguments: RG_OK and *N its particle number,
     * or a status with why in err (empty: the parser said why itself). */
    rg_status (*parse)(void *ctx, int argc, char **argv, int *N, char *err,
                       size_t len);
    /* Check the point parsed last, named name: RG_OK, or why. */
    rg_status (*check)(void *ctx, const char *name, char *err, size_t len);
    /* 1 when a complete point's summary agrees with its arguments, else 0
     * with the first difference in why. */
    int (*agrees)(void *ctx, int argc, char **argv, const jv_object *summary,
                  char *why, size_t len);
    /* Lock path for this process: a descriptor, or -1 with errno and
     * *holder the pid of the holder (0: unknown). */
    int (*lock)(const char *path, long *holder);
    /* Wall clock, seconds. */
    double (*wall)(void);
    /* A line for the user, without "roughgas sweep: " and newline. */
    void (*note)(void *ctx, const char *text);
    /* --dry-run: the plan starts (name NULL), then one point of the shard
     * and its state ("new", "rerun", "resume", "complete", "conflict"). */
    void (*plan)(void *ctx, size_t index, const char *name,
                 const char *state);
} rgsw_hooks;

typedef struct {
    rggrid *grid;    /* the points (lists split, table read) */
    const char *dir; /* the sweep's directory */
    const char *exe; /* the roughgas program to run the points with */
    int jobs;        /* points at a time */
    long shard_k, shard_m; /* the points i with i % m = k - 1 */
    double every;    /* seconds between progress lines */
    int quiet;       /* only failures and stops are noted */
    int dry;         /* classify and plan, run nothing */
} rgsw_spec;

typedef struct {
    int started;     /* 1: the checks passed, the directory is locked */
    size_t total;    /* points of this shard */
    size_t before;   /* complete before this sweep started */
    size_t done;     /* completed by this sweep */
    size_t failed;   /* failed (conflicts included) */
    size_t stopped;  /* interrupted by a stop */
    int stop_signal; /* SIGINT or SIGTERM when stopped, else 0 */
} rgsw_result;

/* Check every point, then run (or plan) this shard's missing ones. RG_OK
 * when the sweep ran to its end (res says how it went); otherwise a status
 * with why in err (empty: a hook said why) and res->started telling
 * whether anything had begun. */
rg_status rgsw_run(const rgsw_spec *s, const rgsw_hooks *h, rgsw_result *res,
                   char *err, size_t len);

/* The exit status of a sweep command: 0 every point complete, 1 a point
 * failed (or an error once started), 2 bad input (nothing run), 128 +
 * signal when stopped. */
int rgsw_exit_status(rg_status st, const rgsw_result *res);

#endif
