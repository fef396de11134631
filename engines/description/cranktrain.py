"""The cranktrain description: frozen dataclasses in SI units, validated on construction.

Its JSON form (``to_dict`` / ``from_dict``) is a public contract; field names never change.
Every check raises :class:`~engines.description.errors.SpecError` naming the field and the allowed range.
Shaft angle 0 has cylinder 1 at gas-exchange TDC when ``tdc_deg = 0``; cylinder 1 sits next to
the flywheel. Crank angle of cylinder k (measured from its own cylinder axis) is
``shaft angle - tdc_deg[k]``.
"""

import math
from dataclasses import MISSING, dataclass, field, fields, replace

from engines.description import checks
from engines.description.constants import (
    CYCLE_DEG,
    CYCLES,
    GAS_KINDS,
    LOAD_KINDS,
    MAX_CYLINDERS,
    MAX_HARMONICS,
    MAX_SPEED_RPM,
)
from engines.description.errors import SpecError

FIRING_TOLERANCE_DEG = 1e-6  # Allowed mismatch of firing_deg and tdc_deg modulo 360.
MIN_TABLE_POINTS = 8  # Fewest samples of a gas-pressure table.
MAX_TABLE_GAP_DEG = 20.0  # Largest angle step of a gas-pressure table, the wrap-around included.


def _set(obj, name: str, value) -> None:
    object.__setattr__(obj, name, value)


def _check(obj, name: str, lo: float | None, hi: float | None, **kwargs) -> None:
    """Replace the attribute ``name`` of a frozen dataclass by its checked float value."""
    _set(obj, name, checks.number(name, getattr(obj, name), lo, hi, **kwargs))


@dataclass(frozen=True)
class Cylinder:
    """One cylinder: where its piston is at TDC, when it fires, its bank and axial position."""

    tdc_deg: float
    firing_deg: float
    bank_deg: float = 0.0
    axial_position_m: float = 0.0

    def __post_init__(self):
        _check(self, "tdc_deg", -720, 720, unit="deg")
        _check(self, "firing_deg", 0, 720, unit="deg")
        _check(self, "bank_deg", -180, 180, unit="deg")
        _check(self, "axial_position_m", -10, 10, unit="m")
        mismatch = (self.firing_deg - self.tdc_deg) % 360.0
        if min(mismatch, 360.0 - mismatch) > FIRING_TOLERANCE_DEG:
            raise SpecError(
                "firing_deg",
                f"must agree with tdc_deg modulo 360 (tdc_deg={self.tdc_deg:g}, firing_deg={self.firing_deg:g};"
                f" allowed: {self.tdc_deg % 360:g} or {self.tdc_deg % 360 + 360:g})",
            )


@dataclass(frozen=True)
class Geometry:
    """Slider-crank geometry shared by all cylinders."""

    crank_radius_m: float
    rod_length_m: float
    bore_m: float
    pin_offset_m: float = 0.0

    def __post_init__(self):
        _check(self, "crank_radius_m", 0, 0.5, lo_open=True, unit="m")
        _check(self, "rod_length_m", 0, 2, lo_open=True, unit="m")
        _check(self, "bore_m", 0, 1, lo_open=True, unit="m")
        _check(self, "pin_offset_m", -0.1, 0.1, unit="m")
        shortest = self.crank_radius_m + abs(self.pin_offset_m)
        if self.rod_length_m <= shortest:
            raise SpecError(
                "rod_length_m",
                f"must exceed crank_radius_m + |pin_offset_m| = {shortest:g} m, got {self.rod_length_m:g}",
            )

    @property
    def rod_ratio(self) -> float:
        """lambda = r / l."""
        return self.crank_radius_m / self.rod_length_m

    @property
    def piston_area_m2(self) -> float:
        return math.pi * self.bore_m**2 / 4.0

    @property
    def stroke_m(self) -> float:
        """Distance between TDC and BDC (2 r for a centric crank)."""
        r, l, e = self.crank_radius_m, self.rod_length_m, self.pin_offset_m
        return math.sqrt((l + r) ** 2 - e**2) - math.sqrt((l - r) ** 2 - e**2)


@dataclass(frozen=True, kw_only=True)
class Masses:
    """Masses and inertias of one cylinder's moving parts (the same for every cylinder)."""

    piston_kg: float
    rod_kg: float = 0.0
    rod_inertia_kgm2: float = 0.0
    rod_cg_from_big_end_m: float = 0.0
    crank_inertia_kgm2: float
    crank_rotating_kg: float = 0.0

    def __post_init__(self):
        _check(self, "piston_kg", 0, 100, unit="kg")
        _check(self, "crank_inertia_kgm2", 0, 100, lo_open=True, unit="kg m^2")
        _check(self, "rod_kg", 0, 100, unit="kg")
        _check(self, "rod_inertia_kgm2", 0, 10, unit="kg m^2")
        _check(self, "rod_cg_from_big_end_m", 0, 2, unit="m")
        _check(self, "crank_rotating_kg", 0, 100, unit="kg")


def _values(name: str, value, lo: float, hi: float, unit: str) -> tuple[float, ...]:
    if not isinstance(value, list | tuple):
        return (checks.number(name, value, lo, hi, unit=unit),)
    return tuple(checks.number(f"{name}[{i}]", v, lo, hi, unit=unit) for i, v in enumerate(value))


@dataclass(frozen=True)
class Crankshaft:
    """Torsional properties of the crankshaft.

    Section lists (stiffness, relative damping) hold one value per section between neighbouring
    cranks (n - 1), absolute damping one value per crank (n); a single number applies to all.
    :class:`Cranktrain` expands them to full length.
    """

    stiffness_nm_per_rad: tuple[float, ...] = (400000.0,)
    relative_damping_nms_per_rad: tuple[float, ...] = (2.0,)
    absolute_damping_nms_per_rad: tuple[float, ...] = (0.0,)

    def __post_init__(self):
        _set(self, "stiffness_nm_per_rad",
             _values("stiffness_nm_per_rad", self.stiffness_nm_per_rad, 1.0, 1e12, "Nm/rad"))
        _set(self, "relative_damping_nms_per_rad",
             _values("relative_damping_nms_per_rad", self.relative_damping_nms_per_rad, 0, 1e9, "Nm s/rad"))
        _set(self, "absolute_damping_nms_per_rad",
             _values("absolute_damping_nms_per_rad", self.absolute_damping_nms_per_rad, 0, 1e9, "Nm s/rad"))

    def expanded(self, n_cranks: int) -> "Crankshaft":
        """The same crankshaft with every list at full length for ``n_cranks`` cranks."""
        return Crankshaft(
            stiffness_nm_per_rad=_expand("stiffness_nm_per_rad", self.stiffness_nm_per_rad, n_cranks - 1),
            relative_damping_nms_per_rad=_expand(
                "relative_damping_nms_per_rad", self.relative_damping_nms_per_rad, n_cranks - 1),
            absolute_damping_nms_per_rad=_expand(
                "absolute_damping_nms_per_rad", self.absolute_damping_nms_per_rad, n_cranks),
        )


def _expand(name: str, values: tuple[float, ...], n: int) -> tuple[float, ...]:
    if len(values) == n:
        return values
    if len(values) == 1:
        return values * n
    per = "crank" if name.startswith("absolute") else "section"
    allowed = "1 value" if n == 1 else f"1 or {n} values"
    raise SpecError(name, f"must hold {allowed} (one per {per}, or one for all), got {len(values)}")


@dataclass(frozen=True)
class Flywheel:
    """Flywheel on crank 1: lumped onto it, or its own inertia behind a shaft section."""

    inertia_kgm2: float = 0.0
    stiffness_nm_per_rad: float | None = None

    def __post_init__(self):
        _check(self, "inertia_kgm2", 0, 1e6, unit="kg m^2")
        if self.stiffness_nm_per_rad is not None:
            _check(self, "stiffness_nm_per_rad", 1.0, 1e12, unit="Nm/rad")


@dataclass(frozen=True)
class Load:
    """Load moment on crank 1, against the direction of rotation."""

    kind: str = "mean_gas"
    moment_nm: float | None = None
    coefficient_nms_per_rad: float | None = None

    def __post_init__(self):
        checks.choice("kind", self.kind, LOAD_KINDS)
        if self.kind == "constant":
            if self.moment_nm is None:
                raise SpecError("moment_nm", "is required when kind is 'constant' (range [-1e6, 1e6] Nm)")
            _check(self, "moment_nm", -1e6, 1e6, unit="Nm")
        elif self.moment_nm is not None:
            raise SpecError("moment_nm", f"applies only to kind 'constant', not {self.kind!r}")
        if self.kind == "damping":
            if self.coefficient_nms_per_rad is None:
                raise SpecError("coefficient_nms_per_rad", "is required when kind is 'damping' (range [0, 1e6])")
            _check(self, "coefficient_nms_per_rad", 0, 1e6, unit="Nm s/rad")
        elif self.coefficient_nms_per_rad is not None:
            raise SpecError("coefficient_nms_per_rad", f"applies only to kind 'damping', not {self.kind!r}")


@dataclass(frozen=True)
class PressureTable:
    """Absolute cylinder pressure over the cylinder's own cycle at one speed, firing TDC at 360 deg."""

    speed_rpm: float
    crank_deg: tuple[float, ...]
    pressure_pa: tuple[float, ...]

    def __post_init__(self):
        _check(self, "speed_rpm", 0, MAX_SPEED_RPM, lo_open=True, unit="rpm")
        if not isinstance(self.crank_deg, list | tuple) or not isinstance(self.pressure_pa, list | tuple):
            raise SpecError("crank_deg", "crank_deg and pressure_pa must be lists of numbers")
        _set(self, "crank_deg", tuple(checks.number(f"crank_deg[{i}]", v, 0, 720, unit="deg")
                                      for i, v in enumerate(self.crank_deg)))
        _set(self, "pressure_pa", tuple(checks.number(f"pressure_pa[{i}]", v, 0, 1e9, lo_open=True, unit="Pa")
                                        for i, v in enumerate(self.pressure_pa)))
        if len(self.crank_deg) < MIN_TABLE_POINTS:
            raise SpecError("crank_deg", f"needs at least {MIN_TABLE_POINTS} points, got {len(self.crank_deg)}")
        if len(self.pressure_pa) != len(self.crank_deg):
            raise SpecError("pressure_pa", f"must have as many values as crank_deg ({len(self.crank_deg)}),"
                                           f" got {len(self.pressure_pa)}")
        for i in range(1, len(self.crank_deg)):
            if self.crank_deg[i] <= self.crank_deg[i - 1]:
                raise SpecError(f"crank_deg[{i}]", f"angles must increase strictly, got {self.crank_deg[i]:g}"
                                                   f" after {self.crank_deg[i - 1]:g}")

    def check_covers(self, cycle_deg: float) -> None:
        """Raise SpecError unless the angles lie in [0, cycle_deg) and leave no gap over MAX_TABLE_GAP_DEG."""
        if self.crank_deg[-1] >= cycle_deg:
            raise SpecError(f"crank_deg[{len(self.crank_deg) - 1}]",
                            f"must be below the cycle length {cycle_deg:g} deg, got {self.crank_deg[-1]:g}")
        steps = [b - a for a, b in zip(self.crank_deg, self.crank_deg[1:], strict=False)]
        steps.append(self.crank_deg[0] + cycle_deg - self.crank_deg[-1])
        worst = max(range(len(steps)), key=steps.__getitem__)
        if steps[worst] > MAX_TABLE_GAP_DEG:
            raise SpecError("crank_deg", f"must cover the {cycle_deg:g} deg cycle with steps of at most"
                                         f" {MAX_TABLE_GAP_DEG:g} deg, found a gap of {steps[worst]:g} deg")


@dataclass(frozen=True)
class Gas:
    """Cylinder pressure source: none, the shipped default curve, or the user's tables."""

    kind: str = "default"
    harmonics: int = 50
    crankcase_pressure_pa: float = 100000.0
    tables: tuple[PressureTable, ...] = ()

    def __post_init__(self):
        checks.choice("kind", self.kind, GAS_KINDS)
        _set(self, "harmonics", checks.integer("harmonics", self.harmonics, 1, MAX_HARMONICS))
        _check(self, "crankcase_pressure_pa", 0, 1e7, unit="Pa")
        _set(self, "tables", tuple(self.tables))
        if self.kind == "table" and not self.tables:
            raise SpecError("tables", "needs at least one table when kind is 'table'")
        if self.kind != "table" and self.tables:
            raise SpecError("tables", f"apply only to kind 'table', not {self.kind!r}")
        speeds = [t.speed_rpm for t in self.tables]
        if len(set(speeds)) != len(speeds):
            raise SpecError("tables", f"speeds must be distinct, got {speeds}")


@dataclass(frozen=True, kw_only=True)
class Cranktrain:
    """A whole cranktrain. Lists are normalised on construction (crankshaft lists at full length)."""

    name: str = ""
    cycle: str = "four_stroke"
    speed_rpm: float
    cylinders: tuple[Cylinder, ...]
    geometry: Geometry
    masses: Masses
    crankshaft: Crankshaft = field(default_factory=Crankshaft)
    flywheel: Flywheel = field(default_factory=Flywheel)
    load: Load = field(default_factory=Load)
    gas: Gas = field(default_factory=Gas)

    def __post_init__(self):
        if not isinstance(self.name, str) or len(self.name) > 200:
            raise SpecError("name", "must be a string of at most 200 characters")
        checks.choice("cycle", self.cycle, CYCLES)
        _check(self, "speed_rpm", 0, MAX_SPEED_RPM, lo_open=True, unit="rpm")
        _set(self, "cylinders", tuple(self.cylinders))
        if not 1 <= len(self.cylinders) <= MAX_CYLINDERS:
            raise SpecError("cylinders", f"must hold 1 to {MAX_CYLINDERS} cylinders, got {len(self.cylinders)}")
        for i, cyl in enumerate(self.cylinders):
            if self.cycle == "two_stroke" and cyl.firing_deg > 360:
                raise SpecError(f"cylinders[{i}].firing_deg",
                                f"must be in [0, 360] deg for a two-stroke engine, got {cyl.firing_deg:g}")
        if self.masses.rod_cg_from_big_end_m > self.geometry.rod_length_m:
            raise SpecError("masses.rod_cg_from_big_end_m",
                            f"must be in [0, rod_length_m = {self.geometry.rod_length_m:g}] m,"
                            f" got {self.masses.rod_cg_from_big_end_m:g}")
        try:
            _set(self, "crankshaft", self.crankshaft.expanded(len(self.cylinders)))
        except SpecError as err:
            raise err.prefixed("crankshaft") from None
        for j, table in enumerate(self.gas.tables):
            try:
                table.check_covers(self.cycle_deg)
            except SpecError as err:
                raise err.prefixed(f"gas.tables[{j}]") from None

    @property
    def n_cylinders(self) -> int:
        return len(self.cylinders)

    @property
    def cycle_deg(self) -> float:
        """Shaft angle of one working cycle: 720 deg four-stroke, 360 deg two-stroke."""
        return CYCLE_DEG[self.cycle]

    @property
    def omega_rad_s(self) -> float:
        """Nominal crank speed."""
        return self.speed_rpm * math.pi / 30.0

    @property
    def oscillating_mass_kg(self) -> float:
        """Piston plus the small-end share of the rod (two-mass equivalent)."""
        m = self.masses
        return m.piston_kg + m.rod_kg * m.rod_cg_from_big_end_m / self.geometry.rod_length_m

    @property
    def rotating_mass_kg(self) -> float:
        """Unbalanced crank mass at the pin radius plus the big-end share of the rod."""
        m = self.masses
        return m.crank_rotating_kg + m.rod_kg * (1.0 - m.rod_cg_from_big_end_m / self.geometry.rod_length_m)

    @property
    def displacement_m3(self) -> float:
        return self.n_cylinders * self.geometry.piston_area_m2 * self.geometry.stroke_m

    def with_changes(self, **changes) -> "Cranktrain":
        """A copy with top-level fields replaced (validated again)."""
        return replace(self, **changes)


_NESTED = {
    "geometry": Geometry,
    "masses": Masses,
    "crankshaft": Crankshaft,
    "flywheel": Flywheel,
    "load": Load,
    "gas": Gas,
}


def _build(cls, data, path: str):
    if not isinstance(data, dict):
        raise SpecError(path, f"must be an object, got {type(data).__name__}")
    names = {f.name: f for f in fields(cls)}
    unknown = sorted(set(data) - set(names))
    if unknown:
        raise SpecError(f"{path}.{unknown[0]}" if path else unknown[0],
                        f"unknown field; allowed: {', '.join(names)}")
    kwargs = {}
    for name, value in data.items():
        sub = f"{path}.{name}" if path else name
        if cls is Cranktrain and name in _NESTED:
            value = _build(_NESTED[name], value, sub)
        elif cls is Cranktrain and name == "cylinders":
            if not isinstance(value, list | tuple):
                raise SpecError(sub, "must be a list of cylinders")
            value = tuple(_build(Cylinder, c, f"{sub}[{i}]") for i, c in enumerate(value))
        elif cls is Gas and name == "tables":
            if not isinstance(value, list | tuple):
                raise SpecError(sub, "must be a list of tables")
            value = tuple(_build(PressureTable, t, f"{sub}[{i}]") for i, t in enumerate(value))
        kwargs[name] = value
    try:
        return cls(**kwargs)
    except TypeError as err:
        missing = [f.name for f in fields(cls) if f.name not in kwargs and _is_required(f)]
        target = missing[0] if missing else ""
        raise SpecError(f"{path}.{target}" if path else target, "is required") from err
    except SpecError as err:
        if cls is Cranktrain:
            raise
        raise err.prefixed(path) if path else err from None


def _is_required(f) -> bool:
    return f.default is MISSING and f.default_factory is MISSING


def from_dict(data: dict) -> Cranktrain:
    """Parse the JSON form of a cranktrain; SpecError names the first invalid field."""
    return _build(Cranktrain, data, "")


def _plain(value):
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    if hasattr(value, "__dataclass_fields__"):
        return {f.name: _plain(getattr(value, f.name)) for f in fields(value)
                if getattr(value, f.name) is not None}
    return value


def to_dict(spec: Cranktrain) -> dict:
    """The JSON form of a (normalised) cranktrain; ``from_dict(to_dict(s)) == s``."""
    return _plain(spec)
