<!-- orr in a ROS graph: the daemon (optional), the bridge, and RViz showing what the paper's Fig. 6 shows.

     ROS_PACKAGE_PATH=$PWD/crates/orr-py/ros:$ROS_PACKAGE_PATH roslaunch orr_ros orr.launch [arg:=value ...]

     Args: service_prefix (the daemon's iceoryx2 prefix), start_daemon (false when orr-daemon runs as a systemd
     service), daemon_config (a TOML config file for the daemon), params (a YAML file of bridge parameters:
     frames, topics, person_id; docs/ROS.md), table_frame, rviz. -->
<launch>
  <arg name="service_prefix" default="orr"/>
  <arg name="start_daemon" default="true"/>
  <arg name="daemon_config" default=""/>
  <arg name="params" default=""/>
  <arg name="table_frame" default="table"/>
  <arg name="rviz" default="false"/>

  <node if="$(arg start_daemon)" name="orr_daemon" pkg="orr_ros" type="orr_daemon" output="screen" required="true"
        args="$(eval '--service-prefix ' + arg('service_prefix') + (' --config ' + arg('daemon_config') if arg('daemon_config') else ''))"/>

  <node name="orr_bridge" pkg="orr_ros" type="orr_bridge" output="screen" respawn="true" respawn_delay="2">
    <param name="service_prefix" type="str" value="$(arg service_prefix)"/>
    <param name="table_frame" type="str" value="$(arg table_frame)"/>
    <rosparam if="$(eval arg('params') != '')" command="load" file="$(arg params)"/>
  </node>

  <node if="$(arg rviz)" name="orr_rviz" pkg="rviz" type="rviz" args="-d $(find orr_ros)/orr.rviz"/>
</launch>
