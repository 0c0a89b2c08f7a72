"""humos.evaluate against the numpy implementation a researcher would write.

    python benches/python/bench_evaluate.py [--frames 200] [--repeat 5]

The body is synthetic and SMPL-sized (6,892 vertices, 13,780 faces: a closed
ellipsoid with a flat sole, 1.7 m tall), swaying, bobbing and tilting for
200 frames at 20 fps (so protocol `humos` evaluates every frame), with four
foot joints named as SMPL names them. It is one part (all torso), so the
per-vertex masses of protocol `humos` (a part's volume shared among its
vertices, scaled to 72.4 kg) are uniform and the baseline needs no part caps.

The baseline follows docs/metrics.md: CoM from vertex masses, the ZMP from
second differences with the authors' denominator m (g - a_z) + 1e-6 and the
rate of angular momentum, the pressure CoP over 20,000 area-weighted surface
samples with np.exp, contact vertices (below 5 cm, moving < 2 cm to the next
frame), a monotone-chain hull per frame, the ZMP's signed distance to it, and
penetrate / float / skate / stability / BoS distance / L_dyn. Its surface
samples are its own (numpy's generator, not humos's ChaCha8 stream), so the
CoP and L_dyn agree statistically, not bit for bit; every other metric and
the CoM and ZMP series agree to 1e-6.
"""

import argparse
import time

import numpy as np

import humos

MASS, G, ALPHA, GAMMA, N_P, RHO = 72.4, 9.8, 100.0, 30.0, 20000, 30.0


def body(n_lat=66, n_lon=106):
    """A closed UV ellipsoid (half-axes 0.16, 0.11, 0.85 m) on z = 0, sole flattened."""
    theta = np.linspace(0, np.pi, n_lat + 1)[1:-1]
    phi = np.linspace(0, 2 * np.pi, n_lon, endpoint=False)
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    ring = np.stack([0.16 * np.sin(th) * np.cos(ph), 0.11 * np.sin(th) * np.sin(ph), -0.85 * np.cos(th)], -1)
    v = np.concatenate([[[0, 0, -0.85]], ring.reshape(-1, 3), [[0, 0, 0.85]]]) + [0, 0, 0.85]
    v[:, 2] = np.maximum(v[:, 2], 0.02) - 0.02  # a flat sole: many vertices touch the ground
    idx = 1 + np.arange((n_lat - 1) * n_lon).reshape(n_lat - 1, n_lon)
    nxt = np.roll(idx, -1, axis=1)
    faces = [np.stack([np.zeros(n_lon, int), nxt[0], idx[0]], 1)]
    faces.append(np.stack([idx[:-1], nxt[:-1], idx[1:]], -1).reshape(-1, 3))
    faces.append(np.stack([nxt[:-1], nxt[1:], idx[1:]], -1).reshape(-1, 3))
    top = len(v) - 1
    faces.append(np.stack([idx[-1], nxt[-1], np.full(n_lon, top)], 1))
    return v, np.concatenate(faces).astype(np.int64)


def motion(frames, fps=20.0):
    rest, faces = body()
    t = np.arange(frames) / fps
    tilt = 0.04 * np.sin(2 * np.pi * 0.7 * t)  # about y, through the origin
    c, s = np.cos(tilt), np.sin(tilt)
    x = rest[None, :, 0] * c[:, None] + rest[None, :, 2] * s[:, None]
    z = -rest[None, :, 0] * s[:, None] + rest[None, :, 2] * c[:, None]
    x = x + (0.12 * np.sin(2 * np.pi * 0.5 * t) + 0.02 * t)[:, None]
    z = z + (0.012 * np.sin(2 * np.pi * 1.3 * t) - 0.002)[:, None]
    y = np.broadcast_to(rest[None, :, 1], x.shape)
    vertices = np.stack([x, y, z], -1).astype(np.float32)
    sole = np.argsort(rest[:, 2] + 0.01 * np.abs(rest[:, 1]))
    feet = [sole[np.argmin(rest[sole[:40], 0])], sole[np.argmax(rest[sole[:40], 0])]]
    joints = vertices[:, [feet[0], feet[1], feet[0], feet[1]]] + np.float32([0, 0, 0.005])
    names = ["left_ankle", "left_foot", "right_ankle", "right_foot"]
    return vertices, faces, joints, names


# ---------------------------------------------------------------- the baseline


def hull(points):
    """Andrew's monotone chain, counter-clockwise; None below 3 non-collinear points."""
    pts = sorted(set(map(tuple, points)))
    if len(pts) < 3:
        return None

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    h = np.array(lower[:-1] + upper[:-1])
    return h if len(h) >= 3 else None


def signed_distance(h, q):
    """Negative inside (distance to the nearest edge), positive outside."""
    a, b = h, np.roll(h, -1, axis=0)
    ab, aq = b - a, q - a
    u = np.clip((aq * ab).sum(1) / (ab * ab).sum(1), 0, 1)
    d = np.sqrt((((a + u[:, None] * ab) - q) ** 2).sum(1)).min()
    inside = np.all(ab[:, 0] * aq[:, 1] - ab[:, 1] * aq[:, 0] > 0)
    return -d if inside else d


def numpy_humos(vertices, faces, joints, fps=20.0, seed=0):
    v = vertices.astype(np.float64)
    T, V, _ = v.shape
    h = 1.0 / fps
    m_v = np.full(V, MASS / V)  # one part: its volume shared equally, scaled to MASS
    com = np.einsum("v,tvk->tk", m_v, v) / MASS
    acc_v = (v[2:] - 2 * v[1:-1] + v[:-2]) / h**2
    acc_g = (com[2:] - 2 * com[1:-1] + com[:-2]) / h**2
    hdot = np.cross(v[1:-1] - com[1:-1, None], m_v[None, :, None] * acc_v).sum(1)
    d = MASS * (G - acc_g[:, 2]) + 1e-6
    zmp = np.empty((T, 2))
    zmp[1:-1, 0] = com[1:-1, 0] - (MASS * com[1:-1, 2] * acc_g[:, 0] + hdot[:, 1]) / d
    zmp[1:-1, 1] = com[1:-1, 1] - (MASS * com[1:-1, 2] * acc_g[:, 1] - hdot[:, 0]) / d
    zmp[0], zmp[-1] = zmp[1], zmp[-2]

    # Pressure CoP: stratified area-weighted samples on frame 0, carried along.
    tri = v[0][faces]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    rng = np.random.default_rng(seed)
    cum = np.cumsum(area) / area.sum()
    face = np.minimum(np.searchsorted(cum, (np.arange(N_P) + rng.random(N_P)) / N_P), len(faces) - 1)
    su, r = np.sqrt(rng.random(N_P)), rng.random(N_P)
    bary = np.stack([1 - su, su * (1 - r), su * r], 1)
    samples = np.einsum("sk,tskd->tsd", bary, v[:, faces[face]])
    hs = samples[..., 2]
    rho = np.where(hs < 0, 1 - ALPHA * hs, np.exp(-GAMMA * hs))
    cop = (rho[..., None] * samples[..., :2]).sum(1) / (rho.sum(1)[:, None] + 1e-6)
    cop = np.where(rho.max(1)[:, None] < 5e-4, com[:, :2], cop)

    zmin = v[..., 2].min(1)
    nb = np.concatenate([v[1:], v[-2:-1]])
    moving = np.linalg.norm(nb - v, axis=2)
    dist = np.zeros(T)
    for t in range(T):
        c = v[t, (v[t, :, 2] < 0.05) & (moving[t] < 0.02), :2]
        hl = hull(c)
        dist[t] = 0.0 if hl is None else signed_distance(hl, zmp[t])

    band = 0.005
    pen, flo = zmin[zmin < -band], zmin[zmin >= band]
    step = np.hypot(*(joints[1:, :, :2] - joints[:-1, :, :2]).transpose(2, 0, 1).astype(np.float64))
    contact = (joints[1:, :, 2] < 0.015) & (joints[:-1, :, 2] < 0.015)
    res = np.linalg.norm(cop[1:-1] - zmp[1:-1], axis=1)
    outside = dist[dist > 0]
    metrics = {
        "penetrate_cm": -pen.mean() * 100 if len(pen) else 0.0,
        "float_cm": flo.mean() * 100 if len(flo) else 0.0,
        "skate_pct": 100.0 * (contact & (step > 0)).mean(),
        "skate_speed_cms": (step * contact * fps).mean() * 100,
        "dyn_stability_pct": 100.0 * (dist < 0).mean(),
        "bos_dist_cm": outside.mean() * 100 if len(outside) else None,
        "l_dyn": (RHO**2 * res**2 / (res**2 + RHO**2)).mean(),
    }
    return metrics, com, zmp, cop


def best_of(repeat, f):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - start)
    return min(times), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=200)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    vertices, faces, joints, names = motion(args.frames)
    parts = np.full(len(faces), 9)
    t_humos, r = best_of(args.repeat, lambda: humos.evaluate(
        vertices, faces, fps=20, parts=parts, joints=joints, joint_names=names))
    t_numpy, (base, com, zmp, cop) = best_of(max(1, args.repeat // 2), lambda: numpy_humos(vertices, faces, joints))

    mine = r.to_dict()
    print(f"body: {vertices.shape[1]} vertices, {len(faces)} faces, {vertices.shape[0]} frames at 20 fps")
    print(f"{'metric':<20}{'humos':>14}{'numpy':>14}")
    for key in humos.METRIC_KEYS:
        fmt = lambda x: "None" if x is None else f"{x:.6f}"
        print(f"{key:<20}{fmt(mine[key]):>14}{fmt(base[key]):>14}")
    np.testing.assert_allclose(r.com, com, atol=1e-6)
    np.testing.assert_allclose(r.zmp, zmp, atol=1e-6)
    cop_diff = np.abs(r.cop - cop).max()
    for key in humos.METRIC_KEYS:
        if key == "l_dyn":
            continue
        if base[key] is None:
            assert mine[key] is None, key
        else:
            assert abs(mine[key] - base[key]) <= 1e-6 * max(1.0, abs(base[key])), (key, mine[key], base[key])
    l_rel = abs(mine["l_dyn"] - base["l_dyn"]) / base["l_dyn"]
    assert cop_diff < 2e-3 and l_rel < 0.05, (cop_diff, l_rel)
    print(f"CoM, ZMP and every metric but L_dyn agree to 1e-6; CoP within {cop_diff * 1000:.3f} mm "
          f"and L_dyn within {100 * l_rel:.2f} % (different surface samples)")
    print(f"humos.evaluate: {t_humos * 1000:9.2f} ms  ({args.frames / t_humos:,.0f} frames/s)")
    print(f"numpy baseline: {t_numpy * 1000:9.2f} ms  ({args.frames / t_numpy:,.0f} frames/s)")
    print(f"speed-up: {t_numpy / t_humos:.0f}x")


if __name__ == "__main__":
    main()
