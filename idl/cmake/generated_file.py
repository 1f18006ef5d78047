"""Writing a generated file: the idl/cmake generators' one way to leave their output."""

from __future__ import annotations

from pathlib import Path


def write(path: Path, text: str) -> None:
    """Write `text` to `path` unless it already holds it, so that an unchanged table leaves the
    file's time alone and nothing that includes it is rebuilt."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")
