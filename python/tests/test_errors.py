"""Bad input becomes a one-line ValueError subclass; a panic becomes InternalError."""

import os

import pytest

import blossom_cagd as bl
from blossom_cagd import _core

CORPUS = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "bad_inputs")
COMMANDS = {"compose_": "compose", "join_": "join", "dimension_": "dimension",
            "ct_": "clough-tocher"}


def corpus_cases():
    with open(os.path.join(CORPUS, "expect.txt"), encoding="utf-8") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            name, words = line.rstrip("\n").split("\t")
            for prefix, command in COMMANDS.items():
                if name.startswith(prefix):
                    yield name, command, words.split("|")


CASES = list(corpus_cases())


def test_the_corpus_is_there():
    assert len(CASES) > 100


@pytest.mark.parametrize("name,command,words", CASES, ids=[c[0] for c in CASES])
def test_bad_input_corpus_raises_one_line_errors(name, command, words):
    # The corpus holds every input the fuzzers ever crashed on (README, "Fuzzing") and the
    # words its message must contain; through the binding each is a BlossomError, never an
    # InternalError (a caught panic).
    with open(os.path.join(CORPUS, name), encoding="utf-8", errors="replace") as f:
        text = f.read()
    with pytest.raises(bl.BlossomError) as e:
        _core.cli(command, text)
    msg = str(e.value)
    assert "\n" not in msg
    assert type(e.value) is not bl.InternalError
    assert any(w.lower() in msg.lower() for w in words), msg


def test_huge_composed_degrees_are_refused_before_any_work():
    with pytest.raises(bl.TooLargeError, match="exceeds the limit 1000"):
        bl.compose(bl.Bezier([[[0.0]] * 600] * 600), bl.Bezier([[0.5, 0.5]] * 3))


def test_a_panic_becomes_internal_error():
    with pytest.raises(bl.InternalError, match="internal error.*deliberate") as e:
        _core.panic_for_test()
    assert isinstance(e.value, ValueError)
    # The interpreter and the module are still usable afterwards.
    assert bl.Bezier([[0.0], [1.0]]).evaluate(0.25).tolist() == [0.25]


def test_each_kind_has_its_class():
    cases = [
        (bl.ShapeError, lambda: bl.Bezier([[[0.0, 0.0]]]).evaluate([0.1, 0.2, 0.3])),
        (bl.NonFiniteError, lambda: bl.Triangle([0.0, float("nan"), 1.0])),
        (bl.WeightError, lambda: bl.Triangle([0.0, 0.0, 1.0], weights=[1, 0, 1])),
        (bl.CountError, lambda: bl.Triangle([0.0] * 4)),
        (bl.TooLargeError, lambda: bl.compose(bl.Bezier([[[0.0]] * 2] * 2),
                                              bl.Bezier([[0.5, 0.5]] * 600))),
        (bl.InputError, lambda: bl.Bezier(object())),
    ]
    for cls, f in cases:
        with pytest.raises(cls) as e:
            f()
        assert "\n" not in str(e.value)
