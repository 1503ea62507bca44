/*
 * cli_figures.c - the figures of a paper directory (see cli_figures.h):
 * gnuplot on each script of plots/ for PNG and SVG, each file drawn under a
 * temporary name and renamed into place, gnuplot's stderr kept in
 * figures/gnuplot.log only when something went wrong.
 */
#include "cli_figures.h"

#include "durable.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "claims.h"
#include "cli.h"
#include "hcs.h"
#include "paperdata.h"
#include "sbuf.h"


/* The gnuplot scripts: --plots, $ROUGHGAS_PLOTS, or plots/ beside the
 * directory of the program (build/roughgas -> plots/), else where make
 * install puts them (PREFIX/bin/roughgas -> PREFIX/share/roughgas/plots,
 * wherever PREFIX and DESTDIR put the tree). */
int cli_fig_find_plots(const char *given, char *buf, size_t len)
{
    char probe[4300];
    if (given || getenv("ROUGHGAS_PLOTS")) {
        snprintf(buf, len, "%s", given ? given : getenv("ROUGHGAS_PLOTS"));
    } else {
        char exe[4096];
        ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (n <= 0) return -1;
        exe[n] = '\0';
        char *slash = strrchr(exe, '/');
        if (slash) *slash = '\0';
        snprintf(buf, len, "%s/../plots", exe);
        snprintf(probe, sizeof probe, "%s/fig1a.gp", buf);
        if (access(probe, R_OK) != 0)
            snprintf(buf, len, "%s/../share/roughgas/plots", exe);
    }
    snprintf(probe, sizeof probe, "%s/fig1a.gp", buf);
    return access(probe, R_OK) == 0 ? 0 : -1;
}

/* 1 when an executable gnuplot is on PATH. */
int cli_fig_have_gnuplot(void)
{
    const char *path = getenv("PATH");
    if (!path) return 0;
    char dir[4096], probe[4200];
    while (*path) {
        size_t n = strcspn(path, ":");
        if (n > 0 && n < sizeof dir) {
            memcpy(dir, path, n);
            dir[n] = '\0';
            snprintf(probe, sizeof probe, "%s/gnuplot", dir);
            if (access(probe, X_OK) == 0) return 1;
        }
        path += n;
        if (*path == ':') path++;
    }
    return 0;
}

/* Run gnuplot on one script for one format; its stderr is appended to log.
 * 0 when it exited 0 and said nothing. */
static int gnuplot_one(const char *script, const char *vars, const char *log)
{
    int fd = open(log, O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd < 0) return -1;
    off_t before = lseek(fd, 0, SEEK_END);
    pid_t pid = fork();
    if (pid < 0) {
        close(fd);
        return -1;
    }
    if (pid == 0) {
        int nul = open("/dev/null", O_RDWR);
        if (nul >= 0) {
            dup2(nul, STDIN_FILENO);
            dup2(nul, STDOUT_FILENO);
        }
        dup2(fd, STDERR_FILENO);
        execlp("gnuplot", "gnuplot", "-e", vars, script, (char *)NULL);
        dprintf(fd, "cannot run gnuplot: %s\n", strerror(errno));
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    off_t after = lseek(fd, 0, SEEK_END);
    close(fd);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 && after == before
               ? 0
               : -1;
}

int cli_fig_draw_one(const char *script, const char *vars_fmt,
                     const char *figdir, const char *name)
{
    char log[4300];
    snprintf(log, sizeof log, "%s/gnuplot.log", figdir);
    unlink(log);
    static const char *const FMT[] = {"png", "svg"};
    int failed = 0;
    for (int k = 0; k < 2; k++) {
        char tmp[4400], made[4500], fin[4500], vars[9000], why[600];
        snprintf(tmp, sizeof tmp, "%s/.%s.tmp", figdir, name);
        snprintf(vars, sizeof vars, "%s; outbase='%s'; fmt='%s'", vars_fmt,
                 tmp, FMT[k]);
        snprintf(made, sizeof made, "%s.%s", tmp, FMT[k]);
        snprintf(fin, sizeof fin, "%s/%s.%s", figdir, name, FMT[k]);
        if (gnuplot_one(script, vars, log) != 0) {
            unlink(made);
            failed++;
            cli_error("gnuplot failed on %s (%s): see %s", script, FMT[k], log);
        } else if (rgd_rename(made, fin, why, sizeof why) != RG_OK) {
            unlink(made);
            failed++;
            cli_error("%s", why);
        }
    }
    if (!failed) unlink(log);
    return failed ? -1 : 0;
}

/* figures/fig4local.tsv, the data of fig4local.gp: the local exponent of
 * the pooled VDFs of C and Omega at beta -0.999 and 1 for every e (coarse
 * bins of 0.25 sigma with at least 100 counts; claims.h). Columns: what
 * beta e x slope err steady. 0, or -1 when it cannot be written. */
static int write_local_data(const char *out, const rgp_cfg *c,
                            const char *figdir)
{
    rgpd d;
    char err[512];
    if (rgpd_open(&d, out, c, err, sizeof err) != RG_OK) return -1;
    sbuf b = {NULL, 0, 0, 0};
    sb_puts(&b, "# the local exponent d ln(-ln P)/d ln x of the pooled VDF "
                "(P(0) = 1), coarse bins of 0.25 sigma with >= 100 counts, "
                "counting errors\nwhat\tbeta\te\tx\tslope\terr\tsteady\n");
    static const char *const B[2] = {"-0.999", "1"};
    for (int w = 0; w < 2; w++)
        for (int k = 0; k < 2; k++) {
            int ib = rgpd_find_beta(c, B[k]);
            if (ib < 0) continue;
            for (int ie = 0; ie < c->ne; ie++) {
                char p[256];
                rga_tail_local_pt pt[64];
                rgpd_name(&d, c->N, ie, ib, p, sizeof p);
                int n = rgcl_local_exponent(&d, p, w ? "vdf_Omega.tsv"
                                                     : "vdf_C.tsv",
                                            0.25, 100.0, pt, 64);
                for (int q = 0; q < n; q++)
                    sb_printf(&b, "%s\t%s\t%s\t%.5g\t%.5g\t%.3g\t%d\n",
                              w ? "Omega" : "C", B[k], c->e[ie], pt[q].x,
                              pt[q].slope, pt[q].err,
                              rgpd_steady(&d, c->N, ie, ib) == 1);
            }
        }
    rgpd_close(&d);
    char path[4400];
    snprintf(path, sizeof path, "%s/fig4local.tsv", figdir);
    rg_status st = b.oom ? RG_ERR_NOMEM
                         : rgd_write(path, b.s, b.n, err, sizeof err);
    sb_free(&b);
    return st == RG_OK ? 0 : -1;
}

/* figures/hcs_points.tsv, the data of the hcs_*.gp scripts (hcs.h). 0, or
 * -1 when it cannot be written. */
static int write_hcs_points(const char *out, const rgp_cfg *c,
                            const char *figdir)
{
    rgpd d;
    char err[512];
    if (rgpd_open(&d, out, c, err, sizeof err) != RG_OK) return -1;
    sbuf b = {NULL, 0, 0, 0};
    rghcs_points_text(&d, &b);
    rgpd_close(&d);
    char path[4400];
    snprintf(path, sizeof path, "%s/hcs_points.tsv", figdir);
    rg_status st = b.oom ? RG_ERR_NOMEM
                         : rgd_write(path, b.s, b.n, err, sizeof err);
    sb_free(&b);
    return st == RG_OK ? 0 : -1;
}

int cli_fig_draw(const char *out, const rgp_cfg *c,
                        const char *plots, int quiet)
{
    char figdir[4200], log[4300], elist[400] = "", blist[600] = "";
    snprintf(figdir, sizeof figdir, "%s/figures", out);
    if (mkdir(figdir, 0777) != 0 && errno != EEXIST) {
        cli_error("cannot create %s: %s", figdir, strerror(errno));
        return -1;
    }
    snprintf(log, sizeof log, "%s/gnuplot.log", figdir);
    unlink(log);
    for (int i = 0; i < c->ne; i++)
        snprintf(elist + strlen(elist), sizeof elist - strlen(elist), "%s%s",
                 i ? " " : "", c->e[i]);
    for (int i = 0; i < c->nbeta; i++)
        snprintf(blist + strlen(blist), sizeof blist - strlen(blist), "%s%s",
                 i ? " " : "", c->beta[i]);
    /* the friction study's scripts also take the mu values */
    char mulist[400] = "";
    if (rgp_is_friction(c)) {
        snprintf(mulist, sizeof mulist, "; mulist='");
        for (int i = 0; i < c->nmu; i++)
            snprintf(mulist + strlen(mulist), sizeof mulist - strlen(mulist),
                     "%s%s", i ? " " : "", c->mu[i]);
        snprintf(mulist + strlen(mulist), sizeof mulist - strlen(mulist), "'");
    }
    if (rgp_is_hcs(c) && write_hcs_points(out, c, figdir) != 0)
        cli_error("cannot write %s/hcs_points.tsv (the hcs figures are "
                  "drawn empty)",
                  figdir);
    if (!rgp_is_friction(c) && !rgp_is_hcs(c) &&
        write_local_data(out, c, figdir) != 0)
        cli_error("cannot write %s/fig4local.tsv (fig4local is drawn empty)",
                  figdir);
    size_t nfig;
    const rgp_figure *fig = rgp_figures(c, &nfig);
    static const char *const FMT[] = {"png", "svg"};
    int failed = 0;
    for (size_t f = 0; f < nfig; f++) {
        for (int k = 0; k < 2; k++) {
            char script[4300], vars[16384], tmp[4400], fin[4400];
            snprintf(script, sizeof script, "%s/%s.gp", plots, fig[f].name);
            snprintf(tmp, sizeof tmp, "%s/.%s.tmp", figdir, fig[f].name);
            snprintf(vars, sizeof vars,
                     "plots='%s'; runs='%s/runs'; table='%s/table.tsv'; "
                     "outbase='%s'; fmt='%s'; N=%ld; Nlo=%ld; Nhi=%ld; "
                     "kappa=%.17g; elist='%s'; blist='%s'%s",
                     plots, out, out, tmp, FMT[k], c->N, c->Nlo, c->Nhi,
                     c->kappa, elist, blist, mulist);
            char made[4500];
            snprintf(made, sizeof made, "%s.%s", tmp, FMT[k]);
            snprintf(fin, sizeof fin, "%s/%s.%s", figdir, fig[f].name, FMT[k]);
            char why[600];
            if (gnuplot_one(script, vars, log) != 0) {
                unlink(made);
                failed++;
                cli_error("gnuplot failed on %s (%s): see %s", script, FMT[k],
                          log);
            } else if (rgd_rename(made, fin, why, sizeof why) != RG_OK) {
                unlink(made);
                failed++;
                cli_error("%s", why);
            }
        }
    }
    if (!failed && !quiet)
        fprintf(stderr, "roughgas paper: %zu figures in %s (PNG and SVG)\n",
                nfig, figdir);
    if (!failed) unlink(log);
    return failed ? -1 : 0;
}

