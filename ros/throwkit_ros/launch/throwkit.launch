<!-- throwkit_node with a config (docs/ros.md):
       roslaunch throwkit_ros throwkit.launch config:=$PWD/configs/panda_ball.yaml rate:=20
     A relative config path is looked up from the node's working directory (roslaunch: ~/.ros),
     then in the installed share/throwkit (or the source tree of the build), so pass an absolute
     path or a shipped name such as panda_ball.yaml. -->
<launch>
  <arg name="config" default="panda_ball.yaml"/>
  <arg name="rate" default="20"/>
  <arg name="commit_time" default="0.1"/>
  <arg name="frame_id" default=""/>
  <arg name="box_pose" default="box_pose"/>
  <node pkg="throwkit_ros" type="throwkit_node" name="throwkit_node" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="commit_time" value="$(arg commit_time)"/>
    <param name="frame_id" value="$(arg frame_id)" unless="$(eval frame_id == '')"/>
    <remap from="box_pose" to="$(arg box_pose)"/>
  </node>
</launch>
