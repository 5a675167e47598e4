# One libFuzzer executable per fuzz_<name>.cc (docs/reliability.md); only
# with -DBRIDGENAV_FUZZ=ON and clang (the top-level CMakeLists.txt).
file(GLOB fuzz_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cc")
foreach(src ${fuzz_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE bridgenav_sim bridgenav_core)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
