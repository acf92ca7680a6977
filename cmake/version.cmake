# Writes include/clbc/version.h with the git revision at build time (run as a
# script by the clbc_version target); the file only changes when the revision does.
#
# And include/clbc/source_diff.h: a hash of the uncommitted changes of a
# -dirty tree ("" when clean), so that two builds of the same revision with
# other edits are told apart (a checkpoint compares builds). Only
# source/utilities/build_info.cc includes it: an edit recompiles that file
# alone. Untracked files are not in the hash.
execute_process(COMMAND git describe --always --dirty
  WORKING_DIRECTORY "${SOURCE_DIR}"
  OUTPUT_VARIABLE CLBC_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CLBC_GIT_REVISION)
  set(CLBC_GIT_REVISION "unknown")
endif()
# Each application test builds its program first, so several of these run
# at once under ctest -j: each writes its own temporary file (configure_file
# and a shared name raced: "No such file or directory") and replaces the
# header only where it differs.
string(RANDOM LENGTH 8 tag)
string(TIMESTAMP now "%s%f")
set(tag "${tag}-${now}")
configure_file("${SOURCE_DIR}/include/clbc/version.h.in" "${OUTPUT}.${tag}" @ONLY)
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different
  "${OUTPUT}.${tag}" "${OUTPUT}")
file(REMOVE "${OUTPUT}.${tag}")

set(CLBC_SOURCE_DIFF "")
if(CLBC_GIT_REVISION MATCHES "-dirty$")
  execute_process(COMMAND git diff HEAD
    WORKING_DIRECTORY "${SOURCE_DIR}"
    OUTPUT_VARIABLE diff ERROR_QUIET)
  string(SHA1 hash "${diff}")
  string(SUBSTRING "${hash}" 0 12 CLBC_SOURCE_DIFF)
endif()
if(DIFF_OUTPUT)
  file(WRITE "${DIFF_OUTPUT}.${tag}"
    "#define CLBC_SOURCE_DIFF \"${CLBC_SOURCE_DIFF}\"\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different
    "${DIFF_OUTPUT}.${tag}" "${DIFF_OUTPUT}")
  file(REMOVE "${DIFF_OUTPUT}.${tag}")
endif()
