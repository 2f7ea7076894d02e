"""Ramp export: ``DIR/<name>.png`` (N×1, 8-bit grayscale) + ``DIR/<name>.json`` sidecar, written atomically."""
from __future__ import annotations

import os
from pathlib import Path

from hatchgen.errors import InputError

__all__ = ["RAMP_FORMAT", "RAMP_VERSION", "ramp_sidecar", "write_ramp"]

RAMP_FORMAT = "hatchgen-ramp"
RAMP_VERSION = 1


def ramp_sidecar(params: dict, png_name: str) -> dict:
    """The JSON sidecar of a ramp: format tag, version, parameters and how to sample it."""
    from hatchgen.io.png_json import jsonable

    return {
        "format": RAMP_FORMAT,
        "version": RAMP_VERSION,
        "kind": params["kind"],
        "width": params["width"],
        "height": 1,
        "bands": params["bands"],
        "thresholds": jsonable(params["thresholds"]),
        "softness": jsonable(params["softness"]),
        "file": png_name,
        "texel_center": "x = (i + 0.5) / width; index 0 = unlit/dark end",
        "sampling": {"filter": "nearest", "wrap": "clamp-to-edge", "color_space": "linear", "mipmaps": False},
    }


def write_ramp(out_dir, kind, *, name=None, **options) -> Path:
    """Make a ramp (:func:`hatchgen.ramps.make_ramp` options) and write its PNG and JSON; return the PNG path.

    Both files are complete in a staging folder before either is moved into place.

    Examples
    --------
    >>> import tempfile
    >>> write_ramp(tempfile.mkdtemp(), "edge", width=8, threshold=0.25).name
    'edge.png'
    """
    from hatchgen.io.atomic import check_writable_dir, staging_dir
    from hatchgen.io.png_json import check_name, dumps_json, encode_png, precheck_out_dir
    from hatchgen.ramps import make_ramp, ramp_params

    params = ramp_params(kind, **options)
    name = check_name(kind if name is None else name)
    precheck_out_dir(out_dir, what="out_dir")
    values = make_ramp(kind, **options)
    out = check_writable_dir(Path(out_dir), what="out_dir")
    files = ((f"{name}.png", encode_png(values[None, :])), (f"{name}.json", dumps_json(ramp_sidecar(params, f"{name}.png"))))
    try:
        with staging_dir(out) as stage:
            for fname, data in files:
                (stage / fname).write_bytes(data)
                os.chmod(stage / fname, 0o644)
            for fname, _ in files:
                os.replace(stage / fname, out / fname)
    except OSError as exc:
        raise InputError(f"cannot write to '{out}' ({exc.strerror or exc})", keyword="out_dir") from None
    return out / f"{name}.png"
