"""humos.Protocol: presets, overrides, and what they change."""

import pytest

import humos


def test_presets():
    h, e = humos.Protocol.humos(), humos.Protocol.exact()
    assert h.name == "humos" and e.name == "exact"
    assert h.to_dict()["eval_fps"] == 20.0 and e.to_dict()["eval_fps"] is None
    assert h == humos.Protocol() == humos.Protocol("HUMOS")
    assert h.to_dict()["mass_kg"] == 72.4 and h.to_dict()["pressure_points"] == 20000
    assert h.to_dict()["pressure_seed"] == 0x48554D4F53


def test_overrides_are_the_json_names():
    p = humos.Protocol("exact", mass_kg=80.0, pressure_points=100, eval_fps=30)
    d = p.to_dict()
    assert (d["name"], d["mass_kg"], d["pressure_points"], d["eval_fps"]) == ("exact", 80.0, 100, 30.0)
    assert set(humos.OVERRIDES) == set(d) - {"name"}


def test_bad_protocols():
    with pytest.raises(humos.ProtocolError, match="unknown override"):
        humos.Protocol(nope=1)
    with pytest.raises(humos.ProtocolError, match="pressure_points"):
        humos.Protocol(pressure_points=0)
    with pytest.raises(humos.ProtocolError, match="unknown protocol"):
        humos.Protocol("textbook")


def test_protocol_object_and_overrides_together(bounce):
    base = bounce.evaluate(humos.Protocol("exact"), mass_kg=60.0)
    assert base.to_dict() == bounce.evaluate("exact", mass_kg=60.0).to_dict()
