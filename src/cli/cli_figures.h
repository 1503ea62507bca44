/*
 * cli_figures.h - the figures of `roughgas paper` (prefix cli_fig_): Figs.
 * 1a-5 of a paper directory drawn by gnuplot with the scripts of plots/
 * (the list of figures is the library's, paper.h).
 */
#ifndef RG_CLI_FIGURES_H
#define RG_CLI_FIGURES_H

#include <stddef.h>

#include "paper.h"

/* The gnuplot scripts: given, $ROUGHGAS_PLOTS, or plots/ beside the
 * directory of the program (build/roughgas -> plots/), into buf; 0 when
 * fig1a.gp is readable there, else -1. */
int cli_fig_find_plots(const char *given, char *buf, size_t len);

/* 1 when an executable gnuplot is on PATH. */
int cli_fig_have_gnuplot(void);

/* Draw every figure of OUT into OUT/figures (PNG and SVG); 0, or -1 after
 * saying which failed (gnuplot's words in OUT/figures/gnuplot.log). */
int cli_fig_draw(const char *out, const rgp_cfg *c, const char *plots,
                 int quiet);

#endif
