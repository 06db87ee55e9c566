# Sanitizer and fuzzing builds.
#
# HYBRIDNAV_SANITIZE: a -fsanitize list such as "address,undefined" (empty: none). Every target
#   of the project is compiled and linked with it; UndefinedBehaviorSanitizer findings abort
#   (-fno-sanitize-recover) so that a test cannot pass over one. The exported library targets
#   carry the flags as link options, so a project linking the installed (instrumented) static
#   libraries gets the sanitizer runtimes too.
# HYBRIDNAV_FUZZ: builds the libFuzzer harnesses of tests/fuzz (clang only). Implies
#   HYBRIDNAV_SANITIZE=address,undefined when that is empty; the project's code gets the
#   fuzzer's coverage instrumentation (-fsanitize=fuzzer-no-link), the harnesses link libFuzzer.
set(HYBRIDNAV_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
option(HYBRIDNAV_FUZZ "Build the libFuzzer harnesses (clang)" OFF)

if(HYBRIDNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HYBRIDNAV_FUZZ needs clang (libFuzzer): configure this build folder with "
                        "-DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(HYBRIDNAV_SANITIZE STREQUAL "")
    set(HYBRIDNAV_SANITIZE "address,undefined" CACHE STRING
        "Sanitizers for every target, e.g. address,undefined" FORCE)
  endif()
endif()

set(HYBRIDNAV_SANITIZER_FLAGS "")
if(NOT HYBRIDNAV_SANITIZE STREQUAL "")
  set(HYBRIDNAV_SANITIZER_FLAGS -fsanitize=${HYBRIDNAV_SANITIZE} -fno-omit-frame-pointer)
  if(HYBRIDNAV_SANITIZE MATCHES "undefined")
    list(APPEND HYBRIDNAV_SANITIZER_FLAGS -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${HYBRIDNAV_SANITIZER_FLAGS})
  add_link_options(${HYBRIDNAV_SANITIZER_FLAGS})
  message(STATUS "hybridnav: sanitizers ${HYBRIDNAV_SANITIZE}")
endif()
if(HYBRIDNAV_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# hybridnav_sanitizer_defaults(<executable>): links the sanitizers' default run-time options
# (cmake/sanitizers/sanitizer_defaults.cpp: the third-party leak suppressions, UBSan stack
# traces) into an executable of a sanitized build; nothing otherwise.
if(HYBRIDNAV_SANITIZER_FLAGS)
  add_library(hybridnav_sanitizer_defaults OBJECT
              ${CMAKE_CURRENT_LIST_DIR}/sanitizers/sanitizer_defaults.cpp)
endif()
function(hybridnav_sanitizer_defaults target)
  if(TARGET hybridnav_sanitizer_defaults)
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:hybridnav_sanitizer_defaults>)
  endif()
endfunction()

# hybridnav_sanitizer_interface(<target>): the link options a consumer of <target> needs.
# A sanitized library is used by programs compiled the same way: the runtimes at link time,
# and the flags at compile time too (Eigen allocates differently under ASan, so a matrix made
# in a sanitized library and freed in a program compiled without it is a bad free).
function(hybridnav_sanitizer_interface target)
  if(HYBRIDNAV_SANITIZER_FLAGS)
    target_compile_options(${target} INTERFACE ${HYBRIDNAV_SANITIZER_FLAGS})
    target_link_options(${target} INTERFACE ${HYBRIDNAV_SANITIZER_FLAGS})
  endif()
endfunction()
