"""setuptools' half of pyproject.toml: the compiled module podia._podia is built with CMake.

The pure-Python files come from python/podia/; build_ext configures this source tree with
CMake (no tests, no benchmarks, no MPI: the module needs none of them), builds the module and
the CUDA backend's module where nvcc is, and copies both into the package. Environment:
  PODIA_CMAKE_BUILD_DIR  an existing build tree to build in (e.g. build/, already configured)
  PODIA_CMAKE_ARGS       more -D options for a fresh configure
  CMAKE_BUILD_PARALLEL_LEVEL  jobs (default 2)
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


def podia_version():
    """cmake/podia_version.cmake's string: the project version, +g<commit>[.dirty] in a clone."""
    base = re.search(r"project\(podia VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text()).group(1)
    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True,
                             check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                               capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return base
    return f"{base}+g{rev}" + (".dirty" if dirty else "") if rev else base


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = Path(os.environ.get("PODIA_CMAKE_BUILD_DIR") or Path(self.build_temp).resolve() / "cmake")
        if not (build / "CMakeCache.txt").exists():
            args = ["-DCMAKE_BUILD_TYPE=Release", "-DPODIA_BUILD_TESTS=OFF", "-DPODIA_BUILD_BENCH=OFF",
                    "-DPODIA_WITH_MPI=OFF", "-DPODIA_WITH_PYTHON=ON", f"-DPython_EXECUTABLE={sys.executable}"]
            args += os.environ.get("PODIA_CMAKE_ARGS", "").split()
            subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build), *args], check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        targets = ["podia_python"]
        if "podia_cuda_module" in subprocess.run(["cmake", "--build", str(build), "--target", "help"],
                                                 capture_output=True, text=True).stdout:
            targets.append("podia_cuda_module")
        subprocess.run(["cmake", "--build", str(build), "-j", jobs, "--target", *targets], check=True)
        out = Path(self.get_ext_fullpath(ext.name)).parent  # .../podia
        out.mkdir(parents=True, exist_ok=True)
        built = sorted((build / "python" / "podia").glob("_podia*.so"))
        if not built:
            raise RuntimeError(f"no _podia module in {build / 'python' / 'podia'}")
        shutil.copy2(built[0], self.get_ext_fullpath(ext.name))
        for m in build.glob("lib*/podia/libpodia_cuda.so"):  # opened beside _podia (backend/module.hpp)
            shutil.copy2(m, out / m.name)


(ROOT / "build-pip").mkdir(exist_ok=True)  # setuptools' own build and egg-info, away from CMake's build/
setup(
    version=podia_version(),
    packages=["podia"],
    package_dir={"": "python"},
    package_data={"podia": ["py.typed", "*.pyi", "libpodia_cuda.so"]},
    ext_modules=[Extension("podia._podia", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": "build-pip"}, "egg_info": {"egg_base": "build-pip"}},
    zip_safe=False,
)
