"""Hostile and broken SVG files: each is refused with one clear line, quickly, never a crash."""

from __future__ import annotations

import gzip
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from inbetweener import FormatError, import_svg
from inbetweener.formats import svg_read

from helpers import unprivileged

S = (
    '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
    'width="100" height="100">'
)
LINE = '<path d="M 0 0 L 10 10" stroke="black"/>'

# name -> (file content, what the message must say)
CASES: dict[str, tuple[str | bytes, str]] = {
    "billion_laughs": (
        '<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY lol "lol">'
        '<!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">'
        '<!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">]>'
        + S + "<text>&lol3;</text></svg>",
        r"<!ENTITY lol> in the document type: XML entity declarations are refused",
    ),
    "external_entity": (
        '<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
        + S + "<text>&x;</text></svg>",
        r"<!ENTITY x>",
    ),
    "parameter_entity": (
        '<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY % p SYSTEM "http://127.0.0.1:9/x.dtd">'
        " %p;]>" + S + "</svg>",
        r"<!ENTITY p>",
    ),
    "self_use": (
        S + '<use id="u" xlink:href="#u"/>' + LINE + "</svg>",
        r"<use id='u'> refers to <use id='u'>, which contains it: a recursive <use>",
    ),
    "use_of_an_ancestor": (
        S + '<g id="g">' + LINE + '<use xlink:href="#g"/></g></svg>',
        r"<use> \(element 3\) refers to <g id='g'>, which contains it",
    ),
    "mutual_use": (
        S + '<defs><g id="a"><use xlink:href="#b"/></g><g id="b"><use href="#a"/></g></defs>'
        '<use xlink:href="#a"/></svg>',
        r"recursive <use> reference",
    ),
    "use_bomb": (
        S + '<defs><path id="p0" d="M0 0 L1 1" stroke="black"/>'
        + "".join(
            f'<g id="p{k}">' + f'<use xlink:href="#p{k - 1}"/>' * 10 + "</g>" for k in range(1, 9)
        )
        + '</defs><use xlink:href="#p8"/></svg>',
        r"more than 200,000 elements once every <use> is expanded",
    ),
    "deep_nesting": (
        S + "<g>" * 5000 + LINE + "</g>" * 5000 + "</svg>",
        r"<g> \(element \d+\): elements nested more than 200 deep",
    ),
    "nan_path": (
        S + '<path id="bad" d="M nan 0 L 10 10" stroke="black"/></svg>',
        r"<path id='bad'>: d=.*'nan' is not a number",
    ),
    "nan_attribute": (
        S + '<line x1="NaN" y1="0" x2="5" y2="5" stroke="red"/></svg>',
        r"<line> \(element 1\): x1='NaN'",
    ),
    "nan_transform": (
        S + '<rect width="5" height="5" transform="rotate(nan)"/></svg>',
        r"<rect> \(element 1\): transform",
    ),
    "1e400": (
        S + '<path id="far" d="M 0 0 L 1e400 10" stroke="black"/></svg>',
        r"<path id='far'>: d: '1e400' is beyond the range of numbers",
    ),
    "huge_coordinate": (
        S + '<path d="M 0 0 L 3e6 10" stroke="black"/></svg>',
        r"<path> \(shape 1\): coordinate \(3e\+06, 10\) after transforms; "
        r"expected finite numbers within ±1e\+06",
    ),
    "huge_transform": (
        S + '<g transform="scale(1e300)"><rect width="10" height="10"/></g></svg>',
        r"<rect> \(shape 1\): coordinate .* after transforms",
    ),
    "huge_width": (
        S + '<path d="M 0 0 L 1 1" stroke="black" stroke-width="1e300"/></svg>',
        r"stroke width 1e\+300 after transforms",
    ),
    "infinite_size": (
        '<svg xmlns="http://www.w3.org/2000/svg" width="1e400" height="9">' + LINE + "</svg>",
        r"<svg> \(element 0\): width: '1e400'",
    ),
    "empty_viewbox": (
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 0 0">' + LINE + "</svg>",
        r"<svg>: viewBox='0 0 0 0'; expected four numbers",
    ),
    "not_svg": (
        "<html><body><p>hello</p></body></html>",
        r"the root element is <html>, expected <svg>",
    ),
    "empty": ("", r"the file is empty"),
    "blank": ("  \n\t ", r"the file is empty"),
    "binary_junk": (bytes(range(256)) * 20, r":1:\d+: not well-formed XML"),
    "truncated": (
        S + '<path d="M 0 0 L 10 10" stroke="bla',
        r":1:\d+: not well-formed XML \(unclosed token\)",
    ),
    "unknown_encoding": (
        '<?xml version="1.0" encoding="bogus-9"?>' + S + "</svg>",
        r"unknown encoding: bogus-9",
    ),
    "nothing_drawn": (
        S + "<text>   </text><rect width='0' height='5'/></svg>",  # text is drawn: blank
        r"nothing to import: no visible path or shape",
    ),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(CASES))
def test_hostile_file_gives_one_clear_line(name: str, tmp_path: Path) -> None:
    content, expected = CASES[name]
    path = tmp_path / f"{name}.svg"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    start = time.perf_counter()
    try:
        import_svg(path)
    except FormatError as exc:
        message = str(exc)
        assert message.startswith(str(path)), message
        assert "\n" not in message
        assert re.search(expected, message), message
    else:
        pytest.fail(f"{name} was imported")
    # A guard against runaway work (an entity expansion, a quadratic parse), not a latency:
    # the refusals take well under a second on an idle machine.
    assert time.perf_counter() - start < 30.0


def test_zero_radius_arc_is_a_line(tmp_path: Path) -> None:
    path = tmp_path / "arc.svg"
    path.write_text(
        S + '<path d="M 0 0 A 0 0 0 0 1 10 10 A 5 0 0 0 1 20 0" fill="none" stroke="black"/></svg>'
    )
    (d,) = import_svg(path).drawings.values()
    assert d.points.tolist() == [[0, 0], [10, 10], [20, 0]]


def test_30_megabyte_file_is_refused_before_reading(tmp_path: Path) -> None:
    path = tmp_path / "big.svg"
    with path.open("wb") as fh:
        fh.write(S.encode())
        fh.write(b"\xff<" * (15 * 1024 * 1024))  # not XML: a parse would fail on it at once
        fh.write(b"</svg>")
    # The size is the reason given, not the broken XML: the file was refused before parsing.
    with pytest.raises(FormatError, match=r"big.svg: the file has 31,457,\d+ bytes; .* 20 MB"):
        import_svg(path)


def test_gzip_bomb_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "bomb.svgz"
    path.write_bytes(gzip.compress(S.encode() + b"<!--" + b"A" * (40 * 1024 * 1024) + b"--></svg>"))
    with pytest.raises(FormatError, match=r"inflates to more than 20 MB"):
        import_svg(path)


def test_compressed_svg_imports(tmp_path: Path) -> None:
    path = tmp_path / "ok.svgz"
    path.write_bytes(gzip.compress((S + LINE + "</svg>").encode()))
    assert len(import_svg(path).drawings["ok"]) == 2


def test_cap_on_the_number_of_segments(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(svg_read, "MAX_SEGMENTS", 1000)
    path = tmp_path / "many.svg"
    d = "M 0 0 " + " ".join(f"L {i % 97} {i % 89}" for i in range(1500))
    path.write_text(S + f'<path id="scribble" d="{d}" stroke="black"/></svg>')
    with pytest.raises(FormatError, match=r"<path id='scribble'>: the file has more than 1,000"):
        import_svg(path)


def test_missing_file_and_folder(tmp_path: Path) -> None:
    with pytest.raises(FormatError, match=r"nope.svg: no such file"):
        import_svg(tmp_path / "nope.svg")
    with pytest.raises(FormatError, match=r"is a folder"):
        import_svg(tmp_path)


def test_standard_doctype_is_accepted_and_never_fetched(tmp_path: Path) -> None:
    path = tmp_path / "dtd.svg"
    path.write_text(
        '<?xml version="1.0"?><!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" '
        '"http://127.0.0.1:9/svg11.dtd">' + S + LINE + "</svg>"
    )
    assert len(import_svg(path).drawings["dtd"]) == 2


def test_unreadable_file(tmp_path: Path) -> None:
    """Run without root's power over permissions (CI runs as root, who reads every file)."""
    path = tmp_path / "locked.svg"
    path.write_text(S + LINE + "</svg>")
    path.chmod(0)
    probe = (
        "import sys\n"
        "from inbetweener import FormatError, import_svg\n"
        "try:\n"
        "    import_svg(sys.argv[1])\n"
        "except FormatError as exc:\n"
        "    print(exc)\n"
    )
    done = subprocess.run([*unprivileged(), sys.executable, "-c", probe, str(path)],
                          capture_output=True, text=True, timeout=60)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "cannot read" in done.stdout and "locked.svg" in done.stdout, done.stdout
