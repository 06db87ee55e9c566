file(GLOB HYBRIDNAV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
hybridnav_add_module(bench
  SOURCES ${HYBRIDNAV_BENCH_SOURCES}
  PUBLIC_DEPS hybridnav::world hybridnav::planning hybridnav::learning hybridnav::compose
  PRIVATE_DEPS PkgConfig::CAIRO SQLite::SQLite3)
target_compile_definitions(hybridnav_bench PRIVATE HYBRIDNAV_VERSION="${PROJECT_VERSION}")
# plan-bench shards scenarios over MPI ranks when OpenMPI is found (as train --workers mpi).
if(HYBRIDNAV_WITH_MPI AND MPI_CXX_FOUND)
  target_link_libraries(hybridnav_bench PRIVATE MPI::MPI_CXX)
  target_compile_definitions(hybridnav_bench PRIVATE HYBRIDNAV_HAVE_MPI)
endif()
