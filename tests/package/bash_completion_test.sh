#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The bash completion (experiments/install/mpcal.bash) against the program it
# completes: every subcommand the sources define (app.add_subcommand), the options of
# a subcommand, the shipped studies where a study is taken and not elsewhere, and the
# shipped tables after --table.
#   bash_completion_test.sh MPCAL COMPLETION SOURCE_DIR
set -euo pipefail
mpcal=$1 completion=$2 source=$3
fail() { echo "bash_completion_test: FAIL: $*" >&2; exit 1; }
# shellcheck source=/dev/null
source "$completion"

complete_words() {  # complete_words WORD...: COMPREPLY for the last word, one a line
  COMP_WORDS=("$mpcal" "$@")
  COMP_CWORD=$#
  _mpcal
  printf '%s\n' "${COMPREPLY[@]}"
}
offers() {  # offers WORD EXPECTED...: fails unless completing WORD offers EXPECTED
  local reply=$1 w
  shift
  for w in "$@"; do grep -qx -- "$w" <<<"$reply" || fail "'$w' not offered; offered: $reply"; done
}

mapfile -t defined < <(cat "$source"/experiments/commands/*.cc | tr '\n' ' ' |
  grep -o 'add_subcommand( *"[a-z-]*"' | grep -o '"[a-z-]*"' | tr -d '"')
((${#defined[@]} >= 10)) || fail "found only ${#defined[@]} subcommands in the sources"
offers "$(complete_words '')" "${defined[@]}"
offers "$(complete_words --)" --help --version --list-studies
offers "$(complete_words run --t)" --trials --threads
offers "$(complete_words run --no)" --no-progress
offers "$(complete_words crlb --out x --s)" --set
for command in run crlb fit-table order plan simulate-log allan; do
  offers "$(complete_words "$command" tab)" table1
done
if complete_words calibrate tab | grep -qx table1; then
  fail "calibrate, which takes a log, is offered the study table1"
fi
offers "$(complete_words fit-table table1 --table paper)" paper_table1
if complete_words run --out tab | grep -qx table1; then
  fail "run --out, an output folder, is offered the study table1"
fi
echo "bash_completion_test: ${#defined[@]} subcommands, options and shipped names offered"
