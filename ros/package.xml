<?xml version="1.0"?>
<package format="2">
  <name>ealio</name>
  <version>0.1.0</version>
  <description>ealio's live LiDAR-inertial odometry node (ealio_ros) and its launch files.</description>
  <maintainer email="maintainers@users.noreply.github.com">ealio maintainers</maintainer>
  <license>See the ealio repository</license>
  <buildtool_depend>cmake</buildtool_depend>
  <depend>roscpp</depend>
  <depend>topic_tools</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>diagnostic_msgs</depend>
</package>
