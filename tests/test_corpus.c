/*
 * test_corpus.c - the fuzzers' kept corpus replayed through their own
 * targets (fuzz/fuzz_*.c, built here with gcc, and under the sanitizers in
 * build-asan/): every input of fuzz/corpus/<target>/ must be refused or
 * handled without a crash, a sanitizer report or a hang.
 *
 * The corpus is the minimised set of inputs that covered the readers when
 * each target was fuzzed (fuzz/README.md says how it is made). The
 * checkpoint target runs in the fuzzers' build without the checksum
 * (FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION); here each image gets its
 * checksum recomputed first, so that it reaches the same code. The
 * command-line target reads the files its arguments name: it runs in an
 * empty scratch directory, as under the fuzzer.
 *
 * Each case prints how many inputs it fed; a target whose corpus is
 * missing or empty fails (the replay would otherwise pass on nothing).
 */
#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "checkpoint.h"
#include "durable.h"
#include "harness.h"

/* the five targets, each under its own name */
#define LLVMFuzzerTestOneInput rgfz_checkpoint
#include "../fuzz/fuzz_checkpoint.c"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput rgfz_xyz
#include "../fuzz/fuzz_xyz.c"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput rgfz_ini
#include "../fuzz/fuzz_ini.c"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput rgfz_cli
#include "../fuzz/fuzz_cli.c"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput rgfz_json
#include "../fuzz/fuzz_json.c"
#undef LLVMFuzzerTestOneInput

typedef int (*target_fn)(const uint8_t *data, size_t size);

/* the checksum as rgck_encode writes it, over the header's first 24 bytes
 * and the payload */
static int checkpoint_target(const uint8_t *data, size_t size)
{
    unsigned char *b = malloc(size ? size : 1);
    if (!b) return 0;
    memcpy(b, data, size);
    if (size >= RGCK_HEADER) {
        uint64_t h = rgck_fnv1a(b, 24, RGCK_FNV_OFFSET);
        h = rgck_fnv1a(b + RGCK_HEADER, size - RGCK_HEADER, h);
        memcpy(b + 24, &h, sizeof h);
    }
    rgfz_checkpoint(b, size);
    free(b);
    return 0;
}

static char root[4096]; /* the repository, where the test starts */

/* Feed every file of fuzz/corpus/<name>/ to fn, from directory cwd (NULL:
 * the repository). */
static void replay(const char *name, target_fn fn, const char *cwd)
{
    char dir[4200];
    snprintf(dir, sizeof dir, "%s/fuzz/corpus/%s", root, name);
    DIR *d = opendir(dir);
    CHECK(d != NULL, "cannot open %s: %s", dir, strerror(errno));
    if (!d) return;
    if (cwd && chdir(cwd) != 0) {
        CHECK(0, "cannot enter %s: %s", cwd, strerror(errno));
        closedir(d);
        return;
    }
    int n = 0;
    size_t bytes = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        char path[4500], err[600], *data = NULL;
        size_t len = 0;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat sb;
        if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode)) continue;
        if (rgd_read(path, 1 << 26, &data, &len, err, sizeof err) != RG_OK) {
            CHECK(0, "%s", err);
            continue;
        }
        fn((const uint8_t *)data, len);
        free(data);
        n++;
        bytes += len;
    }
    closedir(d);
    if (cwd && chdir(root) != 0)
        CHECK(0, "cannot go back to %s: %s", root, strerror(errno));
    printf("  %s: %d inputs (%zu bytes) replayed\n", name, n, bytes);
    CHECK(n > 0, "fuzz/corpus/%s holds no input", name);
}

static void t_checkpoint(void) { replay("checkpoint", checkpoint_target, NULL); }
static void t_xyz(void) { replay("xyz", rgfz_xyz, NULL); }
static void t_ini(void) { replay("ini", rgfz_ini, NULL); }
static void t_json(void) { replay("json", rgfz_json, NULL); }

static void t_cli(void)
{
    char tmpl[] = "/tmp/roughgas-corpus.XXXXXX";
    char *scratch = mkdtemp(tmpl);
    CHECK(scratch != NULL, "mkdtemp: %s", strerror(errno));
    if (!scratch) return;
    replay("cli", rgfz_cli, scratch);
    /* whatever an input made there (nothing, when the parser only reads) */
    DIR *d = opendir(scratch);
    struct dirent *e;
    int left = 0;
    while (d && (e = readdir(d)) != NULL)
        if (e->d_name[0] != '.') left++;
    if (d) closedir(d);
    CHECK(left == 0, "the command-line parser left %d files behind", left);
    rmdir(scratch);
}

static const rgt_case cases[] = {
    {"checkpoint", t_checkpoint}, {"xyz", t_xyz}, {"ini", t_ini},
    {"cli", t_cli},               {"json", t_json},
};

int main(int argc, char **argv)
{
    if (!getcwd(root, sizeof root)) {
        perror("getcwd");
        return 1;
    }
    return rgt_main(argc, argv, cases, (int)(sizeof cases / sizeof cases[0]));
}
