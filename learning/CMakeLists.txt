file(GLOB HYBRIDNAV_LEARNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
hybridnav_add_module(learning
  SOURCES ${HYBRIDNAV_LEARNING_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen hybridnav::world hybridnav::planning
  PRIVATE_DEPS PkgConfig::OPENBLAS yaml-cpp)
