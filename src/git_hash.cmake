# Run at every build (target phigamma_git_hash): writes OUT with the commit of the source tree, and
# "-dirty" if tracked files outside maps/ differ from it, so that output files name the code that
# produced them (maps/ holds outputs, which the README's first command rewrites).
# configure_file rewrites OUT only when the text changes (no rebuild otherwise).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE PHIGAMMA_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  set(PHIGAMMA_GIT_HASH "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no -- . ":(exclude)maps" WORKING_DIRECTORY ${SRC}
                  OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT changes STREQUAL "")
    string(APPEND PHIGAMMA_GIT_HASH "-dirty")
  endif()
endif()
configure_file(${IN} ${OUT} @ONLY)
