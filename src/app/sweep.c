/*
 * sweep.c - a grid of runs, run or resumed (see sweep.h).
 *
 * Invariant: a complete point (ptstate.h) is never touched, so after a kill
 * or a stop the same sweep runs only what is missing. Every line for the
 * user goes out through the caller's note hook.
 */
#include "sweep.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "durable.h"
#include "pool.h"
#include "ptstate.h"
#include "sbuf.h"

/* A duration in seconds as "m:ss" or "XhYYm" ("?" when unknown), as the
 * command line writes durations. */
static void hms(double s, char *buf, size_t len)
{
    if (!isfinite(s) || s < 0) {
        snprintf(buf, len, "?");
        return;
    }
    long t = (long)(s + 0.5);
    if (t >= 3600)
        snprintf(buf, len, "%ldh%02ldm", t / 3600, (t / 60) % 60);
    else
        snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
}

typedef struct {
    const rgsw_spec *s;
    const rgsw_hooks *h;
    rgsw_result *res;
    rgpool pool;
    size_t waiting;      /* not started yet */
    double sum_wall;     /* wall seconds of complete points (for the ETA) */
    size_t n_wall;
    double t_start;
    sbuf failures;       /* names of failed points, ", "-separated */
    size_t n_fail_names;
} runner;

static void note(const runner *r, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void note(const runner *r, const char *fmt, ...)
{
    char buf[8192];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    r->h->note(r->h->ctx, buf);
}

/* Wall time left: the mean time of the complete points for every point
 * waiting or running (less what the running ones have had), spread over
 * the job slots. */
static double time_left(const runner *r, double now)
{
    size_t todo = r->waiting + (size_t)r->pool.running;
    if (todo == 0) return 0;
    if (r->n_wall == 0) return (double)NAN;
    double mean = r->sum_wall / (double)r->n_wall;
    double work = mean * (double)todo;
    for (int s = 0; s < r->pool.jobs; s++)
        if (r->pool.slot[s].pid > 0)
            work -= fmin(now - r->pool.slot[s].t0, mean);
    size_t lanes = todo < (size_t)r->pool.jobs ? todo : (size_t)r->pool.jobs;
    return fmax(work, 0.0) / (double)lanes;
}

static void progress(const runner *r, const char *head)
{
    double now = r->h->wall();
    char el[32], left[32];
    hms(now - r->t_start, el, sizeof el);
    hms(time_left(r, now), left, sizeof left);
    note(r,
         "%s%zu/%zu complete, %d running, %zu failed, %zu waiting; %s "
         "elapsed, %s left",
         head, r->res->before + r->res->done, r->res->total, r->pool.running,
         r->res->failed, r->waiting, el, left);
}

static void note_failure(runner *r, size_t point)
{
    r->res->failed++;
    if (r->n_fail_names < 20) {
        if (r->failures.n) sb_puts(&r->failures, ", ");
        sb_puts(&r->failures, r->s->grid->name[point]);
    }
    r->n_fail_names++;
}

/* Start point i in slot sl; a point that cannot be started is counted as
 * failed and reported. */
static void start_point(runner *r, int sl, size_t i, rgpt_state how)
{
    const rggrid *g = r->s->grid;
    char pdir[RGD_PATH + 32], out[RGD_PATH + 64], errp[RGD_PATH + 64];
    snprintf(pdir, sizeof pdir, "%s/%s", r->s->dir, g->name[i]);
    snprintf(out, sizeof out, "%s/run.out", pdir);
    snprintf(errp, sizeof errp, "%s/run.err", pdir);
    if (how == RGPT_NEW && mkdir(pdir, 0777) != 0 && errno != EEXIST) {
        note(r, "FAILED %s: cannot create %s: %s", g->name[i], pdir,
             strerror(errno));
        note_failure(r, i);
        return;
    }
    long other = rgpt_busy_pid(pdir);
    if (other != 0) {
        /* another sweep (or run) is at it: leave its logs alone */
        note(r, "FAILED %s: its directory is in use by another roughgas "
                "process (pid %ld)",
             g->name[i], other);
        note_failure(r, i);
        return;
    }
    char ferr[RGD_PATH + 128] = "";
    int fo = open(out, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fo < 0)
        snprintf(ferr, sizeof ferr, "cannot open %s: %s", out, strerror(errno));
    int fe = open(errp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fe < 0 && !ferr[0])
        snprintf(ferr, sizeof ferr, "cannot open %s: %s", errp,
                 strerror(errno));
    rggrid_argv av = {NULL, 0, 0, 0};
    rggrid_argv_push(&av, "roughgas");
    rggrid_argv_push(&av, "run");
    sbuf b = {NULL, 0, 0, 0};
    if (how == RGPT_RESUME) {
        sb_printf(&b, "--resume=%s", pdir);
        if (b.oom) av.oom = 1;
        else rggrid_argv_push(&av, b.s);
        rggrid_point_args(g, i, 1, &av);
    } else {
        rggrid_point_args(g, i, 0, &av);
        sb_printf(&b, "--out=%s", pdir);
        if (b.oom) av.oom = 1;
        else rggrid_argv_push(&av, b.s);
        rggrid_argv_push(&av, "--force"); /* the directory is the sweep's */
    }
    sb_free(&b);
    rggrid_argv_push(&av, "--quiet");
    char serr[256] = "";
    const char *why = ferr[0] ? ferr : av.oom ? "out of memory" : NULL;
    if (!why && rgpool_start(&r->pool, sl, r->s->exe, av.v, fo, fe, serr,
                             sizeof serr) != RG_OK)
        why = serr;
    if (fo >= 0) close(fo);
    if (fe >= 0) close(fe);
    rggrid_argv_free(&av);
    if (why) {
        note(r, "FAILED %s: cannot start it: %s", g->name[i], why);
        note_failure(r, i);
        return;
    }
    rgpool_slot *ps = &r->pool.slot[sl];
    ps->tag = i;
    ps->how = (int)how;
    ps->t0 = r->h->wall();
    if (!r->s->quiet)
        note(r, "%-6s %s%s",
             how == RGPT_RESUME  ? "resume"
             : how == RGPT_RERUN ? "rerun"
                                 : "start",
             g->name[i],
             how == RGPT_RESUME  ? " (from its checkpoint)"
             : how == RGPT_RERUN ? " (incomplete: run again with --force)"
                                 : "");
}

static const char *signal_name(int sig)
{
    switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGKILL: return "SIGKILL";
    case SIGSEGV: return "SIGSEGV";
    case SIGABRT: return "SIGABRT";
    case SIGBUS: return "SIGBUS";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
    }
}

/* The process of slot sl has ended with wait status st. */
static void finish_point(runner *r, int sl, int st, int stopping)
{
    const rggrid *g = r->s->grid;
    const rgpool_slot *ps = &r->pool.slot[sl];
    size_t i = ps->tag;
    double wall = r->h->wall() - ps->t0;
    char pdir[RGD_PATH + 32], errp[RGD_PATH + 64], msg[600];
    snprintf(pdir, sizeof pdir, "%s/%s", r->s->dir, g->name[i]);
    snprintf(errp, sizeof errp, "%s/run.err", pdir);
    int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    int sig = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
    jv_object js;
    if (code == 0 && rgpt_read_summary(pdir, &js)) {
        /* the whole run's wall time (a resumed point's earlier sessions
         * included) is the better guess of what a point takes */
        const jv_pair *w = jv_get(&js, "wall_seconds");
        double whole = w && w->kind == JV_NUMBER ? strtod(w->text, NULL) : wall;
        jv_free(&js);
        r->res->done++;
        r->sum_wall += isfinite(whole) && whole >= wall ? whole : wall;
        r->n_wall++;
        if (!r->s->quiet) {
            char head[300], t[32];
            if (wall < 60)
                snprintf(t, sizeof t, "%.2g s", wall);
            else
                hms(wall, t, sizeof t);
            snprintf(head, sizeof head, "done   %s in %s | ", g->name[i], t);
            progress(r, head);
        }
        return;
    }
    if (stopping && (code == 128 + SIGINT || code == 128 + SIGTERM || sig)) {
        r->res->stopped++;
        note(r, "stopped %s%s", g->name[i],
             sig ? " (killed: it continues from its last checkpoint, if any)"
                 : " (checkpoint written)");
        return;
    }
    rgpt_last_line(errp, msg, sizeof msg);
    char how[64];
    if (sig)
        snprintf(how, sizeof how, "killed by %s", signal_name(sig));
    else if (code == 0)
        snprintf(how, sizeof how, "exit status 0 but no summary.json");
    else
        snprintf(how, sizeof how, "exit status %d", code);
    note_failure(r, i);
    note(r, "FAILED %s (%s): %s", g->name[i], how,
         msg[0] ? msg : "(nothing on its stderr)");
}

/* Run the points todo[0..ntodo) (states how[]). */
static void run_points(runner *r, const size_t *todo, const rgpt_state *how,
                       size_t ntodo)
{
    size_t next = 0;
    int stopping = 0;
    double every = r->s->every;
    double last = r->h->wall();
    r->waiting = ntodo;
    for (;;) {
        if (!rgpool_stop_pending(&r->pool)) {
            /* (a stop on its way: start nothing more) */
            while (!stopping && next < ntodo && r->pool.running < r->pool.jobs) {
                int sl = rgpool_free_slot(&r->pool);
                r->waiting--;
                start_point(r, sl, todo[next], how[next]);
                next++;
            }
            if (r->pool.running == 0) break;
        }
        /* sleep until a point ends, a stop signal, or the next progress
         * line; at most 1 s */
        double now = r->h->wall();
        double nap = every - (now - last);
        if (nap < 0.05) nap = 0.05;
        if (nap > 1.0) nap = 1.0;
        int running = r->pool.running;
        int sig = rgpool_wait(&r->pool, nap);
        if (sig) {
            if (!stopping)
                note(r, "%s: stopping %d running point(s) (each writes a "
                        "checkpoint), starting no more",
                     signal_name(sig), running);
            stopping = sig;
        }
        int st, sl;
        while ((sl = rgpool_reap(&r->pool, &st)) >= 0) {
            finish_point(r, sl, st, stopping);
            last = r->h->wall();
        }
        now = r->h->wall();
        if (!r->s->quiet && now - last >= every && r->pool.running > 0) {
            progress(r, "");
            last = now;
        }
    }
    r->res->stop_signal = stopping;
    size_t left = r->waiting + r->res->stopped;
    char el[32];
    hms(r->h->wall() - r->t_start, el, sizeof el);
    const rgsw_result *res = r->res;
    if (stopping) {
        note(r,
             "stopped by %s after %s: %zu/%zu complete, %zu failed, %zu not "
             "finished; run the same command again to continue",
             signal_name(stopping), el, res->before + res->done, res->total,
             res->failed, left);
    } else if (res->failed) {
        note(r,
             "finished in %s with %zu failed point(s): %zu/%zu complete; "
             "failed: %s%s (see %s/<point>/run.err)",
             el, res->failed, res->before + res->done, res->total,
             r->failures.s ? r->failures.s : "",
             r->n_fail_names > 20 ? ", ..." : "", r->s->dir);
    } else if (!r->s->quiet) {
        note(r,
             "finished in %s: %zu/%zu complete (%zu run now, %zu before); "
             "roughgas collect %s gathers them",
             el, res->before + res->done, res->total, res->done, res->before,
             r->s->dir);
    }
}

/* Parse, name and check every point: the messages of the caller's parser
 * and checks. */
static rg_status check_points(const rgsw_spec *s, const rgsw_hooks *h,
                              char *err, size_t len)
{
    rggrid *g = s->grid;
    rg_status st = rggrid_count(g, err, len);
    if (st != RG_OK) return st;
    for (size_t i = 0; i < g->npoint; i++) {
        rggrid_argv av = {NULL, 0, 0, 0};
        rggrid_point_args(g, i, 0, &av);
        if (av.oom) {
            rggrid_argv_free(&av);
            snprintf(err, len, "out of memory");
            return RG_ERR_NOMEM;
        }
        int N = 0;
        err[0] = '\0';
        st = h->parse(h->ctx, av.n, av.v, &N, err, len);
        if (st == RG_OK && i == 0) snprintf(g->N_text, sizeof g->N_text, "%d", N);
        if (st == RG_OK && !(g->name[i] = rggrid_point_name(g, i))) {
            snprintf(err, len, "out of memory");
            st = RG_ERR_NOMEM;
        }
        if (st == RG_OK) st = h->check(h->ctx, g->name[i], err, len);
        rggrid_argv_free(&av);
        if (st != RG_OK) return st;
    }
    return rggrid_check_names(g, err, len);
}

/* Lock DIR/.sweep-K-of-M.lock for this process: shards of one sweep lock
 * files of their own, so that they can share a directory, while a second
 * sweep of the same shard (which would start the same points and fail on
 * their run locks) is refused. */
static int shard_lock(const rgsw_spec *s, const rgsw_hooks *h, char *err,
                      size_t len)
{
    char path[RGD_PATH + 64];
    long pid = 0;
    snprintf(path, sizeof path, "%s/.sweep-%ld-of-%ld.lock", s->dir,
             s->shard_k, s->shard_m);
    int fd = h->lock(path, &pid);
    if (fd >= 0) return fd;
    if (pid > 0)
        snprintf(err, len, "%s is in use by another sweep (pid %ld) of the "
                           "same shard %ld/%ld: wait for it, or stop it",
                 s->dir, pid, s->shard_k, s->shard_m);
    else
        snprintf(err, len, "%s: cannot lock %s: %s", s->dir, path,
                 strerror(errno));
    return -1;
}

rg_status rgsw_run(const rgsw_spec *s, const rgsw_hooks *h, rgsw_result *res,
                   char *err, size_t len)
{
    memset(res, 0, sizeof *res);
    rggrid *g = s->grid;
    rg_status st = check_points(s, h, err, len);
    if (st != RG_OK) return st;
    struct stat sb;
    if (stat(s->dir, &sb) == 0 && !S_ISDIR(sb.st_mode)) {
        snprintf(err, len, "--out %s exists and is not a directory", s->dir);
        return RG_ERR_PARAM;
    }
    runner r;
    memset(&r, 0, sizeof r);
    r.s = s;
    r.h = h;
    r.res = res;
    r.t_start = h->wall();
    size_t *todo = malloc((g->npoint + 1) * sizeof *todo);
    rgpt_state *how = malloc((g->npoint + 1) * sizeof *how);
    int lockfd = -1;
    if (!todo || !how) {
        snprintf(err, len, "out of memory");
        st = RG_ERR_NOMEM;
        goto out;
    }
    if (!s->dry) {
        char merr[600];
        if ((st = rgd_mkdir_p(s->dir, merr, sizeof merr)) != RG_OK) {
            snprintf(err, len, "cannot create the sweep directory: %s", merr);
            goto out;
        }
        if ((lockfd = shard_lock(s, h, err, len)) < 0) {
            st = RG_ERR_IO;
            goto out;
        }
        res->started = 1;
        sbuf tsv = {NULL, 0, 0, 0};
        rggrid_sweep_tsv(g, &tsv);
        char path[RGD_PATH + 32];
        snprintf(path, sizeof path, "%s/sweep.tsv", s->dir);
        if (tsv.oom) {
            snprintf(err, len, "out of memory");
            st = RG_ERR_NOMEM;
        } else {
            st = rgd_write(path, tsv.s, tsv.n, err, len);
        }
        sb_free(&tsv);
        if (st != RG_OK) goto out;
    }
    size_t ntodo = 0;
    if (s->dry) h->plan(h->ctx, (size_t)-1, NULL, NULL);
    for (size_t i = (size_t)(s->shard_k - 1); i < g->npoint;
         i += (size_t)s->shard_m) {
        char pdir[RGD_PATH + 32], why[400] = "";
        snprintf(pdir, sizeof pdir, "%s/%s", s->dir, g->name[i]);
        jv_object js;
        rgpt_state ps = rgpt_classify(pdir, &js);
        double wall = NAN;
        if (ps == RGPT_DONE) {
            rggrid_argv av = {NULL, 0, 0, 0};
            rggrid_point_args(g, i, 0, &av);
            if (!av.oom && !h->agrees(h->ctx, av.n, av.v, &js, why, sizeof why))
                ps = RGPT_CONFLICT;
            rggrid_argv_free(&av);
            const jv_pair *w = jv_get(&js, "wall_seconds");
            if (w && w->kind == JV_NUMBER) wall = strtod(w->text, NULL);
            jv_free(&js);
        }
        res->total++;
        if (s->dry) {
            h->plan(h->ctx, i, g->name[i], rgpt_word(ps));
            continue;
        }
        if (ps == RGPT_DONE) {
            res->before++;
            if (isfinite(wall) && wall >= 0) {
                r.sum_wall += wall;
                r.n_wall++;
            }
        } else if (ps == RGPT_CONFLICT) {
            note(&r,
                 "FAILED %s (conflict): %s; remove %s/%s to run it again, or "
                 "use another --out",
                 g->name[i], why, s->dir, g->name[i]);
            note_failure(&r, i);
        } else {
            todo[ntodo] = i;
            how[ntodo++] = ps;
        }
    }
    if (s->dry) goto out;
    if ((st = rgpool_init(&r.pool, s->jobs, err, len)) != RG_OK) goto out;
    if (!s->quiet) {
        char sh[64] = "";
        if (s->shard_m > 1)
            snprintf(sh, sizeof sh, ", shard %ld/%ld: %zu of them", s->shard_k,
                     s->shard_m, res->total);
        note(&r, "%zu point%s%s -> %s: %zu complete, %zu to run, %d at a time",
             g->npoint, g->npoint == 1 ? "" : "s", sh, s->dir, res->before,
             ntodo, s->jobs);
    }
    run_points(&r, todo, how, ntodo);
    rgpool_free(&r.pool);
out:
    if (lockfd >= 0) close(lockfd);
    sb_free(&r.failures);
    free(todo);
    free(how);
    return st;
}

int rgsw_exit_status(rg_status st, const rgsw_result *res)
{
    if (st != RG_OK) return res->started ? 1 : 2;
    if (res->stop_signal) return 128 + res->stop_signal;
    return res->failed ? 1 : 0;
}
