# Every bench/<name>_benchmark.cc is one Google Benchmark executable ealio_<name>_benchmark.
find_package(benchmark REQUIRED)
# The degeneracy benchmark times the Hessian read off real Ceres factors.
set(EALIO_BENCH_EXTRA_degeneracy ealio::factors)
# The odometry benchmark times its stages on simulated frames.
set(EALIO_BENCH_EXTRA_lio ealio::sim)
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc")
foreach(_src IN LISTS _benches)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(ealio_${_name} ${_src})
  # A module's benchmark links that module only (and through it the floors below).
  string(REGEX REPLACE "_benchmark$" "" _module ${_name})
  if(TARGET ealio_lib_${_module})
    set(_lib ealio::${_module} ${EALIO_BENCH_EXTRA_${_module}})
  else()
    set(_lib ealio::ealio)
  endif()
  target_link_libraries(ealio_${_name} PRIVATE ${_lib} benchmark::benchmark_main)
  ealio_set_target_properties(ealio_${_name})
endforeach()

# Not a Google Benchmark: a plain program that streams a long simulated sequence through
# lio::Odometry and checks memory, per-scan time and quaternion norms (docs/long_run.md).
add_executable(ealio_long_run long_run.cc)
target_link_libraries(ealio_long_run PRIVATE ealio::lio ealio::sim gflags)
ealio_set_target_properties(ealio_long_run)

# Not a Google Benchmark: the LiDAR registration's bias at the true poses of a simulated
# sequence (docs/results.md, "The VLP-16 in the trees").
add_executable(ealio_registration_bias registration_bias.cc)
target_link_libraries(ealio_registration_bias PRIVATE ealio::lio ealio::eval gflags)
ealio_set_target_properties(ealio_registration_bias)
