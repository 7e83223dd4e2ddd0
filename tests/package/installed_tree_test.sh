#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The tree `cmake --install` makes, used from a folder outside the checkout: every
# file in place, nothing that names the build or the source tree, mpcal without MPI,
# the shipped studies and tables found by name (also through a link to the binary, not
# by a copy of it elsewhere), a file of the current folder before a shipped one, and
# the man page with every subcommand and the examples as --help prints them, and
# mpcal-mpi's page a link to it.
#   installed_tree_test.sh BUILD_DIR SOURCE_DIR VERSION
set -euo pipefail
build=$(realpath "$1") source=$(realpath "$2") version=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/mpcal_installed.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "installed_tree_test: FAIL: $*" >&2; exit 1; }
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
mpcal=$prefix/bin/mpcal
mkdir "$work/elsewhere"
cd "$work/elsewhere"

for f in bin/mpcal share/mpcal/data/paper_table1.csv share/doc/mpcal/README.md \
  share/doc/mpcal/LICENSE share/doc/mpcal/REFERENCES.md share/doc/mpcal/configs/README.md \
  share/doc/mpcal/data/PROVENANCE.md share/man/man1/mpcal.1.gz \
  share/bash-completion/completions/mpcal; do
  [[ -f $prefix/$f ]] || fail "$f is not installed"
done
for f in "$source"/experiments/configs/*.yaml; do
  [[ -f $prefix/share/mpcal/configs/$(basename "$f") ]] ||
    fail "the shipped study $(basename "$f") is not installed"
done
if named=$(grep -rlF -e "$source" "$prefix"); then
  fail "installed files name the checkout ($source): $named"
fi
if ldd "$mpcal" | grep -q libmpi; then fail "mpcal links MPI: $(ldd "$mpcal" | grep libmpi)"; fi

[[ $("$mpcal" --version) == "$version" ]] || fail "mpcal --version: $("$mpcal" --version)"
listing=$("$mpcal" --list-studies)
grep -qF "Shipped studies, in $prefix/share/mpcal/configs " <<<"$listing" ||
  fail "--list-studies does not name $prefix/share/mpcal/configs: $listing"
grep -qx '  table1' <<<"$listing" || fail "--list-studies does not list table1: $listing"
grep -qx '  paper_table1' <<<"$listing" || fail "--list-studies lists no table: $listing"

# The same study by its name, with its extension and through a link to the binary.
"$mpcal" run table1 --trials 1000 --out run --no-progress >/dev/null ||
  fail "mpcal run table1 failed"
[[ -s run/summary.csv ]] || fail "mpcal run table1 wrote no summary.csv"
grep -qF "$prefix/share/mpcal/configs/table1.yaml" run/manifest.json ||
  fail "the manifest does not record the shipped study's file"
mkdir links && ln -s "$mpcal" links/mpcal
links/mpcal crlb table1.yaml >crlb.txt || fail "mpcal crlb table1.yaml through a link failed"
[[ -s crlb.txt ]] || fail "mpcal crlb table1.yaml printed nothing"
"$mpcal" fit-table table1 --table paper_table1 --out fit >/dev/null ||
  fail "mpcal fit-table table1 --table paper_table1 failed"
[[ -s fit/fit.json ]] || fail "fit-table wrote no fit.json"

# A copy of the binary outside the prefix finds no shipped study, and says so.
mkdir copy && cp "$mpcal" copy/mpcal
status=0
copy/mpcal crlb table1 2>copy.err || status=$?
((status == 2)) || fail "a copied binary gave status $status for a shipped name, not 2"
grep -q 'File does not exist: table1, nor is it the name of one of the shipped studies' \
  copy.err || fail "a copied binary's message: $(cat copy.err)"

# A file of the current folder comes first: a study named table1.yaml of one's own.
printf 'name: mine\n' >table1.yaml
status=0
"$mpcal" crlb table1.yaml 2>own.err >/dev/null || status=$?
((status == 2)) || fail "the current folder's table1.yaml gave status $status, not 2"
grep -q '^mpcal: error: table1.yaml: ' own.err ||
  fail "the current folder's table1.yaml was not the one read: $(cat own.err)"

man_page=$(zcat "$prefix/share/man/man1/mpcal.1.gz")
for command in $("$mpcal" --help | awk '/^Subcommands:/ { on = 1; next } on { print $1 }'); do
  grep -qx "\.SS $command" <<<"$man_page" || fail "the man page has no section on $command"
done
grep -q '^\.TH MPCAL "1"' <<<"$man_page" || fail "the man page has no title"
# The examples of --help, line for line in no-fill mode (help2man would reflow them).
grep -qzF $'.SH EXAMPLES\n.nf\n' <<<"$man_page" || fail "the man page has no EXAMPLES"
while IFS= read -r line; do
  grep -qxF -- "$line" <<<"$man_page" || fail "the man page lacks the example '$line'"
done < <("$mpcal" --help | awk 'NF == 0 { if (on) exit; blank = 1; next } blank { on = 1; print }')
if [[ -x $prefix/bin/mpcal-mpi ]]; then
  [[ $(readlink "$prefix/share/man/man1/mpcal-mpi.1.gz") == mpcal.1.gz ]] ||
    fail "mpcal-mpi.1.gz is not a link to mpcal.1.gz"
fi
echo "installed_tree_test: the installed mpcal finds its studies, tables and docs"
