# Finds ealio's dependencies and defines the imported targets it links. Included by the
# top-level CMakeLists.txt and by the installed ealioConfig.cmake, so that a consumer of
# find_package(ealio) gets the same targets.
include(CMakeFindDependencyMacro)

find_dependency(Threads)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(Ceres 2.1)
find_dependency(yaml-cpp)
find_dependency(Boost COMPONENTS filesystem)

# PCL: only libpcl_common and libpcl_io are used (PCD files). PCL's own CMake config is
# avoided because its io component drags in VTK and MPI.
if(NOT TARGET ealio_deps::pcl)
  find_path(EALIO_PCL_INCLUDE_DIR pcl/point_types.h PATH_SUFFIXES pcl-1.13 pcl-1.12 pcl-1.11 REQUIRED)
  find_library(EALIO_PCL_COMMON_LIB pcl_common REQUIRED)
  find_library(EALIO_PCL_IO_LIB pcl_io REQUIRED)
  add_library(ealio_deps::pcl INTERFACE IMPORTED)
  set_target_properties(ealio_deps::pcl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${EALIO_PCL_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${EALIO_PCL_IO_LIB};${EALIO_PCL_COMMON_LIB};Eigen3::Eigen")
endif()

# ROS1 bag storage from Debian (no ROS runtime). Debian's rosbag_storage CMake config pulls
# in ament and misses rostime, so the target is assembled by hand from the headers in
# /usr/include and the libraries the bag code needs.
if(NOT TARGET ealio_deps::rosbag)
  find_path(EALIO_ROSBAG_INCLUDE_DIR rosbag/bag.h REQUIRED)
  set(_ealio_ros_incs "${EALIO_ROSBAG_INCLUDE_DIR}")
  foreach(_sub pluginlib class_loader rcpputils rcutils ament_index_cpp)
    if(EXISTS "${EALIO_ROSBAG_INCLUDE_DIR}/${_sub}")
      list(APPEND _ealio_ros_incs "${EALIO_ROSBAG_INCLUDE_DIR}/${_sub}")
    endif()
  endforeach()
  set(_ealio_ros_libs "")
  foreach(_lib rosbag_storage roslz4 rostime cpp_common roscpp_serialization console_bridge)
    find_library(EALIO_ROS_${_lib}_LIB ${_lib} REQUIRED)
    list(APPEND _ealio_ros_libs "${EALIO_ROS_${_lib}_LIB}")
  endforeach()
  list(APPEND _ealio_ros_libs Boost::filesystem)
  add_library(ealio_deps::rosbag INTERFACE IMPORTED)
  set_target_properties(ealio_deps::rosbag PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_ealio_ros_incs}"
    INTERFACE_LINK_LIBRARIES "${_ealio_ros_libs}")
endif()

# rosbag2 storage: SQLite (.db3), and MCAP's chunk compressions (zstd, lz4 frames) and CRC-32
# (zlib), from Debian's -dev packages.
if(NOT TARGET ealio_deps::ros2_storage)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(EALIO_ROS2_STORAGE REQUIRED IMPORTED_TARGET sqlite3 libzstd liblz4 zlib)
  add_library(ealio_deps::ros2_storage INTERFACE IMPORTED)
  set_target_properties(ealio_deps::ros2_storage PROPERTIES
    INTERFACE_LINK_LIBRARIES PkgConfig::EALIO_ROS2_STORAGE)
endif()
