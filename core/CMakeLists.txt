# The base every module stands on: the input error and its messages, atomic file writes and
# bounded reads, and the seeded random generator. Links nothing beyond the standard library.
file(GLOB HYBRIDNAV_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
hybridnav_add_module(core SOURCES ${HYBRIDNAV_CORE_SOURCES})
