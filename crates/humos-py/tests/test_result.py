"""humos.Result: attributes, to_dict, series shapes; the stubs match the module."""

import inspect
import pathlib

import numpy as np

import humos


def test_attributes_and_series(bounce):
    r = bounce.evaluate()
    d = r.to_dict()
    assert list(d) == humos.METRIC_KEYS
    for key in humos.METRIC_KEYS:
        assert getattr(r, key) == d[key]
    t = r.frames
    assert r.fps == 20.0 and t == 80
    assert r.com.shape == (t, 3) and r.zmp.shape == (t, 2) and r.cop.shape == (t, 2)
    assert r.signed_distance.shape == (t,) and r.z_min.shape == (t,)
    assert r.contact_vertices.shape == (t,) and r.part_volumes_m3.shape == (10,)
    assert len(r.hulls) == t
    for h, s in zip(r.hulls, r.signed_distance):
        assert h is None or (h.ndim == 2 and h.shape[1] == 2 and h.shape[0] >= 3)
        if h is None:
            assert s == 0.0
    outside = r.signed_distance[r.signed_distance > 0]
    assert np.isclose(outside.mean() * 100, r.bos_dist_cm)
    assert np.isclose((r.signed_distance < 0).mean() * 100, r.dyn_stability_pct)
    assert "Result(frames=80" in repr(r)


def test_stubs_name_every_public_item():
    stub = (pathlib.Path(humos.__file__).parent / "_humos.pyi").read_text()
    for name in humos.__all__:
        assert name in stub, name
    for cls in (humos.Result, humos.Motion, humos.Protocol):
        for attr, _ in inspect.getmembers(cls):
            if not attr.startswith("_"):
                assert f"def {attr}(" in stub, f"{cls.__name__}.{attr} missing from the stub"
    assert inspect.signature(humos.evaluate).parameters.keys() >= {"vertices", "faces", "fps", "parts", "joints", "joint_names", "protocol"}
