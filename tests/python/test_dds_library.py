"""One Cyclone DDS for everything: the node, the openral_hal module, idlc and the Python binding
all use the project's own build (scripts/build_cyclonedds.sh), and that build is cached."""

from __future__ import annotations

import re
import subprocess
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BUILD_SCRIPT = REPO / "scripts" / "build_cyclonedds.sh"
PATCHES = sorted((REPO / "third_party" / "cyclonedds" / "patches").glob("*.patch"))


def cache_value(build_dir: Path, name: str) -> str:
    for line in (build_dir / "CMakeCache.txt").read_text().splitlines():
        if line.startswith(f"{name}:"):
            return line.split("=", 1)[1]
    raise KeyError(name)


@pytest.fixture(scope="module")
def build_is_bundled(build_dir: Path) -> None:
    if cache_value(build_dir, "OPENRAL_CYCLONEDDS") != "bundled":
        pytest.skip("this build uses a system Cyclone DDS (-DOPENRAL_CYCLONEDDS=system)")


@pytest.fixture(scope="module")
def prefix(build_is_bundled) -> Path:
    """The cached prefix; asking for it again must build nothing."""
    t0 = time.monotonic()
    out = subprocess.run(["bash", str(BUILD_SCRIPT)], capture_output=True, text=True, check=True, timeout=60)
    assert time.monotonic() - t0 < 10, f"a second run rebuilt the library:\n{out.stderr}"
    assert "building" not in out.stderr, out.stderr
    return Path(out.stdout.strip()).resolve()


def libddsc_of(binary: Path) -> Path | None:
    """Where the dynamic linker resolves libddsc.so.0 for `binary` (ldd); None if it links none."""
    out = subprocess.run(["ldd", str(binary)], capture_output=True, text=True, check=True).stdout
    m = re.search(r"^\s*libddsc\.so\.0 => (\S+)", out, re.M)
    return Path(m.group(1)).resolve() if m else None


def test_the_prefix_is_named_by_its_inputs_and_holds_the_patches(prefix: Path):
    key = subprocess.run(["bash", str(BUILD_SCRIPT), "--print-key"], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert prefix.name == f"cyclonedds-0.10.5-{key}"
    assert (prefix / ".openral-complete").exists()
    assert PATCHES, "no patch files in third_party/cyclonedds/patches"
    for p in PATCHES:
        assert (prefix / p.name).read_bytes() == p.read_bytes(), f"{p.name} differs from the one built in"
    features = (prefix / "include" / "dds" / "features.h").read_text()
    assert "#define DDS_HAS_SECURITY 1" in features
    assert "#define DDS_HAS_TYPE_DISCOVERY" not in features
    for plugin in ("auth", "ac", "crypto"):
        assert (prefix / "lib" / f"libdds_security_{plugin}.so").exists()


def test_node_module_and_python_binding_load_the_one_library(prefix: Path, build_dir: Path):
    import cyclonedds._clayer
    import openral_hal
    from cyclonedds.__library__ import library_path

    want = (prefix / "lib" / "libddsc.so.0").resolve()
    assert libddsc_of(build_dir / "hal_node" / "panda_mobile_hal") == want
    assert libddsc_of(Path(cyclonedds._clayer.__file__)) == want
    assert Path(library_path).resolve() == want
    # openral_hal uses only the generated type descriptors, so it may need no libddsc at all;
    # if it links one, it is this one.
    assert libddsc_of(Path(openral_hal.__file__)) in (None, want)
    import cyclonedds.domain  # noqa: F401  (loads the library through ctypes)
    loaded = {Path(line.split()[-1]).resolve() for line in Path("/proc/self/maps").read_text().splitlines()
              if "libddsc.so" in line}
    assert loaded == {want}, f"this process loaded {loaded}"


def test_cmake_found_the_bundled_cyclone_and_its_idlc(prefix: Path, build_dir: Path):
    assert Path(cache_value(build_dir, "CycloneDDS_DIR")).resolve().is_relative_to(prefix)
    assert Path(cache_value(build_dir, "OPENRAL_IDLC")).resolve().is_relative_to(prefix)


def test_the_node_names_its_library_and_patches_at_start(build_dir: Path, prefix: Path):
    from openral_client.process import fresh_domain, hal_node

    with hal_node(build_dir, fresh_domain(), "--backend", "twin", "--duration", "0.2") as proc:
        log = proc.communicate(timeout=60)[0]
    assert proc.returncode == 0, log
    want = "DDS: Cyclone DDS 0.10.5 + " + " + ".join(p.stem for p in PATCHES)
    assert want in log, log
    assert "lacks a fix" not in log, log


def test_version_names_the_node_its_revision_and_the_patched_library(build_dir: Path, prefix: Path):
    out = subprocess.run([str(build_dir / "hal_node" / "panda_mobile_hal"), "--version"], capture_output=True,
                         text=True, timeout=30)
    assert out.returncode == 0, out.stderr
    node, dds = out.stdout.strip().splitlines()
    m = re.fullmatch(r"panda_mobile_hal \d+\.\d+\.\d+ \(git ([0-9a-f]{12})(-dirty)?\)", node)
    assert m, node
    known = subprocess.run(["git", "-C", str(REPO), "cat-file", "-e", f"{m.group(1)}^{{commit}}"])
    assert known.returncode == 0, f"{m.group(1)} is not a commit of this checkout"
    assert dds == "Cyclone DDS 0.10.5 + " + " + ".join(p.stem for p in PATCHES)
