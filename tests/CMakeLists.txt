include(Catch)

# One Catch2 main for all test executables, compiled once. Its optimisation buys nothing and costs
# half a minute per build directory.
add_library(ugvwatch_catch_main OBJECT catch_main.cpp)
target_link_libraries(ugvwatch_catch_main PUBLIC Catch2::Catch2 spdlog::spdlog)
target_compile_options(ugvwatch_catch_main PRIVATE -O0)

# catch.hpp and the standard headers, precompiled once and reused by every test target.
add_library(ugvwatch_test_pch OBJECT test_pch.cpp)
target_link_libraries(ugvwatch_test_pch PUBLIC Catch2::Catch2)
ugvwatch_set_warnings(ugvwatch_test_pch)  # -Wpedantic changes predefined macros: the flags must match
target_precompile_headers(ugvwatch_test_pch PRIVATE
  <catch2/catch.hpp> <vector> <string> <memory> <chrono> <thread> <filesystem> <functional> <map>)

# ugvwatch_test(<name> SOURCES ... LIBS ... [TIMEOUT s] [RESOURCE_LOCK name] [RUN_SERIAL]
#               [SEQUENTIAL]): a test executable whose TEST_CASEs ctest runs one by one. Tests of
# binaries that share a RESOURCE_LOCK never run at the same time (e.g. GigE Vision cameras, which
# all answer on UDP port 3956 of the loopback). RUN_SERIAL tests run with no other test beside them:
# those that measure the timing of a stream (clock estimation through a pty), which a neighbour
# loading both cores would falsify. SEQUENTIAL marks an executable whose tests run no concurrent
# code of ours (features, models, geometry, parsers): ThreadSanitizer has nothing to check there,
# so the ThreadSanitizer tree neither builds nor runs it (README, "Tests").
function(ugvwatch_test name)
  cmake_parse_arguments(ARG "RUN_SERIAL;SEQUENTIAL" "TIMEOUT;RESOURCE_LOCK" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:ugvwatch_catch_main>)
  target_precompile_headers(${name} REUSE_FROM ugvwatch_test_pch)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 spdlog::spdlog ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE UGVWATCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ugvwatch_set_warnings(${name})
  # GCC 12 reports std::string concatenations of literals as out-of-bounds or overflowing memcpy
  # at -O2 (GCC bugs 105329 and 105651, false positives inside libstdc++); test code is full of
  # such concatenations.
  target_compile_options(${name} PRIVATE -Wno-array-bounds -Wno-stringop-overflow)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set(properties TIMEOUT ${ARG_TIMEOUT})
  if(ARG_RESOURCE_LOCK)
    list(APPEND properties RESOURCE_LOCK ${ARG_RESOURCE_LOCK})
  endif()
  if(ARG_RUN_SERIAL)
    list(APPEND properties RUN_SERIAL TRUE)
  endif()
  if(ARG_SEQUENTIAL AND UGVWATCH_SANITIZE MATCHES "thread")
    set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL TRUE)
    return()
  endif()
  catch_discover_tests(${name} PROPERTIES ${properties})
endfunction()

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
set(UGVWATCH_TESTS "" CACHE STRING "Test folders under tests/ to build (e.g. 'hokuyo;replay'); empty: all")
foreach(dir ${test_dirs})
  get_filename_component(name ${dir} NAME)
  if(UGVWATCH_TESTS AND NOT name IN_LIST UGVWATCH_TESTS)
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
