# The `hybridnav` Python module (pybind11): built into <build>/python/hybridnav so that
# PYTHONPATH=<build>/python finds it, installed into HYBRIDNAV_PYTHON_INSTALL_DIR under the
# prefix. Found by the root CMakeLists.txt (HYBRIDNAV_PYTHON_FOUND); sources in python/src.
set(HYBRIDNAV_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/hybridnav)
file(GLOB HYBRIDNAV_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(hybridnav_python MODULE NO_EXTRAS ${HYBRIDNAV_PYTHON_SOURCES})
set_target_properties(hybridnav_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${HYBRIDNAV_PYTHON_PACKAGE_DIR})
target_link_libraries(hybridnav_python PRIVATE hybridnav::learning hybridnav::compose
                                               hybridnav::planning hybridnav::world)
target_compile_definitions(hybridnav_python PRIVATE
  HYBRIDNAV_VERSION="${PROJECT_VERSION}" HYBRIDNAV_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
hybridnav_warnings(hybridnav_python)

# The pure-Python part, the stubs and the marker of a typed package, beside the extension.
set(HYBRIDNAV_PYTHON_FILES __init__.py _spaces.py _core.pyi py.typed)
foreach(file ${HYBRIDNAV_PYTHON_FILES})
  configure_file(hybridnav/${file} ${HYBRIDNAV_PYTHON_PACKAGE_DIR}/${file} COPYONLY)
endforeach()

set(HYBRIDNAV_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Folder under the prefix that receives the hybridnav Python package")
install(TARGETS hybridnav_python LIBRARY DESTINATION ${HYBRIDNAV_PYTHON_INSTALL_DIR}/hybridnav
        COMPONENT python)
list(TRANSFORM HYBRIDNAV_PYTHON_FILES PREPEND ${HYBRIDNAV_PYTHON_PACKAGE_DIR}/)
install(FILES ${HYBRIDNAV_PYTHON_FILES} DESTINATION ${HYBRIDNAV_PYTHON_INSTALL_DIR}/hybridnav
        COMPONENT python)
