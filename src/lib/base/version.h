/*
 * version.h - the version of roughgas, written into every output file, the
 * checkpoint's header and --version.
 */
#ifndef RG_VERSION_H
#define RG_VERSION_H

/* C++ callers link the C symbols; the declarations below are the
 * exported interface of the shared library (the rest is hidden). */
#ifdef __cplusplus
extern "C" {
#endif
#ifdef __GNUC__
#pragma GCC visibility push(default)
#endif

#define RG_VERSION "0.2.0"

#ifdef __GNUC__
#pragma GCC visibility pop
#endif
#ifdef __cplusplus
}
#endif

#endif
