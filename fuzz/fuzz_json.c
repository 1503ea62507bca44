/*
 * fuzz_json.c - libFuzzer target: bytes through jv_parse, the flat JSON
 * reader of collect, sweep and check (summary.json). The text is handed
 * over without a terminating NUL, so a read past its end is caught.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "json.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size ? size : 1), err[256];
    if (!text) return 0;
    memcpy(text, data, size);
    jv_object o;
    if (jv_parse(text, size, &o, err, sizeof err) == 0) {
        for (size_t k = 0; k < o.n; k++) (void)jv_get(&o, o.pair[k].key);
        jv_free(&o);
    }
    free(text);
    return 0;
}
