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

import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

NOT_ASSESSED = "Level: not assessed (no boundary data)"
OUTSIDE = "Level: not assessed (outside every listed boundary)"
KINDS = ("region", "max", "min")
BOUNDARY_KEYS = ("metric", "level", "x", "y", "kind", "points", "limit", "applies_to",
                 "source")
SOURCE_KEYS = ("document", "section", "figure", "table", "note")


class BoundaryError(ValueError):
    """A boundary file is malformed; the message names the boundary and the key."""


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


def _parse(i: int, d: dict) -> Boundary:
    where = f"boundary {i + 1}"
    unknown = set(d) - set(BOUNDARY_KEYS)
    if unknown:
        raise BoundaryError(f"{where}: unknown key(s) {', '.join(sorted(unknown))}; valid "
                            f"keys are {', '.join(BOUNDARY_KEYS)}")
    for key in ("metric", "level", "x", "kind", "source"):
        if key not in d:
            raise BoundaryError(f"{where}: missing '{key}'")
    src = d["source"]
    if not isinstance(src, dict):
        raise BoundaryError(f"{where}: 'source' must be a table")
    unknown = set(src) - set(SOURCE_KEYS)
    if unknown:
        raise BoundaryError(f"{where}: unknown source key(s) {', '.join(sorted(unknown))}; "
                            f"valid keys are {', '.join(SOURCE_KEYS)}")
    if not src.get("document") or not src.get("section") or \
            not (src.get("figure") or src.get("table")):
        raise BoundaryError(f"{where}: the source must give its document, section and "
                            "figure or table")
    kind = d["kind"]
    if kind not in KINDS:
        raise BoundaryError(f"{where}: kind must be one of {', '.join(KINDS)}, got {kind!r}")
    if not isinstance(d["level"], int) or d["level"] < 1:
        raise BoundaryError(f"{where}: level must be an integer >= 1")
    points, limit = (), None
    if kind == "region":
        if "y" not in d or "points" not in d:
            raise BoundaryError(f"{where}: a region needs 'y' and 'points'")
        try:
            points = tuple((float(p[0]), float(p[1])) for p in d["points"])
        except (TypeError, ValueError, IndexError):
            raise BoundaryError(f"{where}: points must be [x, y] pairs") from None
        if len(points) < 3:
            raise BoundaryError(f"{where}: a region needs at least 3 points")
    else:
        if "limit" not in d:
            raise BoundaryError(f"{where}: a '{kind}' boundary needs 'limit'")
        limit = float(d["limit"])
    return Boundary(metric=str(d["metric"]), level=d["level"], x=str(d["x"]), kind=kind,
                    source=Source(**{k: str(v) for k, v in src.items()}), y=d.get("y"),
                    points=points, limit=limit, applies_to=str(d.get("applies_to", "")))


def load_boundaries(path: str | Path | None = None) -> Boundaries:
    """Read a boundary file; the shipped ADS-33E file by default."""
    if path is None:
        text = resources.files("heli_fmu").joinpath("data/ads33e_boundaries.toml").read_text()
        name = "heli_fmu/data/ads33e_boundaries.toml"
    else:
        text = Path(path).read_text()
        name = str(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise BoundaryError(f"{name}: {exc}") from None
    unknown = set(data) - {"schema", "boundary"}
    if unknown:
        raise BoundaryError(f"{name}: unknown key(s) {', '.join(sorted(unknown))}; valid "
                            "keys are schema, boundary")
    if data.get("schema") != 1:
        raise BoundaryError(f"{name}: schema must be 1")
    return Boundaries([_parse(i, d) for i, d in enumerate(data.get("boundary", []))], name)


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
