ealio_add_module(io PUBLIC_DEPS ealio::core
  PRIVATE_DEPS ealio_deps::rosbag ealio_deps::pcl bz2 ealio_deps::ros2_storage)
if(TARGET ealio_lib_io)
  # The generated Livox message headers are an implementation detail of the bag code.
  target_include_directories(ealio_lib_io PRIVATE
    "${PROJECT_SOURCE_DIR}/third_party/livox_ros_driver/include")
  # io/config_dir.cc: the source tree's config/, then the installed copy.
  target_compile_definitions(ealio_lib_io PRIVATE
    EALIO_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    EALIO_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/ealio/config")
endif()
