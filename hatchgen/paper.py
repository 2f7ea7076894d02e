"""Procedural paper grain: a seeded, tileable uint8 texture (255 = the paper's top, darker = pits).

Two components, both periodic (filtered in the Fourier domain, so the tile
wraps seamlessly): a fine isotropic grain (the tooth of the paper) and long,
faint fibres (anisotropic noise). Pure numpy; same size and seed give the
same bytes.
"""
from __future__ import annotations

import numpy as np

from hatchgen.errors import InputError

__all__ = ["make_paper_grain"]


def _filtered_noise(rng, size: int, sigma_x: float, sigma_y: float) -> np.ndarray:
    f = np.fft.fftfreq(size) * size
    fy, fx = f[:, None], f[None, :]
    amp = np.exp(-(fx ** 2) / (2 * sigma_x ** 2) - (fy ** 2) / (2 * sigma_y ** 2))
    field = np.real(np.fft.ifft2(np.fft.fft2(rng.standard_normal((size, size))) * amp))
    return (field - field.mean()) / (field.std() + 1e-12)


def make_paper_grain(*, size: int = 256, seed: int = 0, tooth: float = 0.7, fibres: float = 0.3) -> np.ndarray:
    """A ``(size, size)`` uint8 paper grain; ``tooth`` and ``fibres`` weigh the two components.

    Examples
    --------
    >>> g = make_paper_grain(size=64, seed=1)
    >>> g.shape, g.dtype.name, int(g.max()), bool(np.array_equal(g, make_paper_grain(size=64, seed=1)))
    ((64, 64), 'uint8', 255, True)
    >>> bool(np.array_equal(g, make_paper_grain(size=64, seed=2)))
    False
    """
    if not isinstance(size, (int, np.integer)) or size < 8 or size & (size - 1):
        raise InputError(f"paper grain size: {size!r} is not a power of two >= 8 (allowed: 8, 16, ..., 4096)")
    rng = np.random.default_rng(seed)
    tooth_field = _filtered_noise(rng, size, size / 6.0, size / 6.0)
    fibre_field = _filtered_noise(rng, size, size / 5.0, size / 80.0)
    height = tooth * tooth_field + fibres * fibre_field
    depth = np.clip((height.max() - height) / (height.max() - np.percentile(height, 1)), 0.0, 1.0)
    return np.round(255.0 * (1.0 - depth)).astype(np.uint8)
