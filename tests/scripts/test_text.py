# SPDX-License-Identifier: BSD-3-Clause
"""mpcal_results.text: the one number formatter."""
from mpcal_results.text import fixed, fmt, signed


def test_fmt_gives_significant_digits_and_a_dash_for_nothing():
    assert fmt(None) == "–"
    assert fmt(0.0012345) == "0.00123"
    assert fmt(12345.6) == "1.23e+04"
    assert fmt(1.0) == "1"
    assert fmt(390.126953, 4) == "390.1"
    assert fmt(0.0) == "0"


def test_signed_and_fixed():
    assert signed(1.234) == "+1.23"
    assert signed(-0.00004, 4) == "-0.0000"
    assert fixed(116.25, 1) == "116.2"  # round half to even of the binary value
    assert fixed(3, 1) == "3.0"
