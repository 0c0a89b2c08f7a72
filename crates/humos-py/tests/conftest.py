"""Shared fixtures: the reference vectors, the CLI, and small closed-form bodies."""

import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
REFERENCE = ROOT.parent / "shared" / "data" / "reference"
REFERENCE_FILES = sorted(REFERENCE.glob("*.npz"))


def humos_cli():
    """The built `humos` binary (target/debug or release), else `cargo run`."""
    for profile in ("debug", "release"):
        exe = ROOT / "target" / profile / "humos"
        if exe.exists():
            return [str(exe)]
    if shutil.which("cargo"):
        return ["cargo", "run", "-q", "-p", "humos-cli", "--manifest-path", str(ROOT / "Cargo.toml"), "--"]
    pytest.skip("no humos binary and no cargo")


def cli_json(paths, protocol):
    out = subprocess.run(
        humos_cli() + ["eval", "--quiet", "--format", "json", "--protocol", protocol, *map(str, paths)],
        check=True,
        capture_output=True,
        text=True,
        env=dict(os.environ, RAYON_NUM_THREADS="2"),
    )
    return json.loads(out.stdout)


def cube(frames=3, offset=(0.0, 0.0, 0.0)):
    """A unit cube (metres) resting on z = 0, all of it torso (label 9), as
    (vertices (T, 8, 3) float32, faces (12, 3), parts (12,))."""
    v = np.array(
        [[x, y, z] for z in (0.0, 1.0) for y in (0.0, 1.0) for x in (0.0, 1.0)], dtype=np.float32
    ) + np.asarray(offset, dtype=np.float32)
    faces = np.array(
        [
            [0, 2, 1], [1, 2, 3],  # bottom (z = 0), facing down
            [4, 5, 6], [5, 7, 6],  # top
            [0, 1, 4], [1, 5, 4],  # y = 0
            [2, 6, 3], [3, 6, 7],  # y = 1
            [0, 4, 2], [2, 4, 6],  # x = 0
            [1, 3, 5], [3, 7, 5],  # x = 1
        ],
        dtype=np.int64,
    )
    parts = np.full(len(faces), 9, dtype=np.int64)
    return np.repeat(v[None], frames, axis=0), faces, parts


@pytest.fixture
def bounce():
    import humos

    return humos.load(REFERENCE / "ref_bounce.npz")
