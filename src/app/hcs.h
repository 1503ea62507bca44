/*
 * hcs.h - the cooling-state study's measurements and claims (prefix
 * rghcs_): per point of a `roughgas paper --study hcs` directory, the
 * values of its summary (the hcs_* keys of cellobs_hcs, the flow watch)
 * and from its hcs_series.tsv the settling times, the drift between the
 * last two quarters and the cooling rate per collision; then the verdicts
 * of the six claims, each computed from those numbers and their
 * error bars with the rules of claims.h (docs/hcs.md).
 *
 * Time is counted in collisions per particle s; a cooling run has no
 * warm-up, so configuration k of its series is at s = k sample_every. The
 * final value of a series is its mean over the second half of the run
 * (blocking error); the settling time is where rga_hcs_settle puts it
 * (windows of RGHCS_WIN configurations, RGHCS_K sigma), +inf when that is
 * in the second half (not settled within the run).
 */
#ifndef RG_HCS_H
#define RG_HCS_H

#include <stddef.h>

#include "paperdata.h"
#include "sbuf.h"

#define RGHCS_WIN 10   /* configurations per window of the settling rule */
#define RGHCS_K 4.0    /* sigmas of the settling rule */
#define RGHCS_KZ 3.0   /* sigmas of the other verdicts */
#define RGHCS_TOL 0.10 /* relative tolerance of theta/T against theory */
#define RGHCS_A2TOL 0.01 /* absolute tolerance of a20 against first Sonine */

typedef struct {
    int idx, driven;
    long N;
    double e, beta;
    char name[128];        /* the directory under OUT/runs */
    /* the summary's means over the second half, with errors */
    double r, r_err;       /* theta/T */
    double L, L_err;       /* <cos^2 Psi> */
    double P2, P2_err, P4, P4_err;
    double a20, a20_err, a02, a02_err, a11, a11_err;
    double flow2, flow2_hom, flow4, flow4_hom; /* largest shares, and the
                                                  homogeneous gas's */
    double run_s;          /* collisions per particle measured */
    double settle_r, settle_L; /* s at which theta/T, <cos^2 Psi> settle */
    double z_r, z_L, z_a20;    /* third against fourth quarter, sigmas */
    double zeta, zeta_err;     /* -d ln T/ds over the second half */
    double zeta3, zeta3_err, zeta4, zeta4_err; /* its last two quarters */
    /* theory */
    double r_th;           /* cooling: Huthmann-Zippelius; driven: the
                              spins' balance */
    double zeta_th;        /* the closure's rate at the measured theta/T */
    double a2_smooth;      /* smooth spheres' first Sonine a2 at e */
} rghcs_pt;

/* Point idx of d's study: 0 and *p, or -1 when its summary is missing. */
int rghcs_measure(const rgpd *d, int idx, rghcs_pt *p);

/* Every point as a table (OUT/figures/hcs_points.tsv, the figures' data):
 * a header line of column names, then one row per point, tab-separated;
 * settling times "inf" when not within the run (docs/hcs.md). */
void rghcs_points_text(const rgpd *d, sbuf *b);

/* A claim's row in the report. */
typedef struct {
    const char *id;
    const char *claim;     /* the claim in the words */
    char ours[2048];       /* what was measured */
    char verdict[1024];    /* the computed verdict */
    int holds;             /* 1 confirmed, 0 not, -1 not judged */
} rghcs_claim;

#define RGHCS_NCLAIM 6

/* The six claims' rows for d (all RGHCS_NCLAIM). */
void rghcs_claims(const rgpd *d, rghcs_claim *out);

/* The rules of the verdicts as a paragraph. */
const char *rghcs_rules_text(void);

#endif
