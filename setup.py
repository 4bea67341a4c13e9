"""pip install . (pyproject.toml): builds the module graspsynth with this project's CMake (the
libraries and python/, no tests or benchmarks) in the build folder setuptools gives, for the
Python that runs pip, and puts graspsynth*.so into the wheel. Needs CMake, a C++17 compiler and
the Debian packages of scripts/setup.sh (pybind11-dev, python3-dev, ...). The version is the
CMake project's."""
import os
import re
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


def cmake_version():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        return re.search(r"project\(graspsynth VERSION ([0-9.]+)", f.read()).group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        out_dir = os.path.dirname(os.path.abspath(self.get_ext_fullpath(ext.name)))
        build_dir = os.path.abspath(os.path.join(self.build_temp, "cmake"))
        configure = ["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                     "-DPython_EXECUTABLE=" + sys.executable, "-DGRASPSYNTH_WITH_PYTHON=ON",
                     "-DGRASPSYNTH_BUILD_TESTS=OFF", "-DGRASPSYNTH_BUILD_BENCHMARKS=OFF",
                     "-DGRASPSYNTH_PYTHON_INSTALL_DIR=."]
        if subprocess.run(["ninja", "--version"], capture_output=True).returncode == 0:
            configure += ["-G", "Ninja"]
        subprocess.check_call(configure)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.check_call(["cmake", "--build", build_dir, "--target", "graspsynth_python", "-j", jobs])
        subprocess.check_call(["cmake", "--install", build_dir, "--component", "python", "--prefix", out_dir])


# build-pip/, not build/ (the CMake build folder of scripts/setup.sh).
setup(version=cmake_version(), ext_modules=[CMakeExtension("graspsynth")], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": "build-pip"}}, packages=[], py_modules=[])
