"""Orbit camera and light in the seed's polar coordinates (Y up), float64 matrices.

``eye = r·(sinθ·cosφ, cosθ, sinθ·sinφ)``; θ is clamped to [0.01, π − 0.01],
φ wrapped to [0, 2π), r clamped to [``R_MIN``, ``R_MAX``]. Matrices are
row-major numpy arrays acting on column vectors (``clip = P @ V @ p``); upload
them transposed (or as ``M.T.astype('f4').tobytes()``) to a GLSL ``mat4``.
Compose ``P @ V`` in float64 before the float32 cast: at r = 1e7 the
separate matrices cancel catastrophically in float32, the product does not.
"""
from __future__ import annotations

import math

import numpy as np

from hatchgen.errors import InputError

__all__ = [
    "THETA_MIN",
    "THETA_MAX",
    "R_MIN",
    "R_MAX",
    "orbit_position",
    "clamp_orbit",
    "look_at",
    "perspective",
    "clip_planes",
    "view_projection",
]

THETA_MIN = 0.01
THETA_MAX = math.pi - 0.01
#: closest orbit radius (the mesh fits the unit sphere, so this is inside it: allowed, but clamped above 0)
R_MIN = 1e-3
#: farthest orbit radius: beyond this the object is far below one pixel and float64 depth still works
R_MAX = 1e7


def orbit_position(theta, phi, r):
    """``r·(sinθ·cosφ, cosθ, sinθ·sinφ)`` as a float64 array (3,), exactly as the seed.

    Examples
    --------
    >>> orbit_position(np.pi / 2, 0.0, 2.0).round(12).tolist()
    [2.0, 0.0, 0.0]
    """
    theta, phi, r = float(theta), float(phi), float(r)
    return r * np.array([math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi)])


def clamp_orbit(theta, phi, r, *, name="camera"):
    """Clamp θ to [0.01, π−0.01], wrap φ to [0, 2π), clamp r to [R_MIN, R_MAX].

    Returns ``(theta, phi, r, notes)``; ``notes`` says what was changed.
    Non-finite values are an InputError.

    Examples
    --------
    >>> theta, phi, r, notes = clamp_orbit(0.0, -np.pi / 2, -5.0)
    >>> round(theta, 6), round(phi, 6), r
    (0.01, 4.712389, 0.001)
    >>> notes[-1]
    'camera.r: -5 clamped to 0.001 (allowed: 0.001..1e+07)'
    """
    values = {"theta": theta, "phi": phi, "r": r}
    for key, value in values.items():
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) or not math.isfinite(value):
            raise InputError(f"{name}.{key}: {value!r} is not a finite number (allowed: a finite float)")
    theta, phi, r = float(theta), float(phi), float(r)
    notes = []
    clamped_theta = min(max(theta, THETA_MIN), THETA_MAX)
    if clamped_theta != theta:
        notes.append(f"{name}.theta: {theta:.6g} clamped to {clamped_theta:.6g} (allowed: 0.01..pi-0.01)")
    wrapped_phi = phi % (2.0 * math.pi)
    if wrapped_phi >= 2.0 * math.pi:  # -tiny % 2pi rounds to 2pi
        wrapped_phi = 0.0
    clamped_r = min(max(r, R_MIN), R_MAX)
    if clamped_r != r:
        notes.append(f"{name}.r: {r:.6g} clamped to {clamped_r:.6g} (allowed: {R_MIN:g}..{R_MAX:g})")
    return clamped_theta, wrapped_phi, clamped_r, notes


def look_at(eye, target=(0.0, 0.0, 0.0), up=(0.0, 1.0, 0.0)):
    """View matrix (world -> camera, camera looks down −Z), float64 (4, 4).

    When the view direction is (nearly) parallel to ``up``, the world axis
    least aligned with the view is used as up instead, so the matrix stays
    orthonormal and finite.

    Examples
    --------
    >>> V = look_at([0.0, 0.0, 5.0])
    >>> (V @ [0.0, 0.0, 0.0, 1.0]).tolist()
    [0.0, 0.0, -5.0, 1.0]
    >>> bool(np.isfinite(look_at([0.0, 3.0, 0.0])).all())
    True
    """
    eye = np.asarray(eye, dtype=np.float64)
    target = np.asarray(target, dtype=np.float64)
    up = np.asarray(up, dtype=np.float64)
    forward = target - eye
    if not (np.isfinite(forward).all() and np.isfinite(up).all()):
        raise InputError(f"look_at: eye {eye.tolist()}, target {target.tolist()}, up {up.tolist()} (allowed: finite)")
    distance = np.linalg.norm(forward)
    if distance == 0.0:
        raise InputError(f"look_at: eye {eye.tolist()} equals the target (allowed: distinct points)")
    forward = forward / distance
    up_norm = np.linalg.norm(up)
    up = up / up_norm if up_norm > 0 else np.array([0.0, 1.0, 0.0])
    side = np.cross(forward, up)
    if np.linalg.norm(side) < 1e-6:
        up = np.eye(3)[np.argmin(np.abs(forward))]
        side = np.cross(forward, up)
    side /= np.linalg.norm(side)
    true_up = np.cross(side, forward)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = side, true_up, -forward
    view[:3, 3] = -view[:3, :3] @ eye
    return view


def perspective(fov_deg, aspect, near, far):
    """OpenGL perspective projection (depth −1..1), float64 (4, 4).

    Examples
    --------
    >>> P = perspective(90.0, 1.0, 1.0, 3.0)
    >>> clip = P @ [0.0, 0.0, -1.0, 1.0]
    >>> (clip[2] / clip[3]).round(12)
    np.float64(-1.0)
    """
    checks = {
        "fov": (fov_deg, 0.0 < fov_deg < 180.0, "0 < fov < 180 degrees"),
        "aspect": (aspect, aspect > 0, "> 0"),
        "near": (near, near > 0, "> 0"),
        "far": (far, far > near, "> near"),
    }
    for key, (value, ok, allowed) in checks.items():
        if not (math.isfinite(value) and ok):
            raise InputError(f"perspective {key}: {value!r} (allowed: {allowed})")
    f = 1.0 / math.tan(math.radians(fov_deg) / 2.0)
    depth = far - near
    projection = np.zeros((4, 4))
    projection[0, 0] = f / aspect
    projection[1, 1] = f
    projection[2, 2] = -(far + near) / depth
    projection[2, 3] = -2.0 * far * near / depth
    projection[3, 2] = -1.0
    return projection


def clip_planes(r, *, radius=1.0):
    """Near and far planes for a camera at distance ``r`` from a mesh in the sphere of ``radius``.

    ``near = max(r − 1.5·radius, r·1e-3, 1e-6)`` and ``far = r + 1.5·radius``: the
    object fills the depth range (far/near is about 1 at r = 1e7, at most
    ~1e3·(1 + 1.5/r) outside the sphere), with a margin of 0.5·radius.

    Examples
    --------
    >>> clip_planes(6.0)
    (4.5, 7.5)
    >>> clip_planes(1e-3)
    (1e-06, 1.501)
    """
    r = float(r)
    if not (math.isfinite(r) and r > 0):
        raise InputError(f"camera.r: {r!r} (allowed: > 0; clamp with clamp_orbit first)")
    margin = 1.5 * float(radius)
    return max(r - margin, r * 1e-3, 1e-6), r + margin


def view_projection(theta, phi, r, *, fov_deg=40.0, aspect=1.0, target=(0.0, 0.0, 0.0)):
    """``(P @ V, eye, notes)`` for an orbit camera, composed in float64.

    The orbit is clamped first (``notes`` says how); near/far come from
    :func:`clip_planes`.

    Examples
    --------
    >>> M, eye, notes = view_projection(1.2, 0.0, 6.0)
    >>> clip = M @ [0.0, 0.0, 0.0, 1.0]
    >>> bool(abs(clip[0] / clip[3]) < 1e-12 and abs(clip[1] / clip[3]) < 1e-12)
    True
    """
    theta, phi, r, notes = clamp_orbit(theta, phi, r)
    eye = orbit_position(theta, phi, r) + np.asarray(target, dtype=np.float64)
    near, far = clip_planes(r)
    return perspective(fov_deg, aspect, near, far) @ look_at(eye, target), eye, notes
