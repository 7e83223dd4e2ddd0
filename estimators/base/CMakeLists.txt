# SPDX-License-Identifier: BSD-3-Clause
# mpcal::base: the vocabulary every layer shares, below sim/ and estimators/: units
# and constants, errors with context (ConfigError, Activity), number text in and
# out, SHA-256 digests, atomic files, text files read under limits and the checked
# JSON reader. Namespace mpcal
# itself, so every layer names it unqualified. It depends on no other part of mpcal.
add_library(mpcal_base
  activity.cc
  atomic_files.cc
  decimal_number.cc
  digest.cc
  number_format.cc
  number_text.cc
  text_file.cc
)
add_library(mpcal::base ALIAS mpcal_base)
mpcal_unity(mpcal_base)
# Installed as mpcal::base (experiments/install), its headers under include/mpcal/.
set_target_properties(mpcal_base PROPERTIES EXPORT_NAME base)
target_include_directories(mpcal_base PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${MPCAL_INSTALL_INCLUDEDIR}>)
target_link_libraries(mpcal_base PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE OpenSSL::Crypto)
