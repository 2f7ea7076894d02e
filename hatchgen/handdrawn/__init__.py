"""Import of drawn or scanned tone sets as calibrated, tileable, monotone atlases.

Steps of :func:`import_tones` (:mod:`.pipeline`, one function per step; each one reported):

1. load and validate every source (:mod:`.load`): modes, alpha over paper,
   16-bit, sizes; nothing is computed before every input is known good;
2. scan clean-up (:mod:`.scan`), each step doing nothing on a clean set: an optional
   per-image crop (photos), flat-field (:mod:`.flatfield`), deskew (:mod:`.deskew`),
   crop of rotation corners and scan borders to the largest clean square (:mod:`.border`);
3. resample to a power-of-two square with a periodic Lanczos filter
   (:func:`.seams.resample_periodic`) when the tiles are not one already;
4. order the images lightest to darkest and choose (or reuse) one per target
   tone (:func:`.calibrate.choose_sources`);
5. remove wrap-around seams where the seam ratio is above 1.2
   (:func:`.seams.make_tileable`);
6. calibrate each tone onto its target darkness with a monotone tone curve,
   levelled by default (:mod:`.level`: the curve varies smoothly so the local ink
   coverage is even and the tile tiles without bands); with ``nested=True``
   (default) each tone is also composited under the lighter one, so ink never
   disappears in a darker tone; a seam or stroke break calibration brings back
   gets one cut shared by all tones;
7. mip chain by area filtering (:func:`hatchgen.mips.box_chain`), optionally
   with contrast-preserving levels, then strictly increasing darkness is
   enforced at every level.

:mod:`.degrade` simulates scans of clean tiles (tests, benchmark); :mod:`.continuity` measures
stroke continuity across cuts and the wrap, light falloff left in a tile, and a tile's stroke
orientation (from its power spectrum).
"""
from __future__ import annotations

from .pipeline import LICENCE_NOTE, SEAM_FIX_ABOVE, TARGET_TOLERANCE, default_targets, import_tones

__all__ = ["import_tones", "default_targets", "SEAM_FIX_ABOVE", "LICENCE_NOTE", "TARGET_TOLERANCE"]
