"""Every bad input raises InputError (a ValueError) naming the problem,
with the CLI's wording where the CLI has the same case."""

import subprocess

import numpy as np
import pytest

import humos
from conftest import cube, humos_cli


def good():
    v, f, p = cube(frames=4)
    return dict(vertices=v, faces=f, parts=p)


def call(**changes):
    args = good()
    args.update(changes)
    return humos.evaluate(args.pop("vertices"), args.pop("faces"), **args)


@pytest.mark.parametrize(
    "changes, message",
    [
        (dict(vertices=np.zeros((4, 8))), r"vertices: expected shape \(T, V, 3\), got \(4, 8\)"),
        (dict(vertices=np.zeros((4, 8, 2))), r"vertices: expected shape \(T, V, 3\), got \(4, 8, 2\)"),
        (dict(vertices=np.zeros((1, 4, 8, 3))), r"expected shape \(T, V, 3\), got \(1, 4, 8, 3\)"),
        (dict(vertices=np.array([["a"]])), r"vertices: expected a float array"),
        (dict(faces=np.array([[0, 1, 8]] * 12)), r"faces: face 0 uses vertex 8, but the mesh has 8 vertices"),
        (dict(faces=np.array([[0, 1, -1]] * 12)), r"faces: face 0 has vertex index -1, out of range"),
        (dict(faces=np.zeros((12, 3), dtype=np.float32)), r"faces: expected an integer array of shape \(F, 3\)"),
        (dict(faces=np.zeros((12, 4), dtype=np.int64)), r"faces: expected shape \(F, 3\), got \(12, 4\)"),
        (dict(parts=np.full(5, 9)), r"label"),
        (dict(parts=np.full(12, 10)), r"10"),
        (dict(parts=None), r"no body-part segmentation"),
        (dict(fps=0.0), r"fps: 0, expected a positive"),
        (dict(fps=float("nan")), r"fps"),
        (dict(protocol="bogus"), r'unknown protocol "bogus"; expected one of: humos, exact'),
        (dict(protocol=3), r"protocol must be a name"),
        (dict(mass_kg=-1.0), r"protocol parameter mass_kg = -1: must be positive and finite"),
        (dict(mass=80.0), r'unknown override "mass"; expected one of: eval_fps'),
        (dict(mass_kg="heavy"), r"override mass_kg must be a number"),
        (dict(joints=np.zeros((3, 4, 3))), r"joint"),
        (dict(joints=np.zeros((4, 4, 3)), joint_names=["a"]), r"joint_names: 1 names for 4 joints"),
        (dict(joint_names=["a"]), r"joint_names given without joints"),
    ],
)
def test_bad_input_raises_input_error(changes, message):
    with pytest.raises(humos.InputError, match=message):
        call(**changes)


@pytest.mark.parametrize("value", [np.nan, np.inf])
def test_non_finite_vertices(value):
    v, f, p = cube(frames=4)
    v[2, 5, 1] = value
    with pytest.raises(humos.InputError, match="vertices"):
        humos.evaluate(v, f, parts=p)


def test_too_few_frames():
    v, f, p = cube(frames=2)
    with pytest.raises(humos.InputError, match="at least 3 are needed"):
        humos.evaluate(v, f, parts=p)


def test_exception_hierarchy():
    assert issubclass(humos.InputError, ValueError)
    assert issubclass(humos.ProtocolError, humos.InputError)
    assert issubclass(humos.LoadError, humos.InputError)


def test_load_errors_have_the_cli_message(tmp_path):
    for path in (tmp_path / "missing.npz", tmp_path / "motion.txt", tmp_path / "broken.npz"):
        if path.name != "missing.npz":
            path.write_text("not a motion")
        with pytest.raises(humos.LoadError) as caught:
            humos.load(path)
        message = str(caught.value)
        assert message.startswith(str(path) + ": ")
        cli = subprocess.run(humos_cli() + ["eval", "--quiet", str(path)], capture_output=True, text=True)
        assert cli.returncode != 0
        assert f"humos: {message}" in cli.stderr, cli.stderr


def test_bad_load_option():
    with pytest.raises(humos.InputError, match=r'up: "x", expected "y" or "z"'):
        humos.load("whatever.npz", up="x")
