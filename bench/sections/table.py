"""run_all's one table: a row per figure (ours, the peer or floor beside it, the verdict), printed
as it comes and kept for the JSON."""

from __future__ import annotations

COLUMNS = ("figure", "ours", "peer_or_floor", "verdict")


class Table:
    def __init__(self) -> None:
        self.rows: list[tuple[str, str, str, str]] = []

    def header(self) -> None:
        print(f"  {'figure':44s} {'ours':34s} {'peer / floor':34s} verdict")

    def row(self, figure: str, ours: str, peer: str = "", verdict: str = "") -> None:
        self.rows.append((figure, ours, peer, verdict))
        print(f"  {figure:44s} {ours:34s} {peer:34s} {verdict}", flush=True)

    def as_json(self) -> list[dict]:
        return [dict(zip(COLUMNS, r)) for r in self.rows]
