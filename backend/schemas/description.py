"""The cranktrain description JSON as pydantic models: field names and types, nothing more.

Every class mirrors a dataclass of :mod:`engines.description.cranktrain` field for field (a test checks it),
forbids unknown fields and takes its string flags from :mod:`engines.description.constants`. Ranges and the
cross-field rules live in the engines only: the API parses with these models for types, then
calls ``engines.description.cranktrain.from_dict`` on ``model_dump(exclude_unset=True)``.
"""

from typing import Literal

from pydantic import BaseModel, ConfigDict

from engines.description.constants import CYCLES, GAS_KINDS, LOAD_KINDS

Cycle = Literal[CYCLES]
LoadKind = Literal[LOAD_KINDS]
GasKind = Literal[GAS_KINDS]


class _Strict(BaseModel):
    """JSON types as they are: no strings for numbers, no NaN, no unknown fields."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)


class CylinderIn(_Strict):
    tdc_deg: float
    firing_deg: float
    bank_deg: float = 0.0
    axial_position_m: float = 0.0


class GeometryIn(_Strict):
    crank_radius_m: float
    rod_length_m: float
    bore_m: float
    pin_offset_m: float = 0.0


class MassesIn(_Strict):
    piston_kg: float
    rod_kg: float = 0.0
    rod_inertia_kgm2: float = 0.0
    rod_cg_from_big_end_m: float = 0.0
    crank_inertia_kgm2: float
    crank_rotating_kg: float = 0.0


class CrankshaftIn(_Strict):
    """One value per section (stiffness, relative damping) or per crank (absolute damping), or one for all."""

    stiffness_nm_per_rad: float | list[float] = [400000.0]
    relative_damping_nms_per_rad: float | list[float] = [2.0]
    absolute_damping_nms_per_rad: float | list[float] = [0.0]


class FlywheelIn(_Strict):
    inertia_kgm2: float = 0.0
    stiffness_nm_per_rad: float | None = None


class LoadIn(_Strict):
    kind: LoadKind = "mean_gas"
    moment_nm: float | None = None
    coefficient_nms_per_rad: float | None = None


class PressureTableIn(_Strict):
    """Absolute pressure over the cylinder's own cycle at one speed, firing TDC at 360 deg."""

    speed_rpm: float
    crank_deg: list[float]
    pressure_pa: list[float]


class GasIn(_Strict):
    kind: GasKind = "default"
    harmonics: int = 50
    crankcase_pressure_pa: float = 100000.0
    tables: list[PressureTableIn] = []


class CranktrainIn(_Strict):
    """A whole cranktrain in SI units (the public description contract)."""

    name: str = ""
    cycle: Cycle = "four_stroke"
    speed_rpm: float
    cylinders: list[CylinderIn]
    geometry: GeometryIn
    masses: MassesIn
    crankshaft: CrankshaftIn = CrankshaftIn()
    flywheel: FlywheelIn = FlywheelIn()
    load: LoadIn = LoadIn()
    gas: GasIn = GasIn()

    def engine_dict(self) -> dict:
        """What the client sent, typed, for ``engines.description.cranktrain.from_dict`` (its defaults apply)."""
        return self.model_dump(exclude_unset=True)


MIRRORS = {  # Schema class -> name of the engines.description.cranktrain dataclass it mirrors.
    CylinderIn: "Cylinder",
    GeometryIn: "Geometry",
    MassesIn: "Masses",
    CrankshaftIn: "Crankshaft",
    FlywheelIn: "Flywheel",
    LoadIn: "Load",
    PressureTableIn: "PressureTable",
    GasIn: "Gas",
    CranktrainIn: "Cranktrain",
}
