file(GLOB app_srcs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/apps/*.cc")
add_executable(bridgenav ${app_srcs})
bridgenav_unity(bridgenav)
target_link_libraries(bridgenav PRIVATE bridgenav_core gflags glog::glog)
foreach(lib bridgenav_sim bridgenav_identification bridgenav_filters bridgenav_evaluation
            bridgenav_compare bridgenav_report
            bridgenav_factors bridgenav_estimation)
  if(TARGET ${lib})
    target_link_libraries(bridgenav PRIVATE ${lib})
  endif()
endforeach()
