"""Shared pytest setup: loopback-only DDS, a fresh domain id per run, the build's artefacts.

CYCLONEDDS_URI is forced to config/cyclonedds-loopback.xml before anything imports cyclonedds,
and `child_env()` hands the same to every process a test starts: no test may ever run a
participant on Cyclone's default configuration (external interface, multicast discovery).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
LOOPBACK_CONFIG = REPO / "config" / "cyclonedds-loopback.xml"
ROBOT_YAML = REPO / "config" / "panda_mobile" / "robot.yaml"

os.environ["CYCLONEDDS_URI"] = LOOPBACK_CONFIG.as_uri()
# One DDS domain per test run, so parallel runs on this host (other checkouts, CI) do not see
# each other's traffic. Override with OPENRAL_TEST_DOMAIN.
os.environ.setdefault("OPENRAL_TEST_DOMAIN", str(1 + os.getpid() % 200))
# A developer's own SROS2 settings would turn security on for every node and client a test starts;
# the security tests set these variables themselves.
for _var in [v for v in os.environ if v.startswith("ROS_SECURITY_")]:
    del os.environ[_var]

try:
    import openral_hal  # noqa: E402
except ImportError as exc:  # pragma: no cover - a setup problem, not a test failure mode
    raise ImportError(
        f"cannot import openral_hal ({exc}); run `bash scripts/setup.sh` (it builds the module and "
        "points the venv at build/python) or set PYTHONPATH=<build>/python"
    ) from exc

from hypothesis import HealthCheck, settings  # noqa: E402
from hypothesis.configuration import set_hypothesis_home_dir  # noqa: E402
from hypothesis.database import DirectoryBasedExampleDatabase  # noqa: E402

_BUILD = Path(os.environ.get("OPENRAL_BUILD_DIR") or Path(openral_hal.__file__).resolve().parent.parent)
set_hypothesis_home_dir(str(_BUILD / ".hypothesis"))  # not the source tree
# Keep hypothesis' example database in the build tree, not the source tree; none in CI.
settings.register_profile(
    "openral", deadline=None, suppress_health_check=[HealthCheck.too_slow],
    database=DirectoryBasedExampleDatabase(str(_BUILD / ".hypothesis")))
settings.register_profile("ci", parent=settings.get_profile("openral"), database=None,
                          print_blob=True)
settings.load_profile("ci" if os.environ.get("CI") == "true" else "openral")


def child_env(**extra: str) -> dict[str, str]:
    """Environment for a process started by a test: loopback Cyclone config always set."""
    env = dict(os.environ)
    env["CYCLONEDDS_URI"] = LOOPBACK_CONFIG.as_uri()
    env.update(extra)
    return env


@pytest.fixture(scope="session")
def dds_domain() -> int:
    return int(os.environ["OPENRAL_TEST_DOMAIN"])


@pytest.fixture(scope="session")
def build_dir() -> Path:
    """The CMake build this openral_hal came from (<build>/python/openral_hal*.so)."""
    return _BUILD.resolve()


@pytest.fixture(scope="session")
def robot_yaml() -> Path:
    return ROBOT_YAML


@pytest.fixture(scope="session")
def description(robot_yaml: Path) -> openral_hal.RobotDescription:
    return openral_hal.RobotDescription.load(str(robot_yaml))


@pytest.fixture(scope="session")
def decoder(description) -> openral_hal.Decoder:
    return openral_hal.Decoder(description)
