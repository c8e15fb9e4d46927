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

from ._core import FileError, ParseError, check_c3d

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
    """Reads a C3D file's 3D points. The header and parameters are checked first (the core's
    ``check_c3d``: bounded by the file's size, one-line errors naming the byte); ezc3d then
    reads the file in a child process with its memory and CPU time bounded by the file's size,
    so a file that would crash it or make it allocate gigabytes is a ``ParseError``."""
    path = Path(path)
    if not path.is_file():
        raise FileError(f"{path}: no such file")
    try:
        data = path.read_bytes()
    except OSError as e:
        raise FileError(f"{path}: cannot read: {e.strerror}") from None
    check_c3d(data, str(path))
    arrays = _read_in_child(path, len(data))
    units = str(arrays["units"][0]).strip().lower() if len(arrays["units"]) else "mm"
    if units not in _METRES:
        raise ParseError(f"{path}: POINT:UNITS '{units}': expected one of {', '.join(_METRES)}")
    rate = float(arrays["rate"][0]) if len(arrays["rate"]) else 0.0
    if not (np.isfinite(rate) and rate > 0):
        raise ParseError(f"{path}: POINT:RATE {rate:g}: expected a positive number of frames per second")
    data3 = arrays["points"].transpose(2, 1, 0) * _METRES[units]  # (N, M, 3)
    if data3.shape[1] == 0:
        raise ParseError(f"{path}: the file has no 3D points: nothing to import as markers")
    residuals = arrays["residuals"].T  # (N, M); negative: not seen
    positions = np.where((residuals < 0)[..., None] | ~np.isfinite(data3), np.nan, data3)
    labels = [str(l) for l in arrays["labels"]]
    labels = (labels + [f"marker_{i}" for i in range(len(labels), positions.shape[1])])[: positions.shape[1]]
    return Markers(labels=[l.strip() for l in labels], positions=positions, rate_hz=rate, units=units, first_frame=int(arrays["first_frame"][0]))


# The child's limits: what Python, numpy and ezc3d take at rest (about 120 MB of address
# space), plus room for the data proportional to the file (ezc3d holds about 6x a file's
# size; 64x leaves a wide margin), and CPU seconds likewise.
_BASE_MEMORY = 768 << 20
_MEMORY_PER_BYTE = 64
_BASE_CPU_S = 20
_CPU_S_PER_MB = 5


def _read_in_child(path: Path, size: int) -> dict[str, np.ndarray]:
    import os
    import subprocess
    import sys
    import tempfile

    memory = _BASE_MEMORY + _MEMORY_PER_BYTE * size
    cpu_s = _BASE_CPU_S + _CPU_S_PER_MB * (size >> 20)
    script = Path(__file__).with_name("_c3d_reader.py")
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"}
    with tempfile.TemporaryDirectory(prefix="spherebody-c3d-") as tmp:
        out = Path(tmp) / "points.npz"
        try:
            run = subprocess.run([sys.executable, "-I", str(script), str(path), str(out), str(memory), str(cpu_s)],
                                 capture_output=True, text=True, env=env, timeout=2 * cpu_s + 10)
        except subprocess.TimeoutExpired:
            raise ParseError(f"{path}: not a readable C3D file (the reader ran past {2 * cpu_s + 10} s)") from None
        if run.returncode != 0 or not out.is_file():
            reason = run.stderr.strip().splitlines()[-1] if run.returncode == 3 and run.stderr.strip() else _death(run.returncode)
            raise ParseError(f"{path}: not a readable C3D file ({reason})")
        with np.load(out, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}


def _death(code: int) -> str:
    import signal

    if code < 0:
        name = signal.Signals(-code).name if -code in signal.valid_signals() else f"signal {-code}"
        return f"the reader crashed ({name}) on this file"
    return f"the reader failed with status {code}"
