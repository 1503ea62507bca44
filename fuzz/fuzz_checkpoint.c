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

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[512];
    rg_run *run = NULL;
    rgck_meta meta;
    /* skip boxes wider than 300 d (N, phi at offsets 88, 96): the random
       start's insertion grid (init.c) takes min(L, 1024)^3 ints whatever
       N is, gigabytes that would only report memory exhaustion */
    if (size >= 104) {
        int64_t N;
        double phi;
        memcpy(&N, data + 88, sizeof N);
        memcpy(&phi, data + 96, sizeof phi);
        if (N > 0 && N <= 100000000 && phi > 0 && rgs_box_side((int)N, phi) > 300)
            return 0;
    }
    if (rgck_decode(data, size, "fuzz", &run, &meta, err, sizeof err) ==
        RG_OK) {
        rgrun_advance(run, 300);
        rgrun_destroy(run);
    }
    return 0;
}
