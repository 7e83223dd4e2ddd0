# SPDX-License-Identifier: BSD-3-Clause
# Bash completion of mpcal and mpcal-mpi (installed as
# share/bash-completion/completions/mpcal and mpcal-mpi). It asks the binary it
# completes: the subcommands and options from its --help, the shipped studies and
# tables from --list-studies, so it stays in step with the program without a list
# of its own.

# The names under "Subcommands:" of `PROGRAM --help`.
_mpcal_subcommands() {
  "$1" --help 2>/dev/null | awk '/^Subcommands:/ { on = 1; next } on && /^  [a-z]/ { print $1 }'
}

# The long options that `PROGRAM [SUBCOMMAND] --help` lists under "Options:" (the
# first word of each entry, e.g. "--progress,--no-progress{false}").
_mpcal_options() {
  "$@" --help 2>/dev/null | awk '
    /^Options:/ { on = 1; next }
    /^[A-Z]/ { on = 0 }
    on && /^  -/ {
      n = split($1, names, ",")
      for (i = 1; i <= n; i++) {
        sub(/\{.*/, "", names[i])
        if (names[i] ~ /^--/) print names[i]
      }
    }'
}

# The shipped names of one kind (studies or tables) from `PROGRAM --list-studies`.
_mpcal_shipped() {
  "$1" --list-studies 2>/dev/null |
    awk -v kind="$2" '/^Shipped/ { on = index($2, kind) == 1; next } on && /^  / { print $1 }'
}

# Whether SUBCOMMAND's positional argument is a study, which a shipped name stands for.
_mpcal_takes_study() {
  "$1" "$2" --help 2>/dev/null |
    awk '/^Positionals:/ { on = 1; next } /^[A-Z]/ { on = 0 } on' | grep -q 'shipped study'
}

_mpcal() {
  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD - 1]}
  local program=${COMP_WORDS[0]} command="" i words=""
  for ((i = 1; i < COMP_CWORD; i++)); do
    if [[ ${COMP_WORDS[i]} != -* ]]; then
      command=${COMP_WORDS[i]}
      break
    fi
  done
  COMPREPLY=()
  if [[ -z $command ]]; then
    if [[ $cur == -* ]]; then
      words=$(_mpcal_options "$program")
    else
      words=$(_mpcal_subcommands "$program")
    fi
    mapfile -t COMPREPLY < <(compgen -W "$words" -- "$cur")
    return
  fi
  if [[ $cur == -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "$(_mpcal_options "$program" "$command")" -- "$cur")
    return
  fi
  if [[ $prev == --table ]]; then
    words=$(_mpcal_shipped "$program" tables)
  elif [[ $prev != -* ]] && _mpcal_takes_study "$program" "$command"; then
    words=$(_mpcal_shipped "$program" studies)
  fi
  compopt -o filenames 2>/dev/null
  mapfile -t COMPREPLY < <(compgen -W "$words" -- "$cur"; compgen -f -- "$cur")
}
complete -F _mpcal mpcal mpcal-mpi
