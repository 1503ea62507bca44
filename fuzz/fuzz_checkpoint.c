/*
 * fuzz_checkpoint.c - libFuzzer target: checkpoint images through
 * rgck_decode. Built with FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION, so the
 * checksum does not stop the mutations at the door: every part of the
 * payload (run driver, samples, engine blob) is reached. An accepted run
 * is advanced a few hundred events.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "checkpoint.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The 8-byte value of the configuration record KEY (the run state's
 * key-tagged records: u64 key length, the key, u64 value length 8, the
 * value), the first one in data; 0 when there is none. */
static int record_value(const uint8_t *data, size_t size, const char *key,
                        void *value)
{
    uint8_t pat[8 + 16 + 8];
    uint64_t klen = strlen(key), vlen = 8;
    memcpy(pat, &klen, 8);
    memcpy(pat + 8, key, klen);
    memcpy(pat + 8 + klen, &vlen, 8);
    size_t plen = 16 + klen;
    for (size_t k = 0; k + plen + 8 <= size; k++)
        if (memcmp(data + k, pat, plen) == 0) {
            memcpy(value, data + k + plen, 8);
            return 1;
        }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[512];
    rg_run *run = NULL;
    rgck_meta meta;
    /* skip boxes wider than 300 d (from the records of N and phi): a
       random start's insertion grid (init.c) takes min(L, 1024)^3 ints
       whatever N is, gigabytes that would only report memory exhaustion */
    int64_t N;
    double phi;
    if (record_value(data, size, "N", &N) &&
        record_value(data, size, "phi", &phi) && N > 0 && N <= 100000000 &&
        phi > 0 && rgs_box_side((int)N, phi) > 300)
        return 0;
    if (rgck_decode(data, size, "fuzz", &run, &meta, err, sizeof err) ==
        RG_OK) {
        rgrun_advance(run, 300);
        rgrun_destroy(run);
    }
    return 0;
}
