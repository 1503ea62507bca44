/*
 * cli_opts.h - the options of `roughgas run` (prefix cli_): one table with
 * each option's type, unit, numeric default and range (the library's
 * parameter registry, params.h, then the command line's own rows: the
 * start's files and tables, the run directory, the session), and the parsers of
 * the command line and of INI config files that fill a cli_run_opts from
 * it. The defaults (cli_run_defaults), the range checks (cli_run_check) and
 * the --help text (cli_run_help) are all made from the table's numbers.
 *
 * Flags override the config file. A problem is returned as an rg_status
 * with a one-line message; the parsers print nothing, and nothing but the
 * config file is read. Kept apart from the commands so that tests and
 * fuzzers can call the parsers directly.
 */
#ifndef RG_CLI_OPTS_H
#define RG_CLI_OPTS_H

#include <stddef.h>
#include <stdio.h>

#include "mixspec.h"
#include "params.h"
#include "run.h"
#include "status.h"

typedef enum { CLI_INT, CLI_U64, CLI_DOUBLE, CLI_BOOL, CLI_STRING } cli_type;

/* What an option is to a resumed run: its physics must match the
 * checkpoint, a session option is free, a new-run option is refused. */
typedef enum { CLI_PHYSICS, CLI_SESSION, CLI_NEWRUN } cli_class;

/* Range flags: a strict bound, and 0 allowed outside the range (the
 * registry's RG_PARAM_MIN_OPEN, _MAX_OPEN, _ZERO). */
#define CLI_MIN_OPEN RG_PARAM_MIN_OPEN /* value > min (else >= min) */
#define CLI_MAX_OPEN RG_PARAM_MAX_OPEN /* value < max (else <= max) */
#define CLI_ZERO RG_PARAM_ZERO /* 0 is also accepted; zero says what it means */

typedef struct {
    const char *name; /* flag without the dashes, also the INI key */
    cli_type type;
    size_t offset;    /* into cli_run_opts */
    cli_class cls;
    int ini;          /* 1: also allowed as a config file key */
    double def;       /* default (numbers and switches) */
    double min, max;  /* range (numbers; max HUGE_VAL: the library's) */
    unsigned range;   /* CLI_MIN_OPEN | CLI_MAX_OPEN | CLI_ZERO */
    const char *zero; /* with CLI_ZERO: what 0 means ("off") */
    const char *help; /* what it is and its unit, without range or default */
    const char *defhelp; /* strings: what the default (none given) does */
    const rg_param *param; /* the registry's row (offset: into o->c), NULL:
                              one of the command line's own */
} cli_spec;

#define CLI_MAX_OPTS 96
#define CLI_MAX_STRING 4096

/* A species as the config file or --species states it (mixspec.h;
 * cli_species_apply makes the run configuration's table of them). */
typedef rgms_species cli_species;

/* A [pair A B] section: NAN where the global flag applies. */
typedef struct {
    char a[RGRUN_NAME_MAX], b[RGRUN_NAME_MAX];
    double e, beta, mu;
} cli_pair;

#define CLI_MAX_PAIRS (RG_SPECIES_MAX * (RG_SPECIES_MAX + 1) / 2)

/* One parameter of one species or pair set on the command line,
 * --species.NAME.KEY V (KEY fraction, count, diameter, mass, kappa) or
 * --pair.A-B.KEY V (KEY e, beta, mu), over the table of --species or the
 * config file: a sweep axis of that parameter alone. */
typedef struct {
    char opt[96];   /* the option without "--" */
    char name[2 * RGRUN_NAME_MAX + 2]; /* NAME, or A-B */
    char key[16];
    int pair;       /* 1: a pair's */
    double x;
} cli_set;

#define CLI_MAX_SETS 16

typedef struct {
    rg_run_config c;
    const char *species; /* --species text, NULL: the file's sections */
    const char *poly;    /* --poly text, NULL: none */
    int nfile_species;   /* [species NAME] sections read, in order */
    cli_species file_species[RG_SPECIES_MAX];
    int npairs;          /* [pair A B] sections read */
    cli_pair pairs[CLI_MAX_PAIRS];
    int nsets;          /* --species.NAME.KEY / --pair.A-B.KEY given */
    cli_set sets[CLI_MAX_SETS];
    const char *out;    /* run directory, NULL: a fresh one */
    const char *box;    /* --box LX,LY,LZ, NULL: box-x, box-y, box-z */
    const char *from;   /* extended XYZ start, NULL: random from the seed */
    const char *trajectory; /* H5MD trajectory file, NULL: DIR/trajectory.h5
                               (with --trajectory-every) */
    const char *resume; /* run directory to resume, NULL: a new run */
    const char *config; /* the config file given, NULL if none */
    int force;          /* write into an existing run directory */
    int quiet;          /* no progress */
    int progress_every; /* seconds between plain progress lines */
    double checkpoint_every; /* minutes of wall time; 0: periodic off */
    int help;           /* 1: --help was asked for (nothing else parsed) */
    unsigned char given[CLI_MAX_OPTS]; /* 1: set by a flag or the file */
    char strings[CLI_MAX_OPTS][CLI_MAX_STRING]; /* config file strings */
} cli_run_opts;

/* Every option at the table's default (which, for the run's own fields,
 * is rgrun_config_default's: an assert checks it). */
void cli_run_defaults(cli_run_opts *o);

/* Parse `run` arguments (argv without "roughgas run"): reads the config
 * file if one is named, then the flags, then checks every range
 * (cli_run_check). RG_OK (o->help set for --help), or RG_ERR_PARAM,
 * RG_ERR_FORMAT, RG_ERR_MISSING, RG_ERR_IO with a message in err. */
rg_status cli_opts_parse(int argc, char **argv, cli_run_opts *o, char *err,
                         size_t len);

/* The same for one point of a sweep: checks only the ranges of the
 * session options, leaving the rest to rgrun_config_check (the sweep
 * names the point that fails). */
rg_status cli_opts_parse_point(int argc, char **argv, cli_run_opts *o,
                               char *err, size_t len);

/* Apply the text of a config file named name to o (no range check). */
rg_status cli_run_ini(const char *text, const char *name, cli_run_opts *o,
                      char *err, size_t len);

/* The run configuration's species table (o->c.nspecies, mix, names) from
 * n species (n 0: one species, as without) and o's [pair] sections, the
 * rest of each pair's law from o->c.p's e, beta, mu and each species' kappa
 * from its kappa; the parsers call it, --from again with the file's kinds.
 * RG_ERR_PARAM with a message for a table that does not add up. */
rg_status cli_species_apply(cli_run_opts *o, const cli_species *list, int n,
                            char *err, size_t len);

/* 1 when name (without "--") has the form of a --species.NAME.KEY or
 * --pair.A-B.KEY option (its names and key are checked on use). */
int cli_is_set_option(const char *name);

/* The table's range of every option: RG_OK, or RG_ERR_PARAM naming the
 * first option out of range. */
rg_status cli_run_check(const cli_run_opts *o, char *err, size_t len);

/* One option's help: what it is, its range and its default. */
void cli_spec_help(const cli_spec *sp, char *buf, size_t len);

void cli_run_help(FILE *f);

/* The option table. */
size_t cli_nspecs(void);
const cli_spec *cli_spec_at(size_t k);
const cli_spec *cli_find_spec(const char *name);

/* The value of option sp in o as text (for messages), and whether two
 * option sets hold the same value for it. */
void cli_format_value(const cli_spec *sp, const cli_run_opts *o, char *buf,
                      size_t len);
int cli_same_value(const cli_spec *sp, const cli_run_opts *a,
                   const cli_run_opts *b);

#endif
