# bridgenav_unity(<target>): a unity build of the target when
# BRIDGENAV_UNITY_BUILD is on (top-level CMakeLists.txt). A source file that
# cannot share a translation unit sets SKIP_UNITY_BUILD_INCLUDE.
function(bridgenav_unity target)
  if(BRIDGENAV_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON
                          UNITY_BUILD_BATCH_SIZE ${BRIDGENAV_UNITY_BATCH_SIZE})
  endif()
endfunction()

# bridgenav_library(NAME <target> DIR <folder> DEPS <targets...>)
# Globs the folder's sources so that adding a file needs no CMake edit.
function(bridgenav_library)
  cmake_parse_arguments(ARG "" "NAME;DIR" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS
       "${CMAKE_SOURCE_DIR}/${ARG_DIR}/*.cc")
  if(srcs)
    add_library(${ARG_NAME} STATIC ${srcs})
    bridgenav_unity(${ARG_NAME})
  else()
    add_library(${ARG_NAME} INTERFACE)
  endif()
  if(srcs)
    target_include_directories(${ARG_NAME} PUBLIC ${CMAKE_SOURCE_DIR})
    target_link_libraries(${ARG_NAME} PUBLIC ${ARG_DEPS})
  else()
    target_include_directories(${ARG_NAME} INTERFACE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${ARG_NAME} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

# bridgenav_test_suite(NAME <exe> DIR <tests/folder> DEPS <targets...>)
# Two executables per folder: <name> from *_test.cc (fast, run by default)
# and <name>_statistical from *_stat_test.cc (Monte Carlo / long records,
# CTest label "statistical"). Both are registered with gtest_discover_tests.
function(bridgenav_test_suite)
  cmake_parse_arguments(ARG "" "NAME;DIR" "DEPS" ${ARGN})
  file(GLOB all_tests CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/${ARG_DIR}/*_test.cc")
  file(GLOB stat_tests CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/${ARG_DIR}/*_stat_test.cc")
  set(fast_tests ${all_tests})
  if(stat_tests)
    list(REMOVE_ITEM fast_tests ${stat_tests})
  endif()
  foreach(kind fast stat)
    if(kind STREQUAL "fast")
      set(exe ${ARG_NAME})
      set(files ${fast_tests})
      set(label unit)
    else()
      set(exe ${ARG_NAME}_statistical)
      set(files ${stat_tests})
      set(label statistical)
    endif()
    if(files)
      add_executable(${exe} ${files})
      target_link_libraries(${exe} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
      target_compile_definitions(${exe} PRIVATE
        BRIDGENAV_SHARED_DATA_DIR="${BRIDGENAV_SHARED_DATA_DIR}"
        BRIDGENAV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
      gtest_discover_tests(${exe} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
    endif()
  endforeach()
endfunction()
