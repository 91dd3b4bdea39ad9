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
