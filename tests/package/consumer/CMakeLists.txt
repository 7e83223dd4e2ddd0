# SPDX-License-Identifier: BSD-3-Clause
# A program of a lab's own that uses the installed C++ package: find_package(mpcal)
# and the targets mpcal::estimators and mpcal::sim, nothing else of the checkout
# (tests/package/consumer_test.sh builds it against a tree installed into a temporary
# prefix).
cmake_minimum_required(VERSION 3.25)
project(mpcal_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(mpcal REQUIRED)
message(STATUS "found mpcal ${mpcal_VERSION}")
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE mpcal::estimators mpcal::sim)
