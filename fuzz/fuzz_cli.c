/*
 * fuzz_cli.c - libFuzzer target: `roughgas run` arguments through
 * cli_opts_parse. The input is split at NUL bytes into at most 64
 * arguments; a plain argument is read as a config file, as on the command
 * line (run with the working directory in an empty scratch directory).
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cli_opts.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static cli_run_opts o;
    char *copy = malloc(size + 1), *argv[65], err[8800];
    if (!copy) return 0;
    memcpy(copy, data, size);
    copy[size] = '\0';
    int argc = 0;
    for (size_t k = 0; k <= size && argc < 64;) {
        argv[argc++] = copy + k;
        k += strlen(copy + k) + 1;
    }
    argv[argc] = NULL;
    if (cli_opts_parse(argc, argv, &o, err, sizeof err) == RG_OK) {
        rgrun_config_check(&o.c, err, sizeof err);
        char buf[64];
        for (size_t k = 0; k < cli_nspecs(); k++)
            cli_format_value(cli_spec_at(k), &o, buf, sizeof buf);
    }
    free(copy);
    return 0;
}
