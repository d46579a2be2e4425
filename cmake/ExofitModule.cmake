# SPDX-License-Identifier: GPL-3.0-or-later
# exofit_apply_warnings(target): the project's warning set, per target (never global flags).
function(exofit_apply_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
                                           -Wnon-virtual-dtor -Wcast-align -Wimplicit-fallthrough)
  if(EXOFIT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(EXOFIT_SANITIZE)
    # GCC 12's flow analysis sees through ASan's instrumentation at -O1 and reports
    # maybe-uninitialized on std::optional/std::vector members that are initialised (e.g.
    # optional<ExactVertexWelder>::emplace). The Release build keeps the warning as an error.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined
                                             -Wno-maybe-uninitialized)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# exofit_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One library per module folder, public headers under <module>/include/exofit/<module>/.
# Heavy third-party libraries go in PRIVATE_DEPS so their types never leak upward.
function(exofit_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(exofit_${name} ${ARG_SOURCES})
  add_library(exofit::${name} ALIAS exofit_${name})
  target_include_directories(exofit_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(exofit_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(exofit_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  exofit_apply_warnings(exofit_${name})
endfunction()

# exofit_test(MODULE SOURCES ... [DEPS ...] [LABELS ...]): one GoogleTest executable per module.
function(exofit_test module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  if("slow" IN_LIST ARG_LABELS AND NOT EXOFIT_BUILD_SLOW_TESTS)
    return()  # e.g. the sanitizer build, which runs only the default suite
  endif()
  set(exe exofit_${module}_tests)
  add_executable(${exe} ${ARG_SOURCES})
  target_link_libraries(${exe} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(${exe} PRIVATE
      EXOFIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      EXOFIT_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/fixtures"
      EXOFIT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
      EXOFIT_CLI_PATH="$<TARGET_FILE:exofit>")
  exofit_apply_warnings(${exe})
  if(EXOFIT_UNITY_TESTS)
    # Test files spend most of their CPU parsing and instantiating the same GoogleTest,
    # nlohmann-json and Eigen code; a batch of 8 parses it once (docs/performance.md "CI").
    set_target_properties(${exe} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
  set(props "")
  if(ARG_LABELS)
    set(props PROPERTIES LABELS "${ARG_LABELS}")
  endif()
  if("slow" IN_LIST ARG_LABELS)
    # ctest -j starts the costliest tests first; a fresh clone has no CTestCostData.txt, so
    # without this the minute-long tests can start last and leave one core idle at the end.
    list(APPEND props COST 60)
  endif()
  gtest_discover_tests(${exe} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60 ${props})
endfunction()
