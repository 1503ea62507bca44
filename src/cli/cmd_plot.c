/*
 * cmd_plot.c - `roughgas plot DIR`: the figures of one run directory
 * drawn by gnuplot into DIR/figures: for a walled gas, profile_y.png and
 * .svg (plots/walls.gp: density, temperatures, mean velocity, pressure
 * and heat flux across the gas).
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cli_figures.h"

static void plot_usage(FILE *f)
{
    fprintf(f, "usage: roughgas plot DIR [--plots DIR]\n\n"
               "Draws the figures of the run directory DIR into DIR/figures "
               "with gnuplot:\nprofile_y.png and .svg from a walled run's "
               "profile_y.tsv.\n\n"
               "  --plots D   the gnuplot scripts (default: $ROUGHGAS_PLOTS, "
               "or plots/ beside the program)\n");
}

int cmd_plot(int argc, char **argv)
{
    const char *dir = NULL, *given = NULL;
    for (int a = 0; a < argc; a++) {
        if (!strcmp(argv[a], "--help") || !strcmp(argv[a], "-h")) {
            plot_usage(stdout);
            return 0;
        }
        if (!strcmp(argv[a], "--plots")) {
            if (a + 1 >= argc) {
                cli_error("option '--plots' needs a directory");
                return 2;
            }
            given = argv[++a];
        } else if (argv[a][0] == '-' || dir) {
            cli_error("plot: unexpected argument '%s' (roughgas plot --help)",
                      argv[a]);
            return 2;
        } else {
            dir = argv[a];
        }
    }
    if (!dir) {
        plot_usage(stderr);
        return 2;
    }
    char prof[4200], plots[4096], script[4300], figdir[4200];
    snprintf(prof, sizeof prof, "%s/profile_y.tsv", dir);
    if (access(prof, R_OK) != 0) {
        cli_error("plot: %s: %s (profiles are written by runs with --walls)",
                  prof, strerror(errno));
        return 2;
    }
    if (cli_fig_find_plots(given, plots, sizeof plots) != 0) {
        cli_error("plot: no gnuplot scripts in %s (give --plots DIR)", plots);
        return 2;
    }
    if (!cli_fig_have_gnuplot()) {
        cli_error("plot: gnuplot is not on PATH (Debian: apt-get install "
                  "gnuplot-nox)");
        return 1;
    }
    snprintf(figdir, sizeof figdir, "%s/figures", dir);
    if (mkdir(figdir, 0777) != 0 && errno != EEXIST) {
        cli_error("plot: cannot create %s: %s", figdir, strerror(errno));
        return 1;
    }
    snprintf(script, sizeof script, "%s/walls.gp", plots);
    char vars[4400];
    snprintf(vars, sizeof vars, "profile='%s'", prof);
    if (cli_fig_draw_one(script, vars, figdir, "profile_y") != 0) return 1;
    printf("figures: %s/profile_y.{png,svg}\n", figdir);
    return 0;
}
