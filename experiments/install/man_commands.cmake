# SPDX-License-Identifier: BSD-3-Clause
# Writes help2man's include file for mpcal.1: an EXAMPLES section with the example
# lines of `mpcal --help` as they are printed, a COMMANDS section with the --help of
# every subcommand it lists (so the page follows the program), and the FILES and SEE
# ALSO sections; and HELP_TEXT, `mpcal --help` without its examples, for help2man
# to read (it would reflow the examples' aligned columns into tagged paragraphs).
#   cmake -DMPCAL=<binary> -DOUTPUT=<file> -DHELP_TEXT=<file> -P man_commands.cmake
cmake_minimum_required(VERSION 3.25)

# `text` as roff lines in no-fill mode: backslashes escaped, no line read as a request.
function(mpcal_roff_lines text out)
  string(REPLACE "\\" "\\e" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

execute_process(COMMAND "${MPCAL}" --help OUTPUT_VARIABLE help RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${MPCAL} --help failed (${status})")
endif()
# The examples are the first paragraph of indented lines: after the first blank line,
# up to the next one.
string(FIND "${help}" "\n\n  " examples_begin)
if(examples_begin EQUAL -1)
  message(FATAL_ERROR "${MPCAL} --help has no paragraph of examples")
endif()
math(EXPR examples_begin "${examples_begin} + 2")
string(SUBSTRING "${help}" ${examples_begin} -1 rest)
string(FIND "${rest}" "\n\n" examples_length)
string(SUBSTRING "${rest}" 0 ${examples_length} examples)
string(SUBSTRING "${help}" 0 ${examples_begin} before)
math(EXPR after_begin "${examples_length} + 2")
string(SUBSTRING "${rest}" ${after_begin} -1 after)
file(WRITE "${HELP_TEXT}" "${before}${after}")

string(REGEX MATCH "\nSubcommands:\n.*" listing "${help}")
string(REGEX MATCHALL "\n  [a-z][a-z-]*" names "${listing}")
if(NOT names)
  message(FATAL_ERROR "${MPCAL} --help lists no subcommands")
endif()

mpcal_roff_lines("${examples}\n" examples)
set(page "[EXAMPLES]\n.nf\n${examples}.fi\n[COMMANDS]\n")
foreach(name IN LISTS names)
  string(STRIP "${name}" name)
  execute_process(COMMAND "${MPCAL}" ${name} --help OUTPUT_VARIABLE command_help
    RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${MPCAL} ${name} --help failed (${status})")
  endif()
  mpcal_roff_lines("${command_help}" command_help)
  string(APPEND page ".SS ${name}\n.nf\n${command_help}.fi\n")
endforeach()
string(APPEND page "[FILES]
PREFIX is the folder above the binary's own (/usr for the Debian package).
.TP
.I PREFIX/share/mpcal/configs/
the shipped studies: a name stands for its file (\\fBmpcal run table1\\fR runs
table1.yaml there when the current folder holds no file of that name);
\\fBmpcal \\-\\-list\\-studies\\fR lists them and the folder it found
.TP
.I PREFIX/share/mpcal/data/
the paper's tables (\\fB\\-\\-table paper_table1\\fR)
.TP
.I PREFIX/share/doc/mpcal/
README.md, the study keys (configs/README.md), where the data come from and the
licence
[SEE ALSO]
.B mpcal\\-mpi
is the same program, whose \\fBrun\\fR shares a study among the ranks of an MPI
job (package mpcal\\-mpi).
")
file(WRITE "${OUTPUT}" "${page}")
