# Writes include/clbc/version.h with the git revision at build time (run as a
# script by the clbc_version target); the file only changes when the revision does.
execute_process(COMMAND git describe --always --dirty
  WORKING_DIRECTORY "${SOURCE_DIR}"
  OUTPUT_VARIABLE CLBC_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CLBC_GIT_REVISION)
  set(CLBC_GIT_REVISION "unknown")
endif()
configure_file("${SOURCE_DIR}/include/clbc/version.h.in" "${OUTPUT}" @ONLY)
