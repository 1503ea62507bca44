/*
 * cli_render.h - the report of a paper directory (prefix cli_render_):
 * OUT/report.md and OUT/report.html from OUT/table.tsv and the run
 * directories, for `roughgas paper` and `roughgas report`.
 *
 * Every number is read from the paper directory (paperdata.h) and every
 * verdict comes from the claims table of the library (claims.h); this file
 * only sets them out. Both files are written together, each under a
 * temporary name renamed into place (durable.h).
 */
#ifndef RG_CLI_RENDER_H
#define RG_CLI_RENDER_H

#include <stddef.h>

#include "paper.h"
#include "status.h"

rg_status cli_render_report(const char *out, const rgp_cfg *c, char *err,
                            size_t len);

/* DIR/report.md and DIR/report.html of a sweep directory (DIR/sweep.tsv
 * and the points' summaries, collect.h): every point with the options that
 * vary, and for mixtures the species (N, d, m, T_k/T, theta_k/theta,
 * Lambda_k, P_k/P, T_k/T_0 with errors). */
rg_status cli_render_sweep_report(const char *dir, char *err, size_t len);

#endif
