"""Builds the gdmr Python module (src/python, target gdmr_python) with CMake for pip:

    pip install --no-build-isolation .        # offline with the system's setuptools (Debian: python3-setuptools)

The CMake build goes to build-pip/ (or $GDMR_CMAKE_BUILD_DIR, e.g. an existing build/ to reuse it); extra CMake
arguments come from $CMAKE_ARGS. Tests, benchmarks and the viewer are left out of that build."""

import os
import re
import shlex
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


def version():
    text = open(os.path.join(ROOT, "CMakeLists.txt")).read()
    return re.search(r"project\(gdmr\s+VERSION\s+([0-9.]+)", text).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.environ.get("GDMR_CMAKE_BUILD_DIR", os.path.join(ROOT, "build-pip"))
        args = ["-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release", f"-DPython3_EXECUTABLE={sys.executable}",
                "-DGDMR_BUILD_TESTS=OFF", "-DGDMR_BUILD_BENCH=OFF", "-DGDMR_WITH_VIEWER=OFF"]
        args += shlex.split(os.environ.get("CMAKE_ARGS", ""))
        # An existing build keeps its own settings, its Python included (the same version is needed, checked
        # below): only the module is brought up to date.
        if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            subprocess.check_call(["cmake", "-S", ROOT, "-B", build_dir] + args)
        subprocess.check_call(["cmake", "--build", build_dir, "--target", "gdmr_python", "-j", str(os.cpu_count() or 2)])
        built = os.path.join(build_dir, "src", "python")
        suffix = sysconfig.get_config_var("EXT_SUFFIX")
        module = "gdmr" + suffix
        if not os.path.exists(os.path.join(built, module)):
            raise RuntimeError(f"{built} has no {module}: the CMake build is for another Python version")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        self.copy_file(os.path.join(built, module), target)


setup(version=version(), ext_modules=[Extension("gdmr", sources=[])], cmdclass={"build_ext": CMakeBuild},
      packages=[], py_modules=[], zip_safe=False)
