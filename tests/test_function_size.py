"""No function outside tests/ is over 80 lines (the project's style rule), checked with ast over hatchgen/,
renderer/, bench/ and assets/readme/.

Nothing is allow-listed: ``import_tones`` (193 lines before) was split into its named steps by the scans
work (hatchgen/handdrawn/pipeline.py), which the house refactor left to it.
"""
from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MAX_LINES = 80
ALLOWED: set = set()


def long_functions(source: str, *, limit: int = MAX_LINES) -> list:
    """``(name, lines)`` of every function (methods and nested ones included) longer than ``limit`` lines,
    counted from ``def`` (decorators excluded) to its last line."""
    return [(node.name, node.end_lineno - node.lineno + 1) for node in ast.walk(ast.parse(source))
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.end_lineno - node.lineno + 1 > limit]


def test_the_counter_counts_lines():
    body = "\n".join(f"    x{i} = {i}" for i in range(80))
    assert long_functions(f"def short():\n{body[:-20]}\n") == []
    assert long_functions(f"class A:\n    def long(self):\n    {body.replace(chr(10), chr(10) + '    ')}\n") == [("long", 81)]


def test_no_function_is_over_80_lines():
    files = [p for d in ("hatchgen", "renderer", "bench", "assets/readme") for p in sorted((ROOT / d).rglob("*.py"))]
    assert len(files) > 80
    found = []
    for path in files:
        rel = path.relative_to(ROOT).as_posix()
        found += [f"{rel}:{name} ({n} lines)" for name, n in long_functions(path.read_text())
                  if f"{rel}:{name}" not in ALLOWED]
    assert not found, found
