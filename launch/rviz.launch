<!-- The node and RViz showing the track, the reserved paths, the robots and
     closed track (the markers topic) with the saved config rail_planner.rviz:
       roslaunch rail_planner rviz.launch [config_file:=FILE] ...
     Needs Debian's rviz package (apt-get install rviz), which the tests do not. -->
<launch>
  <arg name="config_file" default="$(find rail_planner)/config/workshop_demo.yaml"/>
  <arg name="horizon_s" default="60.0"/>
  <arg name="frame_id" default="map"/>
  <arg name="anchors_file" default=""/>

  <include file="$(find rail_planner)/launch/rail_planner.launch">
    <arg name="config_file" value="$(arg config_file)"/>
    <arg name="horizon_s" value="$(arg horizon_s)"/>
    <arg name="frame_id" value="$(arg frame_id)"/>
    <arg name="anchors_file" value="$(arg anchors_file)"/>
  </include>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(find rail_planner)/launch/rail_planner.rviz -f $(arg frame_id)"/>
</launch>
