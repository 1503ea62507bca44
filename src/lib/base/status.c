/*
 * status.c - the messages of rg_status (see status.h).
 */
#include "status.h"

const char *rg_status_string(rg_status s)
{
    switch (s) {
    case RG_OK: return "success";
    case RG_END: return "no further event";
    case RG_ERR_PARAM: return "a parameter out of range";
    case RG_ERR_DENSITY: return "the volume fraction cannot be reached";
    case RG_ERR_STATE: return "an inconsistent state";
    case RG_ERR_NOMEM: return "out of memory";
    case RG_ERR_IO: return "a file cannot be read or written";
    case RG_ERR_MISSING: return "no such file";
    case RG_ERR_FORMAT: return "a malformed file";
    case RG_ERR_DATA: return "too few data for the estimate";
    case RG_ERR_FIT: return "fit degenerate or not converged";
    }
    return "unknown status";
}
