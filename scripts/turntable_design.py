#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Prints the --set values (one a line, as scripts/reproduce reads them) that turn the
study of the gyroscope by integration (turntable_or_not.yaml) into MMPM on a
turntable, or into the known-angle method on a six-face session, at the same total
time (mpcal_results/equal_time.py)."""
import argparse

import yaml

from mpcal_results.equal_time import known_angle_overrides, turntable_overrides

OVERRIDES = {"mmpm": turntable_overrides, "known_angle": known_angle_overrides}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("config", help="the study file of the integration method")
    ap.add_argument("--method", choices=sorted(OVERRIDES), default="mmpm",
                    help="the design to print (default: mmpm on the turntable)")
    a = ap.parse_args()
    with open(a.config) as f:
        print("\n".join(OVERRIDES[a.method](yaml.safe_load(f))))


if __name__ == "__main__":
    main()
