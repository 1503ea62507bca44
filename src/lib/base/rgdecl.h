/*
 * rgdecl.h - the frame of every installed header's declarations:
 * RG_BEGIN_DECLS and RG_END_DECLS around them make them C symbols for a
 * C++ caller (extern "C") and the exported interface of the shared
 * library, which is built with -fvisibility=hidden (so whatever the
 * installed headers do not declare stays inside it).
 */
#ifndef RG_DECL_H
#define RG_DECL_H

#if defined(__GNUC__)
#define RG_VISIBLE_PUSH_ _Pragma("GCC visibility push(default)")
#define RG_VISIBLE_POP_ _Pragma("GCC visibility pop")
#else
#define RG_VISIBLE_PUSH_
#define RG_VISIBLE_POP_
#endif

#ifdef __cplusplus
#define RG_BEGIN_DECLS extern "C" { RG_VISIBLE_PUSH_
#define RG_END_DECLS RG_VISIBLE_POP_ }
#else
#define RG_BEGIN_DECLS RG_VISIBLE_PUSH_
#define RG_END_DECLS RG_VISIBLE_POP_
#endif

#endif
