/*
 * pool.h - a pool of child processes, J at a time (prefix rgpool_).
 *
 * The pool blocks SIGCHLD, SIGINT and SIGTERM (a stop signal ignored from
 * the start, as in a background job of a script, stays ignored) and waits
 * for them with sigtimedwait, so that nothing happens in a signal handler;
 * every child is reaped. A stop signal is forwarded to the running
 * children as the other one of the two, so that a child that got it too
 * (from the terminal, or from Slurm) stops once, cleanly, where the same
 * signal twice would kill it. The caller drives the loop: start while a
 * slot is free, wait, reap.
 */
#ifndef RG_POOL_H
#define RG_POOL_H

#include <signal.h>
#include <stddef.h>
#include <sys/types.h>

#include "status.h"

typedef struct {
    pid_t pid;   /* 0: free */
    size_t tag;  /* the caller's (the point) */
    int how;     /* the caller's (how it was started) */
    double t0;   /* the caller's (when it started) */
} rgpool_slot;

typedef struct {
    int jobs;            /* slots */
    rgpool_slot *slot;   /* [jobs] */
    int running;         /* slots in use */
    sigset_t block;      /* the signals waited for */
    sigset_t old;        /* the mask before; children get it back */
} rgpool;

/* jobs slots, the signals blocked. */
rg_status rgpool_init(rgpool *p, int jobs, char *err, size_t len);
/* Frees the slots; the signals stay blocked (a signal after the last child
 * is not lost but has nothing left to stop). */
void rgpool_free(rgpool *p);

/* A free slot, or -1. */
int rgpool_free_slot(const rgpool *p);

/* 1 when SIGINT or SIGTERM is pending (a stop is on its way). */
int rgpool_stop_pending(const rgpool *p);

/* Run exe with argv in slot s, stdin from /dev/null, stdout and stderr
 * into fd_out and fd_err (closed by the caller), the signal mask of
 * before, and (Linux) SIGTERM should the pool's process die. */
rg_status rgpool_start(rgpool *p, int s, const char *exe, char *const *argv,
                       int fd_out, int fd_err, char *err, size_t len);

/* Sleep until a child ends, a stop signal arrives, or nap seconds pass:
 * the stop signal (forwarded to the children as the other one), or 0. */
int rgpool_wait(rgpool *p, double nap);

/* A child that has ended: its slot (freed, pid 0, the rest kept) and wait
 * status, or -1 when none has. */
int rgpool_reap(rgpool *p, int *status);

#endif
