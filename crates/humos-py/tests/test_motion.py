"""humos.load: every format humos reads, and round trips through evaluate."""

import pathlib

import numpy as np
import pytest

import humos
from conftest import REFERENCE_FILES, ROOT, cli_json

SHARED = ROOT.parent / "shared" / "data"
GLTF = sorted((SHARED / "gltf").glob("**/*.gl*")) if (SHARED / "gltf").exists() else []
BVH = sorted((ROOT / "examples").glob("**/*.bvh"))


@pytest.mark.parametrize("path", REFERENCE_FILES, ids=lambda p: p.name)
@pytest.mark.parametrize("protocol", ["humos", "exact"])
def test_npz_round_trip(path, protocol):
    m = humos.load(path)
    assert m.vertices.shape == (m.frames, m.vertices.shape[1], 3) and m.vertices.dtype == np.float32
    assert m.faces.shape[1] == 3 and m.parts.shape == (m.faces.shape[0],)
    again = humos.evaluate(
        m.vertices, m.faces, fps=m.fps, parts=m.parts, joints=m.joints,
        joint_names=m.joint_names, protocol=protocol,
    )
    assert again.to_dict() == m.evaluate(protocol).to_dict()
    np.testing.assert_array_equal(again.com, m.evaluate(protocol).com)


def test_saved_npz_round_trip(tmp_path, bounce):
    m = bounce
    out = tmp_path / "copy.npz"
    np.savez(out, vertices=m.vertices, faces=m.faces, parts=m.parts, joints=m.joints,
             joint_names=np.array(m.joint_names), fps=np.float64(m.fps))
    back = humos.load(out)
    np.testing.assert_array_equal(back.vertices, m.vertices)
    np.testing.assert_array_equal(back.faces, m.faces)
    assert back.joint_names == m.joint_names and back.fps == m.fps
    assert back.evaluate().to_dict() == m.evaluate().to_dict()


def test_options_reach_the_loader(tmp_path, bounce):
    m = bounce
    out = tmp_path / "nofps.npz"
    np.savez(out, vertices=m.vertices, faces=m.faces, parts=m.parts)
    with pytest.raises(humos.LoadError, match="input-fps"):
        humos.load(out)
    assert humos.load(out, input_fps=40).fps == 40
    yup = humos.load(out, input_fps=20, up="y")
    assert yup.up == "y" and yup.notes
    np.testing.assert_array_equal(yup.vertices[..., 2], m.vertices[..., 1])


@pytest.mark.parametrize("path", BVH + GLTF, ids=lambda p: p.name)
def test_other_formats_load_and_score(path):
    m = humos.load(path)
    assert m.frames >= 3 and m.vertices.shape[0] == m.frames
    r = m.evaluate()
    assert 3 <= r.frames <= m.frames and set(r.to_dict()) == set(humos.METRIC_KEYS)


@pytest.mark.parametrize("path", BVH + GLTF, ids=lambda p: p.name)
def test_other_formats_give_the_cli_numbers(path):
    # The CLI tells the loader the protocol's rate (glTF is sampled at it).
    doc = cli_json([path], "humos")
    want = doc["sequences"][0]["metrics"]
    got = humos.load(path, eval_fps=20).evaluate().to_dict()
    for key in humos.METRIC_KEYS:
        if want[key] is None:
            assert got[key] is None
        else:
            assert got[key] == pytest.approx(want[key], rel=1e-6, abs=1e-6), key
