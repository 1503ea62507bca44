/*
 * cli_sweep.h - `roughgas sweep` (a grid of runs, one `roughgas run` process
 * per point, resumable, shardable) and `roughgas collect` (the points'
 * summary.json files as one TSV table). See cli_sweep.c and docs/sweep.md.
 */
#ifndef RG_CLI_SWEEP_H
#define RG_CLI_SWEEP_H

/* argv without "roughgas sweep" / "roughgas collect"; the exit status:
 * sweep 0 every point complete, 1 a point failed, 2 bad input (before any
 * run), 128 + signal when stopped by SIGINT / SIGTERM; collect 0, 1 a file
 * was malformed or unreadable (the others are still listed), 2 bad input. */
int cli_sweep(int argc, char **argv);
int cli_collect(int argc, char **argv);

#endif
