# The command set as a library (hybridnav::cli, runCli), so that an outside project can build
# its own command line with its planners and controllers registered; `hybridnav` calls it.
hybridnav_add_module(cli
  SOURCES src/run_cli.cpp src/cli.cpp src/commands.cpp
          src/cmd_scene.cpp src/cmd_sim_bench.cpp src/cmd_plan.cpp
          src/cmd_navigate.cpp src/cmd_explore.cpp src/cmd_train.cpp
          src/cmd_study.cpp src/cmd_soak.cpp src/cmd_bench.cpp src/cmd_plot.cpp
          src/cmd_env_bench.cpp src/version.cpp
  PUBLIC_DEPS hybridnav::world hybridnav::planning hybridnav::learning hybridnav::bench
  PRIVATE_DEPS nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt)
# The version (the project's) and the git revision of the source tree, read at every build.
set(HYBRIDNAV_REVISION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/hybridnav_revision.h)
add_custom_target(hybridnav_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${HYBRIDNAV_REVISION_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/HybridnavRevision.cmake
  BYPRODUCTS ${HYBRIDNAV_REVISION_HEADER}
  COMMENT "hybridnav: git revision")
add_dependencies(hybridnav_cli hybridnav_revision)
target_include_directories(hybridnav_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_property(SOURCE src/version.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  HYBRIDNAV_VERSION="${PROJECT_VERSION}")
set_property(SOURCE src/version.cpp APPEND PROPERTY OBJECT_DEPENDS ${HYBRIDNAV_REVISION_HEADER})
add_executable(hybridnav src/main.cpp)
target_link_libraries(hybridnav PRIVATE hybridnav::cli)
hybridnav_warnings(hybridnav)
hybridnav_sanitizer_defaults(hybridnav)
install(TARGETS hybridnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
