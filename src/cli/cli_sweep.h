/*
 * cli_sweep.h - `roughgas sweep` (cmd_sweep.c: a grid of runs, resumable,
 * shardable) and `roughgas collect` (cmd_collect.c: the points'
 * summary.json files as one TSV table), and the glue through which
 * `roughgas paper` runs its grid with the same checks. The sweep itself is
 * library code (grid.h, sweep.h, collect.h); see docs/sweep.md.
 */
#ifndef RG_CLI_SWEEP_H
#define RG_CLI_SWEEP_H

#include <stddef.h>

#include "grid.h"
#include "sweep.h"

/* argv without "roughgas sweep" / "roughgas collect"; the exit status:
 * sweep 0 every point complete, 1 a point failed, 2 bad input (before any
 * run), 128 + signal when stopped by SIGINT / SIGTERM; collect 0, 1 a file
 * was malformed or unreadable (the others are still listed), 2 bad input. */
int cli_sweep(int argc, char **argv);
int cli_collect(int argc, char **argv);

/* `roughgas collect dir [--out out]` after the parsing (out NULL:
 * stdout); the exit status. */
int cli_collect_to(const char *dir, const char *out);

/* The CPUs this process may use (1..4096): the default of --jobs. */
int cli_sweep_default_jobs(void);

/* The run options of `roughgas run` as a grid knows them (*n of them). */
const rggrid_opt *cli_sweep_options(size_t *n);

/* Hooks that check each point with `roughgas run`'s own parser and checks,
 * print notes as "roughgas sweep: ..." on stderr and the dry-run plan on
 * stdout; 0, or -1 out of memory. Free with cli_sweep_hooks_free. */
int cli_sweep_hooks(rgsw_hooks *h);
void cli_sweep_hooks_free(rgsw_hooks *h);

/* Run (or plan) the grid g (lists split, table read) in dir; messages on
 * stderr; the exit status as cli_sweep's. */
int cli_sweep_run(rggrid *g, const char *dir, int jobs, long shard_k,
                  long shard_m, double every, int quiet, int dry);

#endif
