# pinarm's compiled plant stepper (pinarm._stepper), built by scikit-build-core from pyproject.toml.
# Pinocchio, Eigen and Boost come from the wheels named in [build-system] requires (pin, cmeel-eigen):
# nothing is vendored. Each missing tool stops the build with one line saying what to install.
cmake_minimum_required(VERSION 3.18...3.31)
project(pinarm_stepper LANGUAGES NONE)

include(CheckLanguage)
check_language(CXX)
if(NOT CMAKE_CXX_COMPILER)
  message(FATAL_ERROR " pinarm: no C++17 compiler found; install one (Debian/Ubuntu: apt-get install g++), then install pinarm again")
endif()
enable_language(CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(Python 3.10 COMPONENTS Interpreter Development.Module)
if(NOT Python_Development.Module_FOUND)
  message(FATAL_ERROR " pinarm: the Python headers (Python.h) of ${Python_EXECUTABLE} are missing; install them (Debian/Ubuntu: apt-get install python3-dev), then install pinarm again")
endif()

# The cmeel wheels (pin, libpinocchio, cmeel-boost, cmeel-eigen) install their CMake configs here.
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c "import cmeel.consts as c, pathlib, sys; print(next(p / c.CMEEL_PREFIX for p in map(pathlib.Path, sys.path) if (p / c.CMEEL_PREFIX / 'lib' / 'cmake' / 'pinocchio').is_dir()))"
  OUTPUT_VARIABLE PINARM_CMEEL_PREFIX OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _cmeel_rc ERROR_QUIET)
if(NOT _cmeel_rc EQUAL 0)
  message(FATAL_ERROR " pinarm: Pinocchio's CMake files were not found in the build environment; build with pip (it installs pin==4.1.0 and cmeel-eigen from pyproject.toml), or pip install pin==4.1.0 cmeel-eigen for --no-build-isolation")
endif()
list(PREPEND CMAKE_PREFIX_PATH "${PINARM_CMEEL_PREFIX}")

execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_VARIABLE nanobind_ROOT OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _nb_rc ERROR_QUIET)
if(NOT _nb_rc EQUAL 0)
  message(FATAL_ERROR " pinarm: nanobind is missing from the build environment; build with pip, or pip install nanobind for --no-build-isolation")
endif()
find_package(nanobind CONFIG REQUIRED)

find_package(Eigen3 3.4 CONFIG QUIET)
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR " pinarm: Eigen's headers were not found; build with pip (it installs cmeel-eigen), or pip install cmeel-eigen for --no-build-isolation")
endif()
set(Boost_NO_WARN_NEW_VERSIONS ON)
find_package(pinocchio 4.1.0 EXACT CONFIG REQUIRED)
set(Boost_USE_DEBUG_RUNTIME OFF)
set(Boost_NO_WARN_NEW_VERSIONS ON)
find_package(Boost 1.90 CONFIG REQUIRED COMPONENTS python311)

# NOMINSIZE: nanobind would compile the module with -Os, which makes Pinocchio's ABA ~4x slower.
nanobind_add_module(_stepper NB_STATIC NOMINSIZE src/cpp/stepper.cpp)
target_link_libraries(_stepper PRIVATE pinocchio::pinocchio_default Boost::python311)
target_compile_definitions(_stepper PRIVATE PINARM_PINOCCHIO_VERSION="${pinocchio_VERSION}")
# At run time the libraries are the pin wheel's, next to pinarm in site-packages.
set_target_properties(_stepper PROPERTIES INSTALL_RPATH "$ORIGIN/../cmeel.prefix/lib" BUILD_WITH_INSTALL_RPATH OFF)
install(TARGETS _stepper LIBRARY DESTINATION pinarm)
# The package's URDFs (the paper's arm): the checkout's urdf/ folder is pinarm/urdf in the wheel.
install(DIRECTORY urdf/ DESTINATION pinarm/urdf)
