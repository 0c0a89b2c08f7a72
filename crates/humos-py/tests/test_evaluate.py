"""humos.evaluate / evaluate_batch: the CLI's numbers, layouts and dtypes,
the closed forms of the core issue."""

import json

import numpy as np
import pytest

import humos
from conftest import REFERENCE, REFERENCE_FILES, cli_json, cube


@pytest.mark.parametrize("protocol", ["humos", "exact"])
def test_same_numbers_as_the_cli(protocol):
    doc = cli_json(REFERENCE_FILES, protocol)
    assert len(doc["sequences"]) == len(REFERENCE_FILES)
    for seq, path in zip(doc["sequences"], REFERENCE_FILES):
        m = humos.load(path)
        mine = humos.evaluate(
            m.vertices, m.faces, fps=m.fps, parts=m.parts, joints=m.joints,
            joint_names=m.joint_names, protocol=protocol,
        )
        assert mine.frames == seq["frames"]
        for key in humos.METRIC_KEYS:
            want, got = seq["metrics"][key], mine.to_dict()[key]
            if want is None:
                assert got is None, key
            else:
                assert got == pytest.approx(want, rel=1e-6, abs=1e-6), (path.name, key)


@pytest.mark.parametrize("protocol", ["humos", "exact"])
def test_same_numbers_as_expected_json(protocol):
    expected = json.loads((REFERENCE / "expected.json").read_text())
    for name, by_protocol in expected.items():
        got = humos.load(REFERENCE / name).evaluate(protocol).to_dict()
        for key, want in by_protocol[protocol].items():
            assert got[key] == pytest.approx(want, rel=1e-6, abs=1e-6), (name, key)


def test_float64_and_fortran_order_give_the_c_float32_numbers(bounce):
    m = bounce
    args = dict(fps=m.fps, parts=m.parts, joints=m.joints, joint_names=m.joint_names)
    base = humos.evaluate(m.vertices, m.faces, **args).to_dict()
    v = m.vertices
    for variant in (
        np.asfortranarray(v),
        v.astype(np.float64),
        np.asfortranarray(v.astype(np.float64)),
        v[::-1][::-1],  # negative strides
        np.ascontiguousarray(np.swapaxes(v, 0, 1)).swapaxes(0, 1),  # strided view
    ):
        assert humos.evaluate(variant, m.faces.astype(np.int32), **args).to_dict() == base


def test_array_protocol_objects_and_lists_are_accepted(bounce):
    m = bounce

    class Tensor:  # like a CPU torch tensor: only __array__
        def __init__(self, a):
            self.a = a

        def __array__(self, dtype=None, copy=None):
            return self.a

    args = dict(fps=m.fps, parts=m.parts, joints=m.joints, joint_names=m.joint_names)
    base = humos.evaluate(m.vertices, m.faces, **args).to_dict()
    assert humos.evaluate(Tensor(m.vertices), Tensor(m.faces), **args).to_dict() == base
    assert humos.evaluate(m.vertices.tolist(), m.faces.tolist(), **args).to_dict() == base


def test_static_body_is_stable_with_the_zmp_under_the_com():
    v, f, p = cube(frames=5, offset=(0.2, -0.3, 0.0))
    r = humos.evaluate(v, f, fps=20, parts=p)
    assert r.dyn_stability_pct == 100.0
    assert r.penetrate_cm == 0.0 and r.float_cm == 0.0
    assert r.bos_dist_cm is None
    assert r.skate_pct is None and any("skate is undefined" in w for w in r.warnings)
    np.testing.assert_allclose(r.com, np.tile([0.7, 0.2, 0.5], (5, 1)), atol=1e-6)
    np.testing.assert_allclose(r.zmp, r.com[:, :2], atol=1e-6)
    np.testing.assert_allclose(r.z_min, 0.0, atol=1e-7)
    assert all(h is not None and h.shape == (4, 2) for h in r.hulls)
    np.testing.assert_allclose(r.signed_distance, -0.5, atol=1e-6)  # the hull's centre


@pytest.mark.parametrize("protocol", ["humos", "exact"])
def test_constant_acceleration_zmp_in_closed_form(protocol):
    # x(t) = a t^2 / 2: ZMP_x = G_x - m G_z a / D, D = m g (+1e-6 under humos).
    a, fps, frames, g, mass = 0.5, 20.0, 9, 9.8, 72.4
    v, f, p = cube(frames=frames)
    t = np.arange(frames) / fps
    v = v.astype(np.float64)
    v[:, :, 0] += 0.5 * a * t[:, None] ** 2
    r = humos.evaluate(v, f, fps=fps, parts=p, protocol=protocol)
    d = mass * g + (1e-6 if protocol == "humos" else 0.0)
    want = r.com[:, 0] - mass * r.com[:, 2] * a / d
    np.testing.assert_allclose(r.zmp[1:-1, 0], want[1:-1], atol=1e-4)
    np.testing.assert_allclose(r.zmp[:, 1], 0.5, atol=1e-6)


def test_overrides_change_the_protocol(bounce):
    heavy = bounce.evaluate("exact", mass_kg=90.0, eval_fps=None)
    assert heavy.to_dict() == bounce.evaluate(humos.Protocol("exact", mass_kg=90.0)).to_dict()
    fewer = bounce.evaluate(pressure_points=500, pressure_seed=7)
    assert fewer.l_dyn != bounce.evaluate().l_dyn


def test_batch_equals_one_by_one_and_aggregates(bounce):
    m = bounce
    shifted = m.vertices + np.float32([0.0, 0.0, 0.03])
    seqs = [m.vertices, shifted, m.vertices[:40]]
    joints = [m.joints, m.joints + np.float32([0.0, 0.0, 0.03]), m.joints[:40]]
    args = dict(fps=m.fps, parts=m.parts, joint_names=m.joint_names)
    batch = humos.evaluate_batch(seqs, m.faces, joints=joints, **args)
    for s, j, r in zip(seqs, joints, batch):
        assert r.to_dict() == humos.evaluate(s, m.faces, joints=j, **args).to_dict()
    stacked = humos.evaluate_batch(np.stack([m.vertices, shifted]), m.faces, joints=np.stack(joints[:2]), **args)
    assert [r.to_dict() for r in stacked] == [r.to_dict() for r in batch[:2]]
    agg = humos.aggregate(batch)
    assert agg["sequences"] == 3 and agg["frames"] == sum(r.frames for r in batch)
    assert set(humos.METRIC_KEYS) <= set(agg)
    assert humos.aggregate(batch[:1])["dyn_stability_pct"] == batch[0].dyn_stability_pct


def test_batch_errors_name_the_sequence(bounce):
    m = bounce
    bad = m.vertices.copy()
    bad[3, 2, 1] = np.nan
    with pytest.raises(humos.InputError, match="sequence 1: "):
        humos.evaluate_batch([m.vertices, bad], m.faces, parts=m.parts)
    with pytest.raises(humos.InputError, match="sequence 0: vertices: expected shape"):
        humos.evaluate_batch([m.vertices[0]], m.faces, parts=m.parts)


def test_a_new_segmentation_on_the_same_faces_is_not_served_from_the_cache():
    # The binding reuses the last mesh's segmentation; a change of labels on
    # the same faces must give the new parts' volumes, and going back the old.
    v, f, torso = cube(frames=3)
    head = np.zeros_like(torso)
    halves = torso.copy()
    halves[:6] = 0  # bottom, top and y = 0 faces: head; the rest torso
    for labels, head_m3 in [(torso, 0.0), (head, 1.0), (halves, None), (torso, 0.0)]:
        volumes = humos.evaluate(v, f, fps=20, parts=labels, protocol="exact").part_volumes_m3
        if head_m3 is None:
            assert 0.0 < volumes[0] < 1.0 and 0.0 < volumes[9] < 1.0
        else:
            assert volumes[0] == pytest.approx(head_m3, abs=1e-9)
            assert volumes[9] == pytest.approx(1.0 - head_m3, abs=1e-9)
