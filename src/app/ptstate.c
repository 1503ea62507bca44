/*
 * ptstate.c - the state of a sweep's point on disk (see ptstate.h).
 */
#include "ptstate.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "checkpoint.h"
#include "durable.h"

#define MAX_SUMMARY ((size_t)16 << 20) /* bytes of a summary.json */

const char *rgpt_word(rgpt_state s)
{
    switch (s) {
    case RGPT_NEW: return "new";
    case RGPT_RERUN: return "rerun";
    case RGPT_RESUME: return "resume";
    case RGPT_DONE: return "complete";
    case RGPT_CONFLICT: return "conflict";
    }
    return "?";
}

int rgpt_read_summary(const char *pdir, jv_object *js)
{
    char path[RGD_PATH], err[200], *text;
    size_t len;
    snprintf(path, sizeof path, "%s/summary.json", pdir);
    if (rgd_read(path, MAX_SUMMARY, &text, &len, err, sizeof err) != RG_OK)
        return 0;
    rg_status st = jv_parse(text, len, js, err, sizeof err);
    free(text);
    if (st != RG_OK) return 0;
    const jv_pair *n = jv_get(js, "N");
    if (!n || n->kind != JV_NUMBER) {
        jv_free(js);
        return 0;
    }
    return 1;
}

rgpt_state rgpt_classify(const char *pdir, jv_object *js)
{
    char path[RGD_PATH + 64];
    if (rgpt_read_summary(pdir, js)) return RGPT_DONE;
    struct stat st;
    if (!(stat(pdir, &st) == 0 && S_ISDIR(st.st_mode))) return RGPT_NEW;
    snprintf(path, sizeof path, "%s/%s", pdir, RGCK_FILE);
    return access(path, F_OK) == 0 ? RGPT_RESUME : RGPT_RERUN;
}

long rgpt_busy_pid(const char *pdir)
{
    char path[RGD_PATH + 64];
    snprintf(path, sizeof path, "%s/.lock", pdir);
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return 0;
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    long pid = 0;
    if (fcntl(fd, F_GETLK, &fl) == 0 && fl.l_type != F_UNLCK)
        pid = fl.l_pid > 0 ? (long)fl.l_pid : -1;
    close(fd);
    return pid;
}

void rgpt_last_line(const char *path, char *out, size_t len)
{
    out[0] = '\0';
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    char buf[4097];
    off_t size = lseek(fd, 0, SEEK_END);
    off_t from = size > 4096 ? size - 4096 : 0;
    ssize_t got = size > 0 ? pread(fd, buf, (size_t)(size - from), from) : 0;
    close(fd);
    if (got <= 0) return;
    size_t n = (size_t)got;
    while (n > 0 && (buf[n - 1] == '\n' || buf[n - 1] == '\r' ||
                     buf[n - 1] == ' '))
        n--;
    buf[n] = '\0';
    size_t s = n;
    while (s > 0 && buf[s - 1] != '\n') s--;
    size_t n_out = n - s < len - 1 ? n - s : len - 1;
    memcpy(out, buf + s, n_out);
    out[n_out] = '\0';
}
