# Script mode (cmake -DSOURCE_DIR=... -DOUT=... -P HybridnavRevision.cmake): writes OUT, a header
# with the source tree's git revision (HYBRIDNAV_GIT_REVISION, "" when it is not a git checkout
# or git is missing; "+dirty" when tracked files have changes). OUT is rewritten only when the
# revision changed, so that a build after no commit compiles nothing.
set(revision "")
find_program(GIT git)
if(GIT)
  execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} rev-parse --short=12 HEAD
                  RESULT_VARIABLE rc OUTPUT_VARIABLE head ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0)
    set(revision "${head}")
    execute_process(COMMAND ${GIT} -C ${SOURCE_DIR} diff --quiet HEAD --
                    RESULT_VARIABLE dirty ERROR_QUIET)
    if(NOT dirty EQUAL 0)
      string(APPEND revision "+dirty")
    endif()
  endif()
endif()
file(WRITE ${OUT}.tmp "#define HYBRIDNAV_GIT_REVISION \"${revision}\"\n")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
