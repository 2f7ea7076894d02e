"""Regenerate the README's scan clean-up picture: ``.venv/bin/python assets/readme/make_scan_picture.py``.

The hardest case of the degraded-scan suite (skew −3°, 25 % light falloff, paper 0.75, noise 0.03,
JPEG quality 70, a 24-px paper frame and a 10-px black lid strip) for each clean set (pencil, comic,
hatchgen crosshatch): on the left the scan of tone 1 as imported, then a 3×3 tiling of each of the 5
imported tones (half size), so any seam, broken stroke or falloff left shows as a repeating pattern.
Deterministic (seeded).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

HERE = Path(__file__).resolve().parent
HARDEST = {"skew": -3.0, "falloff": 0.25, "direction": 30.0, "paper": 0.75, "noise": 0.03, "quality": 70,
           "frame": 24, "lid": 10, "seed": 99}


def main() -> int:
    from hatchgen.handdrawn import import_tones
    from hatchgen.handdrawn.degrade import simulate_set
    from hatchgen.handdrawn.scan_checks import source_sets

    rows = []
    for name, tiles in source_sets(256).items():
        scans = simulate_set(tiles, HARDEST)
        atlas, _ = import_tones(scans, tones=5, size=256, name=name)
        scan = Image.fromarray(scans[1]).resize((384, 384), Image.Resampling.LANCZOS)
        cells = [np.asarray(scan)]
        for tone in atlas.levels[0]:
            tiled = Image.fromarray(np.tile(tone, (3, 3))).resize((384, 384), Image.Resampling.BOX)
            cells.append(np.asarray(tiled))
        gap = np.full((384, 8), 255, np.uint8)
        rows.append(np.concatenate([c for cell in cells for c in (cell, gap)][:-1], axis=1))
    sheet = np.concatenate([r for row in rows for r in (row, np.full((8, row.shape[1]), 255, np.uint8))][:-1])
    Image.fromarray(sheet).save(HERE / "scan_hardest.png", optimize=True)
    print(f"wrote {HERE / 'scan_hardest.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
