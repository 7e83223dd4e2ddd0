// SPDX-License-Identifier: BSD-3-Clause
// A header that stays in its layer, and uses an internal header of its own folder.
#pragma once
#include "estimators/reaches_up.h"
#include "experiments/config/internal/hidden.h"
