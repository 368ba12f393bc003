<?xml version="1.0"?>
<package format="2">
  <name>throwkit_ros</name>
  <version>0.1.0</version>
  <description>
    ROS 1 interface of throwkit (DARKO D4.5 sections 2.4 and 3.2): throw planning service,
    box-pose replanning loop, pneumatic valve topics and the pose_plan service. A thin adapter
    over the throwkit C++ library.
  </description>
  <maintainer email="throwkit@localhost.localdomain">throwkit maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>rospy</test_depend>
  <test_depend>rostest</test_depend>
</package>
