# Run at every build (the edwards_version target): writes the code version into version.cpp from
# `git describe`, touching the file only when the text changes, so a commit recompiles one file and
# an unchanged tree recompiles nothing. Configure-time only, the version went stale after the first
# commit without a re-configure, and every output recorded the wrong code.
# Inputs: ROOT (source tree), IN (version.cpp.in), OUT (generated file), PROJECT_VERSION.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${ROOT} OUTPUT_VARIABLE EDWARDS_GIT_VERSION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT EDWARDS_GIT_VERSION)
  set(EDWARDS_GIT_VERSION "unknown")
endif()
configure_file(${IN} ${OUT} @ONLY)
