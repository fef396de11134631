"""Legal values of every string flag in a cranktrain description or model option.

This module is the single source of these values: the engines validate against it and the
API schemas build their literal types from it.
"""

CYCLES = ("four_stroke", "two_stroke")  # Working cycles; four-stroke repeats every 720 degrees.
CYCLE_DEG = {"four_stroke": 720.0, "two_stroke": 360.0}  # Shaft angle of one working cycle.
LOAD_KINDS = ("mean_gas", "constant", "damping", "none")  # Load moment on crank 1.
GAS_KINDS = ("none", "default", "table")  # Source of the cylinder pressure.
STATIC_MOMENTS = ("include", "exclude")  # Order-0 handling in the frequency-domain model.
INERTIA_MODELS = ("frahme", "exact_mean", "crank_only")  # Crank inertia of the equivalent torsional model.

MAX_CYLINDERS = 24  # Largest engine the description accepts.
MAX_SPEED_RPM = 30000.0  # Highest nominal crank speed accepted.
MAX_HARMONICS = 360  # Highest Fourier order for gas tables and excitation.
