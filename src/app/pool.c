/*
 * pool.c - a pool of child processes (see pool.h).
 */
#include "pool.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

rg_status rgpool_init(rgpool *p, int jobs, char *err, size_t len)
{
    memset(p, 0, sizeof *p);
    p->jobs = jobs;
    p->slot = calloc((size_t)jobs, sizeof *p->slot);
    if (!p->slot) {
        snprintf(err, len, "out of memory");
        return RG_ERR_NOMEM;
    }
    sigemptyset(&p->block);
    sigaddset(&p->block, SIGCHLD);
    static const int stops[] = {SIGINT, SIGTERM};
    for (int k = 0; k < 2; k++) {
        struct sigaction sa;
        if (sigaction(stops[k], NULL, &sa) == 0 && sa.sa_handler == SIG_IGN)
            continue;
        sigaddset(&p->block, stops[k]);
    }
    sigprocmask(SIG_BLOCK, &p->block, &p->old);
    return RG_OK;
}

void rgpool_free(rgpool *p)
{
    free(p->slot);
    p->slot = NULL;
    p->jobs = 0;
}

int rgpool_free_slot(const rgpool *p)
{
    for (int s = 0; s < p->jobs; s++)
        if (p->slot[s].pid == 0) return s;
    return -1;
}

int rgpool_stop_pending(const rgpool *p)
{
    (void)p;
    sigset_t pend;
    return sigpending(&pend) == 0 && (sigismember(&pend, SIGINT) == 1 ||
                                      sigismember(&pend, SIGTERM) == 1);
}

rg_status rgpool_start(rgpool *p, int s, const char *exe, char *const *argv,
                       int fd_out, int fd_err, char *err, size_t len)
{
    pid_t parent = getpid();
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        /* the child: its files, the signal mask it had */
        sigprocmask(SIG_SETMASK, &p->old, NULL);
#ifdef __linux__
        /* should the pool's process die, its children stop cleanly */
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(1);
#else
        (void)parent;
#endif
        int null = open("/dev/null", O_RDONLY | O_CLOEXEC);
        if (null >= 0) dup2(null, STDIN_FILENO);
        dup2(fd_out, STDOUT_FILENO);
        dup2(fd_err, STDERR_FILENO);
        execv(exe, argv);
        char msg[200];
        int n = snprintf(msg, sizeof msg,
                         "roughgas sweep: cannot execute %s: %s\n", exe,
                         strerror(errno));
        if (n > 0 && write(STDERR_FILENO, msg, (size_t)n) < 0) _exit(127);
        _exit(127);
    }
    if (pid < 0) {
        snprintf(err, len, "%s", strerror(errno));
        return RG_ERR_IO;
    }
    p->slot[s].pid = pid;
    p->running++;
    return RG_OK;
}

int rgpool_wait(rgpool *p, double nap)
{
    struct timespec ts;
    ts.tv_sec = (time_t)nap;
    ts.tv_nsec = (long)((nap - (double)ts.tv_sec) * 1e9);
    int sig = sigtimedwait(&p->block, NULL, &ts);
    if (sig != SIGINT && sig != SIGTERM) return 0;
    int fwd = sig == SIGINT ? SIGTERM : SIGINT;
    for (int s = 0; s < p->jobs; s++)
        if (p->slot[s].pid > 0) kill(p->slot[s].pid, fwd);
    return sig;
}

int rgpool_reap(rgpool *p, int *status)
{
    pid_t pid;
    while ((pid = waitpid(-1, status, WNOHANG)) > 0)
        for (int s = 0; s < p->jobs; s++)
            if (p->slot[s].pid == pid) {
                p->slot[s].pid = 0;
                p->running--;
                return s;
            }
    return -1;
}
