<!-- The rail_planner node on one workshop:
       roslaunch rail_planner rail_planner.launch [config_file:=FILE] [horizon_s:=S] [frame_id:=F] [anchors_file:=CSV]
     The node's parameters are loaded with <rosparam> (docs/ros_lcm.md lists them). -->
<launch>
  <arg name="config_file" default="$(find rail_planner)/config/workshop_demo.yaml"/>
  <arg name="horizon_s" default="60.0"/>
  <arg name="frame_id" default="map"/>
  <!-- Anchor CSV (id,x,y[,z]) for uwb/tdoa; empty: TDOA cycles are refused. -->
  <arg name="anchors_file" default=""/>
  <arg name="dispatch_period_s" default="0.5"/>

  <node pkg="rail_planner" type="node" name="rail_planner" output="screen" required="true">
    <rosparam subst_value="true">
      config_file: "$(arg config_file)"
      horizon_s: $(arg horizon_s)
      frame_id: "$(arg frame_id)"
      anchors_file: "$(arg anchors_file)"
      dispatch_period_s: $(arg dispatch_period_s)
    </rosparam>
  </node>
</launch>
