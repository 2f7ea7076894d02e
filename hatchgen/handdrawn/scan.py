"""Scan clean-up of a tone set before import: user crop, flat-field, deskew, border crop.

Each step is its own function over arrays and reports what it found; :func:`clean_scans` runs them in
order. Steps that find nothing to do change nothing (a clean PNG set comes out as it went in):

1. ``crop`` (optional, per image, for photos of a page): the rectangle ``x, y, w, h`` the user gives;
2. ``flat_field`` (:mod:`.flatfield`): divide out the paper's brightness field;
3. ``deskew`` (:mod:`.deskew`): rotate the set so its strokes lie on the tile axes (or on ``angle``);
4. ``crop_border`` (:mod:`.border`): cut away the rotation's fill corners and any scan border (a blank
   paper frame, a black lid strip), keeping the largest clean square.

Perspective correction (photos taken at a slant) is not done: crop a part of the photo that is nearly
frontal with ``crops``.
"""
from __future__ import annotations

import numpy as np

from hatchgen.errors import InputError

__all__ = ["clean_scans", "apply_crops", "parse_crop", "MIN_CLEAN_SHARE"]

MIN_CLEAN_SHARE = 0.5   #: a border crop keeping less than this share of the side is not trusted


def parse_crop(text) -> tuple[int, int, int, int]:
    """``"x,y,w,h"`` -> (x, y, w, h) of non-negative integers; InputError naming ``crop`` otherwise.

    Examples
    --------
    >>> parse_crop("10, 20,100,100")
    (10, 20, 100, 100)
    """
    if isinstance(text, (tuple, list)):
        parts = list(text)
    else:
        parts = str(text).replace(" ", "").split(",")
    try:
        vals = tuple(int(p) for p in parts)
    except (TypeError, ValueError):
        vals = ()
    if len(vals) != 4 or min(vals) < 0:
        raise InputError(f"{text!r} is not a rectangle x,y,w,h of non-negative whole pixels "
                         "(allowed: e.g. 40,40,512,512)", keyword="crop")
    return vals


def apply_crops(images, infos, crops) -> list:
    """Cut each image to its ``(x, y, w, h)`` (one rectangle for all, or one per image).

    Examples
    --------
    >>> import numpy as np
    >>> [a.shape for a in apply_crops([np.ones((40, 50))], [{"path": "a"}], [(5, 0, 20, 30)])]
    [(30, 20)]
    """
    from .load import MIN_SIDE

    rects = [parse_crop(c) for c in crops]
    if len(rects) not in (1, len(images)):
        raise InputError(f"{len(rects)} rectangles given for {len(images)} images "
                         "(allowed: one for all images, or one per image)", keyword="crop")
    rects = rects * len(images) if len(rects) == 1 else rects
    out = []
    for img, info, (x, y, w, h) in zip(images, infos, rects):
        ih, iw = img.shape
        if w < MIN_SIDE or h < MIN_SIDE or x + w > iw or y + h > ih:
            raise InputError(f"{x},{y},{w},{h} does not fit {info['path']} ({iw}×{ih}) (allowed: a rectangle "
                             f"inside the image with sides of at least {MIN_SIDE} px)", keyword="crop")
        out.append(img[y:y + h, x:x + w].copy())
    return out


def _borders(images, enabled: bool) -> list:
    from .border import border_mask

    if not enabled:
        return [np.zeros(im.shape, bool) for im in images]
    return [border_mask(im) for im in images]


def _shrink(valid: np.ndarray, by: int = 8) -> np.ndarray:
    """``valid`` less ``by`` pixels next to any invalid pixel (a square minimum filter)."""
    from scipy.ndimage import minimum_filter

    return minimum_filter(valid.astype(np.uint8), size=2 * by + 1, mode="constant", cval=0) > 0


def _deskew(images, borders, *, angle, enabled: bool) -> tuple[list, list, dict]:
    """Rotate every image by the set's skew correction; return (images, valid masks, report)."""
    from .deskew import rotate_image, set_orientation, skew_rotation

    valid = [~b for b in borders]
    if not enabled:
        return list(images), valid, {"enabled": False}
    side = min(min(im.shape) for im in images)
    # the drawing's own edge (where a border was found) is a straight line at the skew: keep it out
    inner = [v if v.all() else _shrink(v) for v in valid]
    orient = set_orientation(images, valid=inner)
    rot = skew_rotation(orient, side=side, angle=angle)
    report = {"enabled": True, "orientation": orient, "rotation": rot, "angle": angle,
              "method": "structure tensor, ink-weighted 4θ vote, re-measured once turned back"}
    if rot == 0.0:
        report["after"] = orient["skew"]
        return list(images), valid, report
    pairs = [rotate_image(im, rot, valid=v) for im, v in zip(images, valid)]
    inner = [_shrink(p[1]) for p in pairs]
    report["after"] = set_orientation([p[0] for p in pairs], valid=inner)["skew"]
    return [p[0] for p in pairs], [p[1] for p in pairs], report


def _crop_squares(images, valid, infos, *, margin: int = 1) -> tuple[list, list, list]:
    """The largest clean square of each image; return (images, squares, notes)."""
    from .border import largest_clean_square

    out, squares, notes = [], [], []
    for img, ok, info in zip(images, valid, infos):
        if ok.all():
            out.append(img)
            squares.append(None)
            continue
        top, left, side = largest_clean_square(~ok)
        top, left, side = top + margin, left + margin, side - 2 * margin
        if side < MIN_CLEAN_SHARE * min(img.shape):
            notes.append(f"{info['file']}: the clean square would keep only {side} px of {min(img.shape)}; "
                         "kept the whole image")
            out.append(img)
            squares.append(None)
            continue
        out.append(img[top:top + side, left:left + side].copy())
        squares.append([int(left), int(top), int(side), int(side)])
    return out, squares, notes


def clean_scans(images, infos, *, flat_field: bool = True, deskew: bool = True, crop_border: bool = True,
                angle: float | None = None, crops=None) -> tuple[list, dict, list]:
    """Run the scan clean-up on a tone set; return (images, report, notes).

    Images may come out with different sizes (each is cropped to its own clean square); the import
    resamples them to the atlas size.

    Examples
    --------
    >>> import numpy as np
    >>> from hatchgen.handdrawn.degrade import simulate_scan
    >>> tile = np.ones((128, 128)); tile[::8] = 0.0; tile[1::8] = 0.0
    >>> scan = simulate_scan(tile, skew=2.0, paper=0.85, frame=8) / 255.0
    >>> out, report, notes = clean_scans([scan, scan], [{"file": "a", "path": "a"}, {"file": "b", "path": "b"}])
    >>> abs(report["deskew"]["rotation"] + 2.0) < 0.3, report["flat_field"]["flattened"], out[0].shape[0] < 128
    (True, [True, True], True)
    """
    if angle is not None:
        if isinstance(angle, bool) or not np.isfinite(float(angle)) or not -90.0 <= float(angle) <= 90.0:
            raise InputError(f"{angle!r} is out of range (allowed: degrees in -90..90)", keyword="angle")
        angle = float(angle)
    images = [np.asarray(im, dtype=np.float64) for im in images]
    report, notes = {}, []
    if crops:
        images = apply_crops(images, infos, crops)
        report["crop"] = [list(parse_crop(c)) for c in crops]
    if flat_field:
        from .flatfield import flatten_set

        images, report["flat_field"] = flatten_set(images)
    else:
        report["flat_field"] = {"enabled": False}
    borders = _borders(images, crop_border)
    images, valid, report["deskew"] = _deskew(images, borders, angle=angle, enabled=deskew)
    images, squares, crop_notes = _crop_squares(images, valid, infos)
    notes.extend(crop_notes)
    report["crop_border"] = {"enabled": bool(crop_border), "squares": squares,
                             "border_found": [bool(b.any()) for b in borders]}
    return images, report, notes
