/*
 * cmd_report.c - `roughgas report DIR`: the report of a paper directory
 * written again (cli_render.c) from its paper.cfg, table.tsv and runs/.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cli_paper.h"
#include "cli_render.h"
#include "paper.h"

int cli_report(int argc, char **argv)
{
    if (argc == 1 && (strcmp(argv[0], "--help") == 0 ||
                      strcmp(argv[0], "-h") == 0)) {
        printf("usage: roughgas report DIR\n"
               "Writes DIR/report.md and DIR/report.html again from a "
               "roughgas paper directory\n(its paper.cfg, table.tsv and "
               "runs/).\n");
        return 0;
    }
    if (argc != 1 || argv[0][0] == '-') {
        cli_error("report: usage: roughgas report DIR (a roughgas paper "
                  "directory)");
        return 2;
    }
    rgp_cfg c;
    char err[600];
    if (rgp_cfg_read(argv[0], &c, err, sizeof err) != RG_OK) {
        cli_error("report: %s", err);
        return 2;
    }
    if (cli_render_report(argv[0], &c, err, sizeof err) != RG_OK) {
        cli_error("report: %s", err);
        return 1;
    }
    printf("%s/report.md\n%s/report.html\n", argv[0], argv[0]);
    return 0;
}
