"""Builds the shared library and the program of the source tree (make) and
bundles them in the package, so that an installed roughgas needs neither
make install nor PYTHONPATH:

    roughgas/_bundled/lib/libroughgas.so.0       what _lib.py loads
    roughgas/_bundled/bin/roughgas               what cli.py runs
    roughgas/_bundled/share/roughgas/plots/*.gp  the figures' scripts, where
                                                 the program looks for them
                                                 (bin/../share/roughgas/plots)

The source tree is the parent of this folder, or $ROUGHGAS_SRC.
The metadata is in pyproject.toml."""
import glob
import os
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))


class BuildWithLibrary(build_py):
    def run(self):
        super().run()
        src = os.environ.get("ROUGHGAS_SRC", os.path.dirname(HERE))
        if not os.path.exists(os.path.join(src, "src", "lib", "base", "version.h")):
            raise SystemExit("roughgas: %s is not the roughgas source tree "
                             "(set ROUGHGAS_SRC)" % src)
        subprocess.run(["make", "-C", src, "--no-print-directory",
                        "build/roughgas", "shared"], check=True)
        out = os.path.join(self.build_lib, "roughgas", "_bundled")
        lib = os.path.join(out, "lib")
        bindir = os.path.join(out, "bin")
        plots = os.path.join(out, "share", "roughgas", "plots")
        for d in (lib, bindir, plots):
            os.makedirs(d, exist_ok=True)
        # the versioned file under the soname, which is what ctypes loads
        real = os.path.realpath(os.path.join(src, "build", "libroughgas.so.0"))
        shutil.copy2(real, os.path.join(lib, "libroughgas.so.0"))
        shutil.copy2(os.path.join(src, "build", "roughgas"),
                     os.path.join(bindir, "roughgas"))
        for gp in glob.glob(os.path.join(src, "plots", "*.gp")):
            shutil.copy2(gp, plots)


setup(cmdclass={"build_py": BuildWithLibrary})
