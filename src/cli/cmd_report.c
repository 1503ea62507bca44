/*
 * cmd_report.c - `roughgas report DIR`: the report of a paper directory
 * written again (cli_render.c) from its paper.cfg, table.tsv and runs/; or,
 * for a sweep directory (DIR/sweep.tsv and no paper.cfg), the report of its
 * points, with their species when they are mixtures.
 */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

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
               "runs/), or from a roughgas sweep directory (its\nsweep.tsv "
               "and the points' summaries): every point with the options "
               "that vary\nand, for mixtures, each species' N, d, m, T_k/T, "
               "theta_k/theta, Lambda_k, P_k/P\nand T_k/T_0 with errors.\n");
        return 0;
    }
    if (argc != 1 || argv[0][0] == '-') {
        cli_error("report: usage: roughgas report DIR (a roughgas paper "
                  "directory)");
        return 2;
    }
    rgp_cfg c;
    char err[600], path[4200];
    snprintf(path, sizeof path, "%s/paper.cfg", argv[0]);
    if (access(path, F_OK) != 0) {
        snprintf(path, sizeof path, "%s/sweep.tsv", argv[0]);
        if (access(path, F_OK) == 0) {
            if (cli_render_sweep_report(argv[0], err, sizeof err) != RG_OK) {
                cli_error("report: %s", err);
                return 1;
            }
            printf("%s/report.md\n%s/report.html\n", argv[0], argv[0]);
            return 0;
        }
    }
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
