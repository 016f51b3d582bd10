"""A learner robot on ROS 2: the teacher's poses from a geometry_msgs/PoseStamped topic (a
camera, motion capture) go to `mimic live` as JSON lines; the learner's commands come back and
are published as geometry_msgs/Twist on cmd_vel (linear.x m/s, angular.z rad/s, REP 103).
The run folder (summary.json, learned.toml, pictures, robot.mcap) is written when the node
stops (Ctrl-C sends mimic its SIGINT). Needs a ROS 2 installation (rclpy); not run by CI.

    python3 examples/ros2/learner_node.py configs/robot-flower-live.toml \
        --ros-args -r teacher_pose:=/teacher/pose -r cmd_vel:=/p3dx/cmd_vel
"""
import json
import subprocess
import sys
import threading

import rclpy
from geometry_msgs.msg import PoseStamped, Twist

config = sys.argv[1]
rclpy.init(args=sys.argv)
node = rclpy.create_node("mimic_learner")
publisher = node.create_publisher(Twist, "cmd_vel", 10)
live = subprocess.Popen(["mimic", "live", config, "--clock", "wall"],
                        stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)


def on_pose(msg: PoseStamped):
    """One teacher pose: its header stamp (s) and position (m) as a line for `mimic live`."""
    t = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
    line = {"t": t, "x": msg.pose.position.x, "y": msg.pose.position.y}
    try:
        live.stdin.write(json.dumps(line) + "\n")
        live.stdin.flush()
    except BrokenPipeError:
        node.get_logger().error("mimic live has stopped")


def forward_commands():
    """mimic's command lines, one Twist each, as they come."""
    for text in live.stdout:
        tick = json.loads(text)
        msg = Twist()
        msg.linear.x, msg.angular.z = tick["linear_x"], tick["angular_z"]
        publisher.publish(msg)


node.create_subscription(PoseStamped, "teacher_pose", on_pose, 10)
threading.Thread(target=forward_commands, daemon=True).start()
try:
    rclpy.spin(node)
except KeyboardInterrupt:
    pass
finally:
    live.stdin.close()  # end of stream: mimic writes the run folder
    live.wait()
    publisher.publish(Twist())  # stop the robot
    node.destroy_node()
    rclpy.shutdown()
