"""GPU objects made for Python objects (a mesh, an atlas, a program), found by identity.

A :class:`PerObject` entry holds its object next to the value made for it, so
the object stays alive as long as its GPU objects do and a lookup can never
match a newer object that reuses a freed one's memory. Lookups compare with
``is`` over the entries (a renderer holds a handful of meshes and atlases,
and a few dozen programs per mesh); :meth:`PerObject.pop` drops one object's
entry (:meth:`renderer.gpu.pipeline.Renderer.forget`).

Examples
--------
>>> cache, a, b = PerObject(), [1], [1]      # equal but not the same object
>>> cache.get(a, lambda: "made for a"), cache.get(b, lambda: "made for b"), cache.get(a, lambda: "again")
('made for a', 'made for b', 'made for a')
>>> len(cache), cache.pop(a), len(cache), cache.pop(a)
(2, 'made for a', 1, None)
"""
from __future__ import annotations

__all__ = ["PerObject", "release_all"]


class PerObject:
    """``object -> value`` by identity; each entry keeps its object alive."""

    def __init__(self):
        self._entries: list = []   # [(object, value)]

    def get(self, obj, make):
        """The value made for ``obj``; ``make()`` makes it on first use."""
        for held, value in self._entries:
            if held is obj:
                return value
        value = make()
        self._entries.append((obj, value))
        return value

    def find(self, obj, default=None):
        """The value made for ``obj``, or ``default`` (nothing is made)."""
        return next((value for held, value in self._entries if held is obj), default)

    def pop(self, obj):
        """Remove ``obj``'s entry; its value, or None when there was none."""
        for i, (held, value) in enumerate(self._entries):
            if held is obj:
                del self._entries[i]
                return value
        return None

    def values(self) -> list:
        return [value for _, value in self._entries]

    def clear(self) -> None:
        self._entries = []

    def __len__(self) -> int:
        return len(self._entries)


def release_all(objects) -> int:
    """Call ``release()`` on each GL object of ``objects`` (None skipped); the number released."""
    count = 0
    for obj in objects:
        if obj is not None:
            obj.release()
            count += 1
    return count
