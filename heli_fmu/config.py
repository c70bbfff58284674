"""Helicopter data: frozen dataclasses loaded from a TOML file, SI units inside.

One dotted name per parameter (``main_rotor.radius``) serves the TOML file, the FMU
parameter and the SSP parameter. Keys ending in ``_deg`` in a file are degrees and are
converted to radians once, here. Derived quantities (solidity, flap inertia, Lock number,
root spring) are properties, never stored.

Conventions: body axes x forward, y right, z down; positions are from the CG.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Mapping


class ConfigError(ValueError):
    """A helicopter file or parameter set is malformed; the message names the key."""


#: a helicopter file larger than this is refused (the paper's is 4 kB)
MAX_FILE_BYTES = 1 << 20

#: Physical plausibility, SI (dotted name -> (low, high), inclusive), checked on top of the
#: hard limits of each field (which the FMU declares as min/max). Wide enough for any
#: helicopter from a small drone to the largest heavy-lift one; values outside them are
#: typing or unit errors (the model ends in NaN or simulates nonsense with them).
PLAUSIBLE: dict[str, tuple[float, float]] = {
    "atmosphere.density": (0.01, 2.0),           # 30 km altitude .. cold sea level
    "atmosphere.gravity": (1.0, 30.0),
    "body.mass": (1.0, 2.0e5),
    "body.Ixx": (0.01, 1.0e8), "body.Iyy": (0.01, 1.0e8), "body.Izz": (0.01, 1.0e8),
    # body.Ixz: bounded by the inertia relation |Ixz| < sqrt(Ixx Izz) (validate)
    "main_rotor.radius": (0.1, 30.0),
    "main_rotor.angular_speed": (1.0, 1000.0),   # rad/s
    "main_rotor.lift_slope": (0.5, 10.0),        # 2 pi = 6.28 for a thin aerofoil
    "main_rotor.chord": (0.005, 5.0),
    "main_rotor.twist": (-math.radians(45.0), math.radians(45.0)),
    "main_rotor.flap_frequency": (1.0, 3.0),     # per rev: articulated 1.0 .. very stiff
    "main_rotor.hub_x": (-30.0, 30.0), "main_rotor.hub_y": (-30.0, 30.0),
    "main_rotor.hub_z": (-30.0, 30.0),
    "main_rotor.blade_mass": (0.01, 5000.0),
    "main_rotor.profile_drag": (0.0, 0.1),
    "main_rotor.shaft_tilt": (-math.radians(30.0), math.radians(30.0)),
    "tail_rotor.radius": (0.02, 10.0),
    "tail_rotor.angular_speed": (1.0, 2000.0),
    "tail_rotor.lift_slope": (0.5, 10.0),
    "tail_rotor.chord": (0.002, 2.0),
    "tail_rotor.twist": (-math.radians(45.0), math.radians(45.0)),
    "tail_rotor.hub_x": (-50.0, 50.0), "tail_rotor.hub_y": (-50.0, 50.0),
    "tail_rotor.hub_z": (-50.0, 50.0),
    "fuselage.flat_plate_area": (0.0, 100.0),
    **{f"{s}.{k}": r for s in ("horizontal_stabiliser", "vertical_stabiliser")
       for k, r in (("area", (0.0, 50.0)), ("lift_slope", (0.0, 10.0)),
                    ("x", (-50.0, 50.0)), ("y", (-50.0, 50.0)), ("z", (-50.0, 50.0)))},
}


def _p(unit: str, description: str, *, minimum: float | None = None,
       maximum: float | None = None, exclusive_min: bool = True, angle: bool = False):
    return field(metadata={"unit": unit, "description": description, "min": minimum,
                           "max": maximum, "exclusive_min": exclusive_min, "angle": angle})


@dataclass(frozen=True)
class Atmosphere:
    density: float = _p("kg/m3", "air density", minimum=0.0)
    gravity: float = _p("m/s2", "gravitational acceleration", minimum=0.0)


@dataclass(frozen=True)
class Body:
    mass: float = _p("kg", "helicopter mass", minimum=0.0)
    Ixx: float = _p("kg.m2", "roll moment of inertia", minimum=0.0)
    Iyy: float = _p("kg.m2", "pitch moment of inertia", minimum=0.0)
    Izz: float = _p("kg.m2", "yaw moment of inertia", minimum=0.0)
    Ixz: float = _p("kg.m2", "product of inertia (eq. 7 sign convention)")


class _Disc:
    """Geometry shared by the main and tail rotor."""

    @property
    def disc_area(self) -> float:
        return math.pi * self.radius ** 2

    @property
    def tip_speed(self) -> float:
        return self.angular_speed * self.radius

    @property
    def solidity(self) -> float:
        return self.blades * self.chord / (math.pi * self.radius)


@dataclass(frozen=True)
class MainRotor(_Disc):
    radius: float = _p("m", "rotor radius R", minimum=0.0)
    angular_speed: float = _p("rad/s", "rotor speed Omega", minimum=0.0)
    blades: int = _p("1", "number of blades (4 supported)", minimum=0)
    lift_slope: float = _p("1/rad", "blade lift-curve slope a", minimum=0.0)
    chord: float = _p("m", "blade chord c", minimum=0.0)
    twist: float = _p("rad", "linear twist, tip minus root", angle=True)
    flap_frequency: float = _p("1", "rotating flap frequency nu_beta per rev", minimum=1.0,
                               exclusive_min=False)
    hub_x: float = _p("m", "hub position from the CG, x (forward)")
    hub_y: float = _p("m", "hub position from the CG, y (right)")
    hub_z: float = _p("m", "hub position from the CG, z (down)")
    hinge_offset: float = _p("1", "flap hinge offset e, fraction of R", minimum=0.0,
                             maximum=0.5, exclusive_min=False)
    blade_mass: float = _p("kg", "mass of one blade outboard of the hinge (uniform)",
                           minimum=0.0)
    root_cutout: float = _p("1", "start of the aerofoil, fraction of R", minimum=0.0,
                            maximum=0.9, exclusive_min=False)
    profile_drag: float = _p("1", "constant profile drag coefficient", minimum=0.0,
                             exclusive_min=False)
    pitch_reference_radius: float = _p("1", "radius where theta_0 is the blade pitch",
                                       minimum=0.0, maximum=1.0, exclusive_min=False)
    shaft_tilt: float = _p("rad", "forward tilt of the shaft", angle=True)
    rotation: int = _p("1", "+1 counter-clockwise seen from above, -1 clockwise")

    @property
    def blade_length(self) -> float:
        """Length of the flapping blade from the hinge to the tip (m)."""
        return (1.0 - self.hinge_offset) * self.radius

    @property
    def flap_static_moment(self) -> float:
        """S_beta, first mass moment of the blade about the hinge (kg m)."""
        return self.blade_mass * self.blade_length / 2.0

    @property
    def flap_inertia(self) -> float:
        """I_beta, blade moment of inertia about the flap hinge (kg m^2), uniform blade."""
        return self.blade_mass * self.blade_length ** 2 / 3.0

    @property
    def flap_spring(self) -> float:
        """Root spring K_beta (N m/rad) from nu_beta^2 = 1 + 3e/(2(1-e)) + K/(I Omega^2)."""
        e = self.hinge_offset
        nu2 = self.flap_frequency ** 2
        return (nu2 - 1.0 - 1.5 * e / (1.0 - e)) * self.flap_inertia * self.angular_speed ** 2

    def lock_number(self, density: float) -> float:
        """gamma = rho a c R^4 / I_beta."""
        return density * self.lift_slope * self.chord * self.radius ** 4 / self.flap_inertia


@dataclass(frozen=True)
class TailRotor(_Disc):
    radius: float = _p("m", "tail rotor radius", minimum=0.0)
    angular_speed: float = _p("rad/s", "tail rotor speed", minimum=0.0)
    blades: int = _p("1", "number of blades", minimum=0)
    lift_slope: float = _p("1/rad", "lift-curve slope", minimum=0.0)
    chord: float = _p("m", "blade chord", minimum=0.0)
    twist: float = _p("rad", "linear twist, tip minus root", angle=True)
    hub_x: float = _p("m", "hub position from the CG, x")
    hub_y: float = _p("m", "hub position from the CG, y")
    hub_z: float = _p("m", "hub position from the CG, z")
    pitch_reference_radius: float = _p("1", "radius where theta_tr is the blade pitch",
                                       minimum=0.0, maximum=1.0, exclusive_min=False)


@dataclass(frozen=True)
class Fuselage:
    flat_plate_area: float = _p("m2", "equivalent flat-plate drag area", minimum=0.0,
                                exclusive_min=False)


@dataclass(frozen=True)
class Stabiliser:
    area: float = _p("m2", "surface area", minimum=0.0, exclusive_min=False)
    lift_slope: float = _p("1/rad", "normal-force slope", minimum=0.0, exclusive_min=False)
    x: float = _p("m", "position from the CG, x")
    y: float = _p("m", "position from the CG, y")
    z: float = _p("m", "position from the CG, z")


@dataclass(frozen=True)
class Helicopter:
    name: str
    atmosphere: Atmosphere
    body: Body
    main_rotor: MainRotor
    tail_rotor: TailRotor
    fuselage: Fuselage
    horizontal_stabiliser: Stabiliser
    vertical_stabiliser: Stabiliser

    def parameters(self) -> dict[str, float]:
        """All parameters by dotted name, SI units."""
        out: dict[str, float] = {}
        for section in _SECTIONS:
            obj = getattr(self, section)
            for f in dataclasses.fields(obj):
                out[f"{section}.{f.name}"] = getattr(obj, f.name)
        return out

    def replace(self, values: Mapping[str, float]) -> "Helicopter":
        """A new, validated helicopter with some dotted-name parameters replaced (SI)."""
        valid = PARAMETER_INFO
        sections: dict[str, dict[str, Any]] = {s: {} for s in _SECTIONS}
        for key, value in values.items():
            if key not in valid:
                raise ConfigError(f"unknown parameter {key!r}; valid: {', '.join(valid)}")
            section, name = key.split(".", 1)
            sections[section][name] = value
        kwargs = {s: dataclasses.replace(getattr(self, s), **sections[s]) for s in _SECTIONS}
        heli = Helicopter(name=self.name, **kwargs)
        validate(heli)
        return heli


_SECTIONS = {
    "atmosphere": Atmosphere, "body": Body, "main_rotor": MainRotor,
    "tail_rotor": TailRotor, "fuselage": Fuselage,
    "horizontal_stabiliser": Stabiliser, "vertical_stabiliser": Stabiliser,
}

#: dotted name -> (unit, description, min, max, is_angle)
PARAMETER_INFO: dict[str, dict[str, Any]] = {
    f"{s}.{f.name}": dict(f.metadata) | {"type": f.type}
    for s, cls in _SECTIONS.items() for f in dataclasses.fields(cls)
}


def validate(heli: Helicopter, source: str | None = None) -> None:
    """Raise ConfigError naming the first parameter that is out of range (prefixed with
    ``source``, the file, when given): the hard limits of each field, then the physical
    plausibility ranges (PLAUSIBLE), then the relations between parameters."""
    try:
        _validate(heli)
    except ConfigError as exc:
        if source is None:
            raise
        raise ConfigError(f"{source}: {exc}") from None


def _validate(heli: Helicopter) -> None:
    params = heli.parameters()
    for key, value in params.items():
        info = PARAMETER_INFO[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key} must be a number, got {value!r}")
        if not math.isfinite(value):
            raise ConfigError(f"{key} must be finite, got {value!r}")
        lo, hi = info["min"], info["max"]
        if lo is not None:
            bad = value <= lo if info["exclusive_min"] else value < lo
            if bad:
                rel = ">" if info["exclusive_min"] else ">="
                raise ConfigError(f"{key} must be {rel} {lo}, got {value!r}")
        if hi is not None and value > hi:
            raise ConfigError(f"{key} must be <= {hi}, got {value!r}")
    for key, (lo, hi) in PLAUSIBLE.items():
        value = params[key]
        if not lo <= value <= hi:
            unit = PARAMETER_INFO[key]["unit"]
            raise ConfigError(f"{key} = {value!r} is outside the plausible range "
                              f"[{lo:g}, {hi:g}]{'' if unit == '1' else ' ' + unit}")
    b = heli.body
    if abs(b.Ixz) >= math.sqrt(b.Ixx * b.Izz):
        raise ConfigError(f"body.Ixz = {b.Ixz!r} is an impossible inertia: |Ixz| must be "
                          f"below sqrt(Ixx Izz) = {math.sqrt(b.Ixx * b.Izz):.6g} kg.m2")
    for k1, k2, k3 in (("Ixx", "Iyy", "Izz"), ("Iyy", "Izz", "Ixx"), ("Izz", "Ixx", "Iyy")):
        i1, i2, i3 = getattr(b, k1), getattr(b, k2), getattr(b, k3)
        if i1 + i2 < i3:
            raise ConfigError(f"body.{k3} = {i3!r} is an impossible inertia: it must not "
                              f"exceed body.{k1} + body.{k2} = {i1 + i2:.6g} kg.m2")
    mr = heli.main_rotor
    if mr.blades != 4:
        raise ConfigError(f"main_rotor.blades must be 4 (multi-blade coordinates and the "
                          f"FMU interface assume 4), got {mr.blades!r}")
    if mr.rotation not in (1, -1):
        raise ConfigError(f"main_rotor.rotation must be +1 or -1, got {mr.rotation!r}")
    if mr.root_cutout < mr.hinge_offset:
        raise ConfigError(f"main_rotor.root_cutout ({mr.root_cutout}) must not be inboard "
                          f"of main_rotor.hinge_offset ({mr.hinge_offset})")
    if mr.flap_spring < 0.0:
        e = mr.hinge_offset
        nu_min = math.sqrt(1.0 + 1.5 * e / (1.0 - e))
        raise ConfigError(f"main_rotor.flap_frequency {mr.flap_frequency} is below "
                          f"{nu_min:.4f}, the frequency of hinge offset {e} with no spring")


def _coerce(section: str, name: str, value: Any, ftype: str) -> Any:
    key = f"{section}.{name}"
    if key == "main_rotor.rotation" and isinstance(value, str):
        table = {"counter-clockwise": 1, "clockwise": -1}
        if value not in table:
            raise ConfigError(f"{key} must be 'counter-clockwise' or 'clockwise', got {value!r}")
        return table[value]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{key} must be a number, got {value!r}")
    if ftype == "int":
        if float(value) != int(value):
            raise ConfigError(f"{key} must be a whole number, got {value!r}")
        return int(value)
    return float(value)


def helicopter_from_dict(data: Mapping[str, Any], source: str = "<dict>") -> Helicopter:
    """Build and validate a Helicopter from the nested mapping of a TOML file."""
    unknown = set(data) - set(_SECTIONS) - {"name"}
    if unknown:
        raise ConfigError(f"{source}: unknown section(s) {sorted(unknown)}; "
                          f"valid: {['name', *_SECTIONS]}")
    kwargs: dict[str, Any] = {}
    for section, cls in _SECTIONS.items():
        table = data.get(section)
        if not isinstance(table, Mapping):
            raise ConfigError(f"{source}: missing section [{section}]")
        fields = {f.name: f for f in dataclasses.fields(cls)}
        values: dict[str, Any] = {}
        for key, raw in table.items():
            name = key[:-4] if key.endswith("_deg") else key
            if name not in fields:
                valid = ", ".join(f + ("_deg" if fields[f].metadata["angle"] else "")
                                  for f in fields)
                raise ConfigError(f"{source}: unknown key {section}.{key}; valid: {valid}")
            if key.endswith("_deg") and not fields[name].metadata["angle"]:
                raise ConfigError(f"{source}: {section}.{key}: {name} is not an angle")
            if name in values:
                raise ConfigError(f"{source}: {section}.{name} given twice")
            value = _coerce(section, name, raw, fields[name].type)
            values[name] = math.radians(value) if key.endswith("_deg") else value
        missing = [f for f in fields if f not in values]
        if missing:
            raise ConfigError(f"{source}: missing key(s) in [{section}]: {', '.join(missing)}")
        kwargs[section] = cls(**values)
    heli = Helicopter(name=str(data.get("name", source)), **kwargs)
    validate(heli, source)
    return heli


def load_helicopter(path: str | Path | None = None) -> Helicopter:
    """Load a helicopter file (TOML); without a path, the paper's helicopter (Tables 1-2)."""
    if path is None:
        text = resources.files("heli_fmu").joinpath("data/paper_helicopter.toml").read_text()
        source = "paper_helicopter.toml"
    else:
        try:
            with open(path, "rb") as f:
                raw = f.read(MAX_FILE_BYTES + 1)      # a cap: /dev/zero is a "file" too
        except OSError as exc:
            raise ConfigError(f"cannot read helicopter file {path}: {exc.strerror}") from None
        if len(raw) > MAX_FILE_BYTES:
            raise ConfigError(f"helicopter file {path} is larger than the limit of "
                              f"{MAX_FILE_BYTES} bytes")
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise ConfigError(f"helicopter file {path} is not UTF-8 text (byte "
                              f"0x{raw[exc.start]:02x} at offset {exc.start})") from None
        source = str(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{source}: not valid TOML: {exc}") from None
    return helicopter_from_dict(data, source)
