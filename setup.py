"""The Python module thermodem for pip (docs/python.md, "Build and import"): setuptools drives
CMake, as pybind11's CMake example does. build_ext configures the project into build/pip (for
the Python that runs pip; no tests, no FMUs) unless THERMODEM_CMAKE_BUILD_DIR names a build
folder already configured, builds its target thermodem_python there and copies the module
where setuptools packs it. CMAKE_ARGS adds configure arguments (-DCMAKE_CXX_COMPILER_LAUNCHER=ccache).
    /usr/bin/python3 -m pip install --no-build-isolation .
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = Path(__file__).resolve().parent


def version():
    """The project's version, from CMakeLists.txt's project() (THERMODEM_VERSION)."""
    m = re.search(r"project\(thermodem VERSION ([0-9.]+)", (SOURCE / "CMakeLists.txt").read_text())
    if not m:
        sys.exit("setup.py: no `project(thermodem VERSION ...)` in CMakeLists.txt")
    return m.group(1)


class CMakeExtension(Extension):
    """An extension CMake builds: no sources for setuptools to compile."""

    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        target = Path(self.get_ext_fullpath(ext.name)).resolve()
        given = os.environ.get("THERMODEM_CMAKE_BUILD_DIR")
        build = Path(given).resolve() if given else SOURCE / "build" / "pip"
        if not (build / "CMakeCache.txt").is_file():
            if given:
                sys.exit(f"setup.py: THERMODEM_CMAKE_BUILD_DIR={given} is not a configured CMake build folder")
            subprocess.run(["cmake", "-S", str(SOURCE), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                            f"-DPython_EXECUTABLE={sys.executable}", "-DTHERMODEM_TESTS=OFF", "-DTHERMODEM_FMU=OFF",
                            *os.environ.get("CMAKE_ARGS", "").split()], check=True)
        subprocess.run(["cmake", "--build", str(build), "--target", "thermodem_python", "-j",
                        str(os.cpu_count() or 1)], check=True)
        built = sorted((build / "python").glob("thermodem.*.so"))
        if len(built) != 1:
            sys.exit(f"setup.py: expected one module thermodem.*.so in {build / 'python'}, found {built}")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(
    name="thermodem",
    version=version(),
    description="Discrete-element thermo-mechanical damage of two-phase brittle materials (André et al., CMAME 2017)",
    python_requires=">=3.9",
    install_requires=["numpy"],
    ext_modules=[CMakeExtension("thermodem")],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
