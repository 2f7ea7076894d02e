"""Regenerate the bad-input corpus (meshes, scenes, atlases, image modes) deterministically.

Run: ``.venv/bin/python tests/corpus/make_corpus.py`` (writes tests/corpus/{meshes,scenes,atlases,modes}/;
``tests/corpus/images/`` belongs to ``make_images.py``). Every file is small (a few KiB at most) and
the same bytes come out on every run. What each case is and what the CLI must say about it is
documented in ``tests/corpus/README.md``; the tests are ``tests/test_corpus.py``.

Big inputs are not committed: the over-the-size-limit mesh is a sparse file made at test time.
"""
from __future__ import annotations

import io
import json
import shutil
import struct
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
DIRS = ("meshes", "scenes", "atlases", "modes")

# a tetrahedron: 4 vertices, 4 outward faces (1-based in OBJ)
TETRA_V = np.array([[1, 1, 1], [-1, -1, 1], [-1, 1, -1], [1, -1, -1]], dtype=np.float64)
TETRA_F = np.array([[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]], dtype=np.int64)


def obj_text(vertices, faces) -> bytes:
    lines = ["# hatchgen corpus"] + [f"v {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in vertices]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    return ("\n".join(lines) + "\n").encode("ascii")


def ply_binary(vertices, faces, *, claim_vertices=None, claim_faces=None) -> bytes:
    nv = len(vertices) if claim_vertices is None else claim_vertices
    nf = len(faces) if claim_faces is None else claim_faces
    header = (f"ply\nformat binary_little_endian 1.0\nelement vertex {nv}\nproperty float x\nproperty float y\n"
              f"property float z\nelement face {nf}\nproperty list uchar int vertex_indices\nend_header\n")
    body = np.asarray(vertices, "<f4").tobytes()
    for f in faces:
        body += struct.pack("<B3i", 3, *map(int, f))
    return header.encode("ascii") + body


def stl_binary(vertices, faces, *, claim=None) -> bytes:
    tris = np.asarray(vertices, np.float32)[np.asarray(faces)]
    out = b"hatchgen corpus".ljust(80, b" ") + struct.pack("<I", len(faces) if claim is None else claim)
    for tri in tris:
        out += struct.pack("<3f", 0, 0, 0) + tri.astype("<f4").tobytes() + b"\x00\x00"
    return out


def off_text(vertices, faces, *, claim=None) -> bytes:
    nv, nf = (len(vertices), len(faces)) if claim is None else claim
    lines = ["OFF", f"{nv} {nf} 0"] + [f"{x:g} {y:g} {z:g}" for x, y, z in vertices]
    lines += [f"3 {a} {b} {c}" for a, b, c in faces]
    return ("\n".join(lines) + "\n").encode("ascii")


def glb_bytes(vertices, faces) -> bytes:
    """A minimal valid glTF 2.0 binary (one mesh, positions + indices), written by hand."""
    pos = np.asarray(vertices, "<f4").tobytes()
    idx = np.asarray(faces, "<u4").tobytes()
    binary = pos + idx
    doc = {
        "asset": {"version": "2.0", "generator": "hatchgen corpus"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "buffers": [{"byteLength": len(binary)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos), "target": 34962},
                        {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx), "target": 34963}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(vertices), "type": "VEC3",
             "min": np.min(vertices, axis=0).tolist(), "max": np.max(vertices, axis=0).tolist()},
            {"bufferView": 1, "componentType": 5125, "count": int(np.size(faces)), "type": "SCALAR"},
        ],
    }
    js = json.dumps(doc, sort_keys=True, separators=(",", ":")).encode("ascii")
    js += b" " * (-len(js) % 4)
    binary += b"\x00" * (-len(binary) % 4)
    chunks = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(binary), b"BIN\x00") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def mesh_files() -> dict:
    rng = np.random.default_rng(8)
    v, f = TETRA_V, TETRA_F
    good_obj = obj_text(v, f)
    nan_v = v.copy()
    nan_v[2, 1] = np.nan
    inf_v = v.copy()
    inf_v[1, 0] = np.inf
    # non-manifold: three triangles sharing one edge (a "book" of pages), plus a separate fan vertex
    book_v = np.array([[0, 0, 0], [0, 1, 0], [1, 0, 0], [-1, 0, 0], [0, 0, 1]], float)
    book_f = np.array([[0, 1, 2], [0, 1, 3], [0, 1, 4]])
    # self-intersecting: two triangles passing through each other
    cross_v = np.array([[-1, 0, -1], [1, 0, -1], [0, 0, 1], [0, -1, 0], [0, 1, 0], [0, 0.2, -2]], float)
    cross_f = np.array([[0, 1, 2], [3, 4, 5]])
    degenerate_v = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]], float)
    return {
        "good.obj": good_obj,
        "empty.obj": b"",
        "empty.ply": b"",
        "empty.stl": b"",
        "empty.glb": b"",
        "empty.off": b"",
        "whitespace.obj": b"\n   \n\t\n",
        "truncated.obj": good_obj[: good_obj.index(b"\nf ") // 2],  # cut inside the vertex list: no faces left
        "truncated.ply": ply_binary(v, f)[:-30],
        "truncated.stl": stl_binary(v, f, claim=12)[: 84 + 50 * 2 + 10],
        "truncated.glb": glb_bytes(v, f)[:200],
        "truncated.off": off_text(v, f, claim=(8, 12)),
        "garbage.obj": bytes(rng.integers(0, 256, 1500, dtype=np.uint8)),
        "garbage.stl": bytes(rng.integers(0, 256, 700, dtype=np.uint8)),
        "text.glb": b"this is not a binary glTF file\n",
        "faces_past_end.obj": obj_text(v, [[0, 1, 2], [0, 1, 98]]),
        "faces_past_end.off": off_text(v, [[0, 1, 2], [0, 3, 57]]),
        "faces_past_end.ply": ply_binary(v, [[0, 1, 2], [0, 3, 41]]),
        "no_faces.obj": obj_text(v, []),
        "no_faces.ply": ply_binary(v, []),
        "all_degenerate.obj": obj_text(degenerate_v, [[0, 1, 2], [1, 2, 3]]),
        "nan_vertex.obj": obj_text(nan_v, f),
        "inf_vertex.obj": obj_text(inf_v, f),
        "nan_vertex.stl": stl_binary(nan_v, f),
        "nonmanifold.obj": obj_text(book_v, book_f),
        "selfintersecting.obj": obj_text(cross_v, cross_f),
        "good.ply": ply_binary(v, f),
        "good.stl": stl_binary(v, f),
        "good.off": off_text(v, f),
        "good.glb": glb_bytes(v, f),
        "cube.xyz": good_obj,
    }


def toml_value(value) -> str:
    """A tiny TOML writer for scalars and lists (what the corpus needs)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    raise TypeError(type(value))


def scene_files() -> dict:
    small = "[output]\nsize = [32, 32]\nsamples = 0\n"
    return {
        "syntax_error.toml": b"[camera\ntheta = 1.2\n",
        "syntax_value.toml": b"[camera]\ntheta = = 1.2\n",
        "unknown_key.toml": b'[style]\nshadr = "toon"\n',
        "unknown_section.toml": b"[camra]\ntheta = 1.0\n",
        "wrong_type.toml": b'[camera]\nfov = "wide"\n',
        "wrong_type_vector.toml": b"[material]\ndiffuse = 0.8\n",
        "out_of_range.toml": b"[camera]\nfov = 500\n",
        "bad_samples.toml": b"[output]\nsamples = 3\n",
        "zero_size.toml": b"[output]\nsize = [0, 64]\n",
        "nan_value.toml": b"[camera]\nr = nan\n",
        "bad_shader.toml": b'[style]\nshader = "phong"\n',
        "missing_mesh.toml": b'[mesh]\nsource = "no_such_mesh.obj"\n',
        "bad_mesh_ref.toml": f'[mesh]\nsource = "../meshes/garbage.obj"\n{small}'.encode(),
        "not_utf8.toml": b'[style]\nshader = "\xff\xfe"\n',
        "escape_atlas.toml": f'[style]\natlas = "../atlases/escape_dotdot.json"\n{small}'.encode(),
        # renders: relative paths resolve against this file's folder, whatever the working directory
        "relative_mesh.toml": f'[mesh]\nsource = "../meshes/good.obj"\n[style]\nshader = "basic"\n{small}'.encode(),
        "nonmanifold.toml": f'[mesh]\nsource = "../meshes/nonmanifold.obj"\n[style]\nshader = "basic"\n{small}'.encode(),
    }


def atlas_files() -> dict:
    """A tiny valid atlas (2 tones, 32², level 0 only) and broken copies of its JSON."""
    import tempfile

    from hatchgen.io.png_json import write_atlas
    from hatchgen.tam import make_atlas

    with tempfile.TemporaryDirectory() as tmp:
        write_atlas(make_atlas("crosshatch", size=32, tones=2, mips="none", seed=0), tmp, name="good")
        root = Path(tmp)
        files = {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}
    doc = json.loads(files["good.json"])

    def variant(**files_changes):
        d = json.loads(json.dumps(doc))
        for key, value in files_changes.items():
            if key == "level":
                d["files"]["levels"][0][0] = value
            else:
                d[key] = value
        return (json.dumps(d, indent=2, sort_keys=True) + "\n").encode()

    files.update({
        "escape_dotdot.json": variant(level="../x.png"),
        "escape_absolute.json": variant(level="/etc/hostname"),
        "escape_nested.json": variant(level="good/../../x.png"),
        "missing_level.json": variant(level="good/tone9_level0.png"),
        "wrong_format.json": variant(format="something-else"),
        "wrong_tones.json": variant(tones=7),
        "not_json.json": b"{ this is not json\n",
        "top_level_list.json": b"[1, 2, 3]\n",
        "binary.json": bytes(range(256)),
    })
    return files


def mode_files() -> dict:
    """Tone sets in the image modes import must accept: 16-bit, palette, CMYK, RGBA (3 images each)."""
    from PIL import Image

    def tile(k):
        rng = np.random.default_rng(100 + k)
        return np.where(rng.random((32, 32)) < 0.15 + 0.3 * k, 0, 255).astype(np.uint8)

    out = {}
    for k in range(3):
        gray = tile(k)
        images = {
            "i16": Image.frombytes("I;16", (32, 32), (gray.astype("<u2") * 257).tobytes()),
            "palette": Image.fromarray(gray).convert("P"),
            "cmyk": Image.fromarray(gray).convert("CMYK"),
            "rgba": Image.fromarray(np.dstack([gray, gray, gray, np.full_like(gray, 255)])),
        }
        for mode, im in images.items():
            buf = io.BytesIO()
            if mode == "cmyk":
                im.save(buf, format="JPEG", quality=95)
                out[f"{mode}/tone{k}.jpg"] = buf.getvalue()
            else:
                im.save(buf, format="PNG", compress_level=9)
                out[f"{mode}/tone{k}.png"] = buf.getvalue()
    return out


def make(root: Path = HERE) -> list[Path]:
    """Write every corpus folder under ``root`` (replacing it); return the paths written."""
    groups = {"meshes": mesh_files(), "scenes": scene_files(), "atlases": atlas_files(), "modes": mode_files()}
    written = []
    for folder, files in groups.items():
        target = root / folder
        if target.exists():
            shutil.rmtree(target)
        for rel, data in sorted(files.items()):
            path = target / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
            written.append(path)
    (root / "meshes" / "directory.obj").mkdir()  # a folder where a file is expected
    (root / "meshes" / "directory.obj" / ".keep").write_bytes(b"")
    return written


if __name__ == "__main__":
    for p in make():
        print(p.relative_to(HERE), p.stat().st_size)
