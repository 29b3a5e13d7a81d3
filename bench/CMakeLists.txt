# Every bench/<name>_benchmark.cc is one Google Benchmark executable ealio_<name>_benchmark.
find_package(benchmark REQUIRED)
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc")
foreach(_src IN LISTS _benches)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(ealio_${_name} ${_src})
  target_link_libraries(ealio_${_name} PRIVATE ealio::ealio benchmark::benchmark_main)
  ealio_set_target_properties(ealio_${_name})
endforeach()
