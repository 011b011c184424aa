"""Scenes (docs/FORMATS.md §5) and their pictures."""

import json
import os

from . import _core
from ._errors import InputError

__all__ = ["Scene", "render"]


def _object_json(obj, name):
    if hasattr(obj, "_json"):
        return obj._json()
    if isinstance(obj, dict):
        return obj
    raise InputError(f"{name}: expected a Bezier, BSpline or Triangle, not {type(obj).__name__}")


class Scene:
    """A scene document: what the Blossom editor saves and ``blossom render`` draws.

    Build one from a document dict, from JSON text (:meth:`from_json`), from a file
    (:meth:`load`) or from objects (:meth:`of`). In a notebook it shows as its picture
    (``_repr_png_``).

    >>> from blossom_cagd import Bezier
    >>> surface = Bezier([[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1]]])
    >>> scene = Scene.of(surfaces=[surface], curves=[Bezier([[0.1, 0.2], [0.9, 0.7]])],
    ...                  title="A line on a bilinear surface")
    >>> png = scene.render(size=(240, 160))
    >>> png[:8] == b"\\x89PNG\\r\\n\\x1a\\n"
    True
    >>> scene.render("svg", size=(240, 160))[:4] == b"<svg"
    True
    """

    def __init__(self, document):
        if not isinstance(document, dict):
            raise InputError("document: expected a dict (a scene document)")
        self.document = document

    @classmethod
    def from_json(cls, text):
        """A scene from JSON text."""
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as e:
            raise InputError(f"invalid JSON: {e}") from e
        return cls(doc)

    @classmethod
    def load(cls, path):
        """A scene read from a file."""
        with open(os.fspath(path), encoding="utf-8") as f:
            return cls.from_json(f.read())

    def to_json(self):
        """The document as JSON text."""
        return json.dumps(self.document, indent=2)

    def save(self, path):
        """Writes the document to ``path``."""
        with open(os.fspath(path), "w", encoding="utf-8") as f:
            f.write(self.to_json())

    @classmethod
    def of(cls, surfaces=(), curves=(), title="", caption="", volumes=()):
        """A scene of ``surfaces`` (two-parameter Bezier/BSpline maps or Triangles),
        ``curves`` (one-parameter maps in the parameter domain of the first surface) and
        ``volumes`` ((lattice, [embedded surfaces]) pairs)."""
        doc = {
            "version": 1,
            "title": title,
            "caption": caption,
            "surfaces": [
                {"object": _object_json(s, f"surfaces[{i}]")} for i, s in enumerate(surfaces)
            ],
            "curves": [
                {"surface": 0, "object": _object_json(c, f"curves[{i}]")}
                for i, c in enumerate(curves)
            ],
            "volumes": [
                {
                    "lattice": _object_json(lat, f"volumes[{i}]"),
                    "embedded": [_object_json(e, f"volumes[{i}].embedded") for e in emb],
                }
                for i, (lat, emb) in enumerate(volumes)
            ],
        }
        return cls(doc)

    def render(self, format="png", path=None, *, size=(960, 640), view="auto", titles=True):
        """The picture as PNG, SVG or display-list text (``format`` "png", "svg" or "text")
        bytes, or written to ``path`` (then the format follows its extension)."""
        if path is not None:
            ext = os.path.splitext(os.fspath(path))[1].lower()
            format = {".svg": "svg", ".txt": "text"}.get(ext, "png")
        w, h = size
        data = _core.render_scene(
            json.dumps(self.document), format, int(w), int(h), view, bool(titles)
        )
        if path is not None:
            with open(os.fspath(path), "wb") as f:
                f.write(data)
        return data

    def _repr_png_(self):
        return self.render("png", size=(640, 420))

    def _repr_svg_(self):
        return self.render("svg", size=(640, 420)).decode("utf-8")


def render(scene, format="png", path=None, *, size=(960, 640), view="auto", titles=True):
    """Renders a :class:`Scene`, a scene dict or JSON text; see :meth:`Scene.render`."""
    if isinstance(scene, str):
        scene = Scene.from_json(scene)
    elif isinstance(scene, dict):
        scene = Scene(scene)
    return scene.render(format, path, size=size, view=view, titles=titles)
