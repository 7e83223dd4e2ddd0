# SPDX-License-Identifier: BSD-3-Clause
# mpcal::config: a study as a value (StudyConfig), its schema, its patches and rules,
# the study file read and written, and the other inputs a study reads (published
# tables). internal/ is what the schema's rows are made of.
add_library(mpcal_config
  config_yaml.cc
  internal/schema_access.cc
  parameter_labels.cc
  published_table.cc
  sensor_schema.cc
  study_config.cc
  study_patch.cc
  study_rules.cc
  study_schema.cc
  study_yaml.cc
  sweep_points.cc
)
add_library(mpcal::config ALIAS mpcal_config)
mpcal_unity(mpcal_config EXCLUDE study_rules.cc)
target_include_directories(mpcal_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_config PUBLIC mpcal::sim mpcal::estimators yaml-cpp)
