"""Lazy, headless pygame import shared by the render modules.

Nothing in :mod:`swarmphys.render` imports pygame at module level, so ``import swarmphys``
(and ``import swarmphys.render``) never needs pygame; the first renderer or writer that
needs it calls :func:`pygame_module`.
"""

from __future__ import annotations

import os
from typing import Any

_PG: Any = None


def pygame_module() -> Any:
    """Import pygame with the dummy SDL video driver (no window) and the font module ready."""
    global _PG
    if _PG is None:
        os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame

        if not pygame.font.get_init():
            pygame.font.init()
        _PG = pygame
    return _PG


def even(n: int, minimum: int = 2) -> int:
    """The largest even integer <= n (and >= minimum)."""
    return max(minimum, int(n) - (int(n) % 2))
