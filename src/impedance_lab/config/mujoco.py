"""``simulation.mujoco``: how MuJoCo's plant integrates and contacts (``simulation.plant: mujoco``).

See :mod:`impedance_lab.simulation.mujoco_plant` for the model and the matched contact.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from .sections import _Strict

__all__ = ["MujocoConfig"]


class MujocoConfig(_Strict):
    """MuJoCo's plant: its contact and integrator (used only with ``simulation.plant: mujoco``)."""

    contact: Literal["matched", "native"] = Field(
        "matched",
        description="matched: solref in MuJoCo's direct form from the wall's K_e(t) and B_e, "
        "k = K_e (1 − d) Â, b = B_e (1 − d) Â with d = 1e-4, so that MuJoCo's contact presses "
        "like eq. 3 (exactly at rest); native: MuJoCo's defaults, or solref/solimp below [-]",
    )
    integrator: Literal["RK4", "implicitfast"] = Field(
        "RK4", description="MuJoCo's integrator, with the torque held over the period [-]"
    )
    meshes: bool = Field(
        True,
        description="the URDF's visual meshes (STL, OBJ) as visual-only geoms of MuJoCo's "
        "model (no contact, no mass; other formats such as DAE are skipped, and the run's "
        "meta says which); false: none, a faster build for meshes of many vertices [-]",
    )
    solref: list[float] | None = Field(
        None,
        description="native only: MuJoCo's solref, (timeconst, dampratio) both positive, or "
        "the direct form (−stiffness, −damping) both negative; none: MuJoCo's default "
        "(0.02, 1) [s, - | 1/s², 1/s]",
    )
    solimp: list[float] | None = Field(
        None,
        description="native only: MuJoCo's solimp (d0, dwidth, width, midpoint, power), d0 and "
        "dwidth in (0, 1); none: MuJoCo's default [-, -, m, -, -]",
    )

    @field_validator("solref")
    @classmethod
    def _solref(cls, value: list[float] | None) -> list[float] | None:
        if value is None:
            return value
        if len(value) != 2:
            raise ValueError(f"must have 2 numbers, got {len(value)}")
        a, b = value
        if not ((a > 0 and b > 0) or (a < 0 and b < 0)):
            raise ValueError(
                f"{list(value)} must be both positive (timeconst [s], dampratio) or both "
                "negative (−stiffness, −damping)"
            )
        return value

    @field_validator("solimp")
    @classmethod
    def _solimp(cls, value: list[float] | None) -> list[float] | None:
        if value is None:
            return value
        if len(value) != 5:
            raise ValueError(f"must have 5 numbers, got {len(value)}")
        d0, dwidth, width, mid, power = value
        if not (0 < d0 < 1 and 0 < dwidth < 1 and width > 0 and 0 < mid < 1 and power >= 1):
            raise ValueError(
                f"{list(value)} must have d0 and dwidth in (0, 1), width > 0 [m], midpoint in "
                "(0, 1) and power ≥ 1"
            )
        return value

    @model_validator(mode="after")
    def _native_only(self) -> MujocoConfig:
        if self.contact == "matched" and (self.solref is not None or self.solimp is not None):
            key = "solref" if self.solref is not None else "solimp"
            raise ValueError(
                f"{key} is MuJoCo's own contact setting: give it with contact: native "
                "(matched sets it from the wall's K_e and B_e)"
            )
        return self
