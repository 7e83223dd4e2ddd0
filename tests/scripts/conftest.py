# SPDX-License-Identifier: BSD-3-Clause
"""The report scripts' package and scripts are imported from scripts/, as the scripts
import it when run (their folder is first on sys.path)."""
import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
