"""Every input that once broke spherebody (``../shared/repro``, see its README), each through
the command that broke, now a one-line error or the right answer; and the cases found by other
means (array order, read-only outputs, thread counts, nesting, signals, left-overs, modes)."""

from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import spherebody as sb
from conftest import cli, corpus_dir, one_line_error
from spherebody._core import check_c3d
from spherebody._files import read_json, temp_beside

REPRO = corpus_dir().parent / "repro"


def test_the_repro_folder_is_there():
    assert len(list(REPRO.glob("*"))) >= 12, REPRO


def test_asf_dof_ending_in_a_multibyte_character():
    r = cli("capture", corpus_dir() / "asfamc" / "pirouette.amc", "--asf", REPRO / "asf_dof_multibyte_panic.asf")
    one_line_error(r, "asf_dof_multibyte_panic.asf:31", "dof 'é'")
    with pytest.raises(sb.ParseError):  # not a PanicException, which `except Exception` misses
        sb.Animation.load_asf_amc(REPRO / "asf_dof_multibyte_panic.asf", corpus_dir() / "asfamc" / "pirouette.amc")


def test_a_skeleton_with_a_kilometre_bone(tmp_path):
    r = cli("animate", REPRO / "skeleton_body_oom.bvh", "--skeleton", "-o", tmp_path / "x.mp4", timeout=60)
    one_line_error(r, "joint 'Hips'", "check the file's units")
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("name, words", [
    ("ply_empty_element_hang.ply", ["encloses no volume"]),  # read at once: the empty element takes no room
    ("ply_empty_element_hang_u64.ply", ["encloses no volume"]),
    ("ply_fractional_index.ply", [":18: face 0: vertex index 0.9"]),
    ("ply_nan_index.ply", [":18: face 0: vertex index NaN"]),
    ("ply_negative_index.ply", [":18: face 0: vertex index -1"]),
])
def test_ply_files_that_hung_or_lied(tmp_path, name, words):
    r = cli("fit", REPRO / name, "--spheres", "4", "-o", tmp_path / "o.json", timeout=60)
    one_line_error(r, name, *words)
    assert not (tmp_path / "o.json").exists()


def test_a_ply_element_larger_than_its_file_is_refused_at_once(tmp_path):
    p = tmp_path / "big.ply"
    p.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 4294967295\nproperty float x\nproperty float y\nproperty float z\nend_header\n" + bytes(64))
    one_line_error(cli("fit", p, "--spheres", "4", "-o", tmp_path / "o.json", timeout=60), "more than the rest of the file can hold")


@pytest.mark.parametrize("name, words", [
    ("c3d_abort_1_rc139.c3d", ["byte 650", "parameter 'UNITS'"]),
    ("c3d_abort_2_rc139.c3d", ["record 'RATE'", "outside the parameter section"]),
    ("c3d_slow.c3d", ["not a readable C3D file"]),
    ("c3d_unclean_1_ZeroDivisionError.c3d", ["POINT:RATE 0"]),
])
def test_c3d_files_that_crashed_or_ate_memory(name, words):
    r = cli("capture", REPRO / name, timeout=60)
    one_line_error(r, name, *words)


def test_the_c3d_reader_runs_where_a_crash_cannot_reach_the_caller(monkeypatch, tmp_path):
    from spherebody import markers

    # A file that passes the core's check but whose reader dies: the child's death is an error.
    monkeypatch.setattr(markers, "_MEMORY_PER_BYTE", 0)
    monkeypatch.setattr(markers, "_BASE_MEMORY", 32 << 20)  # too little for Python itself
    with pytest.raises(sb.ParseError, match="not a readable C3D file"):
        markers.load_c3d(corpus_dir() / "c3d" / "Vicon.c3d")


def test_c3d_with_no_points_and_capture_o():
    c3d = corpus_dir() / "c3d" / "Vicon.c3d"
    data = bytearray(c3d.read_bytes())
    data[2:4] = (0).to_bytes(2, "little")  # the header's point count, and POINT:USED below
    with pytest.raises(sb.ParseError, match="no 3D points"):
        check_c3d(bytes(data).replace(b"USED", b"USEX"), "zero.c3d")
    r = cli("capture", c3d, "-o", "never.json")
    one_line_error(r, "holds marker trajectories")
    assert not Path("never.json").exists()


def test_model_direction_1e308_round_trips(tmp_path):
    b = sb.Body.load(REPRO / "model_direction_1e308_roundtrip.json")
    b.save(tmp_path / "m.json")  # the direction [1, 0, 1e308] was saved as [0, 0, 0] ...
    sb.Body.load(tmp_path / "m.json").save(tmp_path / "again.json")  # ... which loading refused
    assert (tmp_path / "m.json").read_bytes() == (tmp_path / "again.json").read_bytes()


def test_fortran_ordered_arrays_are_read_in_their_logical_order(body):
    rng = np.random.default_rng(4)
    q = rng.normal(size=(6, body.n_joints, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    t = np.zeros((6, body.n_joints, 3))
    t[:, 0] = rng.normal(size=(6, 3))
    c, f = body.forward_batch(q, translations=t), body.forward_batch(np.asfortranarray(q), translations=np.asfortranarray(t))
    assert np.array_equal(c.spheres, f.spheres)
    cam = sb.Camera.look_at([4, 0, 1], [0, 0, 1], width=64, height=48, fov_deg=40)
    assert np.array_equal(sb.render_frames(c.spheres, cam, body=body), sb.render_frames(np.asfortranarray(c.spheres), cam, body=body))
    a, b = sb.contacts_over_motion(body, q), sb.contacts_over_motion(body, np.asfortranarray(q))
    assert a.json() == b.json() and a.n_frames == 6


def test_read_only_outputs_and_huge_thread_counts(body):
    q = np.tile([1.0, 0, 0, 0], (5, body.n_joints, 1))
    r = body.forward_batch(q)
    frozen = np.zeros_like(r.world_from_segment)
    frozen.flags.writeable = False
    with pytest.raises(sb.ArgumentError, match="not writeable"):
        body.forward_batch(q, out=(frozen, np.zeros_like(r.spheres)))
    cam = sb.Camera.look_at([4, 0, 1], [0, 0, 1], width=32, height=24, fov_deg=40)
    img = np.zeros((24, 32, 4), np.uint8)
    img.flags.writeable = False
    with pytest.raises(sb.ArgumentError, match="not writeable"):
        sb.render(r.spheres[0], cam, out=img)
    t0 = time.perf_counter()
    big = body.forward_batch(np.tile(q, (40, 1, 1)), threads=10**4)
    assert np.array_equal(big.spheres[:5], r.spheres) and time.perf_counter() - t0 < 20  # was 40 s: capped
    with pytest.raises(sb.ArgumentError, match="at most"):
        sb.Camera.look_at([4, 0, 1], [0, 0, 1], width=16384, height=16384, fov_deg=40)
    with pytest.raises(sb.ArgumentError, match="at most 2000000 frames"):
        body.random_rotations(10**12)
    big_cam = sb.Camera.look_at([4, 0, 1], [0, 0, 1], width=8192, height=8192, fov_deg=40)
    with pytest.raises(sb.ArgumentError, match="render fewer frames at a time"):
        sb.render_frames(np.repeat(r.spheres, 8, 0), big_cam, body=body)


def test_deep_json_bad_bytes_and_wrong_types_are_one_line(tmp_path):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 100_000 + "]" * 100_000)
    for args in (("render", "--camera", deep), ("contacts", deep), ("render", deep)):
        one_line_error(cli(*args, "-o", tmp_path / "r.png") if args[0] == "render" else cli(*args), "deep.json")
    bad = tmp_path / "cam.json"
    bad.write_bytes(b'{"format": "spherebody.camera", "version": 1, "fov_deg": \xff}')
    one_line_error(cli("render", "--camera", bad, "-o", tmp_path / "r.png"), "cam.json:1: not UTF-8")
    bad.write_text(json.dumps({"format": "spherebody.camera", "version": 1, "look_at": {"eye": [3, 0, 1], "target": [0, 0, 1]}, "fov_deg": "wide"}))
    one_line_error(cli("render", "--camera", bad, "-o", tmp_path / "r.png"), "fov_deg: expected a number")
    with pytest.raises(sb.ParseError, match="nested more than"):
        read_json(deep)


def test_a_20000_joint_bvh_is_refused_quickly(tmp_path):
    p = tmp_path / "deep.bvh"
    n = 20_000
    text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
    text += "".join(f"JOINT j{k}\n{{\nOFFSET 0 0 1\nCHANNELS 3 Zrotation Xrotation Yrotation\n" for k in range(1, n))
    text += "}\n" * n + "MOTION\nFrames: 1\nFrame Time: 0.1\n" + " 0" * (3 * n) + "\n"
    p.write_text(text)
    r = cli("capture", p, timeout=60)
    one_line_error(r, "more than 1000 joints")


def test_a_non_planar_polygon_is_refused(tmp_path):
    env = tmp_path / "env.json"
    env.write_text(json.dumps({"format": "spherebody.environment", "version": 1, "polygons": [
        {"name": "warped", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0.3], [0, 1, 0]]}]}))
    with pytest.raises(sb.ParseError, match=r"polygons\[0\].*'warped': vertex \d is 0\.\d+ m off the plane"):
        sb.Environment.load(env)


def test_ctrl_c_and_sigterm_leave_one_line_and_no_temporary_files(tmp_path):
    take = corpus_dir() / "bvh" / "cmu_01_01.bvh"
    out = tmp_path / "long.mp4"
    for sig, status, word in ((signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")):
        p = subprocess.Popen([sys.executable, "-m", "spherebody.cli", "animate", str(take), "--slow", "8", "-o", str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 60
        while not list(tmp_path.glob(".long.mp4.*.tmp.mp4")):  # the video has started
            assert time.monotonic() < deadline and p.poll() is None, p.communicate()
            time.sleep(0.05)
        p.send_signal(sig)
        _, err = p.communicate(timeout=60)
        assert p.returncode == status and err.strip().splitlines() == [f"spherebody: {word}"], err
        assert list(tmp_path.iterdir()) == []


def test_a_killed_writers_temporary_file_is_removed_by_the_next_run(tmp_path):
    take = corpus_dir() / "bvh" / "cmu_01_01.bvh"
    p = subprocess.Popen([sys.executable, "-m", "spherebody.cli", "animate", str(take), "--slow", "8", "-o", str(tmp_path / "v.mp4")],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while not list(tmp_path.glob(".v.mp4.*.tmp.mp4")):
        assert time.monotonic() < deadline and p.poll() is None
        time.sleep(0.05)
    p.kill()
    p.wait()
    assert list(tmp_path.glob(".v.mp4.*.tmp.mp4"))  # kill -9 leaves it ...
    temp_beside(tmp_path / "v.mp4", ".tmp.mp4").unlink()  # ... and the next write beside it removes it
    assert list(tmp_path.iterdir()) == []


def test_outputs_have_an_ordinary_files_mode(tmp_path, body):
    from spherebody.animate import render_video

    umask = os.umask(0o022)
    try:
        q = np.tile([1.0, 0, 0, 0], (4, body.n_joints, 1))
        render_video(body, q, 1 / 30, tmp_path / "v.mp4", progress=False)
        r = cli("render", "-o", tmp_path / "p.png")
        assert r.returncode == 0
    finally:
        os.umask(umask)
    modes = {f.name: stat.S_IMODE(f.stat().st_mode) for f in tmp_path.iterdir()}
    assert modes == {"v.mp4": 0o644, "v.contacts.txt": 0o644, "p.png": 0o644}, modes


def test_export_html_with_no_motion_and_takes_with_no_contacts(tmp_path):
    r = cli("export-html", "-o", tmp_path / "rest.html")  # no motion: the body at rest
    assert r.returncode == 0 and (tmp_path / "rest.html").stat().st_size > 10_000, r.stderr
    still = tmp_path / "still.json"  # three frames at rest: no contact anywhere
    still.write_text(json.dumps({"format": "spherebody.motion", "version": 1, "frame_time_s": 0.1, "joints": [], "rotations_wxyz": [[], [], []]}))
    assert "no contacts" in cli("contacts", still).stdout
    r = cli("export-html", still, "-o", tmp_path / "still.html")
    assert r.returncode == 0 and "3 frames" in r.stdout, r.stderr


def test_capture_o_memory_goes_with_the_output_not_many_times_it(tmp_path):
    # The repro was a 200 MB BVH peaking at 3.9 GB; here 20 MB of the CMU take repeated. Before
    # the chunked retargeting this peaked near 17x its output, now about 7x (plus Python's base).
    head, motion = (corpus_dir() / "bvh" / "cmu_01_01.bvh").read_text().split("MOTION\n", 1)
    lines = motion.splitlines()
    frames = [l for l in lines[2:] if l.strip()]
    reps = 20_000_000 // sum(len(l) + 1 for l in frames) + 1
    big = tmp_path / "big.bvh"
    big.write_text(head + f"MOTION\nFrames: {reps * len(frames)}\n{lines[1]}\n" + ("\n".join(frames) + "\n") * reps)
    out = tmp_path / "big.json"
    probe = ("import resource, subprocess, sys; r = subprocess.run([sys.executable, '-m', 'spherebody.cli', 'capture', sys.argv[1], '-o', sys.argv[2]], "
             "capture_output=True); print(r.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    r = subprocess.run([sys.executable, "-c", probe, str(big), str(out)], capture_output=True, text=True, timeout=300)
    code, peak_kb = map(int, r.stdout.split())
    assert code == 0 and out.is_file(), r.stderr
    out_mb, peak_mb = out.stat().st_size / 1e6, peak_kb / 1e3
    assert peak_mb < 250 + 10 * out_mb, (peak_mb, out_mb)
