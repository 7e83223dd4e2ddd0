# SPDX-License-Identifier: BSD-3-Clause
"""mpcal from Python: the Monte Carlo study suite for calibrating MEMS IMUs.

A thin door onto the C++ libraries the ``mpcal`` command line links: the same
study files and keys, the same numbers, the same messages.

    import mpcal
    study = mpcal.Study.from_yaml("experiments/configs/table1.yaml")
    study.set("trials", 200)
    bound = study.crlb()                 # crlb.csv as a DataFrame
    result = study.run(threads=2)        # summary.csv as result.summary
    cal = mpcal.calibrate(t, acc, units="counts")
    p = mpcal.plan(study, targets=["gyroscope.bias<=0.02dps"])   # mpcal plan

Tables are pandas DataFrames (a dict of numpy arrays when pandas is absent), with
the columns and values of the CSV files the CLI writes. Errors a user can cause
raise ``mpcal.ConfigError`` (a ValueError) naming the file, key and value.
"""

from mpcal._mpcal import (
    CalibrationError,
    Calibration,
    ConfigError,
    Design,
    Plan,
    RunResult,
    SimulatedLog,
    Study,
    calibrate,
    design,
    plan,
    simulate_log,
)

__all__ = [
    "CalibrationError",
    "Calibration",
    "ConfigError",
    "Design",
    "Plan",
    "RunResult",
    "SimulatedLog",
    "Study",
    "calibrate",
    "design",
    "plan",
    "simulate_log",
]

# The classes as the package names them (mpcal.ConfigError in a traceback, not the
# compiled module's own name).
for _name in __all__:
    _item = globals()[_name]
    if isinstance(_item, type):
        _item.__module__ = __name__
del _name, _item
