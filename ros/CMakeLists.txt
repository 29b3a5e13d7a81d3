# The live ROS1 node (configured only where cmake/EalioRos1.cmake found ROS1). The edge code
# is a small library of its own so that its tests link it without the node's main.
add_library(ealio_ros_edge STATIC live_input.cc ros_messages.cc)
target_link_libraries(ealio_ros_edge PUBLIC ealio::lio ealio_deps::ros1)
ealio_set_target_properties(ealio_ros_edge)

add_executable(ealio_ros ealio_ros.cc)
target_link_libraries(ealio_ros PRIVATE ealio_ros_edge)
ealio_set_target_properties(ealio_ros)

# A ROS package in the build tree too (package.xml, the node and launch/ beside it), so that
# `ROS_PACKAGE_PATH=build/ros rosrun ealio ealio_ros` and roslaunch find it before installing.
configure_file(package.xml ${CMAKE_CURRENT_BINARY_DIR}/package.xml COPYONLY)
configure_file(launch/ealio.launch ${CMAKE_CURRENT_BINARY_DIR}/launch/ealio.launch COPYONLY)
# Installed: the node in lib/ealio, the package in share/ealio with a link to the node, where
# roslaunch and rosrun look (the package's folder) with ROS_PACKAGE_PATH=<prefix>/share.
install(TARGETS ealio_ros DESTINATION ${CMAKE_INSTALL_LIBDIR}/ealio)
install(FILES package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/ealio)
install(DIRECTORY launch/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ealio/launch)
file(RELATIVE_PATH _ealio_node_link "/${CMAKE_INSTALL_DATADIR}/ealio"
     "/${CMAKE_INSTALL_LIBDIR}/ealio/ealio_ros")
install(CODE "file(CREATE_LINK \"${_ealio_node_link}\"
  \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/ealio/ealio_ros\" SYMBOLIC)")
