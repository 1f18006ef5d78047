"""Writing a generated file, and the command line of a generator that turns one source file into
a C++ header and a Python module: the idl/cmake generators' one way to leave their output."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path


def write(path: Path, text: str) -> None:
    """Write `text` to `path` unless it already holds it, so that an unchanged table leaves the
    file's time alone and nothing that includes it is rebuilt."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def generate(source_option: str, texts: Callable[[Path], tuple[str, str]]) -> int:
    """`--<source_option> SOURCE --cpp HPP --py PY`: write texts(SOURCE)'s (C++, Python) pair. A
    source texts() refuses (SystemExit) leaves both outputs unwritten."""
    ap = argparse.ArgumentParser()
    ap.add_argument(f"--{source_option}", required=True, type=Path, dest="source")
    ap.add_argument("--cpp", required=True, type=Path)
    ap.add_argument("--py", required=True, type=Path)
    a = ap.parse_args()
    cpp, py = texts(a.source)
    write(a.cpp, cpp)
    write(a.py, py)
    return 0
