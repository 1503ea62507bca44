/*
 * cli_opts.h - the options of `roughgas run` (prefix cli_): one table with
 * each option's type, unit, range and default, and the parsers of the
 * command line and of INI config files that fill a cli_run_opts from it.
 *
 * Flags override the config file. Every problem is printed as one line on
 * stderr (cli_error) and makes the parser return -1; nothing but the config
 * file is read. Kept apart from main.c so that tests and fuzzers can call
 * the parsers directly.
 */
#ifndef RG_CLI_OPTS_H
#define RG_CLI_OPTS_H

#include <stddef.h>
#include <stdio.h>

#include "run.h"

typedef enum { CLI_INT, CLI_U64, CLI_DOUBLE, CLI_BOOL, CLI_STRING } cli_type;

/* What an option is to a resumed run: its physics must match the
 * checkpoint, a session option is free, a new-run option is refused. */
typedef enum { CLI_PHYSICS, CLI_SESSION, CLI_NEWRUN } cli_class;

typedef struct {
    const char *name; /* flag without the dashes, also the INI key */
    cli_type type;
    size_t offset;    /* into cli_run_opts */
    cli_class cls;
    int ini;          /* 1: also allowed as a config file key */
    const char *help; /* unit, range and default */
} cli_spec;

#define CLI_MAX_OPTS 32
#define CLI_MAX_STRING 4096

typedef struct {
    rg_run_config c;
    const char *out;    /* run directory, NULL: a fresh one */
    const char *from;   /* extended XYZ start, NULL: random from the seed */
    const char *resume; /* run directory to resume, NULL: a new run */
    const char *config; /* the config file given, NULL if none */
    int force;          /* write into an existing run directory */
    int quiet;          /* no progress */
    int progress_every; /* seconds between plain progress lines */
    double checkpoint_every; /* minutes of wall time; 0: periodic off */
    unsigned char given[CLI_MAX_OPTS]; /* 1: set by a flag or the file */
    char strings[CLI_MAX_OPTS][CLI_MAX_STRING]; /* config file strings */
} cli_run_opts;

/* Defaults (rgrun_config_default; checkpoint every 10 min; progress 5 s). */
void cli_run_defaults(cli_run_opts *o);

/* Parse `run` arguments (argv without "roughgas run"): reads the config
 * file if one is named, then the flags. 0, 1 for --help, -1 bad input. */
int cli_run_parse(int argc, char **argv, cli_run_opts *o);

/* Apply the text of a config file named name to o: 0 or -1. */
int cli_run_ini(const char *text, const char *name, cli_run_opts *o);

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
