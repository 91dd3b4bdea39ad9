"""Python's part of the bad-input corpus: every call in tests/bad_inputs/python_calls.tsv raises
catchsim.InputError (a ValueError) with the C++ message, and leaves no output directory."""
import math
from pathlib import Path

import numpy as np
import pytest

import catchsim

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "replays" / "golden"


def corpus():
    rows = []
    for line in (ROOT / "tests" / "bad_inputs" / "python_calls.tsv").read_text().splitlines():
        if line and not line.startswith("#"):
            call, message = line.split("\t")
            rows.append(pytest.param(call, message, id=call))
    return rows


@pytest.mark.parametrize("call, message", corpus())
def test_bad_call_raises_input_error_with_the_cpp_message(call, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # "unused" output directories would land here
    with pytest.raises(catchsim.InputError) as e:
        eval(call, {"catchsim": catchsim, "math": math, "np": np, "GOLDEN": GOLDEN})
    assert message in str(e.value)
    assert isinstance(e.value, ValueError)
    assert not any(tmp_path.iterdir()), "a refused call left something behind"


def test_json_read_in_python_is_bounded_as_in_cpp():
    # Replay channels and campaign files are read here too: a deep document is an InputError, not
    # a RecursionError, at the C++ reader's depth, and a key twice is refused, not the last kept.
    from catchsim._engine import _loads

    with pytest.raises(catchsim.InputError, match="x.json: nested deeper than 64 levels"):
        _loads("[" * 100000 + "]" * 100000, "x.json")
    with pytest.raises(catchsim.InputError, match="x.json: nested deeper than 64 levels"):
        _loads("[" * 65 + "]" * 65, "x.json")
    assert _loads("[" * 64 + "]" * 64, "x.json") is not None
    with pytest.raises(catchsim.InputError, match="x.json: max_time: appears twice in one object"):
        _loads('{"trial": {"max_time": 2.5, "max_time": 0.3}}', "x.json")
    with pytest.raises(catchsim.InputError, match="x.json: malformed JSON"):
        _loads('{"trial": ', "x.json")


class _Refuses:
    """A number whose conversion fails with its own exception."""

    def __float__(self):
        raise ZeroDivisionError("the value's own error")


@pytest.mark.parametrize("call", [
    lambda: catchsim.inverse_kinematics([0.5, 0.5, 1.0], [0, 0, 1], base_x=_Refuses()),
    lambda: catchsim.inverse_kinematics([0.5, _Refuses(), 1.0], [0, 0, 1]),
    lambda: catchsim.forward_kinematics([0.0] * 7 + [_Refuses()]),
    lambda: catchsim.problem([2, 2, 1.5], [-2, -2, 4], weight_arm=_Refuses()),
    lambda: catchsim.problem([2, 2, 1.5], [-2, -2, 4]).ball_position(_Refuses()),
    lambda: catchsim.plan_batch([[2, 2, 1.5, -2, -2, _Refuses()]]),
], ids=["ik base_x", "ik position", "fk q", "problem weight", "ball_position t", "plan_batch states"])
def test_a_values_own_exception_reaches_the_caller(call):
    # pybind11's converters once replaced it with a TypeError listing the overloads.
    with pytest.raises(ZeroDivisionError, match="the value's own error"):
        call()
