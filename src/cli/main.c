/*
 * main.c - the roughgas command line: a table of commands, each with its
 * one-line help, from which `roughgas --help` is made. Each command lives
 * in its own file, cmd_<name>.c.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cli_paper.h"
#include "cli_sweep.h"
#include "version.h"

typedef struct {
    const char *name;                /* roughgas NAME */
    int (*fn)(int argc, char **argv); /* argv without "roughgas NAME" */
    const char *help;                /* one line for roughgas --help */
} command;

static const command commands[] = {
    {"run", cmd_run,
     "a sheared (or freely cooling) run, or run --resume DIR to continue an "
     "interrupted one"},
    {"check", cmd_check, "verify a run directory"},
    {"bench", cmd_bench, "speed benchmark of fixed cases"},
    {"sweep", cli_sweep, "a grid of runs, resumable and shardable"},
    {"collect", cli_collect, "the summaries of a sweep as one TSV table"},
    {"analyse", cmd_analyse,
     "the cell-wise analysis of saved configurations"},
    {"paper", cli_paper, "the runs, figures and report of Gayen & Alam (2008)"},
    {"report", cli_report, "write a paper directory's report again"},
    {"plot", cmd_plot, "the figures of a walled run (profiles across the gas)"},
};
#define NCOMMAND (sizeof commands / sizeof commands[0])

static void main_help(FILE *f)
{
    fprintf(f,
            "roughgas %s - event-driven simulation of rough inelastic hard "
            "spheres\n\n"
            "usage: roughgas COMMAND [options]   (roughgas COMMAND --help: "
            "its options)\n\n"
            "commands:\n",
            RG_VERSION);
    for (size_t k = 0; k < NCOMMAND; k++)
        fprintf(f, "  %-8s %s\n", commands[k].name, commands[k].help);
    fprintf(f, "  %-8s %s\n\n", "help", "this text");
    fprintf(f, "options:\n"
               "  --help      this text\n"
               "  --version   print the version\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        main_help(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 ||
        strcmp(cmd, "help") == 0) {
        main_help(stdout);
        return 0;
    }
    if (strcmp(cmd, "--version") == 0) {
        printf("roughgas %s\n", RG_VERSION);
        return 0;
    }
    for (size_t k = 0; k < NCOMMAND; k++)
        if (strcmp(cmd, commands[k].name) == 0)
            return commands[k].fn(argc - 2, argv + 2);
    cli_error("unknown command '%s' (try roughgas --help)", cmd);
    return 2;
}
