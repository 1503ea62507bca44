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

/* Draw one figure NAME into figdir (NAME.png and NAME.svg, each under a
 * temporary name, then renamed) with gnuplot on script, given the
 * variables vars ("a='x'; b=2"; outbase and fmt are added); 0, or -1
 * after saying what failed (gnuplot's words in figdir/gnuplot.log). */
int cli_fig_draw_one(const char *script, const char *vars,
                     const char *figdir, const char *name);

/* Draw every figure of OUT into OUT/figures (PNG and SVG); 0, or -1 after
 * saying which failed (gnuplot's words in OUT/figures/gnuplot.log). */
int cli_fig_draw(const char *out, const rgp_cfg *c, const char *plots,
                 int quiet);

#endif
