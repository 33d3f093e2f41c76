cmake_minimum_required(VERSION 3.25)
project(ugvwatch VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(UGVWATCH_WERROR "Treat warnings as errors" OFF)
option(UGVWATCH_ASSERTIONS "Keep assert() active in optimised builds" OFF)
option(UGVWATCH_BUILD_TESTS "Build the Catch2 tests" ON)
option(UGVWATCH_BENCHMARKS "Build the benchmark cases (and link them into 'ugvwatch bench')" ON)
set(UGVWATCH_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address,undefined' or 'thread'")
set(UGVWATCH_MODULES "" CACHE STRING "Module folders to build (e.g. 'src/common;drivers/hokuyo'); empty: all")

if(UGVWATCH_ASSERTIONS)
  foreach(flags CMAKE_CXX_FLAGS_RELWITHDEBINFO CMAKE_CXX_FLAGS_RELEASE CMAKE_C_FLAGS_RELWITHDEBINFO CMAKE_C_FLAGS_RELEASE)
    string(REPLACE "-DNDEBUG" "" ${flags} "${${flags}}")
  endforeach()
endif()

include(cmake/Warnings.cmake)
include(cmake/Sanitizers.cmake)
include(cmake/Dependencies.cmake)
# A system daemon: installed under /usr by default, so that the unit file, the configuration's
# default model path (/usr/share/ugvwatch) and the binaries agree.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix" FORCE)
endif()
include(GNUInstallDirs)

# Every module is a static library of its own folder; ugvwatch_add_module wires the shared flags.
function(ugvwatch_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  ugvwatch_set_warnings(${name})
endfunction()

# Libraries first, in dependency order; then the benchmark cases; executables (daemon, cli) last.
foreach(dir src/common src/config drivers/hokuyo drivers/replay drivers/replay/laser drivers/replay/camera drivers/camera src/laser src/sim src/sim/scip src/evaluation
            src/vision src/calibration src/fusion src/tracking src/pipeline src/output src/mqtt src/wiring src/view src/daemon benchmarks src/cli)
  if(UGVWATCH_MODULES AND NOT dir IN_LIST UGVWATCH_MODULES)
    continue()
  endif()
  if(dir STREQUAL "benchmarks" AND NOT UGVWATCH_BENCHMARKS)
    continue()
  endif()
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(UGVWATCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Fuzz targets of the parsers of untrusted input, after the tests: their corpus is a test too.
if(EXISTS ${PROJECT_SOURCE_DIR}/fuzz/CMakeLists.txt AND TARGET ugvwatch_replay_camera AND TARGET ugvwatch_output)
  add_subdirectory(fuzz)
endif()

# Installed files besides the binaries: the unit (pointing at the installed daemon), the
# documented default configuration, and the default models.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/systemd/ugvwatchd.service)
file(READ ${PROJECT_SOURCE_DIR}/systemd/ugvwatchd.service unit_text)
string(REPLACE "/usr/bin/ugvwatchd" "${CMAKE_INSTALL_FULL_BINDIR}/ugvwatchd" unit_text "${unit_text}")
file(WRITE ${CMAKE_BINARY_DIR}/ugvwatchd.service "${unit_text}")
install(FILES ${CMAKE_BINARY_DIR}/ugvwatchd.service DESTINATION ${CMAKE_INSTALL_PREFIX}/lib/systemd/system)
install(FILES config/ugvwatch.toml DESTINATION /etc/ugvwatch)
install(FILES models/laser-model.txt models/laser-cnn-cluster.cnn models/laser-cnn-point.cnn models/laser-ensemble.txt
        DESTINATION ${CMAKE_INSTALL_DATADIR}/ugvwatch)
# The build tree has the installed layout too (bin/, share/ugvwatch/), so that build/bin/ugvwatchd
# finds its model where an installed one would (src/wiring/model_location.cpp).
foreach(model laser-model.txt laser-cnn-cluster.cnn laser-cnn-point.cnn laser-ensemble.txt)
  configure_file(models/${model} ${CMAKE_BINARY_DIR}/share/ugvwatch/${model} COPYONLY)
endforeach()
