#!/bin/sh
# Regenerate the shipped hand-drawn atlases (pencil, comic) from the source images.
# Usage, from the repository root:  sh assets/atlases/handdrawn/regenerate.sh [SOURCE_ROOT]
# SOURCE_ROOT defaults to assets/atlases/handdrawn/sources (copies of shared/data/handdrawn) (folders pencil/ and comic/ with hatch0..5).
# Writes the reports next to the atlases (pencil.report.json, comic.report.json).
set -e
SRC="${1:-assets/atlases/handdrawn/sources}"
OUT=assets/atlases/handdrawn
HATCHGEN="${HATCHGEN:-.venv/bin/hatchgen}"
LICENCE="MIT, Copyright (c) 2018 nkihrk, from github.com/nkihrk/HatchingShader (see LICENSE in this folder)"
for NAME in pencil comic; do
  "$HATCHGEN" import "$SRC/$NAME" --name "$NAME" --size 256 --tones 5 --licence "$LICENCE" --out "$OUT" --json \
    | grep -v '"json":' >"$OUT/$NAME.report.json"
done
