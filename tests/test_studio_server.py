"""The studio's server without a browser: its API, its files, and its security rules."""

from __future__ import annotations

import copy
import inspect
import itertools
import json
import os
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

pytest.importorskip("starlette")
pytest.importorskip("httpx")

with warnings.catch_warnings():  # newer starlette prefers httpx2; httpx still works
    warnings.simplefilter("ignore", DeprecationWarning)
    from starlette.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from inbetweener.errors import InbetweenerError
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


def test_the_page_is_told_the_curve_of_a_scene_that_names_none(client: TestClient) -> None:
    from inbetweener.scene.model import SceneModel

    s = doc_of(client)
    assert "curve" not in s["doc"]  # wave.json names no curve: the model's default draws it
    assert s["default_curve"] == SceneModel.model_fields["curve"].default
    points = s["doc"]["drawings"]["up_left"]["points"]
    asked = client.post("/api/smooth", json={"points": points}, headers=ORIGIN).json()
    named = {"points": points, "method": s["default_curve"]}
    assert asked == client.post("/api/smooth", json=named, headers=ORIGIN).json()
    # The page falls back on what the server says, never on a name of its own.
    static = Path(inspect.getfile(create_app)).parent / "static" / "js"
    for js in static.glob("*.js"):
        for name in s["methods"]:
            assert f'|| "{name}"' not in js.read_text(), (js.name, name)


def test_the_shot_editor_is_given_the_shot_kinds_records_and_their_templates_load(
    client: TestClient,
) -> None:
    from inbetweener.records import SHOT_KINDS
    from inbetweener.scene import scene_from_json

    s = doc_of(client)
    assert list(s["shot_kinds"]) == list(SHOT_KINDS)
    for name, kind in s["shot_kinds"].items():
        assert kind["label"] == SHOT_KINDS[name].label
        if kind["template"] is None:
            continue
        text = json.dumps(kind["template"])
        shot = json.loads(text.replace("$drawing", "up_left").replace("$other", "up_right"))
        doc = copy.deepcopy(s["doc"])
        doc["layers"][0]["shots"].append(shot)
        if name == "type2":  # a new Type II shot waits for its first part, drawn on the page
            with pytest.raises(InbetweenerError, match=r"shots\[3\]\.parts: list should have"):
                scene_from_json(doc, source="s.json")
            continue
        scene = scene_from_json(doc, source="s.json")  # a new shot of the kind loads
        assert scene.frame_count >= 1
        r = client.post("/api/preview", json={"doc": doc, "frames": [0]}, headers=ORIGIN)
        assert r.status_code == 200 and "error" not in r.json(), (name, r.text[:300])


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
    body = {"doc": doc, "path": "wave.json", "tab": "t1", "seq": 1}
    r = c.put("/api/journal", json=body, headers=ORIGIN)
    assert r.status_code == 200 and not r.json()["other_tab"]
    assert c.put("/api/journal", json={**body, "tab": "t2"}, headers=ORIGIN).json()["other_tab"]
    again = client_for(wave)  # a new server on the same scene
    s = again.get("/api/session?tab=t1").json()
    assert s["journal"]["tab"] == "t1" and not s["journal"]["live"]  # its own, first
    got = again.get("/api/journal?path=wave.json&tab=t1").json()
    assert got["doc"] == doc
    saved = again.post(
        "/api/save",
        json={"doc": doc, "path": "wave.json", "revision": s["revision"], "tab": "t1"},
        headers=ORIGIN,
    )
    assert saved.status_code == 200
    # The saving tab's journal is gone; t2's (another tab's work) is kept, and now matches
    # the file, so it is offered to no one.
    assert [p.name for p in wave.parent.glob(".*journal*")] == [".wave.json.t2.studio-journal.json"]
    assert again.get("/api/session?tab=t1").json()["journal"] is None


def journal_put(c: TestClient, path: str | None, tab: str, doc: Any, seq: int = 1) -> Any:
    r = c.put(
        "/api/journal", json={"doc": doc, "path": path, "tab": tab, "seq": seq}, headers=ORIGIN
    )
    assert r.status_code == 200, r.text
    return r.json()


def test_journals_belong_to_the_file_and_tab_each_request_names(tmp_path: Path) -> None:
    """Issue 20's sequence at the API: B edits hop.json, C opens it, is offered B's edits,
    discards the offer (B's journal stays: B is still open), opens big.json; B's next
    autosave goes to hop.json's journal, and nothing is ever offered for big.json."""
    hop, big = tmp_path / "hop.json", tmp_path / "big.json"
    hop.write_text((EXAMPLES / "wave.json").read_text())
    big.write_text((EXAMPLES / "obaq.json").read_text())
    c = client_for(hop)
    b_doc = doc_of(c)["doc"]
    b_doc["canvas"]["fps"] = 6
    journal_put(c, "hop.json", "B", b_doc)
    offer = c.get("/api/session?tab=C").json()["journal"]
    assert offer == {**offer, "tab": "B", "live": True, "scene": "hop.json"}
    gone = c.delete("/api/journal?path=hop.json&tab=B&by=C", headers=ORIGIN)
    assert gone.status_code == 409 and "still open" in gone.json()["error"]["message"]
    assert json.loads((tmp_path / ".hop.json.B.studio-journal.json").read_text())["doc"] == b_doc
    opened = c.post("/api/open", json={"path": "big.json", "tab": "C"}, headers=ORIGIN).json()
    assert opened["path"] == "big.json" and opened["journal"] is None
    b_doc["canvas"]["fps"] = 8
    journal_put(c, "hop.json", "B", b_doc, seq=2)
    assert not list(tmp_path.glob(".big.json*"))
    assert c.get("/api/journal?path=hop.json&tab=B").json()["doc"]["canvas"]["fps"] == 8
    assert (
        c.post("/api/open", json={"path": "big.json", "tab": "C"}, headers=ORIGIN).json()["journal"]
        is None
    )
    # A tab may always discard its own journal; an orphan (its tab not heard from by this
    # server) is anyone's to discard.
    journal_put(c, "hop.json", "C", b_doc)
    assert c.delete("/api/journal?path=hop.json&tab=C&by=C", headers=ORIGIN).status_code == 200
    restarted = client_for(hop)
    assert restarted.get("/api/session?tab=C").json()["journal"]["live"] is False
    r = restarted.delete("/api/journal?path=hop.json&tab=B&by=C", headers=ORIGIN)
    assert r.status_code == 200
    assert not list(tmp_path.glob(".*journal*"))


def test_journal_patches_change_what_the_server_holds(wave: Path) -> None:
    c = client_for(wave)
    s = doc_of(c)
    doc = copy.deepcopy(s["doc"])
    head = {"path": "wave.json", "tab": "t", "revision": s["revision"]}
    # The first patch starts from the file as the page loaded it.
    ops = [["set", ["drawings", "down", "points", 2, 0], 1.5], ["set", ["canvas", "fps"], 6]]
    r = c.patch("/api/journal", json={**head, "base": None, "seq": 1, "ops": ops}, headers=ORIGIN)
    assert r.status_code == 200, r.text
    doc["drawings"]["down"]["points"][2][0] = 1.5
    doc["canvas"]["fps"] = 6
    assert c.get("/api/journal?path=wave.json&tab=t").json()["doc"] == doc
    # Then from the version the server acknowledged: splices, new keys, removed keys.
    ops = [
        ["splice", ["drawings", "down", "points"], 1, 1, [[9, 9, "smooth"], [8, 8, "corner"]]],
        ["set", ["drawings", "new"], {"points": []}],
        ["del", ["canvas", "background"]],
    ]
    r = c.patch("/api/journal", json={**head, "base": 1, "seq": 2, "ops": ops}, headers=ORIGIN)
    assert r.status_code == 200, r.text
    doc["drawings"]["down"]["points"][1:2] = [[9, 9, "smooth"], [8, 8, "corner"]]
    doc["drawings"]["new"] = {"points": []}
    del doc["canvas"]["background"]
    assert c.get("/api/journal?path=wave.json&tab=t").json()["doc"] == doc
    # A version the server does not hold, or a file changed since: send the document.
    stale = c.patch("/api/journal", json={**head, "base": 1, "seq": 3, "ops": []}, headers=ORIGIN)
    assert stale.status_code == 410
    moved = {**head, "revision": "0" * 16, "base": None, "seq": 3, "ops": ops}
    assert c.patch("/api/journal", json=moved, headers=ORIGIN).status_code == 410
    # After a restart the version is read back from the journal file.
    again = client_for(wave)
    ok = again.patch("/api/journal", json={**head, "base": 2, "seq": 2, "ops": []}, headers=ORIGIN)
    assert ok.status_code == 200 and ok.json()["seq"] == 2  # no ops: "still open", no change
    bad = [["splice", ["drawings", "down", "points"], 99, 1, []]]
    r = again.patch("/api/journal", json={**head, "base": 2, "seq": 3, "ops": bad}, headers=ORIGIN)
    assert r.status_code == 400 and "splice" in r.json()["error"]["message"]
    assert again.get("/api/journal?path=wave.json&tab=t").json()["doc"] == doc


@pytest.mark.parametrize(
    "query", ["path=../x.json&tab=t", "path=wave.json&tab=a.b", "path=wave.json&tab=" + "x" * 40]
)
def test_journal_requests_name_a_file_of_the_folder_and_a_tab(
    client: TestClient, query: str
) -> None:
    r = client.get(f"/api/journal?{query}")
    assert r.status_code == 400


def test_export_renders_a_gif_with_progress(client: TestClient, wave: Path) -> None:
    doc = doc_of(client)["doc"]
    for layer in doc["layers"]:  # the wave itself (its Type I shot, short), not a hold
        layer["shots"] = [dict(next(s for s in layer["shots"] if s["kind"] == "type1"), frames=4)]
    job = client.post(
        "/api/export", json={"doc": doc, "writer": "gif", "output": "out.gif"}, headers=ORIGIN
    ).json()
    end = time.monotonic() + 120  # a deadline, not a rate: the job is polled until it ends
    while job["state"] == "running" and time.monotonic() < end:
        time.sleep(0.05)
        job = client.get(f"/api/jobs/{job['id']}").json()
    assert job["state"] == "done", job
    assert job["done"] == job["total"] == 7  # three keys, two legs of 4 sharing the middle key
    # The file is a GIF of the scene's seven frames at the canvas's size, and they move.
    with Image.open(wave.parent / "out.gif") as gif:
        assert gif.format == "GIF" and gif.size == (640, 480)
        count = getattr(gif, "n_frames", 1)
        assert count == 7
        frames = []
        for k in range(count):
            gif.seek(k)
            frames.append(np.asarray(gif.convert("RGB"), dtype=np.int16))
    assert any(np.abs(a - b).max() > 0 for a, b in itertools.pairwise(frames))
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


def test_the_live_socket_previews_as_the_api_does(client: TestClient) -> None:
    doc = doc_of(client)["doc"]
    http = client.post(
        "/api/preview", json={"doc": doc, "frames": [5], "ticks": [0, 1]}, headers=ORIGIN
    ).json()
    with client.websocket_connect("/ws/live", headers=WS_HEADERS) as ws:
        ws.send_text(json.dumps({"id": 7, "kind": "preview", "frames": [5], "ticks": [0, 1],
                                 "doc": doc}))  # fmt: skip
        out = json.loads(ws.receive_text())
        assert out["id"] == 7
        got = out["preview"]
        assert got["token"] == http["token"] and got["frames"] == http["frames"]
        assert got["ticks"] == http["ticks"] and got["frame_count"] == 35
        # The next edit: only the document changes; a refusal comes back located.
        doc["layers"][0]["shots"][1]["parts"][0]["tip"] = 99
        ws.send_text(json.dumps({"id": 8, "kind": "preview", "frames": [0], "doc": doc}))
        err = json.loads(ws.receive_text())["preview"]["error"]
        assert err["loc"] == ["layers", 0, "shots", 1, "parts", 0, "tip"] and err["point"] == 99
        doc["layers"][0]["shots"][1]["parts"][0]["tip"] = 0
        ws.send_text(json.dumps({"id": 9, "kind": "preview", "frames": "all", "doc": doc}))
        assert "frames: expected" in json.loads(ws.receive_text())["error"]["message"]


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
    assert client.patch("/api/journal", json={"ops": [], "tab": "x"}).status_code == 403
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


# -- sweeps: a slider's figure at every position ------------------------------------------


class SweepTable:
    """What the page keeps of a sweep: the answers merged, the lines of every position."""

    def __init__(self) -> None:
        self.shared: list[Any] = []
        self.rows: dict[int, list[Any]] = {}
        self.order: list[int] = []
        self.head: dict[str, Any] = {}
        self.bytes = 0

    def merge(self, data: bytes) -> dict[str, Any]:
        n = int.from_bytes(data[:4], "little")
        head: dict[str, Any] = json.loads(data[4 : 4 + n])
        xy = np.frombuffer(data[4 + n :], dtype="<f4").reshape(-1, 2)
        at = 0

        def take(c: int) -> Any:
            nonlocal at
            at += c
            return xy[at - c : at]

        if head["shared"] is not None:
            self.shared = [None if c is None else take(c) for c in head["shared"]["counts"]]
        for r in head["rows"]:
            self.rows[r["k"]] = [
                self.shared[s] if c is None else take(c) for s, c in enumerate(r["counts"])
            ]
            self.order.append(r["k"])
        assert at == len(xy), "every float32 pair belongs to a stroke"
        self.head = head
        self.bytes += len(data)
        return head


def start_sweep(c: TestClient, doc: Any, pot: str, values: dict[str, Any]) -> Any:
    body = {"doc": doc, "layer": 0, "shot": 0, "pot": pot, "values": values}
    return c.post("/api/sweep", json=body, headers=ORIGIN)


def finish(
    c: TestClient, table: SweepTable, *, timeout: float = 60.0, at: float | None = None
) -> None:
    deadline = time.monotonic() + timeout
    while not table.head["done"]:
        assert time.monotonic() < deadline, f"the sweep is not done after {timeout} s"
        more = {"sweep": table.head["id"], "since": table.head["next"], "at": at}
        r = c.post("/api/sweep", json=more, headers=ORIGIN)
        assert r.status_code == 200 and r.headers["content-type"] == "application/octet-stream"
        table.merge(r.content)


def analog_lines(doc: Any, values: dict[str, float]) -> list[Any]:
    from inbetweener.backends.pen import stroke_polylines
    from inbetweener.studio.live import LIVE_TOLERANCE, LiveFigures

    return stroke_polylines(LiveFigures()._analog(doc, 0, 0, values), tolerance=LIVE_TOLERANCE)


def test_a_sweep_draws_at_every_position_what_a_live_redraw_draws(tmp_path: Path) -> None:
    from inbetweener.studio.sweep import SWEEP_STEPS

    doc = json.loads((EXAMPLES / "obaq.json").read_text())
    c = client_for(None, root=tmp_path)
    r = start_sweep(c, doc, "wave", {"look": -0.5, "wave": 0.25, "frame": 3})
    assert r.status_code == 200 and r.headers["content-type"] == "application/octet-stream"
    table = SweepTable()
    head = table.merge(r.content)
    finish(c, table)
    assert head["pot"] == "wave" and (head["low"], head["high"]) == (-1.0, 1.0)
    assert sorted(table.rows) == list(range(SWEEP_STEPS + 1))  # every slider position
    assert table.order[0] == round((0.25 + 1) / 2 * SWEEP_STEPS)  # the slider's own first
    # Only the arms move with "wave": the other strokes are sent once, not at each position.
    shared = head["shared"]["counts"]
    assert sum(c is None for c in shared) == 1 and len(shared) == 14
    assert table.bytes < 400_000
    for k in (0, 37, 150, SWEEP_STEPS):
        value = -1.0 + k * 2.0 / SWEEP_STEPS
        direct = analog_lines(doc, {"look": -0.5, "wave": value})
        assert len(direct) == len(table.rows[k])
        for a, b in zip(direct, table.rows[k], strict=True):
            np.testing.assert_allclose(b, a, atol=1e-3, rtol=0)  # float32 of the core's lines
    # The same sweep again (another drag, the other pots unchanged): kept, not made again.
    again = SweepTable()
    again.merge(start_sweep(c, doc, "wave", {"look": -0.5, "wave": -0.9}).content)
    assert again.head["id"] == head["id"]


def test_a_large_sweep_comes_in_parts_within_its_bound(tmp_path: Path) -> None:
    from inbetweener.studio.sweep import FIRST_BYTES, SWEEP_STEPS

    doc = json.loads((EXAMPLES / "obaq.json").read_text())
    c = client_for(None, root=tmp_path)
    r = start_sweep(c, doc, "hop", {"hop": 0.5})  # "hop" moves every stroke
    table = SweepTable()
    head = table.merge(r.content)
    assert not head["done"] and len(r.content) < FIRST_BYTES + 200_000
    first = sorted(table.order)
    assert first == list(range(first[0], first[-1] + 1)) and first[0] <= 100 <= first[-1]
    finish(c, table)
    assert sorted(table.rows) == list(range(SWEEP_STEPS + 1))
    assert 7_000_000 < table.bytes < 9_000_000  # 201 positions of 4,983 float32 points
    # A figure too large to sweep at every position is swept at every other one (or fewer).
    api = c.app.app.state.api  # type: ignore[attr-defined]
    api.sweeps.max_bytes = 2_500_000
    small = SweepTable()
    small.merge(start_sweep(c, doc, "hop", {"hop": 0.5, "look": 0.25}).content)
    finish(c, small)
    assert small.head["positions"] == len(small.rows) < SWEEP_STEPS // 2
    assert small.bytes < 2_500_000
    direct = analog_lines(doc, {"look": 0.25, "hop": 0.0})
    for a, b in zip(direct, small.rows[0], strict=True):
        np.testing.assert_allclose(b, a, atol=1e-3, rtol=0)


def test_coarse_to_fine_visits_every_position_once() -> None:
    from inbetweener.studio.sweep import coarse_to_fine

    for first in (0, 37, 200):
        order = coarse_to_fine(first)
        assert order[0] == first and sorted(order) == list(range(201))
        assert {0, 128, 200} <= set(order[:5])  # the range's ends and middle come early


def test_a_head_sweep_is_made_in_the_background_and_answers_live_redraws(tmp_path: Path) -> None:
    from inbetweener.backends.pen import stroke_polylines
    from inbetweener.studio.live import LIVE_TOLERANCE, LiveFigures

    doc = json.loads((EXAMPLES / "head_turn.json").read_text())
    c = client_for(None, root=tmp_path)
    values = {"yaw": 9.0, "pitch": 6.0, "roll": 0.0, "frame": 0}
    r = start_sweep(c, doc, "yaw", values)
    assert r.status_code == 200
    table = SweepTable()
    head = table.merge(r.content)
    assert (head["low"], head["high"]) == (-90.0, 90.0) and head["positions"] == 201
    deadline = time.monotonic() + 120
    while len(table.rows) < 12:  # the coarse positions come next, one projection each
        assert time.monotonic() < deadline
        # Each ask waits on the sweep's next row (the server's condition), as the page asks.
        more = {"sweep": head["id"], "since": table.head["next"], "at": 9.0}
        table.merge(c.post("/api/sweep", json=more, headers=ORIGIN).content)
    assert table.order[0] == 110  # yaw 9 degrees: the slider's position is made first
    assert {0, 128, 200} <= set(table.rows)
    for k in (110, 0, 200):
        yaw = -90.0 + k * 0.9
        direct = stroke_polylines(
            LiveFigures()._turn(doc, 0, 0, {**values, "yaw": yaw}), tolerance=LIVE_TOLERANCE
        )
        assert [len(a) for a in direct] == [len(b) for b in table.rows[k]]
        for a, b in zip(direct, table.rows[k], strict=True):
            np.testing.assert_allclose(b, a, atol=1e-3, rtol=0)
    # A live redraw at a position of the sweep is the sweep's (made now if it is not yet).
    with c.websocket_connect("/ws/live", headers=WS_HEADERS) as ws:
        for k in (110, 111):
            ask = {**values, "yaw": -90.0 + k * 0.9, "sweep": "yaw"}
            ws.send_text(json.dumps({"id": k, "kind": "turn", "layer": 0, "shot": 0, "doc": doc,
                                     "values": ask}))  # fmt: skip
            data = ws.receive_bytes()
            n = int.from_bytes(data[:4], "little")
            reply = json.loads(data[4 : 4 + n])
            xy = np.frombuffer(data[4 + n :], dtype="<f4").reshape(-1, 2)
            assert reply["id"] == k and len(xy) == sum(reply["layer"]["counts"])
    api = c.app.app.state.api  # type: ignore[attr-defined]
    sweep = api.sweeps.get(head["id"])
    assert 111 in sweep.layers  # made for the live redraw, kept for the page's table


@pytest.mark.parametrize(
    ("body", "status", "message"),
    [
        ({"layer": 0, "shot": 5, "pot": "wave"}, 400, "there is no such shot"),
        ({"layer": 0, "shot": 0, "pot": "spin"}, 400, "has no pot 'spin'"),
        ({"layer": 0, "shot": 0, "pot": "wave", "values": [1]}, 400, "values: expected"),
        ({"layer": 0, "shot": 0}, 400, "pot: expected the name of a slider"),
        ({"layer": "0", "shot": 0, "pot": "wave"}, 400, "layer: expected an integer"),
        ({"sweep": "nope", "since": 0}, 410, "no longer kept"),
        ({"sweep": "nope", "since": -1}, 400, "since: expected"),
    ],
)
def test_sweep_requests_that_name_nothing_usable_are_refused(
    tmp_path: Path, body: dict[str, Any], status: int, message: str
) -> None:
    doc = json.loads((EXAMPLES / "obaq.json").read_text())
    c = client_for(None, root=tmp_path)
    r = c.post("/api/sweep", json={"doc": doc, **body}, headers=ORIGIN)
    assert r.status_code == status and message in r.json()["error"]["message"]


def test_sweeps_of_other_shots_are_refused(client: TestClient) -> None:
    doc = doc_of(client)["doc"]  # wave.json: keys and holds, no figure, no head
    r = start_sweep(client, doc, "wave", {})
    assert r.status_code == 400 and "not an analog shot or a turning head" in r.text
    head = json.loads((EXAMPLES / "head_turn.json").read_text())
    r = start_sweep(client, head, "spin", {})
    assert r.status_code == 400 and "a head turns by yaw, pitch, roll" in r.text
    assert client.post("/api/sweep", content=b"{}", headers=ORIGIN).status_code == 415


def test_sweeps_keep_the_host_origin_and_size_rules(client: TestClient) -> None:
    doc = json.loads((EXAMPLES / "obaq.json").read_text())
    body = {"doc": doc, "layer": 0, "shot": 0, "pot": "wave"}
    assert client.post("/api/sweep", json=body).status_code == 403  # no Origin
    evil = client.post("/api/sweep", json=body, headers={"Origin": "http://evil.example"})
    assert evil.status_code == 403
    rebound = client.post(
        "/api/sweep", json=body, headers={**ORIGIN, "Host": "rebound.example:8123"}
    )
    assert rebound.status_code == 421 and "application/octet-stream" not in rebound.text
    big = b'{"doc": "' + b"x" * (17 * 1024 * 1024) + b'"}'
    r = client.post(
        "/api/sweep", content=big, headers={**ORIGIN, "Content-Type": "application/json"}
    )
    assert r.status_code == 413
    assert client.post("/api/sweep", json=body, headers=ORIGIN).status_code == 200


def test_bad_requests_are_refused_with_the_reason_not_a_500(client: TestClient) -> None:
    """Issue 20's list: each of these was a 500 with a traceback, or passed silently."""
    doc = doc_of(client)["doc"]
    long_name = "x" * 300 + ".json"
    r = client.post("/api/save", json={"doc": doc, "path": long_name}, headers=ORIGIN)
    assert r.status_code == 400 and "255 bytes" in r.json()["error"]["message"]
    r = client.post("/api/open", json={"path": f"sub/{long_name}"}, headers=ORIGIN)
    assert r.status_code == 400
    for layer, shot in ((5, 0), (0, 9), (-1, 0)):
        r = client.post(
            "/api/pots", json={"doc": doc, "layer": layer, "shot": shot}, headers=ORIGIN
        )
        assert r.status_code == 400 and "no such shot" in r.json()["error"]["message"], r.text
    rows = doc["drawings"]["down"]["points"]
    r = client.post("/api/align", json={"a": rows, "b": rows, "a_closed": "zz"}, headers=ORIGIN)
    assert r.status_code == 400 and "a_closed" in r.json()["error"]["message"]
    # A save may not take the name of an autosave journal (its own or another's).
    for name in (".wave.json.studio-journal.json", ".wave.json.t1.studio-journal.json"):
        r = client.post("/api/save", json={"doc": doc, "path": name}, headers=ORIGIN)
        assert r.status_code == 400 and "journal" in r.json()["error"]["message"]
    # Coordinates beyond the files' own limit never come back as infinity.
    r = client.post(
        "/api/smooth", json={"points": [[0, 0, "start"], [1e308, 1, "end"]]}, headers=ORIGIN
    )
    assert r.status_code == 400 and "point 1" in r.json()["error"]["message"], r.text
    many = [[0, 0, "smooth"]] * 200_001
    r = client.post("/api/smooth", json={"points": many}, headers=ORIGIN)
    assert r.status_code == 400 and "at most 200,000" in r.json()["error"]["message"]


def test_reading_requests_that_name_a_foreign_origin_are_refused(client: TestClient) -> None:
    """The README says Origin is checked on every request: a script on another site that
    asks for the session or an export's progress names its origin, and is refused."""
    evil = {"Origin": "http://evil.example"}
    assert client.get("/api/session", headers=evil).status_code == 403
    assert client.get("/api/jobs/nope", headers=evil).status_code == 403
    assert client.get("/api/session", headers=ORIGIN).status_code == 200
    assert client.get("/api/session").status_code == 200  # a page loaded names none


def test_off_this_machine_every_request_needs_the_token(wave: Path) -> None:
    app = create_app(
        Workspace.for_scene(wave), hosts=allowed_hosts("0.0.0.0", 8123), wildcard=True,
        token="s3cret",
    )  # fmt: skip
    c = TestClient(app, base_url=BASE)
    for url in ("/", "/api/session", "/static/js/main.js", "/api/session?token=wrong"):
        r = c.get(url)
        assert r.status_code == 403 and "token" in r.json()["error"]["message"], url
    assert c.put("/api/journal", json={"tab": "t"}, headers=ORIGIN).status_code == 403
    with (
        pytest.raises(WebSocketDisconnect),
        client_for_ws(c) as ws,
    ):
        ws.receive_text()
    first = c.get("/?token=s3cret")
    assert first.status_code == 200
    kept = first.headers["set-cookie"]
    assert "s3cret" in kept and "HttpOnly" in kept and "SameSite=Strict" in kept
    # The page's own requests then carry the cookie (the test client keeps it, as a browser).
    assert c.get("/api/session").status_code == 200
    assert c.get("/api/session", headers={"X-Inbetweener-Token": "s3cret"}).status_code == 200
    cookie = {**WS_HEADERS, "Cookie": "inbetweener-token=s3cret"}  # as a browser sends it
    with c.websocket_connect("/ws/live", headers=cookie) as ws:
        ws.send_text("[]")
        assert "expected an object" in ws.receive_text()


def client_for_ws(c: TestClient) -> Any:
    return c.websocket_connect("/ws/live", headers=WS_HEADERS)
