# mpcal::config: the study file (schema, YAML, names) and the
# other inputs a study reads (published tables).
add_library(mpcal_config
  config_yaml.cc
  log_settings.cc
  navigation_settings.cc
  parameter_labels.cc
  published_table.cc
  sensor_config.cc
  study_config.cc
  study_schema.cc
  sweep_config.cc
)
add_library(mpcal::config ALIAS mpcal_config)
target_include_directories(mpcal_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_config PUBLIC mpcal::sim mpcal::estimators yaml-cpp)
