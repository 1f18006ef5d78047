"""The slot dispatcher: a flat env action, in any layout of a robot description (robot.yaml),
to the typed chunks of one trace — the exact inverse of the node's packer.

The node's packer (hal_node/src/packer.cpp) fills slot i of the env action from one component
of a typed command: `scale * component + offset` in float64, or the slot's default where no
command fills it (constant slices). The dispatcher goes the other way: for every slot it finds
the component whose packing is exactly the slot's value (bit for bit, searching the float64
neighbours of (value - offset) / scale), and groups the components into the chunks of one
trace: CARTESIAN_DELTA rows, BODY_TWIST rows, GRIPPER_POSITION openings.

  dispatcher = Dispatcher.from_robot_yaml("config/panda_mobile/robot.yaml", "robosuite_panda_omron")
  trace = dispatcher.dispatch(action)          # one row; an (H, size) array gives H rows per chunk
  client.send_trace(trace_id, **trace.chunks())

Every value a packer can produce comes back bit for bit. A value it cannot produce (-0.0, which
`x + 0.0` never gives, or a value between two reachable ones where |scale| > 1) gets the
nearest reachable one, and the trace says `exact=False`. A constant slot (robosuite's torso
and mode flag) carries no command: a value other than its default raises DispatchError
(check_constants=False ignores it). Payload ranges are the node's business: a component
outside what robot.yaml allows is refused there, with a counted reason.

Standard library and PyYAML only.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import openral_chunk_limits
import openral_row_fields

# The components of each source's row, in wire order (idl/row_fields.json, as the node's parser).
SOURCE_FIELDS = openral_row_fields.FIELDS
MAX_HORIZON = openral_chunk_limits.MAX_HORIZON  # rows per chunk the wire types hold (ChunkHeader.msg)
_SEARCH_STEPS = 4096  # float64 neighbours tried around (value - offset) / scale


class DispatchError(ValueError):
    """An action the layout cannot express as commands (wrong size, not finite, a constant
    slot off its default, two slots of one component that disagree)."""


@dataclass(frozen=True)
class Slice:
    name: str
    source: str                 # a key of SOURCE_FIELDS
    start: int
    fields: tuple[int, ...]     # component indices into the source's row (empty: constant)
    scale: tuple[float, ...]
    offset: tuple[float, ...]
    defaults: tuple[float, ...]

    @property
    def width(self) -> int:
        return len(self.defaults)


@dataclass(frozen=True)
class Layout:
    """An env action vector as named slices: robot.yaml's `layouts.<name>`."""

    name: str
    size: int
    slices: tuple[Slice, ...]

    @property
    def defaults(self) -> list[float]:
        d = [0.0] * self.size
        for s in self.slices:
            d[s.start:s.start + s.width] = s.defaults
        return d

    @staticmethod
    def parse(name: str, node: dict) -> Layout:
        """One layout from its YAML mapping, with robot.yaml's defaults (scale 1, offset 0,
        default 0) and its checks."""
        size = int(node["size"])
        slices = []
        owner: dict[int, str] = {}
        for raw in node["slices"]:
            source = raw["source"]
            if source not in SOURCE_FIELDS:
                raise ValueError(f"layout {name!r}: slice {raw.get('name')!r}: unknown source {source!r}")
            if source == "constant":
                fields: tuple[int, ...] = ()
                defaults = tuple(float(v) for v in raw["default"])
            else:
                fields = tuple(SOURCE_FIELDS[source].index(f) for f in raw["fields"])
                defaults = tuple(float(v) for v in raw.get("default", [0.0] * len(fields)))
            width = len(defaults)
            s = Slice(name=raw["name"], source=source, start=int(raw["start"]), fields=fields,
                      scale=tuple(float(v) for v in raw.get("scale", [1.0] * width)),
                      offset=tuple(float(v) for v in raw.get("offset", [0.0] * width)), defaults=defaults)
            if len(s.scale) != width or len(s.offset) != width or (fields and len(fields) != width):
                raise ValueError(f"layout {name!r}: slice {s.name!r} needs one field, scale and offset per default")
            if s.start + width > size:
                raise ValueError(f"layout {name!r}: slice {s.name!r} runs past slot {size - 1}")
            if fields and any(k == 0.0 for k in s.scale):
                raise ValueError(f"layout {name!r}: slice {s.name!r} scale must be nonzero")
            for k in range(width):
                if s.start + k in owner:
                    raise ValueError(f"layout {name!r}: slot {s.start + k} in both {owner[s.start + k]!r} and {s.name!r}")
                owner[s.start + k] = s.name
            slices.append(s)
        return Layout(name=name, size=size, slices=tuple(slices))

    @staticmethod
    def from_hal(layout) -> Layout:
        """From an `openral_hal.ActionLayout` (the node's own parse of robot.yaml)."""
        slices = tuple(
            Slice(name=s.name, source=s.source.name.lower(), start=int(s.start), fields=tuple(s.fields),
                  scale=tuple(s.scale), offset=tuple(s.offset), defaults=tuple(s.defaults))
            for s in layout.slices)
        return Layout(name=layout.name, size=int(layout.size), slices=slices)


def load_layouts(robot_yaml: Path | str) -> tuple[dict[str, Layout], str]:
    """Every layout of a robot description, and the name of its default layout."""
    import yaml

    doc = yaml.safe_load(Path(robot_yaml).read_text())
    return {name: Layout.parse(name, node) for name, node in doc["layouts"].items()}, doc["default_layout"]


def pack_slot(scale: float, offset: float, component: float) -> float:
    """What the packer computes for one slot (float64 multiply, then add; no fused multiply-add)."""
    return scale * component + offset


def invert_slot(scale: float, offset: float, value: float) -> tuple[float, bool]:
    """The component x whose pack_slot(scale, offset, x) is `value`: @return (x, True), or
    (the x that packs nearest to `value`, False) where no float64 packs to it exactly."""
    x = (value - offset) / scale
    y = pack_slot(scale, offset, x)
    if y == value and math.copysign(1.0, y) == math.copysign(1.0, value):
        return x, True
    best, best_err = x, abs(y - value)
    # pack_slot is monotonic in x: walk towards `value` until the packing passes it.
    below = y < value
    toward = math.inf if below == (scale > 0) else -math.inf
    for _ in range(_SEARCH_STEPS):
        x = math.nextafter(x, toward)
        y = pack_slot(scale, offset, x)
        err = abs(y - value)
        if y == value and math.copysign(1.0, y) == math.copysign(1.0, value):
            return x, True
        if err < best_err:
            best, best_err = x, err
        if (y < value) != below and y != value:
            break
    return best, False


@dataclass
class Trace:
    """The typed chunks of one trace, one row per action row. None = the layout has no slice of
    that surface (the node then does what it does for an uncarried surface: holds or zeroes)."""

    cartesian: list[list[float]] | None = None   # CARTESIAN_DELTA rows (6, normalized OSC_POSE)
    body_twist: list[list[float]] | None = None  # BODY_TWIST rows (vx vy vz wx wy wz, base frame)
    gripper: list[float] | None = None           # GRIPPER_POSITION openings [m]
    exact: bool = True                           # packing the rows gives the action back bit for bit
    inexact_slots: list[int] = field(default_factory=list)

    def chunks(self) -> dict:
        """HalClient.send_trace keyword arguments: the surfaces this trace carries."""
        return {k: v for k, v in (("cartesian", self.cartesian), ("gripper", self.gripper),
                                  ("body_twist", self.body_twist)) if v is not None}

    @property
    def chunk_count(self) -> int:
        return len(self.chunks())

    def send(self, client, trace_id: int, **kwargs) -> int:
        """client.send_trace(trace_id, <these chunks>, **kwargs)."""
        return client.send_trace(trace_id, **self.chunks(), **kwargs)


class Dispatcher:
    """Flat env actions of one layout -> Trace."""

    def __init__(self, layout: Layout, check_constants: bool = True) -> None:
        self.layout = layout
        self.check_constants = check_constants
        self.sources = {s.source for s in layout.slices} - {"constant"}

    @classmethod
    def from_robot_yaml(cls, robot_yaml: Path | str, layout_name: str | None = None, **kwargs) -> Dispatcher:
        """For a layout of a robot description (None: its default_layout)."""
        layouts, default = load_layouts(robot_yaml)
        name = layout_name or default
        if name not in layouts:
            raise KeyError(f"{robot_yaml}: no layout {name!r} (has {', '.join(layouts)})")
        return cls(layouts[name], **kwargs)

    @property
    def size(self) -> int:
        return self.layout.size

    def dispatch(self, action) -> Trace:
        """`action`: one row of `size` numbers, or H rows (1 <= H <= 64; row k for the k-th tick)."""
        rows = [list(map(float, r)) for r in action] if _is_2d(action) else [list(map(float, action))]
        if not 1 <= len(rows) <= MAX_HORIZON:
            raise DispatchError(f"{len(rows)} rows: a trace holds 1..{MAX_HORIZON}")
        trace = Trace(cartesian=[] if "cartesian_delta" in self.sources else None,
                      body_twist=[] if "body_twist" in self.sources else None,
                      gripper=[] if "gripper" in self.sources else None)
        for k, row in enumerate(rows):
            cartesian, twist, gripper, inexact = self._row(row)
            if trace.cartesian is not None:
                trace.cartesian.append(cartesian)
            if trace.body_twist is not None:
                trace.body_twist.append(twist)
            if trace.gripper is not None:
                trace.gripper.append(gripper[0])
            trace.inexact_slots += [(k, i) if len(rows) > 1 else i for i in inexact]
        trace.exact = not trace.inexact_slots
        return trace

    def _row(self, row: Sequence[float]):
        if len(row) != self.size:
            raise DispatchError(f"layout {self.layout.name!r}: action of {len(row)} values, expected {self.size}")
        bad = [i for i, v in enumerate(row) if not math.isfinite(v)]
        if bad:
            raise DispatchError(f"layout {self.layout.name!r}: slots {bad} are not finite")
        surfaces = {"cartesian_delta": [0.0] * 6, "body_twist": [0.0] * 6, "gripper": [0.0]}
        owner: dict[tuple[str, int], int] = {}  # (source, component) -> the slot that set it
        inexact = []
        for s in self.layout.slices:
            for k in range(s.width):
                slot, value = s.start + k, row[s.start + k]
                if s.source == "constant":
                    if self.check_constants and value != s.defaults[k]:
                        raise DispatchError(
                            f"layout {self.layout.name!r}: slot {slot} ({s.name}) is constant {s.defaults[k]!r}, "
                            f"the action has {value!r}")
                    if value != s.defaults[k] or math.copysign(1.0, value) != math.copysign(1.0, s.defaults[k]):
                        inexact.append(slot)
                    continue
                x, exact = invert_slot(s.scale[k], s.offset[k], value)
                key = (s.source, s.fields[k])
                if key in owner:  # a second slot of the same component: it must agree
                    first = surfaces[s.source][s.fields[k]]
                    if _packs_to(s.scale[k], s.offset[k], first, value):
                        continue
                    raise DispatchError(f"layout {self.layout.name!r}: slots {owner[key]} and {slot} set "
                                        f"{s.source} component {s.fields[k]} to different values")
                owner[key] = slot
                surfaces[s.source][s.fields[k]] = x
                if not exact:
                    inexact.append(slot)
        return surfaces["cartesian_delta"], surfaces["body_twist"], surfaces["gripper"], inexact


def _packs_to(scale: float, offset: float, x: float, value: float) -> bool:
    y = pack_slot(scale, offset, x)
    return y == value and math.copysign(1.0, y) == math.copysign(1.0, value)


def _is_2d(action) -> bool:
    shape = getattr(action, "shape", None)
    if shape is not None:
        return len(shape) == 2
    return len(action) > 0 and hasattr(action[0], "__len__")
