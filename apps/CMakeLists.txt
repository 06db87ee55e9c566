add_executable(hybridnav
  src/main.cpp src/cli.cpp src/commands.cpp
  src/cmd_scene.cpp src/cmd_sim_bench.cpp src/cmd_plan.cpp
  src/cmd_navigate.cpp src/cmd_explore.cpp src/cmd_train.cpp src/cmd_study.cpp
  src/cmd_soak.cpp src/cmd_bench.cpp src/cmd_plot.cpp src/cmd_env_bench.cpp)
target_link_libraries(hybridnav PRIVATE hybridnav::world hybridnav::planning hybridnav::learning
                                        hybridnav::bench nlohmann_json::nlohmann_json CLI11::CLI11
                                        fmt::fmt)
hybridnav_warnings(hybridnav)
hybridnav_sanitizer_defaults(hybridnav)
install(TARGETS hybridnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
