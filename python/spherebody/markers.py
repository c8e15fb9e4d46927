"""Marker trajectories from C3D files, through ezc3d (which handles Intel, DEC and MIPS
encodings, integer and float storage and the LABELS2 continuation): labels, positions in
metres with NaN where a marker was not seen, and the frame rate.

Markers can be drawn with the body in the same camera (``as_spheres``), the seed's
superimposition of the model on the recorded subject.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ._core import FileError, ParseError

_METRES = {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "dm": 0.1, "in": 0.0254, "ft": 0.3048}


@dataclass
class Markers:
    labels: list[str]
    positions: np.ndarray  # (N, M, 3) metres, NaN where missing
    rate_hz: float
    units: str  # as the file gives them
    first_frame: int

    @property
    def n_frames(self) -> int:
        return self.positions.shape[0]

    def missing_fraction(self) -> np.ndarray:
        """(M,) fraction of frames each marker is missing."""
        return np.isnan(self.positions[..., 0]).mean(0)

    def as_spheres(self, frame: int, radius_m: float = 0.012) -> np.ndarray:
        """(M, 4) spheres at the markers of one frame (missing ones NaN: not drawn)."""
        p = self.positions[frame]
        return np.column_stack([p, np.full(len(p), radius_m)])


def load_c3d(path: str | Path) -> Markers:
    try:
        import ezc3d
    except ImportError as e:  # pragma: no cover - ezc3d is a dependency
        raise FileError(f"{path}: reading C3D needs ezc3d ({e})") from None
    path = Path(path)
    if not path.is_file():
        raise FileError(f"{path}: no such file")
    try:
        c = ezc3d.c3d(str(path))
    except Exception as e:  # ezc3d raises RuntimeError/IOError with its own words
        raise ParseError(f"{path}: not a readable C3D file ({str(e).strip() or type(e).__name__})") from None
    point = c["parameters"]["POINT"]
    labels = list(point["LABELS"]["value"])
    if "LABELS2" in point:
        labels += list(point["LABELS2"]["value"])
    units = point["UNITS"]["value"][0].strip().lower() if point["UNITS"]["value"] else "mm"
    if units not in _METRES:
        raise ParseError(f"{path}: POINT:UNITS '{units}': expected one of {', '.join(_METRES)}")
    data = c["data"]["points"][:3].transpose(2, 1, 0) * _METRES[units]  # (N, M, 3)
    residuals = c["data"]["meta_points"]["residuals"][0].T  # (N, M); negative: not seen
    positions = np.where((residuals < 0)[..., None] | ~np.isfinite(data), np.nan, data)
    labels = (labels + [f"marker_{i}" for i in range(len(labels), positions.shape[1])])[: positions.shape[1]]
    rate = float(np.ravel(point["RATE"]["value"])[0])
    return Markers(labels=[l.strip() for l in labels], positions=positions, rate_hz=rate, units=units, first_frame=int(c["header"]["points"]["first_frame"]))
