"""Simulated scans of a clean tone tile: what a flatbed scanner or a phone does to a drawing.

Used by the tests and the benchmark of the scan clean-up (:mod:`hatchgen.handdrawn.scan`), deterministic
for a given seed: skew (the page rotated on the glass, light fill in the corners), a paper frame, grey
paper, light falling off in one direction, a black strip where the scanner lid ended, noise and JPEG.
"""
from __future__ import annotations

import io

import numpy as np

__all__ = ["simulate_scan"]


def simulate_scan(tile: np.ndarray, *, skew: float = 0.0, falloff: float = 0.0, direction: float = 0.0,
                  paper: float = 1.0, noise: float = 0.0, quality: int | None = None, frame: int = 0,
                  lid: int = 0, seed: int = 0) -> np.ndarray:
    """A uint8 "scan" of a float tile (1 = paper).

    Parameters
    ----------
    tile : ndarray
        2-D float drawing in [0, 1] (or uint8).
    skew : float
        Rotation of the page in degrees (counter-clockwise), filled with paper.
    falloff : float
        Light lost from one side of the scan to the other (0.25 = 25 %).
    direction : float
        Direction in degrees in which the light falls (0 = towards the right, 90 = towards the bottom).
    paper : float
        Paper brightness (1 = white).
    noise : float
        Standard deviation of additive Gaussian noise.
    quality : int, optional
        JPEG quality of the stored scan (None = lossless).
    frame : int
        Width in pixels of blank paper around the drawing, on the page (rotates with it).
    lid : int
        Width in pixels of a black strip along the left edge of the scan (where the lid ended).
    seed : int
        Seed of the noise.

    Examples
    --------
    >>> import numpy as np
    >>> scan = simulate_scan(np.ones((32, 32)), paper=0.8, frame=4, lid=3)
    >>> scan.shape, int(scan[16, 0]) < 40, int(scan[16, 20])
    ((40, 40), True, 204)
    """
    from PIL import Image
    from skimage.transform import rotate

    f = np.asarray(tile, dtype=np.float64)
    f = f / 255.0 if np.asarray(tile).dtype == np.uint8 else f
    page = np.pad(f, frame, mode="constant", constant_values=1.0)
    if skew:
        page = rotate(page, skew, resize=False, order=3, mode="constant", cval=1.0)
    h, w = page.shape
    yy, xx = np.mgrid[0:h, 0:w]
    ux, uy = np.cos(np.radians(direction)), np.sin(np.radians(direction))
    t = xx * ux + yy * uy
    t = (t - t.min()) / max(float(np.ptp(t)), 1e-9)
    scan = page * paper * (1.0 - falloff * t)
    if lid:
        scan[:, :lid] = 0.06
    scan = scan + np.random.default_rng(seed).normal(0.0, noise, scan.shape) if noise else scan
    out = np.clip(np.rint(scan * 255.0), 0, 255).astype(np.uint8)
    if quality is not None:
        buf = io.BytesIO()
        Image.fromarray(out, mode="L").save(buf, format="JPEG", quality=int(quality))
        out = np.asarray(Image.open(io.BytesIO(buf.getvalue())).convert("L"), dtype=np.uint8)
    return out


#: the ranges of :func:`random_case` (the scan clean-up is tested over these)
RANGES = {"skew": (-3.0, 3.0), "falloff": (0.0, 0.25), "direction": (0.0, 360.0), "paper": (0.75, 1.0),
          "noise": (0.0, 0.03), "quality": (70, 95)}


def random_case(seed: int, *, side: int = 256) -> dict:
    """Scan parameters drawn uniformly from ``RANGES`` (plus a frame and, every other seed, a lid strip).

    Examples
    --------
    >>> c = random_case(3)
    >>> -3 <= c["skew"] <= 3 and 0 <= c["falloff"] <= 0.25 and 70 <= c["quality"] <= 95
    True
    """
    rng = np.random.default_rng(seed)
    u = {k: float(rng.uniform(*v)) for k, v in RANGES.items()}
    u["quality"] = int(round(u["quality"]))
    u["frame"] = int(rng.integers(side // 16, side // 8))
    u["lid"] = int(rng.integers(side // 40, side // 20)) if seed % 2 else 0
    u["seed"] = int(seed)
    return u


def simulate_set(tiles, case: dict) -> list:
    """One scan per tile with the same scanner settings (``case``), noise seeded per tile.

    Examples
    --------
    >>> import numpy as np
    >>> scans = simulate_set([np.ones((32, 32))] * 2, {"paper": 0.9, "noise": 0.01, "seed": 1})
    >>> len(scans), scans[0].dtype.name, bool((scans[0] != scans[1]).any())
    (2, 'uint8', True)
    """
    params = {k: v for k, v in case.items() if k != "seed"}
    return [simulate_scan(t, seed=int(case.get("seed", 0)) * 1000 + i, **params) for i, t in enumerate(tiles)]
