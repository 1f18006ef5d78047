"""What every section of run_all is given: the build, its own DDS domains, the run's length and
output folder, the table its rows go to."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from sections.table import Table


@dataclass(frozen=True)
class Run:
    build: Path
    domain: int    # the first of the run's DDS domains; a section uses domain + its own offsets
    quick: bool    # --quick: short runs, a smoke test
    out: Path      # the folder of the JSON file: a section's own files go here
    table: Table
