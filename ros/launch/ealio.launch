<!-- ealio_ros on the live topics (or a bag played with rosbag play):
       roslaunch ealio ealio.launch config:=/path/to/config/avia.yaml out:=/tmp/run
     The input topics are the config's; remap them here to match other drivers, e.g.
       <remap from="/livox/lidar" to="/my/lidar"/> -->
<launch>
  <arg name="config" doc="a YAML configuration of ealio's config/ (as ealio_run's --config)"/>
  <arg name="mode" default="" doc="baseline, angle or full (empty: the config's)"/>
  <arg name="out" default="" doc="the run folder written on shutdown (empty: none)"/>
  <arg name="world_frame" default="world"/>
  <arg name="body_frame" default="imu"/>
  <arg name="map_period" default="5.0" doc="seconds of data between map messages (0: none)"/>

  <node pkg="ealio" type="ealio_ros" name="ealio" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="out" value="$(arg out)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="body_frame" value="$(arg body_frame)"/>
    <param name="map_period" value="$(arg map_period)"/>
  </node>
</launch>
