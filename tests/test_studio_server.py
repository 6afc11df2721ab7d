"""The studio's server without a browser: its API, its files, and its security rules."""

from __future__ import annotations

import copy
import inspect
import json
import os
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("starlette")
pytest.importorskip("httpx")

with warnings.catch_warnings():  # newer starlette prefers httpx2; httpx still works
    warnings.simplefilter("ignore", DeprecationWarning)
    from starlette.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from inbetweener.core.align import align
from inbetweener.studio.app import create_app
from inbetweener.studio.security import PathError, allowed_hosts, confined
from inbetweener.studio.workspace import Workspace

EXAMPLES = Path(__file__).parent.parent / "examples"
BASE = "http://127.0.0.1:8123"
ORIGIN = {"Origin": BASE}
WS_HEADERS = {"Origin": BASE, "Host": "127.0.0.1:8123"}  # the test client names no host


def client_for(scene: Path | None, root: Path | None = None) -> TestClient:
    ws = Workspace.for_scene(scene) if root is None else Workspace(root)
    app = create_app(ws, hosts=allowed_hosts("127.0.0.1", 8123))
    return TestClient(app, base_url=BASE)


@pytest.fixture
def wave(tmp_path: Path) -> Path:
    path = tmp_path / "wave.json"
    path.write_text((EXAMPLES / "wave.json").read_text())
    return path


@pytest.fixture
def client(wave: Path) -> TestClient:
    return client_for(wave)


def doc_of(client: TestClient) -> dict[str, Any]:
    out: dict[str, Any] = client.get("/api/session").json()
    return out


# -- the API ---------------------------------------------------------------------------


def test_session_names_the_scene_and_the_generators(client: TestClient) -> None:
    s = doc_of(client)
    assert s["path"] == "wave.json" and s["revision"] and not s["example"]
    assert s["doc"]["layers"][0]["name"] == "pip"
    assert "analog" in s["methods"] and "mp4" in s["exports"]
    page = client.get("/")
    assert page.status_code == 200 and "function switches" in page.text.lower()
    assert "default-src 'self'" in page.headers["content-security-policy"]


def test_without_a_scene_the_example_opens_and_save_asks_for_a_name(tmp_path: Path) -> None:
    c = client_for(None, root=tmp_path)
    s = doc_of(c)
    assert s["example"] and s["path"] is None and s["doc"]["layers"]
    r = c.post("/api/save", json={"doc": s["doc"]}, headers=ORIGIN)
    assert r.status_code == 400 and "give a name" in r.json()["error"]["message"]
    r = c.post("/api/save", json={"doc": s["doc"], "path": "mine.json"}, headers=ORIGIN)
    assert r.status_code == 200, r.text
    assert json.loads((tmp_path / "mine.json").read_text()) == s["doc"]


def test_preview_counts_frames_and_keys(client: TestClient) -> None:
    doc = doc_of(client)["doc"]
    r = client.post(
        "/api/preview", json={"doc": doc, "frames": [0, 5], "ticks": [0, 1]}, headers=ORIGIN
    )
    out = r.json()
    assert out["frame_count"] == 35 and 0 in out["keys"] and "error" not in out
    assert set(out["frames"]) == {"0", "5"}
    layer = out["frames"]["5"]["layers"][0]
    assert len(layer["counts"]) == len(layer["stroke_style"]) == len(layer["closed"])
    assert {t["path"] for t in out["ticks"]} >= {"head_0", "feet_0"}
    more = client.post("/api/frames", json={"token": out["token"], "frames": [34]}, headers=ORIGIN)
    assert set(more.json()["frames"]) == {"34"}
    gone = client.post("/api/frames", json={"token": "nope", "frames": [1]}, headers=ORIGIN)
    assert gone.status_code == 410


def test_preview_locates_mismatched_keys_and_offers_to_align(client: TestClient) -> None:
    doc = doc_of(client)["doc"]
    doc["drawings"]["up_left"]["points"].insert(3, [300, 200, "smooth"])
    out = client.post("/api/preview", json={"doc": doc, "frames": [0]}, headers=ORIGIN).json()
    err = out["error"]
    assert err["kind"] == "mismatch" and err["loc"] == ["layers", 0, "shots", 1, "keys", 1]
    a, b = doc["drawings"]["down"], doc["drawings"]["up_left"]
    r = client.post(
        "/api/align",
        json={"a": a["points"], "b": b["points"], "a_closed": a["closed"], "b_closed": b["closed"]},
        headers=ORIGIN,
    ).json()
    assert len(r["a"]) == len(r["b"]) >= len(b["points"])


@pytest.mark.skipif(
    "pairs" not in inspect.signature(align).parameters,
    reason="core.align.align has no pairs= yet (added on another branch)",
)
def test_align_with_named_pairs(client: TestClient) -> None:
    a = [[0, 0, "start"], [10, 5, "smooth"], [20, 0, "end"]]
    b = [[0, 0, "start"], [5, 5, "smooth"], [12, 6, "smooth"], [20, 0, "end"]]
    r = client.post("/api/align", json={"a": a, "b": b, "pairs": [[1, 2]]}, headers=ORIGIN)
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["a_index"][1] == out["b_index"][2]


def test_preview_locates_a_point_that_does_not_exist(client: TestClient) -> None:
    doc = doc_of(client)["doc"]
    doc["layers"][0]["shots"][1]["parts"][0]["tip"] = 99
    err = client.post("/api/preview", json={"doc": doc}, headers=ORIGIN).json()["error"]
    assert err["loc"] == ["layers", 0, "shots", 1, "parts", 0, "tip"]
    assert err["point"] == 99 and "64 points" in err["message"]


def test_smooth_draws_a_stroke_still_being_drawn(client: TestClient) -> None:
    rows = [[0, 0, "start"], [50, 30, "smooth"], [100, 0, "smooth"]]
    out = client.post("/api/smooth", json={"points": rows}, headers=ORIGIN).json()
    assert out["lines"]["counts"] and out["lines"]["counts"][0] > 3
    assert "still open" in out["note"]
    bad = client.post(
        "/api/smooth", json={"points": [[0, 0, "smooth"], [1, 1, "end"]]}, headers=ORIGIN
    )
    assert "point 0" in bad.json()["problem"]


def test_save_checks_the_revision(client: TestClient, wave: Path) -> None:
    s = doc_of(client)
    doc = s["doc"]
    doc["canvas"]["fps"] = 24
    first = client.post(
        "/api/save",
        json={"doc": doc, "path": "wave.json", "revision": s["revision"]},
        headers=ORIGIN,
    )
    assert first.status_code == 200
    assert '[150.0, 148.0, "start"],\n' in wave.read_text()  # one point per line
    # Another tab, still holding the first revision, is refused …
    stale = client.post(
        "/api/save", json={"doc": s["doc"], "path": "wave.json", "revision": s["revision"]},
        headers=ORIGIN,
    )  # fmt: skip
    assert stale.status_code == 409 and stale.json()["error"]["kind"] == "conflict"
    assert json.loads(wave.read_text())["canvas"]["fps"] == 24
    # … unless it asks to overwrite.
    forced = client.post(
        "/api/save",
        json={"doc": s["doc"], "path": "wave.json", "revision": s["revision"], "force": True},
        headers=ORIGIN,
    )
    assert forced.status_code == 200


def test_journal_survives_a_restart_and_a_save_clears_it(wave: Path) -> None:
    c = client_for(wave)
    doc = doc_of(c)["doc"]
    doc["canvas"]["background"] = "#000000"
    r = c.put("/api/journal", json={"doc": doc, "tab": "t1"}, headers=ORIGIN)
    assert r.status_code == 200 and not r.json()["other_tab"]
    assert c.put("/api/journal", json={"doc": doc, "tab": "t2"}, headers=ORIGIN).json()["other_tab"]
    again = client_for(wave)  # a new server on the same scene
    s = doc_of(again)
    assert s["journal"] is not None
    assert again.get("/api/journal").json()["doc"] == doc
    saved = again.post(
        "/api/save",
        json={"doc": doc, "path": "wave.json", "revision": s["revision"]},
        headers=ORIGIN,
    )
    assert saved.status_code == 200
    assert doc_of(again)["journal"] is None
    assert not list(wave.parent.glob(".*journal*"))


def test_export_renders_a_gif_with_progress(client: TestClient, wave: Path) -> None:
    doc = doc_of(client)["doc"]
    doc["canvas"].update(width=96, height=72)
    for layer in doc["layers"]:
        layer["shots"] = layer["shots"][:1]
    job = client.post(
        "/api/export", json={"doc": doc, "writer": "gif", "output": "out.gif"}, headers=ORIGIN
    ).json()
    for _ in range(200):
        job = client.get(f"/api/jobs/{job['id']}").json()
        if job["state"] != "running":
            break
        time.sleep(0.05)
    assert job["state"] == "done", job
    assert job["done"] == job["total"] == 4
    assert (wave.parent / "out.gif").stat().st_size > 0
    bad = client.post(
        "/api/export", json={"doc": doc, "writer": "gif", "output": "out.mp4"}, headers=ORIGIN
    )
    assert bad.status_code == 400


def test_contact_sheet_is_a_png(client: TestClient) -> None:
    doc = doc_of(client)["doc"]
    r = client.post("/api/sheet", json={"doc": doc}, headers=ORIGIN)
    assert r.status_code == 200 and r.content[:8] == b"\x89PNG\r\n\x1a\n"


def test_live_socket_draws_an_analog_figure(tmp_path: Path) -> None:
    doc = {
        "format": "inbetweener/scene", "version": 2,
        "layers": [{"name": "q", "shots": [{"kind": "analog", "figure": "obaq", "frames": 4}]}],
    }  # fmt: skip
    c = client_for(None, root=tmp_path)
    pots = c.post("/api/pots", json={"doc": doc, "layer": 0, "shot": 0}, headers=ORIGIN).json()
    name = pots["pots"][0]["name"]
    assert pots["values"] == {}
    obaq = json.loads((EXAMPLES / "obaq.json").read_text())
    at = c.post(
        "/api/pots", json={"doc": obaq, "layer": 0, "shot": 0, "frame": 4}, headers=ORIGIN
    ).json()["values"]
    assert 0 < at["wave"] < 1  # eased between its keys at frames 0 and 8, as rendered
    with c.websocket_connect("/ws/live", headers=WS_HEADERS) as ws:
        ws.send_text(json.dumps({"id": 1, "kind": "analog", "layer": 0, "shot": 0, "doc": doc,
                                 "values": {name: pots["pots"][0]["high"]}}))  # fmt: skip
        data = ws.receive_bytes()
        n = int.from_bytes(data[:4], "little")
        reply = json.loads(data[4 : 4 + n])
        assert reply["id"] == 1 and reply["layer"]["counts"]
        assert len(data) - 4 - n == 8 * sum(reply["layer"]["counts"])  # float32 x, y
        ws.send_text(json.dumps({"id": 2, "kind": "analog", "layer": 0, "shot": 5, "values": {}}))
        assert "no such shot" in json.loads(ws.receive_text())["error"]["message"]


def test_figure_expressions_are_never_evaluated_as_code(client: TestClient, tmp_path: Path) -> None:
    marker = tmp_path / "pwned"
    doc = {
        "format": "inbetweener/scene", "version": 2,
        "figures": {"evil": {"name": "evil", "pots": {}, "curves": [
            {"name": "c", "kind": "circle",
             "params": {"r": f"__import__('os').system('touch {marker}')"}}]}},
        "layers": [{"name": "q", "shots": [{"kind": "analog", "figure": "evil", "frames": 2}]}],
    }  # fmt: skip
    out = client.post("/api/preview", json={"doc": doc}, headers=ORIGIN).json()
    assert "error" in out
    assert not marker.exists()


# -- security ----------------------------------------------------------------------------


def test_foreign_host_is_refused_even_for_reading(client: TestClient) -> None:
    r = client.get("/api/session", headers={"Host": "evil.example:8123"})
    assert r.status_code == 421 and "doc" not in r.text
    assert client.get("/", headers={"Host": "attacker.test"}).status_code == 421
    assert client.get("/api/session", headers={"Host": "localhost:8123"}).status_code == 200
    with (
        pytest.raises(WebSocketDisconnect),
        client.websocket_connect(
            "/ws/live", headers={"Host": "evil.example:8123", "Origin": "http://evil.example:8123"}
        ) as ws,
    ):
        ws.receive_text()


def test_mutating_requests_need_our_origin(client: TestClient) -> None:
    doc = doc_of(client)["doc"]
    body = {"doc": doc, "path": "wave.json", "force": True}
    assert client.post("/api/save", json=body).status_code == 403  # no Origin
    evil = client.post("/api/save", json=body, headers={"Origin": "http://evil.example"})
    assert evil.status_code == 403 and "foreign origin" in evil.json()["error"]["message"]
    other_port = client.post("/api/save", json=body, headers={"Origin": "http://127.0.0.1:9999"})
    assert other_port.status_code == 403
    assert client.put("/api/journal", json={"doc": doc, "tab": "x"}).status_code == 403
    assert client.delete("/api/journal").status_code == 403
    with (
        pytest.raises(WebSocketDisconnect),
        client.websocket_connect(
            "/ws/live", headers={**WS_HEADERS, "Origin": "http://evil.example"}
        ) as ws,
    ):
        ws.receive_text()
    assert client.post("/api/save", json=body, headers=ORIGIN).status_code == 200


@pytest.mark.parametrize(
    "path", ["../outside.json", "/etc/passwd.json", "sub/../../x.json", "a\x00b.json", "."]
)
def test_paths_outside_the_folder_are_refused(client: TestClient, path: str) -> None:
    doc = doc_of(client)["doc"]
    r = client.post("/api/save", json={"doc": doc, "path": path, "force": True}, headers=ORIGIN)
    assert r.status_code == 400
    o = client.post("/api/open", json={"path": path}, headers=ORIGIN)
    assert o.status_code == 400
    e = client.post(
        "/api/export", json={"doc": doc, "writer": "gif", "output": path}, headers=ORIGIN
    )
    assert e.status_code == 400


def test_symlinks_that_leave_the_folder_are_refused(tmp_path: Path) -> None:
    inside = tmp_path / "work"
    outside = tmp_path / "secret"
    inside.mkdir()
    outside.mkdir()
    (outside / "s.json").write_text("{}")
    os.symlink(outside, inside / "link")
    os.symlink(outside / "s.json", inside / "s.json")
    for rel in ("link/s.json", "s.json", "link/new.json"):
        with pytest.raises(PathError):
            confined(inside, rel)
    c = client_for(None, root=inside)
    r = c.post("/api/open", json={"path": "s.json"}, headers=ORIGIN)
    assert r.status_code == 400 and "outside" in r.json()["error"]["message"]
    assert confined(inside, "fine.json") == inside.resolve() / "fine.json"


def test_oversized_bodies_are_refused(client: TestClient) -> None:
    big = b'{"points": [' + b'[1, 2, "smooth"],' * 1_200_000 + b'[1, 2, "end"]]}'
    r = client.post(
        "/api/smooth", content=big, headers={**ORIGIN, "Content-Type": "application/json"}
    )
    assert r.status_code == 413

    def chunks() -> Any:
        for _ in range(20):
            yield b" " * (1024 * 1024)

    r = client.post(
        "/api/smooth", content=chunks(), headers={**ORIGIN, "Content-Type": "application/json"}
    )
    assert r.status_code == 413


def test_the_package_is_never_written(tmp_path: Path) -> None:
    from importlib import resources

    examples = Path(str(resources.files("inbetweener").joinpath("data/examples")))
    before = (examples / "wave.json").read_bytes()
    c = client_for(None, root=examples)
    doc = copy.deepcopy(doc_of(c)["doc"])
    r = c.post("/api/save", json={"doc": doc, "path": "wave.json", "force": True}, headers=ORIGIN)
    assert r.status_code == 400 and "package" in r.json()["error"]["message"]
    assert (examples / "wave.json").read_bytes() == before


def test_the_command_is_registered_and_light() -> None:
    import click

    from inbetweener.cli import main

    assert "studio" in main.list_commands(click.Context(main))
    assert main.get_command(click.Context(main), "studio") is not None
    import subprocess
    import sys

    code = (
        "import sys, inbetweener.cli; print('starlette' in sys.modules or 'uvicorn' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_a_slider_sweep_draws_what_the_figure_draws() -> None:
    from inbetweener.studio.live import LiveFigures

    doc = json.loads((EXAMPLES / "obaq.json").read_text())
    live = LiveFigures()
    values = {"wave": 0.25, "look": -0.5}
    direct = live._analog(doc, 0, 0, values)
    live._analog(doc, 0, 0, {**values, "sweep": "wave"})  # starts the sweep of "wave"
    for _ in range(100):
        if live._sweeps and None not in live._sweeps.values():
            break
        time.sleep(0.05)
    swept = live._analog(doc, 0, 0, {**values, "sweep": "wave"})
    assert np.allclose(swept.drawing.points, direct.drawing.points, atol=1e-9)
    assert swept.styles == direct.styles and swept.drawing.closed == direct.drawing.closed
