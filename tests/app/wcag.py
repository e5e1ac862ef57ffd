"""WCAG 2 contrast: relative luminance of sRGB colours and the contrast ratio of two.

The HUD's backdrop colour and opacity are tested with these on the pixels actually drawn:
text must reach AA contrast, 4.5:1, on its backdrop whatever is behind the backdrop.
"""

from __future__ import annotations

from collections.abc import Sequence

#: WCAG AA for normal-size text.
AA = 4.5


def _linear(c: float) -> float:
    """One sRGB channel (0..1) decoded to linear light, as WCAG 2 defines it."""
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def luminance(rgb: Sequence[float]) -> float:
    """Relative luminance of an 8-bit sRGB colour (0 black .. 1 white)."""
    r, g, b = (_linear(float(v) / 255.0) for v in rgb[:3])
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def ratio(a: Sequence[float], b: Sequence[float]) -> float:
    """The contrast ratio of two 8-bit sRGB colours, 1 (same) .. 21 (black on white)."""
    la, lb = luminance(a), luminance(b)
    hi, lo = max(la, lb), min(la, lb)
    return (hi + 0.05) / (lo + 0.05)


def over(top: Sequence[float], alpha: float, below: Sequence[float]) -> tuple[float, ...]:
    """`top` blended at `alpha` over `below`, as GL blends into an 8-bit target."""
    return tuple(
        alpha * float(t) + (1.0 - alpha) * float(u) for t, u in zip(top, below, strict=False)
    )


def worst_ratio(text: Sequence[float], backdrop: Sequence[float], alpha: float) -> float:
    """The lowest contrast of `text` on the backdrop over any background: a light text's
    worst background is white, a dark text's black."""
    return min(ratio(text, over(backdrop, alpha, bg)) for bg in ((255, 255, 255), (0, 0, 0)))
