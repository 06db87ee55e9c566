# hybridnav_add_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines library hybridnav_<name> with alias hybridnav::<name>, headers in
# <name>/include, installed and exported as hybridnav::<name>.
set(HYBRIDNAV_WARNING_FLAGS -Wall -Wextra -Wpedantic)
if(HYBRIDNAV_WERROR)
  list(APPEND HYBRIDNAV_WARNING_FLAGS -Werror)
endif()

function(hybridnav_warnings target)
  target_compile_options(${target} PRIVATE ${HYBRIDNAV_WARNING_FLAGS})
endfunction()

function(hybridnav_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target hybridnav_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(hybridnav::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME hybridnav_${name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  hybridnav_warnings(${target})
  hybridnav_sanitizer_interface(${target})
  install(TARGETS ${target} EXPORT hybridnavTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
