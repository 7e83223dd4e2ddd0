# SPDX-License-Identifier: BSD-3-Clause
"""Reading mpcal's outputs for the report scripts, and the statistics and verdicts the
reports state. One reader (`read`), one formatter (`text`), the statistics (`stats`)
and the verdicts (`verdicts`); tested by tests/scripts/ (ctest runs them with pytest).
No number of mpcal's physics is copied here: what a report needs (a bound, a
prediction, a rate) it reads from mpcal's outputs."""
