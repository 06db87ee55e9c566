file(GLOB HYBRIDNAV_LEARNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
option(HYBRIDNAV_WITH_ONEDNN "Use oneDNN for the float matrix products when it is found" ON)
set(HYBRIDNAV_LEARNING_GEMM PkgConfig::OPENBLAS)
if(HYBRIDNAV_WITH_ONEDNN AND TARGET hybridnav_dnnl)
  list(APPEND HYBRIDNAV_LEARNING_GEMM hybridnav_dnnl)
  message(STATUS "hybridnav: float GEMM kernels onednn (default), openblas")
else()
  list(REMOVE_ITEM HYBRIDNAV_LEARNING_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/gemm_onednn.cpp)
  message(STATUS "hybridnav: float GEMM kernel openblas (oneDNN not used)")
endif()
hybridnav_add_module(learning
  SOURCES ${HYBRIDNAV_LEARNING_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen hybridnav::world hybridnav::planning
  PRIVATE_DEPS ${HYBRIDNAV_LEARNING_GEMM} yaml-cpp)
if(TARGET hybridnav_dnnl AND HYBRIDNAV_WITH_ONEDNN)
  target_compile_definitions(hybridnav_learning PRIVATE HYBRIDNAV_HAVE_ONEDNN)
endif()
