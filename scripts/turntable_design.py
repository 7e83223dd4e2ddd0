#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Prints the --set values (one a line, as scripts/reproduce reads them) that turn the
study of the gyroscope by integration (turntable_or_not.yaml) into MMPM on a
turntable at the same total time (mpcal_results/equal_time.py)."""
import argparse

import yaml

from mpcal_results.equal_time import turntable_overrides


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("config", help="the study file of the integration method")
    a = ap.parse_args()
    with open(a.config) as f:
        print("\n".join(turntable_overrides(yaml.safe_load(f))))


if __name__ == "__main__":
    main()
