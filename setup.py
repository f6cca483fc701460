"""The build of `pip install --no-build-isolation .` (pyproject.toml): CMake builds the engine and
installs it into a staging prefix, whose pieces go into the package folder `rths/`, itself laid
out as a prefix: bin/rths, lib/ (librths and its modules, found by RPATH from bin/ and from the
Python module), share/rths/ (benchmark data, analysis scripts, studies, examples), include/ and
lib/cmake/rths (find_package(rths) for plug-ins, with CMAKE_PREFIX_PATH set to the package).

RTHS_CMAKE_BUILD_DIR=DIR reuses a configured build tree (the tests do, so as not to build twice);
otherwise the build goes to the build's temporary folder, without tests and benchmarks.
CMAKE_BUILD_PARALLEL_LEVEL sets the build's jobs (default: every CPU)."""

import os
import shutil
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

ROOT = os.path.dirname(os.path.abspath(__file__))


def run(cmd):
    print("rths setup:", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)


def copy_tree(src, dst):
    if os.path.isdir(src):
        shutil.copytree(src, dst, symlinks=True, dirs_exist_ok=True)


class BuildWithCMake(build_py):
    def run(self):
        super().run()
        build_temp = self.get_finalized_command("build").build_temp
        build_dir = os.environ.get("RTHS_CMAKE_BUILD_DIR") or os.path.join(build_temp, "cmake")
        if not os.environ.get("RTHS_CMAKE_BUILD_DIR"):
            run(["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release", "-DRTHS_BUILD_TESTS=OFF",
                 "-DRTHS_BUILD_BENCHMARKS=OFF", "-DRTHS_WITH_OCTAVE=OFF", "-DRTHS_PYTHON=/usr/bin/python3"])
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
        run(["cmake", "--build", build_dir, "-j", jobs, "--target", "rths", "rths_python", "rths_formats",
             "feedforward_pi"])
        stage = os.path.join(build_temp, "stage")
        shutil.rmtree(stage, ignore_errors=True)
        run(["cmake", "--install", build_dir, "--prefix", stage])
        package = os.path.join(self.build_lib, "rths")
        python_dir = os.path.join(stage, "lib", "python3", "dist-packages", "rths")
        if not os.path.isdir(python_dir):
            sys.exit("rths setup: the build made no Python module: install pybind11-dev (scripts/install-deps.sh)")
        copy_tree(python_dir, package)
        copy_tree(os.path.join(stage, "bin"), os.path.join(package, "bin"))
        lib = os.path.join(package, "lib")
        os.makedirs(lib, exist_ok=True)
        # A wheel keeps no symbolic links: librths goes in under its soname (what the module and
        # the executable load) and its full name (what the CMake package names), not as the
        # development link librths.so.
        for name in os.listdir(os.path.join(stage, "lib")):
            path = os.path.join(stage, "lib", name)
            if name.startswith("librths") and ".so" in name and name != "librths.so":
                shutil.copy2(path, os.path.join(lib, name))
        copy_tree(os.path.join(stage, "lib", "rths"), os.path.join(lib, "rths"))
        copy_tree(os.path.join(stage, "lib", "cmake"), os.path.join(lib, "cmake"))
        copy_tree(os.path.join(stage, "include"), os.path.join(package, "include"))
        copy_tree(os.path.join(stage, "share", "rths"), os.path.join(package, "share", "rths"))


class BinaryDistribution(Distribution):
    """The package holds compiled code: its wheel is for this platform and Python."""

    def has_ext_modules(self):
        return True


# setuptools' own build folders go to build-pip/, beside (not into) CMake's build/.
os.makedirs(os.path.join(ROOT, "build-pip"), exist_ok=True)
setup(cmdclass={"build_py": BuildWithCMake}, distclass=BinaryDistribution,
      options={"build": {"build_base": os.path.join(ROOT, "build-pip")},
               "egg_info": {"egg_base": os.path.join(ROOT, "build-pip")}})
