"""Shared fixtures of the CFD tests: comparing two run folders."""

from __future__ import annotations

import json

import numpy as np
import pytest


def _fields(folder):
    meta = json.loads((folder / "checkpoints" / "latest.json").read_text())
    with np.load(folder / "checkpoints" / meta["file"], allow_pickle=False) as z:
        return {k: np.array(z[k]) for k in ("u", "v", "p", "hu_prev", "hv_prev")}, meta


def _assert_identical(a, b):
    fa, ma = _fields(a)
    fb, mb = _fields(b)
    assert ma["step"] == mb["step"] and ma["t"] == mb["t"]
    for k in fa:
        assert np.array_equal(fa[k], fb[k]), k  # bitwise
    assert (a / "series.csv").read_bytes() == (b / "series.csv").read_bytes()


@pytest.fixture
def checkpoint_fields():
    """``folder -> (fields, pointer)``: the latest checkpoint's arrays and ``latest.json``."""
    return _fields


@pytest.fixture
def assert_identical_runs():
    """``(a, b) -> None``: the two run folders' latest checkpoints and series are bit-identical."""
    return _assert_identical
