# SPDX-License-Identifier: BSD-3-Clause
# mpcal::navigation: the position error the calibration's residuals leave after an
# outage, by the first-order budget of [Paper, Eq. (1)] (the full strapdown check is
# sim/strapdown.h).
add_library(mpcal_navigation
  navigation_error.cc
)
add_library(mpcal::navigation ALIAS mpcal_navigation)
mpcal_unity(mpcal_navigation)
target_include_directories(mpcal_navigation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_navigation PUBLIC mpcal::sim mpcal::estimators)
