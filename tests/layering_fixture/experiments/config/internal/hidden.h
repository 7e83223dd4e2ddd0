// SPDX-License-Identifier: BSD-3-Clause
// A header internal to experiments/config/: only the files under it may include it.
#pragma once
