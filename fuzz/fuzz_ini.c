/*
 * fuzz_ini.c - libFuzzer target: config file text through cli_run_ini (the
 * INI handler of roughgas run) and the configuration check.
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
    char *text = malloc(size + 1), err[512];
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    cli_run_defaults(&o);
    if (cli_run_ini(text, "fuzz.ini", &o, err, sizeof err) == RG_OK)
        rgrun_config_check(&o.c, err, sizeof err);
    free(text);
    return 0;
}
