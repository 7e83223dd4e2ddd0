# SPDX-License-Identifier: BSD-3-Clause
# same_outputs DIR_A DIR_B: every file of DIR_A but manifest.json (the command) and
# run.json (how it ran) is the bytes of DIR_B's, and the two hold the same files; the
# sourcing script's fail() reports otherwise.
same_outputs() {
  local f n=0
  for f in "$1"/*; do
    [[ $(basename "$f") == manifest.json || $(basename "$f") == run.json ]] && continue
    cmp -s "$f" "$2/$(basename "$f")" || fail "$f differs from $2/$(basename "$f")"
    n=$((n + 1))
  done
  [[ $(ls "$1" | wc -l) == $(ls "$2" | wc -l) ]] || fail "$1 and $2 hold other files"
  ((n >= 2)) || fail "$1 holds too few files"
}
