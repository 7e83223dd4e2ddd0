// SPDX-License-Identifier: BSD-3-Clause
// A header of a layer that may use experiments/config/ but not its internal/ headers:
// layering_test.cmake must reject it.
#pragma once
#include "experiments/config/internal/hidden.h"
