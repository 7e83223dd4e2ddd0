// SPDX-License-Identifier: BSD-3-Clause
// A header of the lowest layer that reaches up: layering_test.cmake must reject it.
#pragma once
#include "experiments/config/study_config.h"
