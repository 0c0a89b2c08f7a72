"""Type stubs of the extension module ``humos._humos`` (re-exported by ``humos``).

Frame and units everywhere: right-handed, z up, metres, seconds, kilograms.
"""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str
METRIC_KEYS: List[str]
"""The metric keys of ``Result.to_dict()``, as in the CLI's JSON ``metrics``."""
OVERRIDES: List[str]
"""Protocol parameters accepted as keyword overrides."""

class InputError(ValueError):
    """Input humos cannot score (shape, dtype, index, NaN/inf, < 3 frames, ...)."""

class ProtocolError(InputError):
    """An unknown protocol or override, or a parameter out of range."""

class LoadError(InputError):
    """A file ``load`` cannot read; the message is ``"<file>: <what>"``."""

ArrayLike = Any
"""A numpy array or anything ``numpy.asarray`` accepts (``__array__``, e.g. a CPU torch tensor)."""

class Protocol:
    """A metric protocol: the ``"humos"`` or ``"exact"`` preset with overrides.

    Overrides (keyword arguments, units in the names): eval_fps (fps or None for
    the source rate), mass_kg, gravity_m_s2, ground_band_m, contact_height_m,
    contact_displacement_m, foot_contact_height_m, pressure_points,
    pressure_seed, pressure_alpha (1/m), pressure_gamma (1/m),
    cop_min_pressure, gmof_rho (m).
    """

    def __init__(self, name: str = "humos", **overrides: Any) -> None: ...
    @staticmethod
    def humos() -> Protocol: ...
    @staticmethod
    def exact() -> Protocol: ...
    @property
    def name(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...

class Result:
    """One evaluated sequence. Metrics are None where undefined, never NaN."""

    @property
    def penetrate_cm(self) -> Optional[float]:
        """Mean depth of the lowest vertex over frames below -5 mm (cm)."""
    @property
    def float_cm(self) -> Optional[float]:
        """Mean height of the lowest vertex over frames above +5 mm (cm)."""
    @property
    def skate_pct(self) -> Optional[float]:
        """Share of contact entries whose foot slides (%); None without foot joints."""
    @property
    def skate_speed_cms(self) -> Optional[float]:
        """Mean sliding speed in contact (cm/s); None without foot joints."""
    @property
    def dyn_stability_pct(self) -> Optional[float]:
        """Share of frames with the ZMP strictly inside the base of support (%)."""
    @property
    def bos_dist_cm(self) -> Optional[float]:
        """Mean ZMP distance outside the base of support (cm); None if never outside."""
    @property
    def l_dyn(self) -> Optional[float]:
        """Mean Geman-McClure penalty of |CoP - ZMP| (m^2)."""
    @property
    def frames(self) -> int:
        """Evaluated frames T (after resampling to the protocol's rate)."""
    @property
    def fps(self) -> float:
        """Evaluation rate (frames per second)."""
    @property
    def source_fps(self) -> float: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def part_volumes_m3(self) -> npt.NDArray[np.float64]:
        """(10,) part volumes on frame 0 (m^3), METRICS.md order."""
    @property
    def com(self) -> npt.NDArray[np.float64]:
        """(T, 3) centre of mass (m)."""
    @property
    def zmp(self) -> npt.NDArray[np.float64]:
        """(T, 2) zero moment point on the ground (m)."""
    @property
    def cop(self) -> npt.NDArray[np.float64]:
        """(T, 2) centre of pressure (m)."""
    @property
    def signed_distance(self) -> npt.NDArray[np.float64]:
        """(T,) ZMP to base of support (m), negative inside, 0 without a hull."""
    @property
    def z_min(self) -> npt.NDArray[np.float64]:
        """(T,) lowest vertex height (m)."""
    @property
    def contact_vertices(self) -> npt.NDArray[np.uint32]:
        """(T,) number of contact vertices."""
    @property
    def hulls(self) -> List[Optional[npt.NDArray[np.float64]]]:
        """Per frame a (k, 2) counter-clockwise hull (m), or None."""
    def to_dict(self) -> Dict[str, Optional[float]]:
        """The metrics keyed as the CLI's JSON ``metrics`` (``METRIC_KEYS``)."""

class Motion:
    """A motion read by ``load`` (z up, metres)."""

    @property
    def vertices(self) -> npt.NDArray[np.float32]:
        """(T, V, 3) positions (m), a copy."""
    @property
    def faces(self) -> npt.NDArray[np.int64]:
        """(F, 3) vertex indices."""
    @property
    def parts(self) -> Optional[npt.NDArray[np.int64]]:
        """(F,) part labels 0..9, or None (no segmentation, or faces without a part)."""
    @property
    def joints(self) -> Optional[npt.NDArray[np.float32]]:
        """(T, J, 3) joint positions (m), or None."""
    @property
    def joint_names(self) -> Optional[List[str]]: ...
    @property
    def fps(self) -> float: ...
    @property
    def source_fps(self) -> float: ...
    @property
    def frames(self) -> int: ...
    @property
    def up(self) -> str:
        """The source's up axis, "z" or "y" (rotated to z up at load)."""
    @property
    def notes(self) -> List[str]: ...
    @property
    def warnings(self) -> List[str]: ...
    def evaluate(self, protocol: Union[str, Protocol, None] = None, **overrides: Any) -> Result:
        """Scores the motion as ``humos eval`` scores its file."""

def evaluate(
    vertices: ArrayLike,
    faces: ArrayLike,
    fps: float = 20.0,
    parts: Optional[ArrayLike] = None,
    joints: Optional[ArrayLike] = None,
    joint_names: Optional[Sequence[str]] = None,
    protocol: Union[str, Protocol, None] = None,
    **overrides: Any,
) -> Result:
    """Scores one sequence (the GIL is released while it computes).

    vertices: (T, V, 3) float32/float64, metres, z up, any memory order.
    faces: (F, 3) integer vertex indices. fps: the source rate (frames/s).
    parts: (F,) or (V,) labels 0..9 (METRICS.md order). joints: (T, J, 3)
    metres; foot points are found by ``joint_names`` (SMPL, CMU, MakeHuman
    conventions) or, for 22+ unnamed joints, SMPL's indices.
    protocol: "humos" (default), "exact" or a Protocol; overrides as Protocol's.
    Raises InputError (ProtocolError for protocol problems).
    """

def evaluate_batch(
    sequences: Union[Sequence[ArrayLike], ArrayLike],
    faces: ArrayLike,
    fps: float = 20.0,
    parts: Optional[ArrayLike] = None,
    joints: Optional[Union[Sequence[ArrayLike], ArrayLike]] = None,
    joint_names: Optional[Sequence[str]] = None,
    protocol: Union[str, Protocol, None] = None,
    **overrides: Any,
) -> List[Result]:
    """Scores many (T_i, V, 3) sequences (a list, or a (B, T, V, 3) array) on the
    same faces, in parallel with the GIL released; ``joints`` one array per
    sequence. Pool them with ``aggregate``. Errors name the sequence index."""

def aggregate(results: Sequence[Result]) -> Dict[str, Any]:
    """Dataset metrics pooled over sequences (frames and entries add up), with
    ``sequences`` and ``frames``; the keys of the CLI's JSON ``aggregate``."""

def load(
    path: Union[str, PathLike[str]],
    *,
    input_fps: Optional[float] = None,
    up: Optional[str] = None,
    body_models: Optional[Union[str, PathLike[str]]] = None,
    body_model: Optional[Union[str, PathLike[str]]] = None,
    segmentation: Optional[Union[str, PathLike[str]]] = None,
    eval_fps: Optional[float] = None,
    skip_tpose: Optional[bool] = None,
    animation: Optional[Union[str, int]] = None,
    joint_map: Optional[Union[str, PathLike[str]]] = None,
) -> Motion:
    """Reads any file ``humos eval`` reads (npz, SMPL-family npz, BVH, glTF);
    options as the CLI's flags. Raises LoadError naming the file."""
