/*
 * version.h - the version of roughgas, written into every output file, the
 * checkpoint's header and --version.
 */
#ifndef RG_VERSION_H
#define RG_VERSION_H

#include "rgdecl.h"

RG_BEGIN_DECLS

#define RG_VERSION "0.3.0"

RG_END_DECLS

#endif
