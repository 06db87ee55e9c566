# Third-party packages, all from Debian (scripts/install-deps.sh). Also included by the
# installed hybridnavConfig.cmake so that downstream projects see the same imported targets.
include(CMakeFindDependencyMacro)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(octomap 1.9 REQUIRED)

# OMPL 1.5 ships variables only; wrap them in an imported target.
find_package(ompl 1.5 QUIET)
if(ompl_FOUND AND NOT TARGET ompl::ompl)
  add_library(ompl::ompl INTERFACE IMPORTED)
  set_target_properties(ompl::ompl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()

find_package(NLopt QUIET)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of policy files (run provenance)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO IMPORTED_TARGET cairo)

# OpenBLAS for the learning module's large float matrix products (cblas_sgemm, CPU dispatch
# at run time). pkg-config points at Debian's openblas-pthread variant and its cblas.h.
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)

# oneDNN (libdnnl-dev) for the float matrix products when present: its sgemm picks its own ISA
# at run time. Found by library and header (its CMake package drags in OpenCL). Threads with
# OpenMP (libgomp), whose team size the learning module sets per calling thread.
find_library(HYBRIDNAV_DNNL_LIBRARY NAMES dnnl)
find_path(HYBRIDNAV_DNNL_INCLUDE_DIR NAMES dnnl.h)
find_package(OpenMP COMPONENTS CXX QUIET)
if(HYBRIDNAV_DNNL_LIBRARY AND HYBRIDNAV_DNNL_INCLUDE_DIR AND OpenMP_CXX_FOUND
   AND NOT TARGET hybridnav_dnnl)
  add_library(hybridnav_dnnl INTERFACE IMPORTED)
  set_target_properties(hybridnav_dnnl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${HYBRIDNAV_DNNL_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${HYBRIDNAV_DNNL_LIBRARY};OpenMP::OpenMP_CXX")
endif()

# BLIS (libblis-dev) as a further float GEMM kernel when its header is present. The library
# is opened at run time (it exports cblas_sgemm too, which must not shadow OpenBLAS's), so
# only its header and the real file behind Debian's libblis.so.4 alternative are needed here.
find_path(HYBRIDNAV_BLIS_INCLUDE_DIR NAMES blis.h PATH_SUFFIXES blis)
find_library(HYBRIDNAV_BLIS_LIBRARY NAMES libblis.so.4 blis)

# libxsmm (libxsmm-dev) as a further float GEMM kernel when present: JIT kernels for the CPU
# it runs on, tiled for large products by libxsmmext (OpenMP). Its fallback BLAS is OpenBLAS.
pkg_check_modules(LIBXSMM QUIET libxsmm)
find_library(HYBRIDNAV_LIBXSMM_LIBRARY NAMES libxsmm.a xsmm)
find_library(HYBRIDNAV_LIBXSMMEXT_LIBRARY NAMES libxsmmext.a xsmmext)
find_path(HYBRIDNAV_LIBXSMM_INCLUDE_DIR NAMES libxsmm.h)
if(HYBRIDNAV_LIBXSMM_LIBRARY AND HYBRIDNAV_LIBXSMMEXT_LIBRARY AND HYBRIDNAV_LIBXSMM_INCLUDE_DIR
   AND OpenMP_CXX_FOUND AND NOT TARGET hybridnav_libxsmm)
  add_library(hybridnav_libxsmm INTERFACE IMPORTED)
  set_target_properties(hybridnav_libxsmm PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${HYBRIDNAV_LIBXSMM_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES
      "${HYBRIDNAV_LIBXSMMEXT_LIBRARY};${HYBRIDNAV_LIBXSMM_LIBRARY};PkgConfig::OPENBLAS;OpenMP::OpenMP_CXX;${CMAKE_DL_LIBS};pthread;rt;m")
endif()

# OpenMPI (libopenmpi-dev) for rollout workers on other ranks (train --workers mpi) when present.
find_package(MPI COMPONENTS CXX QUIET)

# CLI11 (libcli11-dev) parses the command line's options; fmt (libfmt-dev) formats its text.
find_package(CLI11 CONFIG QUIET)
find_package(fmt QUIET)

# nlohmann-json for the command line's JSON output.
find_package(nlohmann_json 3 QUIET)
