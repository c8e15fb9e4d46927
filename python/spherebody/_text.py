"""Words for messages: counts with the noun's right number ("1 frame", "2 frames", "1 body")."""

from __future__ import annotations

_IRREGULAR = {"body": "bodies", "axis": "axes", "vertex": "vertices"}


def count(n: int, noun: str) -> str:
    """``n`` and the noun, singular for exactly one."""
    return f"{n} {noun if n == 1 else _IRREGULAR.get(noun, noun + 's')}"
