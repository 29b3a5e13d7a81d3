ealio_add_module(io PUBLIC_DEPS ealio::core
  PRIVATE_DEPS ealio_deps::rosbag ealio_deps::pcl bz2 ealio_deps::ros2_storage)
if(TARGET ealio_lib_io)
  # The generated Livox message headers are an implementation detail of the bag code.
  target_include_directories(ealio_lib_io PRIVATE
    "${PROJECT_SOURCE_DIR}/third_party/livox_ros_driver/include")
endif()
