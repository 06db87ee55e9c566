# Learning by concern: algorithms/ (TD3, recurrent TD3, PPO), buffers/ (replay, sequences,
# rollouts), envs/ (NavEnv and its tasks, Pendulum, the registry, observations), training/
# (the trainers, configs, checkpoints, evaluation); the policy files and controller on top.
file(GLOB_RECURSE HYBRIDNAV_LEARNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
hybridnav_add_module(learning
  SOURCES ${HYBRIDNAV_LEARNING_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen hybridnav::nn hybridnav::world hybridnav::planning
  PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json)
target_include_directories(hybridnav_learning PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
option(HYBRIDNAV_WITH_MPI "Build MPI rollout workers when OpenMPI is found" ON)
if(HYBRIDNAV_WITH_MPI AND MPI_CXX_FOUND)
  target_link_libraries(hybridnav_learning PRIVATE MPI::MPI_CXX)
  target_compile_definitions(hybridnav_learning PRIVATE HYBRIDNAV_HAVE_MPI)
  message(STATUS "hybridnav: MPI rollout workers (${MPI_CXX_VERSION})")
endif()
