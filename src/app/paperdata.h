/*
 * paperdata.h - the measurements of a paper directory, read (prefix
 * rgpd_): the summary values of each point from OUT/table.tsv, and from
 * each run's data files the pieces the claims use (the mean of a column of
 * corr.tsv over a range of r, the spread of hist_phi.tsv, the asymmetry of
 * a velocity distribution).
 *
 * A point is named by (N, e index, beta index) in the configuration; beta
 * index -1 is beta = 0. Every value that is missing or not a number is NaN.
 */
#ifndef RG_PAPERDATA_H
#define RG_PAPERDATA_H

#include <stddef.h>

#include "paper.h"
#include "status.h"
#include "tsv.h"

typedef struct {
    const char *out;  /* the paper directory */
    const rgp_cfg *c; /* its settings */
    rgtsv t;          /* table.tsv; first column "point" */
} rgpd;

/* Read OUT/table.tsv for configuration c (both must outlive d). */
rg_status rgpd_open(rgpd *d, const char *out, const rgp_cfg *c, char *err,
                    size_t len);
void rgpd_close(rgpd *d);

/* Index of a value of e / beta in the configuration, or -1. */
int rgpd_find_e(const rgp_cfg *c, const char *e);
int rgpd_find_beta(const rgp_cfg *c, const char *beta);

/* The name of point (N, ie, ib) under OUT/runs. */
void rgpd_name(const rgpd *d, long N, int ie, int ib, char *buf, size_t len);

/* A summary value of a point. */
double rgpd_val(const rgpd *d, long N, int ie, int ib, const char *key);

/* 1 steady, 0 not, -1 unknown. */
int rgpd_steady(const rgpd *d, long N, int ie, int ib);

/* The same by the point's directory name (every study; rgp_point_dir). */
double rgpd_val_at(const rgpd *d, const char *point, const char *key);
int rgpd_steady_at(const rgpd *d, const char *point);
double rgpd_corr_mean_at(const rgpd *d, const char *point, int col,
                         double rlo, double rhi);

/* Mean of column col of a run's corr.tsv over the bins with centre in
 * [rlo, rhi) (NaN entries skipped). */
double rgpd_corr_mean(const rgpd *d, long N, int ie, int ib, int col,
                      double rlo, double rhi);

/* From a run's hist_phi.tsv at beta 0: the fraction of cells with a local
 * volume fraction in [lo, hi], and the standard deviation of the
 * distribution. */
void rgpd_phi_spread(const rgpd *d, long N, int ie, double lo, double hi,
                     double *frac, double *sd);

/* Asymmetry of the low-velocity part of one VDF component (gnuplot index
 * idx of a run's vdf file): over the bin pairs x, -x with 0 < x < xmax, the
 * mean of P(-x) - P(x) with its error, and chi^2 per pair of the
 * differences (about 1 for a symmetric distribution). */
void rgpd_vdf_asym(const rgpd *d, long N, int ie, int ib, const char *file,
                   int idx, double xmax, double *D, double *Derr,
                   double *chi2n);

#endif
