/*
 * cli_render_hcs.h - the report of the cooling-state study (roughgas paper
 * --study hcs): what was run, the claims with their computed verdicts
 * (hcs.h), the points, the figures. No date or timing in it, so that
 * `roughgas report DIR` writes it again byte for byte from the stored
 * data.
 */
#ifndef RG_CLI_RENDER_HCS_H
#define RG_CLI_RENDER_HCS_H

#include "cli_doc.h"
#include "paperdata.h"

void cli_render_hcs(cli_doc *r, const rgpd *d);

/* The report's "Figures" section: each figure of the study c with its
 * caption (cli_render.c). */
void cli_render_figures(cli_doc *r, const rgp_cfg *c);

#endif
