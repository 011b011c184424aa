import json
import struct

import numpy as np
import pytest

import blossom_cagd as bl


def png_size(data):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def scene():
    surf = bl.Bezier(np.random.default_rng(0).random((3, 3, 3)))
    return bl.Scene.of(surfaces=[surf], curves=[bl.Bezier([[0.1, 0.2], [0.8, 0.9]])],
                       title="t", caption="c")


def test_png_svg_text_and_repr(tmp_path):
    s = scene()
    assert png_size(s.render(size=(200, 100))) == (200, 100)
    svg = s.render("svg", size=(200, 100)).decode()
    assert svg.startswith("<svg") and 'width="200"' in svg
    text = s.render("text").decode()
    assert text.splitlines()[0].startswith("view")
    assert png_size(s._repr_png_()) == (640, 420)
    assert s._repr_svg_().startswith("<svg")
    p = tmp_path / "x.svg"
    s.render(path=p)
    assert p.read_bytes().startswith(b"<svg")


def test_save_load_and_render_a_shipped_scene(tmp_path):
    s = scene()
    s.save(tmp_path / "s.json")
    t = bl.Scene.load(tmp_path / "s.json")
    assert t.document == json.loads(s.to_json())
    assert t.render(size=(64, 64)) == s.render(size=(64, 64))


def test_bad_scene():
    with pytest.raises(bl.InputError, match="version"):
        bl.render({"title": "no version"})
    with pytest.raises(bl.InputError, match="format"):
        scene().render("gif")
    with pytest.raises(bl.InputError, match="view"):
        scene().render(view="sideways")
