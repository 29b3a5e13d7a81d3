# libFuzzer targets: fuzz/fuzz_<name>.cc -> the executable fuzz_<name>, seeded from
# corpus/fuzz_<name>/. The libraries already carry the fuzzer's instrumentation and the
# sanitizers (the top-level CMakeLists.txt adds fuzzer-no-link to EALIO_SANITIZERS); only
# these executables link libFuzzer and its main().
# The two targets that read a config build the config parser's own sources: linking
# ealio::lio would compile all of lio and the floors under it (mapping, factors, degeneracy),
# two thirds of the fuzz build, for three functions.
set(_config_srcs ${PROJECT_SOURCE_DIR}/lio/config.cc ${PROJECT_SOURCE_DIR}/lio/yaml_reader.cc
  ${PROJECT_SOURCE_DIR}/lio/odometry_params.cc ${PROJECT_SOURCE_DIR}/factors/loss.cc)
set(_config_libs ealio::io Ceres::ceres yaml-cpp)
set(EALIO_FUZZ_SRCS_fuzz_bag_reader ${_config_srcs})
set(EALIO_FUZZ_LIBS_fuzz_bag_reader ${_config_libs})
set(EALIO_FUZZ_LIBS_fuzz_pointcloud2 ealio::io)
set(EALIO_FUZZ_LIBS_fuzz_livox ealio::io)
set(EALIO_FUZZ_SRCS_fuzz_config ${_config_srcs})
set(EALIO_FUZZ_LIBS_fuzz_config ${_config_libs})
set(EALIO_FUZZ_LIBS_fuzz_ply ealio::io)
set(EALIO_FUZZ_LIBS_fuzz_tf ealio::io)
set(EALIO_FUZZ_LIBS_fuzz_ros2_bag ealio::io)
set(EALIO_FUZZ_LIBS_fuzz_cdr ealio::io)

file(GLOB _fuzzers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cc")
foreach(_src IN LISTS _fuzzers)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src} ${EALIO_FUZZ_SRCS_${_name}})
  target_link_libraries(${_name} PRIVATE ${EALIO_FUZZ_LIBS_${_name}})
  target_compile_options(${_name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${_name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${_name} PRIVATE EALIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  ealio_set_target_properties(${_name})
  # The seed corpus once, without mutation: a quick check that every seed still passes.
  set(_corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_name}")
  if(EXISTS "${_corpus}")
    add_test(NAME ${_name}_corpus COMMAND ${_name} -runs=0 -rss_limit_mb=2048 -timeout=10 "${_corpus}")
    set_tests_properties(${_name}_corpus PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endforeach()
