"""A default view that shows the model: turn the default camera toward a model it would see edge-on.

The seed's default camera looks from ``θ = 1.2, φ = 0`` (nearly along +x), which
sees a model lying in the z = 0 plane exactly edge-on: a blank frame. When a
scene sets no camera (``[camera].auto``), :func:`default_view` measures the
model's projected area from the default direction, ``Σ |A_f · d|`` over the
faces (area vectors ``A_f``; a closed surface counts twice, so closed models
are never turned by mistake), against its bounding circle ``π r²``. Below
``VISIBLE_FRACTION`` the camera turns to the model's most visible axis: the
world axis or principal axis (of the area-weighted face centroids; for a planar
model its normal) with the largest projected area, from the side its faces
face.

``VISIBLE_FRACTION = 0.25``: a quarter of the bounding circle, about 13 % of a
square frame at the default ``r = 3.5``, ``fov = 40`` (the unit bounding
circle covers 53 % of it). A cube is at 0.85 or more from any direction, a
square seen face-on at 0.64; the z = 0 square at the default direction is at 0,
the y = 0 square at 0.23 (it is seen at 21 degrees).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["VISIBLE_FRACTION", "projected_fraction", "most_visible_direction", "default_view"]

VISIBLE_FRACTION = 0.25
#: a world axis is preferred to a principal axis that shows at most this much more (1 %: within 8 degrees)
WORLD_AXIS_SLACK = 0.01
_AXIS_NAMES = ("x", "y", "z")


def _area_vectors(positions, faces):
    p = np.asarray(positions, np.float64)
    f = np.asarray(faces, np.int64)
    return 0.5 * np.cross(p[f[:, 1]] - p[f[:, 0]], p[f[:, 2]] - p[f[:, 0]])


def projected_fraction(positions, faces, directions):
    """``Σ_f |A_f · d| / (π r²)`` for each unit direction ``d`` (rows), ``r`` = the farthest vertex from 0.

    Examples
    --------
    >>> p = np.array([[-1.0, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]) / np.sqrt(2)
    >>> f = np.array([[0, 1, 2], [0, 2, 3]])
    >>> projected_fraction(p, f, np.eye(3)).round(4).tolist()
    [0.0, 0.0, 0.6366]
    """
    areas = _area_vectors(positions, faces)
    radius2 = float(np.einsum("ij,ij->i", positions, positions).max())
    return np.abs(areas @ np.atleast_2d(directions).T).sum(axis=0) / (math.pi * radius2)


def most_visible_direction(positions, faces, *, toward=(1.0, 0.0, 0.0)):
    """``(unit direction to look from, name)``: the world or principal axis of largest projected area.

    World axes win within ``WORLD_AXIS_SLACK``. The sign puts the eye on the side the faces face (their summed
    area vector), or, for a closed model, on the side of ``toward``.

    Examples
    --------
    >>> p = np.array([[-1.0, 0, -1], [1, 0, -1], [1, 0, 1], [-1, 0, 1]])
    >>> d, name = most_visible_direction(p, np.array([[0, 2, 1], [0, 3, 2]]))
    >>> d.round(6).tolist(), name
    ([0.0, 1.0, 0.0], '+y')
    """
    areas = _area_vectors(positions, faces)
    weight = np.linalg.norm(areas, axis=1)
    centroid = np.asarray(positions, np.float64)[np.asarray(faces, np.int64)].mean(axis=1)
    mean = (weight[:, None] * centroid).sum(axis=0) / max(weight.sum(), 1e-300)
    spread = centroid - mean
    _, principal = np.linalg.eigh((weight[:, None] * spread).T @ spread)
    candidates = np.vstack([np.eye(3), principal[:, ::-1].T])   # x, y, z, then principal axes (largest first)
    score = np.abs(areas @ candidates.T).sum(axis=0)
    best = int(np.flatnonzero(score >= score.max() * (1.0 - WORLD_AXIS_SLACK))[0])
    direction = candidates[best]
    net = float(areas.sum(axis=0) @ direction)
    if abs(net) <= 1e-9 * score[best]:
        net = float(np.dot(direction, toward)) or 1.0
    direction = direction * (1.0 if net > 0 else -1.0)
    name = ("+" if direction[best] > 0 else "-") + _AXIS_NAMES[best] if best < 3 else \
        "(" + ", ".join(f"{v:.3g}" for v in direction) + ")"
    return direction, name


def default_view(positions, faces, *, theta, phi, fraction=VISIBLE_FRACTION):
    """``None`` when the orbit view ``(theta, phi)`` sees at least ``fraction``; else the turned view.

    Returns a dict: ``theta``, ``phi`` (the new orbit angles, θ within [0.01, π − 0.01]), ``seen``
    and ``seen_after`` (projected fractions before and after), ``axis`` (its name) and ``note``
    (one line for the CLI).

    Examples
    --------
    >>> p = np.array([[-1.0, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]) / np.sqrt(2)
    >>> view = default_view(p, np.array([[0, 1, 2], [0, 2, 3]]), theta=1.2, phi=0.0)
    >>> round(view["theta"], 6), round(view["phi"], 6), view["axis"]
    (1.570796, 1.570796, '+z')
    >>> default_view(p, np.array([[0, 1, 2], [0, 2, 3]]), theta=1.5, phi=1.5) is None
    True
    """
    from renderer.scene.camera import THETA_MAX, THETA_MIN, orbit_position

    eye = orbit_position(theta, phi, 1.0)
    seen = float(projected_fraction(positions, faces, eye)[0])
    if seen >= fraction:
        return None
    direction, axis = most_visible_direction(positions, faces, toward=eye)
    new_theta = min(max(math.acos(max(-1.0, min(1.0, float(direction[1])))), THETA_MIN), THETA_MAX)
    new_phi = math.atan2(float(direction[2]), float(direction[0])) % (2.0 * math.pi)
    after = float(projected_fraction(positions, faces, orbit_position(new_theta, new_phi, 1.0))[0])
    note = (f"camera: the default view (theta {theta:.4g}, phi {phi:.4g}) sees {seen:.0%} of the model's bounding "
            f"circle (below {fraction:.0%}): turned to look from {axis} (theta {new_theta:.4g}, phi {new_phi:.4g}), "
            f"{after:.0%}; any [camera] key or --theta/--phi/--r keeps the camera as given")
    return {"theta": new_theta, "phi": new_phi, "seen": seen, "seen_after": after, "axis": axis, "note": note}
