# SPDX-License-Identifier: BSD-3-Clause
"""Numbers as the reports print them."""


def fmt(x, digits=3):
    """`digits` significant digits ("%g"), "–" for a missing value."""
    return "–" if x is None else f"{x:.{digits}g}"


def signed(x, decimals=2):
    """A signed number with fixed decimals, e.g. a z score: +1.23."""
    return f"{x:+.{decimals}f}"


def fixed(x, decimals):
    """A number with fixed decimals: 12.3."""
    return f"{x:.{decimals}f}"
