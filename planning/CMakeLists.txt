file(GLOB HYBRIDNAV_PLANNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
hybridnav_add_module(planning
  SOURCES ${HYBRIDNAV_PLANNING_SOURCES}
  PUBLIC_DEPS hybridnav::world hybridnav::mapping
  PRIVATE_DEPS ompl::ompl NLopt::nlopt)
