#!/usr/bin/env python3
"""tools/apidoc.py - docs/api.md, the reference of libroughgas's public
interface, written from the installed headers themselves: each header's
opening comment, then every function it declares with the comment above
it, then its types and constants as they are declared. The headers are the
source; this page is their index, so it cannot drift from them.

    python3 tools/apidoc.py            writes docs/api.md
    python3 tools/apidoc.py --check    exits 1 (naming the first difference)
                                       when docs/api.md is not what it writes
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAYERS = ["base", "engine", "analysis", "io", "run"]
OUT = os.path.join(ROOT, "docs", "api.md")
EXAMPLE = os.path.join(ROOT, "examples", "shear.c")

INTRO = """# libroughgas: the C interface

This page lists every function, type and constant that the installed
headers declare, with the comment that documents each, in the order of
`<roughgas.h>`. It is written from the headers by `tools/apidoc.py` (and
checked against them by `make test`), so it is the interface as it is.

    #include <roughgas.h>                                  /* every header below */
    cc prog.c $(pkg-config --cflags --libs roughgas)       /* shared library */
    cc prog.c $(pkg-config --cflags roughgas) /usr/local/lib/libroughgas.a -lm   /* static */

The conventions hold everywhere:

- **Errors are values.** A function that can fail returns an `rg_status`
  (`RG_OK`, `RG_END` for "no further event" or "the run is complete",
  which is a result, and the errors `RG_ERR_*`; `rg_status_string` names
  each) and, where it can say why, writes one line into the caller's
  buffer, the last two arguments `char *err, size_t len`. The library never
  prints, never exits and never reads the clock.
- **The caller owns memory.** `_create` allocates, `_destroy` frees;
  `_destroy(NULL)` is a no-op. Nothing is allocated inside the event loop.
- **Prefixes are modules**: `rgs_` the engine, `rgc_` the collision rules,
  `rgrun_` the run driver, `rgck_` checkpoints, `rga_` the estimators,
  `rgco_` the run's cell-wise observer, `rgst_` statistics, `rgo_`
  instantaneous observables, `rgx_`/`rgxw_` XYZ files, `rgapi_` the flat
  interface of plain types that Python's ctypes calls.
- **C++**: every header is `extern "C"`; a C++ program includes and links
  them as a C program does. The shared library exports exactly these
  declarations (every symbol prefixed `rg`); everything else is hidden.

## A complete program

`examples/shear.c`: a sheared steady state configured, run to its end and
measured, with the averages' errors. `make test` builds it against the
installed library, as C and as C++, and runs it.

```c
%s```

"""


def find(h):
    for layer in LAYERS:
        p = os.path.join(ROOT, "src", "lib", layer, h)
        if os.path.exists(p):
            return p
    return None


def public_headers():
    """The headers <roughgas.h> includes, in its order, each followed by the
    installed headers it includes itself (analysis.h's estimators, run.h's
    types), with their paths."""
    top = []
    with open(os.path.join(ROOT, "include", "roughgas.h")) as f:
        for line in f:
            m = re.match(r'#include "roughgas/([a-z_0-9]+\.h)"', line)
            if m:
                top.append(m.group(1))
    seen = set(top)
    paths = []

    def add(h):
        p = find(h)
        if p is None:
            sys.exit("apidoc: %s is included but found in no layer" % h)
        paths.append((h, p))
        with open(p) as f:
            text = f.read()
        for inc in re.findall(r'#include "([a-z_0-9]+\.h)"', text):
            q = find(inc)
            if inc not in seen and q and inc != "rgdecl.h" and \
                    "RG_BEGIN_DECLS" in open(q).read():
                seen.add(inc)
                add(inc)

    for h in top:
        add(h)
    return paths


def uncomment(block):
    """The text of a /* ... */ comment without its frame."""
    lines = block.strip().split("\n")
    text = []
    for ln in lines:
        ln = ln.strip()
        ln = re.sub(r"^/\*+ ?", "", ln)
        ln = re.sub(r"\*+/$", "", ln)
        ln = re.sub(r"^\* ?", "", ln)
        text.append(ln.rstrip())
    while text and not text[0]:
        text.pop(0)
    while text and not text[-1]:
        text.pop()
    return "\n".join(text)


SKIP = re.compile(r"^\s*(#ifndef RG_|#define RG_[A-Z0-9_]*_H\s*$|#endif|#ifdef __cplusplus|"
                  r"#ifdef __GNUC__|#pragma GCC visibility|extern \"C\" \{|\}\s*$|#include|RG_BEGIN_DECLS|RG_END_DECLS)")


def items(text):
    """(comment, declaration) pairs of a header after its opening comment.
    A declaration runs to the ';' (or, for a macro, the line's end) that
    closes it at brace depth 0; a comment right above it belongs to it."""
    body = text
    m = re.match(r"\s*/\*.*?\*/", body, re.S)
    head = uncomment(m.group(0)) if m else ""
    body = body[m.end():] if m else body
    lines = body.split("\n")
    out = []
    comment = []
    decl = []
    depth = 0
    in_comment = False
    for ln in lines:
        if not decl and not in_comment and SKIP.match(ln):
            comment = []
            continue
        if not decl and (in_comment or ln.strip().startswith("/*")):
            comment.append(ln)
            in_comment = "*/" not in ln
            continue
        if not decl and not ln.strip():
            comment = []
            continue
        decl.append(ln)
        depth += ln.count("{") - ln.count("}")
        stripped = re.sub(r"/\*.*?\*/", "", ln).strip()
        if stripped.startswith("#define") or (decl[0].lstrip().startswith("#") and not stripped.endswith("\\")):
            done = not stripped.endswith("\\")
        else:
            done = depth == 0 and (stripped.endswith(";") or stripped.endswith("}"))
            # an inline function's body ends at its closing brace
        if done:
            out.append((uncomment("\n".join(comment)) if comment else "", "\n".join(decl)))
            decl = []
            comment = []
            depth = 0
    return head, out


def kind(decl):
    d = decl.strip()
    if d.startswith("#"):
        return "const"
    if d.startswith("typedef") or d.startswith("struct") or d.startswith("enum"):
        return "type"
    if d.startswith("static inline"):
        return "inline"
    if "(" in d:
        return "func"
    return "const"


def name_of(decl):
    d = re.sub(r"/\*.*?\*/", "", decl, flags=re.S)
    if d.strip().startswith("#define"):
        return d.split()[1].split("(")[0]
    m = re.search(r"\b(rg[a-zA-Z0-9_]*)\s*\(", d)
    if m:
        return m.group(1)
    m = re.search(r"\b(rg[a-zA-Z0-9_]*)\s*;\s*$", d.strip())
    if m:
        return m.group(1)
    m = re.search(r"\b(rg[a-zA-Z0-9_]*)\b", d)
    return m.group(1) if m else "?"


def render():
    with open(EXAMPLE) as f:
        out = [INTRO % f.read()]
    hdrs = public_headers()
    out.append("## The headers\n\n")
    out.append(" ".join("[`%s`](#roughgas%s)" % (h, h.replace(".", "")) for h, _ in hdrs))
    out.append("\n\n")
    for h, p in hdrs:
        with open(p) as f:
            head, its = items(f.read())
        out.append("## roughgas/%s\n\n" % h)
        if head:
            out.append(head + "\n\n")
        funcs = [(c, d) for c, d in its if kind(d) in ("func", "inline")]
        rest = [(c, d) for c, d in its if kind(d) not in ("func", "inline")]
        if rest:
            out.append("Types and constants:\n\n```c\n")
            for c, d in rest:
                if c:
                    out.append("/* " + c.replace("\n", "\n * ") + " */\n")
                out.append(d.rstrip() + "\n")
            out.append("```\n\n")
        for c, d in funcs:
            sig = d.strip()
            if kind(d) == "inline":
                sig = sig.split("{")[0].rstrip() + ";  /* static inline */"
            out.append("**`%s`**\n\n```c\n%s\n```\n\n" % (name_of(d), sig))
            if c:
                out.append(c + "\n\n")
    return "".join(out).rstrip() + "\n"


def main():
    text = render()
    if len(sys.argv) > 1 and sys.argv[1] == "--check":
        try:
            with open(OUT) as f:
                old = f.read()
        except OSError:
            old = ""
        if old != text:
            a, b = old.split("\n"), text.split("\n")
            for i in range(max(len(a), len(b))):
                if i >= len(a) or i >= len(b) or a[i] != b[i]:
                    print("apidoc: docs/api.md differs from the headers at line %d "
                          "(run python3 tools/apidoc.py)" % (i + 1))
                    break
            return 1
        return 0
    tmp = OUT + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, OUT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
