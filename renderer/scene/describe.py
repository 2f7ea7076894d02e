"""Documents made from the declared scene keys: the JSON Schema of a scene file and the README table.

``hatchrender schema`` prints :func:`json_schema` (a committed copy is ``assets/scene.schema.json``;
editors such as Taplo or VS Code "Even Better TOML" use it for completion and checking);
``hatchrender schema --markdown`` prints :func:`markdown_table`, the README's table of scene keys.
Both are tested to match what they are made from.

Examples
--------
>>> json_schema()["properties"]["mesh"]["properties"]["tessellation"]["maximum"]
64
>>> markdown_table().splitlines()[2].startswith("| `[mesh].source` |")
True
"""
from __future__ import annotations

import math

from renderer.scene.schema import Key, keys_of
from renderer.scene.sections import MATERIAL_KEYS, SECTIONS, StyleSection

__all__ = ["json_schema", "markdown_table", "key_schema", "SCHEMA_ID"]

SCHEMA_ID = "https://hatchgen.invalid/scene.schema.json"


def _number_schema(spec: Key, kind: str = "number") -> dict:
    out = {"type": kind}
    if math.isfinite(spec.lo):
        out["exclusiveMinimum" if spec.lo_open else "minimum"] = spec.lo
    if math.isfinite(spec.hi):
        out["maximum"] = spec.hi
    return out


def _value_schema(spec: Key) -> dict:
    k = spec.kind
    if k == "number":
        return _number_schema(spec)
    if k == "integer":
        return _number_schema(spec, "integer")
    if k in ("boolean", "auto"):
        return {"type": "boolean"}
    if k == "choice":
        return {"enum": list(spec.choices)}
    if k in ("vector", "point", "direction"):
        return {"type": "array", "items": _number_schema(spec), "minItems": spec.n, "maxItems": spec.n}
    if k == "uv":
        positive = {"type": "number", "exclusiveMinimum": 0, "maximum": spec.hi}
        return {"anyOf": [positive, {"type": "array", "items": positive, "minItems": 2, "maxItems": 2}]}
    if k == "pow2":
        return {"enum": [2 ** e for e in range(int(math.log2(spec.lo)), int(math.log2(spec.hi)) + 1)]}
    if k == "size":
        return {"type": "array", "items": _number_schema(spec, "integer"), "minItems": 2, "maxItems": 2}
    if k == "samples":
        return {"enum": list(spec.choices)}
    if k == "mesh":
        from renderer.meshes.formats import BUILTIN_MESHES, MESH_SUFFIXES

        # any letter case (load_mesh lowers the suffix); ECMA-262 patterns have no inline flags
        suffix = "|".join("".join(f"[{c.lower()}{c.upper()}]" if c.isalpha() else c for c in s.lstrip("."))
                          for s in MESH_SUFFIXES)
        return {"anyOf": [{"enum": list(BUILTIN_MESHES)}, {"type": "string", "pattern": rf"\.({suffix})$"}]}
    if k == "atlas":
        return {"anyOf": [{"enum": list(spec.choices)}, {"type": "string", "pattern": r"\.json$"}]}
    raise ValueError(f"unknown key kind {k!r}")


def key_schema(spec: Key) -> dict:
    out = {"description": spec.help, **_value_schema(spec)}
    if spec.kind not in ("point", "direction"):
        out["default"] = list(spec.default) if isinstance(spec.default, tuple) else spec.default
    return out


def _section_schema(section_cls, *, keys=None) -> dict:
    specs = keys_of(section_cls)
    keys = list(specs) if keys is None else keys
    return {"type": "object", "additionalProperties": False,
            "properties": {k: key_schema(specs[k]) for k in keys}}


def json_schema() -> dict:
    """The JSON Schema (draft 2020-12) of a scene file, from the declared keys."""
    props = {name: {**_section_schema(cls), "description": (cls.__doc__ or name).splitlines()[0]}
             for name, cls in SECTIONS.items()}
    part_keys = [k for k, s in keys_of(StyleSection).items() if not s.frame]
    part = _section_schema(StyleSection, keys=part_keys)
    part["properties"].update(_section_schema(SECTIONS["material"])["properties"])
    assert set(part["properties"]) == set(part_keys) | set(MATERIAL_KEYS)
    props["parts"] = {"type": "object", "description": "[parts.<group>]: [style] and [material] keys for one mesh group",
                      "additionalProperties": part}
    # [light]: position and directional exclude each other
    props["light"]["not"] = {"required": ["position", "directional"]}
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", "$id": SCHEMA_ID,
            "title": "hatchrender scene", "description": "A hatchrender scene file (TOML); every key has a default.",
            "type": "object", "additionalProperties": False, "properties": props}


def _allowed(spec: Key) -> str:
    k = spec.kind
    if k in ("choice", "samples"):
        return ", ".join(map(str, spec.choices))
    if k in ("number", "integer", "vector", "point", "direction", "size", "pow2"):
        lo = "(" if spec.lo_open else "["
        rng = f"{lo}{spec.lo:g}, {spec.hi:g}]" if k != "integer" and k != "size" and k != "pow2" else f"{spec.lo:g}..{spec.hi:g}"
        prefix = {"vector": f"{spec.n} numbers in ", "point": f"{spec.n} numbers in ", "direction": f"{spec.n} numbers in ",
                  "size": "[W, H], each ", "pow2": "a power of two "}.get(k, "")
        return prefix + rng
    if k in ("boolean", "auto"):
        return "true, false"
    if k == "uv":
        return f"a number or [u, v] in (0, {spec.hi:g}]"
    if k == "mesh":
        from renderer.meshes.formats import BUILTIN_MESHES, MESH_SUFFIXES

        return f"{', '.join(BUILTIN_MESHES)}, or a {' '.join(MESH_SUFFIXES)} file"
    if k == "atlas":
        return f"{', '.join(spec.choices)} or an atlas .json"
    return ""


def _default(spec: Key) -> str:
    if spec.kind in ("point", "direction"):
        return "—"
    d = spec.default
    if isinstance(d, bool):
        return "true" if d else "false"
    if isinstance(d, tuple):
        return "[" + ", ".join(f"{v:g}" if isinstance(v, float) else str(v) for v in d) + "]"
    if isinstance(d, float):
        return f"{d:g}"
    return f"{d}"


def markdown_table() -> str:
    """The README's table of scene keys (one row per key), from the declared keys."""
    rows = ["| key | default | allowed | what |", "|---|---|---|---|"]
    for name, cls in SECTIONS.items():
        for k, spec in keys_of(cls).items():
            rows.append(f"| `[{name}].{k}` | `{_default(spec)}` | {_allowed(spec)} | {spec.help} |")
    return "\n".join(rows) + "\n"
