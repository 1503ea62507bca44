"""tools/pydir.py PREFIX - the folder under PREFIX where this Python finds
packages, for make install's PYDIR: the first entry of sys.path under
PREFIX/lib that ends in site-packages or dist-packages (Debian's
/usr/local/lib/python3.X/dist-packages, /usr/lib/python3/dist-packages),
else the user site when PREFIX is the user base (~/.local ->
~/.local/lib/python3.X/site-packages, searched once it exists), else the
interpreter's own layout under PREFIX (not searched: then PYTHONPATH is
needed, which a line on stderr says)."""
import os
import site
import sys
import sysconfig


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: pydir.py PREFIX")
    prefix = os.path.normpath(os.path.abspath(sys.argv[1]))
    lib = os.path.join(prefix, "lib") + os.sep
    for p in sys.path:
        p = os.path.normpath(os.path.abspath(p)) if p else ""
        if p.startswith(lib) and p.endswith(("site-packages", "dist-packages")):
            print(p)
            return
    if os.path.normpath(site.getuserbase()) == prefix:
        print(site.getusersitepackages())
        return
    p = sysconfig.get_path("purelib", "posix_prefix",
                           vars={"base": prefix, "platbase": prefix})
    sys.stderr.write("roughgas: %s is not on this Python's path: set "
                     "PYTHONPATH=%s to import roughgas\n" % (p, p))
    print(p)


main()
