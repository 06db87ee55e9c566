file(GLOB HYBRIDNAV_WORLD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
hybridnav_add_module(world
  SOURCES ${HYBRIDNAV_WORLD_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen hybridnav::core
  PRIVATE_DEPS fcl yaml-cpp)
# Where findDataFile() looks for the shipped data besides $HYBRIDNAV_DATA_DIR and the running
# executable's ../share/hybridnav (README, "Installed data").
set_property(SOURCE src/data_files.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  HYBRIDNAV_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/hybridnav"
  HYBRIDNAV_BUILD_DIR="${PROJECT_BINARY_DIR}"
  HYBRIDNAV_SOURCE_DATADIR="${PROJECT_SOURCE_DIR}/data")
