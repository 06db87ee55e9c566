# The command set as a library (hybridnav::cli, runCli), so that an outside project can build
# its own command line with its planners and controllers registered; `hybridnav` calls it.
hybridnav_add_module(cli
  SOURCES src/run_cli.cpp src/cli.cpp src/commands.cpp
          src/cmd_scene.cpp src/cmd_sim_bench.cpp src/cmd_plan.cpp
          src/cmd_navigate.cpp src/cmd_explore.cpp src/cmd_train.cpp
          src/cmd_study.cpp src/cmd_soak.cpp src/cmd_bench.cpp src/cmd_plot.cpp
          src/cmd_env_bench.cpp
  PUBLIC_DEPS hybridnav::world hybridnav::planning hybridnav::learning hybridnav::bench
  PRIVATE_DEPS nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt)
add_executable(hybridnav src/main.cpp)
target_link_libraries(hybridnav PRIVATE hybridnav::cli)
hybridnav_warnings(hybridnav)
hybridnav_sanitizer_defaults(hybridnav)
install(TARGETS hybridnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
