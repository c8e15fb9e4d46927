"""The viewer server under bad requests and load: every error is a JSON reply with its status,
idle and half-sent connections are closed, connections are bounded, a video renders outside
the scene's lock, and after a loopback load test (about 10 s; $SPHEREBODY_LOAD_S under
``make fuzz``) the server still answers."""

from __future__ import annotations

import http.client
import json
import os
import socket
import threading
import time

import pytest

import spherebody.animate
from conftest import corpus_dir
from spherebody.takes import Take, on_body
from spherebody.viewer import ViewServer, scene_of

CAM = {"eye": [4.0, 1.0, 1.5], "target": [0.0, 0.0, 1.0], "fov_deg": 35}


@pytest.fixture(scope="module")
def take(body):
    t = on_body(corpus_dir() / "bvh" / "pirouette.bvh", body)
    return Take(t.name, t.body, t.rotations_wxyz[100:110], t.translations[100:110], t.frame_time_s)


@pytest.fixture()
def server(take):
    s = ViewServer(scene_of([take]), idle_s=0.5, max_connections=8).start()
    yield s
    s.close()


def request(server, method, path, body=None, timeout=30):
    c = http.client.HTTPConnection("127.0.0.1", server.port, timeout=timeout)
    data = body if isinstance(body, (bytes, type(None))) else json.dumps(body).encode()
    c.request(method, path, body=data, headers={"Host": f"127.0.0.1:{server.port}", "X-Spherebody-Token": server.token})
    r = c.getresponse()
    out = r.status, r.read()
    c.close()
    return out


@pytest.mark.parametrize("payload, message", [
    (b"[" * 20000 + b"]" * 20000, "nested more than"),
    (b'{"camera": {"eye": [1, 0, 0], "target": [0, 0, 0]}, "width": 1e400}', "width: expected a number of pixels"),
    ({"camera": CAM, "mode": "crayon"}, "mode"),
    ({"camera": {**CAM, "eye": CAM["target"]}}, "eye"),
    ({"camera": {**CAM, "fov_deg": 0}}, "field of view"),
    (b'{"camera": {"eye": [NaN, 0, 1], "target": [0, 0, 1], "fov_deg": 30}}', "eye"),
    ({"camera": CAM, "width": "wide"}, "width"),
    ({"camera": CAM, "body": 7}, "body 7"),
])
def test_every_bad_video_request_gets_a_json_error(server, payload, message):
    status, data = request(server, "POST", "/api/video", payload)
    assert status == 400, data
    assert message in json.loads(data)["error"]


def test_a_half_sent_request_is_closed_when_idle(server):
    s = socket.create_connection(("127.0.0.1", server.port), timeout=5)
    s.sendall(b"GET /api/scene HTTP/1.1\r\nHost: 127.0.0.1\r\n")  # never finished
    assert s.recv(1024) == b""  # the server closed it (idle_s = 0.5) rather than waiting on
    s.close()
    assert request(server, "GET", "/api/scene")[0] == 200


def test_connections_are_bounded(take):
    server = ViewServer(scene_of([take]), idle_s=5, max_connections=8).start()
    held = [socket.create_connection(("127.0.0.1", server.port), timeout=5) for _ in range(8)]
    for s in held:  # each is being served once it has an answer
        s.sendall(f"GET /api/scene HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Spherebody-Token: {server.token}\r\n\r\n".encode())
        assert s.recv(12) == b"HTTP/1.1 200"
    extra = socket.create_connection(("127.0.0.1", server.port), timeout=5)
    extra.sendall(f"GET /api/scene HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Spherebody-Token: {server.token}\r\n\r\n".encode())
    reply = extra.recv(4096)
    assert reply.startswith(b"HTTP/1.1 503") and b"busy" in reply
    for s in held + [extra]:
        s.close()
    deadline = time.monotonic() + 10
    while request(server, "GET", "/api/scene")[0] != 200:  # the slots come back as they close
        assert time.monotonic() < deadline
        time.sleep(0.1)
    server.close()


def test_a_video_renders_outside_the_scene_lock(server, monkeypatch):
    entered, release = threading.Event(), threading.Event()
    real = spherebody.animate.render_video

    def held_render(*args, **kwargs):
        entered.set()
        release.wait(30)
        return real(*args, **kwargs)

    monkeypatch.setattr(spherebody.animate, "render_video", held_render)
    result = {}
    t = threading.Thread(target=lambda: result.setdefault("video", request(server, "POST", "/api/video", {"camera": CAM, "width": 64, "height": 48})))
    t.start()
    assert entered.wait(30)
    # The render is in progress: the scene and a change of it still answer, and at once.
    assert request(server, "GET", "/api/scene", timeout=5)[0] == 200
    assert request(server, "POST", "/api/window", {"body": 0, "segments": None}, timeout=5)[0] == 200
    release.set()
    t.join(60)
    assert result["video"][0] == 200


def test_still_answers_after_a_loopback_load(server):
    seconds = float(os.environ.get("SPHEREBODY_LOAD_S", "10"))
    stop = time.monotonic() + seconds
    counts = {"ok": 0, "refused": 0, "dropped": 0}
    lock = threading.Lock()
    bad = [b"[" * 5000, b"{", b'{"body": 99}', b"\xff\xfe", b'{"segments": 5}']

    def hammer(k: int) -> None:
        i = 0
        while time.monotonic() < stop:
            i += 1
            try:
                if i % 7 == 0:  # a half-sent request left to the idle timeout
                    s = socket.create_connection(("127.0.0.1", server.port), timeout=5)
                    s.sendall(b"POST /api/window HTTP/1.1\r\nContent-Length: 100\r\n\r\n{")
                    s.close()
                    continue
                path, body = ("/api/window", bad[i % len(bad)]) if i % 2 else ("/api/scene", None)
                status, _ = request(server, "POST" if body else "GET", path, body, timeout=10)
                with lock:
                    counts["ok" if status in (200, 400) else "refused"] += 1
                assert status in (200, 400, 503), status
            except (ConnectionError, socket.timeout, http.client.RemoteDisconnected):
                with lock:
                    counts["dropped"] += 1

    threads = [threading.Thread(target=hammer, args=(k,)) for k in range(12)]
    [t.start() for t in threads]
    [t.join(seconds + 60) for t in threads]
    assert counts["ok"] > 0
    deadline = time.monotonic() + 10
    while request(server, "GET", "/api/scene")[0] != 200:
        assert time.monotonic() < deadline
        time.sleep(0.1)
