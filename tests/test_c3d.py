"""C3D marker trajectories through ezc3d, on every corpus file (Intel floats, DEC integers,
metres and millimetres): counts, rates, units to metres, missing samples as NaN."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import ezc3d
import numpy as np
import pytest

import spherebody as sb
from conftest import corpus_dir
from spherebody.markers import load_c3d

FILES = sorted((corpus_dir() / "c3d").glob("*.c3d"))
BIN = Path(sys.executable).parent / "spherebody"


def test_the_corpus_has_c3d_files():
    assert len(FILES) == 4


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.name)
def test_every_file_imports_with_the_header_counts(path):
    m = load_c3d(path)
    header = ezc3d.c3d(str(path))["header"]["points"]
    assert m.positions.shape == (header["last_frame"] - header["first_frame"] + 1, header["size"], 3)
    assert m.rate_hz == pytest.approx(header["frame_rate"])
    assert len(m.labels) == m.positions.shape[1] and all(m.labels)
    seen = m.positions[np.isfinite(m.positions[..., 0])]
    assert 0.05 < np.ptp(seen, axis=0).max() < 5.0, "a lab-sized volume, in metres"


def test_known_facts_of_the_corpus():
    dec = load_c3d(corpus_dir() / "c3d" / "read_NOTworking2.c3d")
    assert dec.positions.shape[1] == 23 and dec.rate_hz == 25.0 and dec.labels[:3] == ["LFHD", "RFHD", "LSHO"]
    fp = load_c3d(corpus_dir() / "c3d" / "FP_Type1.c3d")
    assert fp.units == "m"
    opto = load_c3d(corpus_dir() / "c3d" / "Optotrak.c3d")
    assert 0 < opto.missing_fraction().max() <= 1, "missing samples are NaN"


def test_markers_are_drawn_over_the_body():
    m = load_c3d(corpus_dir() / "c3d" / "read_NOTworking2.c3d")
    balls = m.as_spheres(0)
    centre = np.nanmean(balls[:, :3], 0)
    cam = sb.Camera.look_at(tuple(centre + (3.0, 0.0, 0.0)), tuple(centre), width=80, height=120, ortho_height_m=2.2)
    img = sb.render(balls, cam, mode="exact", colors=np.tile([1.0, 0.2, 0.2], (len(balls), 1)))
    assert np.count_nonzero(img[..., 0] > 100) > 10


def test_bad_files_are_one_line_errors(tmp_path):
    bad = tmp_path / "junk.c3d"
    bad.write_bytes(b"\x00" * 600)
    with pytest.raises(sb.ParseError, match="junk.c3d"):
        load_c3d(bad)
    r = subprocess.run([str(BIN), "capture", str(bad)], capture_output=True, text=True)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    r = subprocess.run([str(BIN), "capture", str(FILES[0])], capture_output=True, text=True)
    assert r.returncode == 0 and "markers" in r.stdout, r.stderr
