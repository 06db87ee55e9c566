# The Python interpreter, its development files and pybind11 for the `hybridnav` module.
#
# Sets HYBRIDNAV_PYTHON_EXECUTABLE (an interpreter that imports numpy: the tests' interpreter,
# empty when there is none) and HYBRIDNAV_PYTHON_FOUND (the module can be built: pybind11-dev,
# python3-dev, python3-numpy, and no sanitizer build, whose instrumented code an uninstrumented
# interpreter cannot load). Without Python_EXECUTABLE given, the first python3 on PATH that
# imports numpy is taken, else Debian's /usr/bin/python3.
set(HYBRIDNAV_PYTHON_FOUND OFF)
set(HYBRIDNAV_PYTHON_EXECUTABLE "")
if(NOT Python_EXECUTABLE)
  find_program(HYBRIDNAV_PATH_PYTHON NAMES python3)
  foreach(candidate ${HYBRIDNAV_PATH_PYTHON} /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "import numpy" RESULT_VARIABLE rc OUTPUT_QUIET
                    ERROR_QUIET)
    if(rc EQUAL 0)
      set(Python_EXECUTABLE ${candidate} CACHE FILEPATH "Python interpreter of the module")
      break()
    endif()
  endforeach()
endif()
find_package(Python 3.9 QUIET COMPONENTS Interpreter Development.Module NumPy)
if(Python_Interpreter_FOUND AND Python_NumPy_FOUND)
  set(HYBRIDNAV_PYTHON_EXECUTABLE ${Python_EXECUTABLE})
endif()
if(NOT HYBRIDNAV_BUILD_PYTHON)
  message(STATUS "hybridnav: Python module off (HYBRIDNAV_BUILD_PYTHON)")
elseif(NOT HYBRIDNAV_SANITIZE STREQUAL "" OR HYBRIDNAV_FUZZ)
  message(STATUS "hybridnav: Python module not built in a sanitizer build")
elseif(NOT Python_FOUND)
  message(STATUS "hybridnav: Python module not built (needs python3-dev and python3-numpy)")
else()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(HYBRIDNAV_PYTHON_FOUND ON)
    message(STATUS "hybridnav: Python module for ${Python_EXECUTABLE} (${Python_VERSION}), "
                   "pybind11 ${pybind11_VERSION}")
  else()
    message(STATUS "hybridnav: Python module not built (needs pybind11-dev)")
  endif()
endif()
