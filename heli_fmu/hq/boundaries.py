"""Level boundaries as data, each with its source, and the Level of a metric.

Boundaries are read from a TOML file (``heli_fmu/data/ads33e_boundaries.toml`` by
default, or the user's own, same form; the shipped file documents it). A boundary is a
region of one Level in the plane of two metrics (a polygon, e.g. bandwidth against phase
delay) or a limit on one metric. The Level of a metric group is the best (lowest) Level
whose boundaries all hold; where no boundary is given for the group, the assessment says
"Level: not assessed (no boundary data)" and nothing else. Points outside every listed
region are reported as outside, not given a Level the data do not state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from ..data.config import ConfigError, read_text_file

NOT_ASSESSED = "Level: not assessed (no boundary data)"
OUTSIDE = "Level: not assessed (outside every listed boundary)"
KINDS = ("region", "max", "min")
BOUNDARY_KEYS = ("metric", "level", "x", "y", "kind", "points", "limit", "applies_to",
                 "source")
SOURCE_KEYS = ("document", "section", "figure", "table", "note")
#: the most vertices of one region (the shipped file's have at most 10)
MAX_POLYGON_POINTS = 1000


class BoundaryError(ConfigError):
    """A boundary file is malformed; the message names the boundary and the key (bad
    input: ``heli-fmu`` exits with status 2, as for a helicopter file); one line."""

    def __init__(self, message: str):
        from ..data.config import one_line
        super().__init__(one_line(message))


def _finite(where: str, key: str, v) -> float:
    """A finite number (not a bool), else BoundaryError."""
    try:
        ok = not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)
    except OverflowError:                 # an integer beyond the float range
        ok = False
    if not ok:
        shown = repr(v) if len(repr(v)) <= 40 else repr(v)[:37] + "..."
        raise BoundaryError(f"{where}: {key} must be a finite number, got {shown}")
    return float(v)


def _text(where: str, key: str, v) -> str:
    if not isinstance(v, str) or not v or not v.isprintable():
        raise BoundaryError(f"{where}: {key} must be a non-empty string of printable "
                            f"characters")
    return v


@dataclass(frozen=True)
class Source:
    document: str
    section: str
    figure: str | None = None
    table: str | None = None
    note: str | None = None

    def cite(self) -> str:
        where = f"figure {self.figure}" if self.figure else f"table {self.table}"
        return f"{self.document}, para. {self.section}, {where}"


@dataclass(frozen=True)
class Boundary:
    metric: str
    level: int
    x: str
    kind: str
    source: Source
    y: str | None = None
    points: tuple = ()
    limit: float | None = None
    applies_to: str = ""

    def holds(self, values: dict) -> bool | None:
        """Whether the metric values satisfy this boundary; None if a value is missing."""
        xv = values.get(self.x)
        if xv is None:
            return None
        if self.kind == "max":
            return xv <= self.limit
        if self.kind == "min":
            return xv >= self.limit
        yv = values.get(self.y)
        if yv is None:
            return None
        return point_in_polygon(xv, yv, self.points)


@dataclass
class Boundaries:
    boundaries: list = field(default_factory=list)
    path: str = ""

    def for_metric(self, metric: str) -> list:
        return [b for b in self.boundaries if b.metric == metric]


@dataclass
class Assessment:
    level: int | None
    text: str
    sources: tuple = ()

    def as_dict(self) -> dict:
        return {"level": self.level, "text": self.text, "sources": list(self.sources)}


def point_in_polygon(x: float, y: float, points) -> bool:
    """Even-odd rule; points on an edge count as inside."""
    n = len(points)
    inside = False
    for i in range(n):
        x0, y0 = points[i]
        x1, y1 = points[(i + 1) % n]
        # on the edge
        cross = (x1 - x0) * (y - y0) - (y1 - y0) * (x - x0)
        if abs(cross) <= 1e-12 * max(1.0, abs(x1 - x0) + abs(y1 - y0)) and \
                min(x0, x1) - 1e-12 <= x <= max(x0, x1) + 1e-12 and \
                min(y0, y1) - 1e-12 <= y <= max(y0, y1) + 1e-12:
            return True
        if (y0 > y) != (y1 > y):
            xc = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
            if x < xc:
                inside = not inside
    return inside


def _names(keys) -> str:
    return ", ".join(sorted(repr(k) if not k.isprintable() else k for k in keys))


def _parse(i: int, d: dict) -> Boundary:
    where = f"boundary {i + 1}"
    if not isinstance(d, dict):
        raise BoundaryError(f"{where}: expected a table [[boundary]], got {type(d).__name__}")
    unknown = set(d) - set(BOUNDARY_KEYS)
    if unknown:
        raise BoundaryError(f"{where}: unknown key(s) {_names(unknown)}; valid "
                            f"keys are {', '.join(BOUNDARY_KEYS)}")
    for key in ("metric", "level", "x", "kind", "source"):
        if key not in d:
            raise BoundaryError(f"{where}: missing '{key}'")
    src = d["source"]
    if not isinstance(src, dict):
        raise BoundaryError(f"{where}: 'source' must be a table")
    unknown = set(src) - set(SOURCE_KEYS)
    if unknown:
        raise BoundaryError(f"{where}: unknown source key(s) {_names(unknown)}; "
                            f"valid keys are {', '.join(SOURCE_KEYS)}")
    if not src.get("document") or not src.get("section") or \
            not (src.get("figure") or src.get("table")):
        raise BoundaryError(f"{where}: the source must give its document, section and "
                            "figure or table")
    source = Source(**{k: _text(where, f"source.{k}", v) for k, v in src.items()})
    kind = d["kind"]
    if kind not in KINDS:
        raise BoundaryError(f"{where}: kind must be one of {', '.join(KINDS)}, got "
                            f"{kind!r:.40}")
    level = d["level"]
    if isinstance(level, bool) or not isinstance(level, int) or not 1 <= level <= 9:
        raise BoundaryError(f"{where}: level must be an integer from 1 to 9")
    metric, x = _text(where, "metric", d["metric"]), _text(where, "x", d["x"])
    points, limit, y = (), None, None
    if kind == "region":
        if "y" not in d or "points" not in d:
            raise BoundaryError(f"{where}: a region needs 'y' and 'points'")
        y = _text(where, "y", d["y"])
        raw = d["points"]
        if not isinstance(raw, list) or not all(isinstance(p, list) and len(p) == 2
                                                for p in raw):
            raise BoundaryError(f"{where}: points must be a list of [x, y] pairs")
        if len(raw) > MAX_POLYGON_POINTS:
            raise BoundaryError(f"{where}: a region has at most {MAX_POLYGON_POINTS} points, "
                                f"got {len(raw)}")
        points = tuple((_finite(where, f"points[{j}][0]", p[0]),
                        _finite(where, f"points[{j}][1]", p[1])) for j, p in enumerate(raw))
        if len(set(points)) < 3:
            raise BoundaryError(f"{where}: a region needs at least 3 distinct points")
    else:
        if "limit" not in d:
            raise BoundaryError(f"{where}: a '{kind}' boundary needs 'limit'")
        if "points" in d or "y" in d:
            raise BoundaryError(f"{where}: a '{kind}' boundary has a limit, not 'y' or "
                                f"'points'")
        limit = _finite(where, "limit", d["limit"])
    applies_to = d.get("applies_to", "")
    if not isinstance(applies_to, str) or not applies_to.isprintable():
        raise BoundaryError(f"{where}: applies_to must be a string")
    return Boundary(metric=metric, level=level, x=x, kind=kind, source=source, y=y,
                    points=points, limit=limit, applies_to=applies_to)


def load_boundaries(path: str | Path | None = None) -> Boundaries:
    """Read a boundary file; the shipped ADS-33E file by default."""
    if path is None:
        text = resources.files("heli_fmu").joinpath("data/ads33e_boundaries.toml").read_text()
        name = "heli_fmu/data/ads33e_boundaries.toml"
    else:
        # read as helicopter files and sweep specs are: a regular file, 1 MiB, UTF-8
        text = read_text_file(path, "boundary file", BoundaryError)
        name = str(path)
    from ..data.config import parse_toml
    data = parse_toml(text, name, BoundaryError)
    unknown = set(data) - {"schema", "boundary"}
    if unknown:
        raise BoundaryError(f"{name}: unknown key(s) {_names(unknown)}; valid "
                            "keys are schema, boundary")
    schema = data.get("schema")
    if isinstance(schema, bool) or schema != 1:
        raise BoundaryError(f"{name}: schema must be 1")
    entries = data.get("boundary", [])
    if not isinstance(entries, list):
        raise BoundaryError(f"{name}: boundary must be an array of tables [[boundary]]")
    try:
        return Boundaries([_parse(i, d) for i, d in enumerate(entries)], name)
    except BoundaryError as exc:
        raise BoundaryError(f"{name}: {exc}") from None


def assess(metric: str, values: dict, boundaries: Boundaries) -> Assessment:
    """The Level of one metric group (e.g. "roll" with bandwidth_rad_s and
    phase_delay_s): the best Level all of whose boundaries hold."""
    bs = boundaries.for_metric(metric)
    if not bs:
        return Assessment(None, NOT_ASSESSED)
    levels = sorted({b.level for b in bs})
    for level in levels:
        here = [b for b in bs if b.level == level]
        checks = [b.holds(values) for b in here]
        if any(c is None for c in checks):
            return Assessment(None, NOT_ASSESSED + ": a metric the boundary needs is "
                              "missing", tuple(b.source.cite() for b in here))
        if all(checks):
            return Assessment(level, f"Level {level}", tuple(b.source.cite() for b in here))
    return Assessment(None, OUTSIDE, tuple(b.source.cite() for b in bs))
