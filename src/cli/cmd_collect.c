/*
 * cmd_collect.c - `roughgas collect DIR [--out FILE]`: the summaries of a
 * sweep as one TSV table (collect.h), on stdout or written durably.
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cli_sweep.h"
#include "collect.h"
#include "durable.h"
#include "sbuf.h"

static void collect_help(FILE *f)
{
    fprintf(f,
            "usage: roughgas collect DIR [--out FILE]\n\n"
            "Gathers every DIR/*/summary.json (the points of a sweep, or any "
            "run directories)\ninto one TSV table: a header line, then one "
            "row per point sorted by name\n(numbers inside names by value). "
            "Columns: point (the directory name), the\nparameters N phi e "
            "beta mu kappa shear seed, then every other key in the order\nof "
            "the files. Numbers as written in the JSON, booleans true/false, "
            "null and\nmissing keys NA; tabs and newlines inside strings "
            "become spaces.\n\n"
            "options:\n"
            "  --out FILE  write the table to FILE (atomically) instead of "
            "stdout\n"
            "  --help      this text\n\n"
            "A malformed summary.json is reported with its file name and "
            "skipped; exit\nstatus 0, 1 when a file was skipped or nothing "
            "was found, 2 bad usage.\n");
}

int cli_collect(int argc, char **argv)
{
    const char *dir = NULL, *out = NULL;
    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
            collect_help(stdout);
            return 0;
        }
        if (strcmp(arg, "--out") == 0 || strncmp(arg, "--out=", 6) == 0) {
            const char *v = arg[5] == '=' ? arg + 6
                            : a + 1 < argc ? argv[++a]
                                           : NULL;
            if (!v || !v[0]) {
                cli_error("collect: option '--out' needs a file name");
                return 2;
            }
            out = v;
        } else if (arg[0] == '-' && arg[1] != '\0') {
            cli_error("unknown collect option '%.100s' (see roughgas collect "
                      "--help)",
                      arg);
            return 2;
        } else if (dir) {
            cli_error("collect: one directory only ('%.200s' and '%.200s')",
                      dir, arg);
            return 2;
        } else {
            dir = arg;
        }
    }
    if (!dir) {
        cli_error("collect: which directory? usage: roughgas collect DIR "
                  "[--out FILE]");
        return 2;
    }
    return cli_collect_to(dir, out);
}

int cli_collect_to(const char *dir, const char *out)
{
    sbuf table = {NULL, 0, 0, 0}, notes = {NULL, 0, 0, 0};
    rgcol_result res;
    char err[4400];
    rg_status st = rgcol_collect(dir, &table, &notes, &res, err, sizeof err);
    /* the files left out, each a line */
    for (const char *p = notes.s; p && *p;) {
        const char *nl = strchr(p, '\n');
        int n = nl ? (int)(nl - p) : (int)strlen(p);
        fprintf(stderr, "roughgas collect: %.*s\n", n, p);
        p += n + (nl ? 1 : 0);
    }
    int rc = 0;
    if (st == RG_ERR_IO) {
        cli_error("collect: %s", err);
        rc = 2;
    } else if (st != RG_OK) {
        cli_error("%s", err);
        rc = 1;
    } else if (out) {
        if (rgd_write(out, table.s, table.n, err, sizeof err) != RG_OK) {
            cli_error("%s", err);
            rc = 1;
        }
    } else if (fwrite(table.s, 1, table.n, stdout) != table.n ||
               fflush(stdout) != 0) {
        cli_error("collect: cannot write the table: %s", strerror(errno));
        rc = 1;
    }
    if (st == RG_OK && res.skipped) rc = 1;
    sb_free(&table);
    sb_free(&notes);
    return rc;
}
