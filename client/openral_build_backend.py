"""The build backend of client/pyproject.toml: scikit-build-core for a wheel (the openral_hal
extension, the bundled libddsc, the generated modules and the data: docs/python_package.md), and
setuptools for an editable install (scripts/setup.sh). Setuptools' editable install of a src
layout is one path entry in a .pth file, so PYTHONPATH still comes first (bench/eval_throughput.py
--baseline runs another client tree in the same venv); scikit-build-core's is an import hook,
which would take openral_client from this checkout whatever PYTHONPATH says.

The CMake source directory (the checkout's root) is given here, not in pyproject.toml: there,
scikit-build-core's setuptools plugin would run CMake in the editable install too."""

from scikit_build_core import build as _skbuild
from scikit_build_core.build import (  # noqa: F401  (PEP 517 hooks, re-exported)
    build_sdist,
    get_requires_for_build_sdist,
)
from setuptools.build_meta import (  # noqa: F401  (PEP 660 hooks, re-exported)
    build_editable,
    get_requires_for_build_editable,
    prepare_metadata_for_build_editable,
)

_SOURCE_DIR = {"cmake.source-dir": ".."}


def _with_source_dir(config_settings):
    return {**_SOURCE_DIR, **(config_settings or {})}


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    return _skbuild.build_wheel(wheel_directory, _with_source_dir(config_settings), metadata_directory)


def get_requires_for_build_wheel(config_settings=None):
    return _skbuild.get_requires_for_build_wheel(_with_source_dir(config_settings))


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    return _skbuild.prepare_metadata_for_build_wheel(metadata_directory, _with_source_dir(config_settings))
