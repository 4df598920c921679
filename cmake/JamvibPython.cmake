# The Python the jamvib package is built for: the first python3 on PATH that imports numpy
# (a pyenv or virtualenv python3 earlier on PATH may lack it; Debian's python3-numpy,
# python3-scipy and pybind11-dev belong to /usr/bin/python3), then pybind11 for it.
# Sets JAMVIB_PYTHON_FOUND. Give -DPython3_EXECUTABLE=... to choose another.
set(JAMVIB_PYTHON_FOUND FALSE)
if(NOT Python3_EXECUTABLE)
  string(REPLACE ":" ";" _jamvib_path "$ENV{PATH}")
  foreach(_jamvib_dir IN LISTS _jamvib_path)
    if(EXISTS "${_jamvib_dir}/python3")
      execute_process(COMMAND "${_jamvib_dir}/python3" -c "import numpy" RESULT_VARIABLE _jamvib_numpy
                      OUTPUT_QUIET ERROR_QUIET)
      if(_jamvib_numpy EQUAL 0)
        set(Python3_EXECUTABLE "${_jamvib_dir}/python3" CACHE FILEPATH "Python for the jamvib package")
        break()
      endif()
    endif()
  endforeach()
endif()
if(Python3_EXECUTABLE)
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
endif()
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)  # pybind11 takes the Python3 found above
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND)
    set(JAMVIB_PYTHON_FOUND TRUE)
  endif()
endif()
if(NOT JAMVIB_PYTHON_FOUND)
  message(STATUS "jamvib: no Python 3 with numpy and pybind11 (cmake/install-deps.sh installs them): the Python package is not built")
endif()
