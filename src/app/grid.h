/*
 * grid.h - the points of a sweep (prefix rggrid_): the rows of a table
 * times the Cartesian product of the run options given as comma-separated
 * lists; every other option goes to every point as it is.
 *
 * Invariant: points are numbered in a fixed order (table rows outermost,
 * then the list options in the order of the option table, the last
 * fastest) and named after the values that vary (N first), so the same
 * grid always yields the same points under the same names.
 */
#ifndef RG_GRID_H
#define RG_GRID_H

#include <stddef.h>

#include "sbuf.h"
#include "status.h"
#include "tsv.h"

#define RGGRID_MAX_OPTS 96     /* run options, those added included */
#define RGGRID_MAX_ADDED 16    /* options added by rggrid_add_opt */
#define RGGRID_ADDED_NAME 96   /* bytes of an added option's name */
#define RGGRID_MAX_POINTS 1000000
#define RGGRID_MAX_NAME 200    /* bytes of a point's directory name */

/* A run option as the grid knows it (the caller's option table). */
typedef struct {
    const char *name; /* `roughgas run --<name>` */
    int newrun;       /* 1: only for a new run (not repeated on --resume) */
} rggrid_opt;

/* An argument vector, NULL-terminated; every string owned. */
typedef struct {
    char **v;
    int n, cap;
    int oom; /* 1: an allocation failed, v is incomplete */
} rggrid_argv;

void rggrid_argv_push(rggrid_argv *a, const char *s);
void rggrid_argv_free(rggrid_argv *a);

typedef struct {
    size_t nopt;                       /* run options */
    const rggrid_opt *opt;             /* [nopt]: own, below (a grid is
                                          not to be copied) */
    rggrid_opt own[RGGRID_MAX_OPTS];   /* the caller's table, then the
                                          options added */
    size_t nadded;
    char added[RGGRID_MAX_ADDED][RGGRID_ADDED_NAME];
    /* A name outside the table that still names a run option (a table
     * column such as species.big.mass, added when met); NULL: none. */
    int (*extra)(const char *name);
    const char *text[RGGRID_MAX_OPTS]; /* value given for every point */
    char *listbuf[RGGRID_MAX_OPTS];    /* a list's text, cut into items */
    char **item[RGGRID_MAX_OPTS];      /* a list's items; NULL: not a list */
    size_t nitem[RGGRID_MAX_OPTS];
    const char *config;                /* CONFIG.ini for every point */
    rgtsv table;                       /* the table, if any */
    int tcol[RGGRID_MAX_OPTS];         /* option's table column, -1 */
    size_t nrow;                       /* table rows; 1 without a table */
    size_t npoint;
    char **name;                       /* [npoint] once named */
    int with_N;                        /* names start with N */
    int name_by;                       /* 1: only named[] options name */
    unsigned char named[RGGRID_MAX_OPTS];
    char N_text[32];                   /* N when no value gives it */
} rggrid;

/* An empty grid over the run options opt[0..nopt) (nopt at most
 * RGGRID_MAX_OPTS; both outlive the grid). */
void rggrid_init(rggrid *g, const rggrid_opt *opt, size_t nopt);
void rggrid_free(rggrid *g);

/* Add a run option outside the caller's table (e.g. species.big.mass,
 * one parameter of a species): its index (an existing one's if already
 * there), or (size_t)-1 with a message when the grid is full. Options
 * added come after the table's in the points' order and names. */
size_t rggrid_add_opt(rggrid *g, const char *name, int newrun, char *err,
                      size_t len);

/* Index of run option name, or (size_t)-1. */
size_t rggrid_opt_index(const rggrid *g, const char *name);

/* A sweep refuses these run options (the sweep resumes and reruns by
 * itself): NULL, or why. */
const char *rggrid_refused(const char *name);
/* Run options the sweep takes as its own (out, quiet, progress-every). */
int rggrid_own(const char *name);

/* --name-by A,B: only these options name a point. */
rg_status rggrid_name_by(rggrid *g, const char *list, char *err, size_t len);

/* Cut the values that hold a comma into lists. */
rg_status rggrid_split_lists(rggrid *g, char *err, size_t len);

/* The table: text (n bytes, NUL-terminated, taken over) of file name, a
 * header of run option names and one row per point, blanks or tabs
 * between fields, '#' lines and blank lines skipped. */
rg_status rggrid_table(rggrid *g, const char *name, char *text, size_t n,
                       char *err, size_t len);

/* Count the points (after the lists and the table) and decide whether names
 * carry N. */
rg_status rggrid_count(rggrid *g, char *err, size_t len);

/* Option k's value at point i, or NULL (the run's default). */
const char *rggrid_value(const rggrid *g, size_t i, size_t k);

/* Point i's name (N, then every option that varies, each as name and
 * value, joined by '_'), allocated; NULL when out of memory. */
char *rggrid_point_name(const rggrid *g, size_t i);

/* Point i's arguments for `roughgas run` (config file first, each option
 * as --name=value) onto av; resume: without the new-run options. */
void rggrid_point_args(const rggrid *g, size_t i, int resume,
                       rggrid_argv *av);

/* After naming: refuse names that are too long or shared. */
rg_status rggrid_check_names(const rggrid *g, char *err, size_t len);

/* DIR/sweep.tsv: index, name, N and every option with a value. */
void rggrid_sweep_tsv(const rggrid *g, sbuf *b);

#endif
