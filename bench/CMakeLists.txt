# Google Benchmark targets: one executable per bench/*_bench.cc.
find_package(benchmark REQUIRED)
file(GLOB bench_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/bench/*_bench.cc")
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE bridgenav_core benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE BRIDGENAV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  foreach(lib bridgenav_sim bridgenav_identification bridgenav_filters bridgenav_estimation)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
endforeach()

# Diagnostic (not a benchmark): outage errors from the filter's state against
# the true state at each outage start (bench/outage_oracle.cc).
if(TARGET bridgenav_compare)
  add_executable(outage_oracle ${CMAKE_SOURCE_DIR}/bench/outage_oracle.cc)
  target_link_libraries(outage_oracle PRIVATE bridgenav_core bridgenav_sim bridgenav_filters
                                              bridgenav_compare)
endif()
