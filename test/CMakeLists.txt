find_package(GTest REQUIRED)
include(GoogleTest)

# One gtest executable per folder: test/<folder>/*_test.cc -> ealio_<folder>_tests, linked to
# that folder's library (and through it the floors below) plus the few extra modules its tests
# use to build realistic inputs.
set(EALIO_TEST_EXTRA_factors ealio::mapping)
set(EALIO_TEST_EXTRA_degeneracy ealio::factors ealio::mapping)
set(EALIO_TEST_EXTRA_eval ealio::sim)
set(EALIO_TEST_EXTRA_io ealio_deps::ros2_storage)  # hand-built MCAP chunks (lz4, CRC-32)
set(EALIO_TEST_EXTRA_lio ealio::sim ealio::eval)
foreach(_dir IN ITEMS ${EALIO_MODULES} apps)
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${_dir}/*_test.cc")
  if(NOT _srcs)
    continue()
  endif()
  set(_exe ealio_${_dir}_tests)
  add_executable(${_exe} ${_srcs})
  if(TARGET ealio_lib_${_dir})
    set(_libs ealio::${_dir} ${EALIO_TEST_EXTRA_${_dir}})
  else()
    set(_libs ealio::ealio)
  endif()
  target_link_libraries(${_exe} PRIVATE ${_libs} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${_exe} PRIVATE
    EALIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EALIO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  ealio_set_target_properties(${_exe})
  gtest_discover_tests(${_exe} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${_dir} TIMEOUT 900)
endforeach()

# The live ROS1 node's edge (built only where ROS1 is found).
if(TARGET ealio_ros_edge)
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/ros/*_test.cc")
  add_executable(ealio_ros_tests ${_srcs})
  target_link_libraries(ealio_ros_tests PRIVATE ealio_ros_edge GTest::gtest GTest::gtest_main)
  ealio_set_target_properties(ealio_ros_tests)
  gtest_discover_tests(ealio_ros_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ros TIMEOUT 900)
  # A private ROS master, the node and a bag played into it (test/ros/live_node_test.py).
  find_program(EALIO_ROSMASTER rosmaster)
  if(EALIO_ROSMASTER AND TARGET ealio_run AND TARGET ealio_sim)
    add_test(NAME ros_live_node
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ros/live_node_test.py
        --build ${PROJECT_BINARY_DIR} --source ${PROJECT_SOURCE_DIR}
        --work ${CMAKE_CURRENT_BINARY_DIR}/ros_live_node)
    set_tests_properties(ros_live_node PROPERTIES LABELS ros TIMEOUT 120)
  else()
    message(STATUS "ealio: rosmaster not found: the live node's test ros_live_node is not "
                   "registered (scripts/install_deps.sh installs python3-rosmaster)")
  endif()
endif()

# Tests that run the command-line tools need them built first.
if(EALIO_BUILD_APPS)
  foreach(_pair IN ITEMS "eval:ealio_eval" "eval:ealio_dead_reckon" "sim:ealio_sim" "sim:ealio_bag_info" "apps:ealio_run" "apps:ealio_map_eval" "apps:ealio_scan_degeneracy" "apps:ealio_sim" "apps:ealio_eval" "apps:ealio_dead_reckon" "apps:ealio_bag_info")
    string(REPLACE ":" ";" _pair "${_pair}")
    list(GET _pair 0 _dir)
    list(GET _pair 1 _app)
    if(TARGET ealio_${_dir}_tests AND TARGET ${_app})
      add_dependencies(ealio_${_dir}_tests ${_app})
    endif()
  endforeach()
endif()

# The suite runner's smoke: the demo sequence once per mode, producing the tables' files.
if(EALIO_BUILD_APPS)
  add_test(NAME suite_runner_quick
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/run_suite.py --quick
      --build ${PROJECT_BINARY_DIR} --cache ${PROJECT_BINARY_DIR}/test_data/suite
      --out ${CMAKE_CURRENT_BINARY_DIR}/suite_quick)
  set_tests_properties(suite_runner_quick PROPERTIES LABELS suite TIMEOUT 900
    FIXTURES_SETUP suite_demo)
  # The same through BotanicGarden's VLP-16 rig with its shipped config (--frame gt).
  add_test(NAME suite_runner_quick_vlp16
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/run_suite.py --quick --sensor vlp16
      --build ${PROJECT_BINARY_DIR} --cache ${PROJECT_BINARY_DIR}/test_data/suite
      --out ${CMAKE_CURRENT_BINARY_DIR}/suite_quick_vlp16)
  set_tests_properties(suite_runner_quick_vlp16 PROPERTIES LABELS suite TIMEOUT 900)
  # The map laid at the ground truth (ealio_run --map_poses); the runner checks every run did.
  add_test(NAME suite_runner_quick_true_map
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/run_suite.py --quick --modes baseline
      --map-at-truth --build ${PROJECT_BINARY_DIR} --cache ${PROJECT_BINARY_DIR}/test_data/suite
      --out ${CMAKE_CURRENT_BINARY_DIR}/suite_quick_true_map)
  set_tests_properties(suite_runner_quick_true_map PROPERTIES LABELS suite TIMEOUT 900
    FIXTURES_REQUIRED suite_demo)
endif()

# The Avia's registration stays unbiased at the true poses of the demo (docs/results.md, the
# VLP-16 in the trees: its ring scans are biased by about 0.1 deg of pitch a scan there).
if(TARGET ealio_registration_bias AND EALIO_BUILD_APPS)
  add_test(NAME registration_bias_quick
    COMMAND ealio_registration_bias --sequence ${PROJECT_BINARY_DIR}/test_data/suite/demo_seed1
      --config ${PROJECT_SOURCE_DIR}/config/sim_avia.yaml --start 30 --every 10
      --max_tilt_bias_deg 0.03)
  set_tests_properties(registration_bias_quick PROPERTIES LABELS suite TIMEOUT 600
    FIXTURES_REQUIRED suite_demo)
  # --information names three eigenvalues and the weakest direction for each measured scan.
  add_test(NAME registration_information_quick
    COMMAND ealio_registration_bias --sequence ${PROJECT_BINARY_DIR}/test_data/suite/demo_seed1
      --config ${PROJECT_SOURCE_DIR}/config/sim_avia.yaml --start 30 --every 50 --information)
  set_tests_properties(registration_information_quick PROPERTIES LABELS suite TIMEOUT 600
    FIXTURES_REQUIRED suite_demo
    PASS_REGULAR_EXPRESSION "position information [0-9]+ [0-9]+ [0-9]+ m\\^-2, weakest along")
  # --start_offset: on the demo's structured scene a registration started 10 cm off along x
  # comes back to within 2 cm of the truth on average (in a uniform bore it would not).
  add_test(NAME registration_restoring_quick
    COMMAND ealio_registration_bias --sequence ${PROJECT_BINARY_DIR}/test_data/suite/demo_seed1
      --config ${PROJECT_SOURCE_DIR}/config/sim_avia.yaml --start 30 --every 10 --start_offset 0.1)
  set_tests_properties(registration_restoring_quick PROPERTIES LABELS suite TIMEOUT 600
    FIXTURES_REQUIRED suite_demo
    PASS_REGULAR_EXPRESSION "mean over [0-9]+ scans: rotation [-+0-9. ]+ deg, translation [+-]0\\.0[01]")
endif()

# The long-run gate (docs/long_run.md): three minutes of the demo loop streamed into Odometry
# with a map that is full within seconds; fails on a memory leak, a per-scan time that grows or
# a quaternion norm that drifts. A Release-speed job, like the suite smoke.
if(TARGET ealio_long_run)
  add_test(NAME long_run_quick
    COMMAND ealio_long_run --scene demo --minutes 3 --row_seconds 20 --map_capacity 3000
      --out ${CMAKE_CURRENT_BINARY_DIR}/long_run_quick.csv --max_rss_slope_mb_per_hour 100
      --max_time_slope_ms_per_hour 400 --max_quat_error 1e-9)
  set_tests_properties(long_run_quick PROPERTIES LABELS long TIMEOUT 900)
endif()

# A separate project builds against the installed tree with find_package(ealio).
string(REPLACE ";" "," _ealio_sanitizers "${EALIO_SANITIZERS}")
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DEALIO_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DSANITIZERS=${_ealio_sanitizers}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(consumer_find_package PROPERTIES LABELS consumer TIMEOUT 900)
