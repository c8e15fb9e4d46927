"""spherebody's errors are also the standard exceptions they are kinds of, keep their message
as written, and survive pickling (Dask sends them between processes)."""

from __future__ import annotations

import pickle

import pytest

import spherebody as sb


def test_errors_are_standard_exceptions_too(body, tmp_path):
    with pytest.raises(KeyError) as e:
        body.segment_index("tail")
    assert isinstance(e.value, sb.UnknownNameError) and str(e.value).startswith("unknown segment 'tail'")
    with pytest.raises(OSError) as e:
        sb.Body.load(tmp_path / "missing.json")
    assert isinstance(e.value, sb.FileError) and "missing.json" in str(e.value)
    (tmp_path / "bad.json").write_text("{")
    with pytest.raises(ValueError) as e:
        sb.Body.load(tmp_path / "bad.json")
    assert isinstance(e.value, sb.ParseError)
    with pytest.raises(ValueError) as e:
        sb.Camera.look_at([0, 0, 0], [0, 0, 0], width=8, height=8, fov_deg=30)
    assert isinstance(e.value, sb.ArgumentError)
    for cls in (sb.Error, sb.ModelError, sb.ParseError, sb.UnknownNameError, sb.PoseError, sb.ArgumentError, sb.FileError):
        assert issubclass(cls, sb.Error) and cls.__module__ == "spherebody" and sb._core.__dict__[cls.__name__] is cls
        again = pickle.loads(pickle.dumps(cls("where: what")))
        assert type(again) is cls and str(again) == "where: what"
