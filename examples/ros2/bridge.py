"""Forward `mimic drive` to a ROS 2 robot: each JSON line becomes a geometry_msgs/Twist on
cmd_vel (linear.x m/s, angular.z rad/s counter-clockwise, REP 103); the zero line mimic writes
last stops the robot. Needs a ROS 2 installation (rclpy); not run by CI.

    mimic drive configs/robot-flower.toml | python3 examples/ros2/bridge.py --ros-args -r cmd_vel:=/p3dx/cmd_vel
"""
import json
import sys

import rclpy
from geometry_msgs.msg import Twist

rclpy.init(args=sys.argv)
node = rclpy.create_node("mimic_bridge")
publisher = node.create_publisher(Twist, "cmd_vel", 10)
for line in sys.stdin:  # mimic paces the lines: publish each as it arrives
    tick = json.loads(line)
    msg = Twist()
    msg.linear.x, msg.angular.z = tick["linear_x"], tick["angular_z"]
    publisher.publish(msg)
node.destroy_node()
rclpy.shutdown()
