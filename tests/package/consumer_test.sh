#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The C++ package as a lab's own program uses it: the development component
# installed into a temporary prefix, tests/package/consumer configured against it
# with find_package(mpcal) alone, built and run (a noise-free calibration that must
# recover the truth).
#   consumer_test.sh BUILD_DIR CONSUMER_SOURCE CXX_COMPILER VERSION
set -euo pipefail
build=$1 consumer=$2 cxx=$3 version=$4
work=$(mktemp -d "${TMPDIR:-/tmp}/mpcal_consumer.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "consumer_test: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" --component development >/dev/null
[[ -f $work/prefix/lib/cmake/mpcal/mpcalConfig.cmake ]] || fail "no mpcalConfig.cmake"
[[ -f $work/prefix/lib/cmake/mpcal/mpcalConfigVersion.cmake ]] ||
  fail "no mpcalConfigVersion.cmake"
[[ -z $(find "$work/prefix/include" -path '*/internal/*') ]] ||
  fail "internal/ headers installed: $(find "$work/prefix/include" -path '*/internal/*')"
[[ ! -e $work/prefix/bin ]] || fail "the development component installs programs"

cmake -S "$consumer" -B "$work/build" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; fail "the consumer does not configure"; }
grep -q "found mpcal $version" "$work/configure.log" ||
  fail "find_package(mpcal) did not find version $version: $(cat "$work/configure.log")"
cmake --build "$work/build" >"$work/build.log" 2>&1 ||
  { cat "$work/build.log" >&2; fail "the consumer does not build"; }
"$work/build/consumer" || fail "the consumer's calibration did not recover the truth"

echo "consumer_test: find_package(mpcal) builds and runs the consumer"
