"""Decode a robot run's robot.mcap with the readers ROS tooling uses (the `mcap` and
`mcap-ros2-support` packages) and check every message against the run's CSVs, and the lines of
`mimic drive` against the MCAP's commands.

python3 tests/ros2/check_mcap.py RUN_DIR DRIVE_JSONL
"""
import csv
import json
import math
import sys
from collections import Counter
from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

run, drive_lines = Path(sys.argv[1]), Path(sys.argv[2])
summary = json.loads((run / "summary.json").read_text())
messages = {}
counts = Counter()
with open(run / "robot.mcap", "rb") as f:
    reader = make_reader(f, decoder_factories=[DecoderFactory()])
    header = reader.get_header()
    assert header.profile == "ros2", header.profile
    for schema, channel, message, ros in reader.iter_decoded_messages(log_time_order=True):
        counts[channel.topic] += 1
        messages.setdefault(channel.topic, []).append((message.log_time, schema.name, ros))

print("topics and message counts:")
for topic, n in sorted(counts.items()):
    print(f"  {topic:20s} {messages[topic][0][1]:32s} {n}")
first_twist = messages["/teacher/cmd_vel"][100][2]
first_pose = messages["/teacher/pose"][100][2]
print("a Twist:", first_twist)
print("a PoseStamped:", first_pose)

motif_table = []
for robot in ("teacher", "learner"):
    rows = list(csv.DictReader(open(run / f"{robot}_path.csv")))
    poses = messages[f"/{robot}/pose"]
    motifs = messages[f"/{robot}/motif"]
    twists = messages[f"/{robot}/cmd_vel"]
    assert len(poses) == len(rows) == len(motifs) == len(twists), (robot, len(poses), len(rows))
    for row, (ns, _, p), (_, _, m), (_, _, tw) in zip(rows, poses, motifs, twists):
        t = float(row["t"])
        assert abs(ns * 1e-9 - t) < 1e-9, (ns, t)
        assert abs(p.header.stamp.sec + p.header.stamp.nanosec * 1e-9 - t) < 1e-9
        assert p.header.frame_id == "arena"
        assert abs(p.pose.position.x - float(row["x"])) < 1e-12
        assert abs(p.pose.position.y - float(row["y"])) < 1e-12
        q = p.pose.orientation
        heading = 2 * math.atan2(q.z, q.w)
        d = (heading - float(row["heading"]) + math.pi) % (2 * math.pi) - math.pi
        assert abs(d) < 1e-9, (heading, row["heading"])
        assert m.data == int(float(row["motif"])), (m.data, row["motif"])
        assert tw.linear.y == tw.linear.z == tw.angular.x == tw.angular.y == 0.0
    print(f"{robot}: {len(rows)} poses, motifs and Twists agree with {robot}_path.csv")

# The camera's views and D(t): as many as the distance CSV says, in order.
dist = list(csv.DictReader(open(run / "distance.csv")))
got = messages["/distance"]
assert len(got) == len(dist)
for row, (ns, _, d) in zip(dist, got):
    assert abs(ns * 1e-9 - float(row["t"])) < 1e-9 and abs(d.data - float(row["D"])) < 1e-12
print(f"/distance: {len(got)} values agree with distance.csv")

# mimic drive's lines are the teacher's commands, tick for tick.
lines = [json.loads(l) for l in drive_lines.read_text().splitlines()]
*ticks, last = lines
assert (last["linear_x"], last["angular_z"], last["motif"]) == (0.0, 0.0, None), last
twists = messages["/teacher/cmd_vel"]
motifs = messages["/teacher/motif"]
for k, line in enumerate(ticks):
    ns, _, tw = twists[k]
    assert abs(line["t"] - ns * 1e-9) < 1e-9, (line, ns)
    assert line["linear_x"] == tw.linear.x and line["angular_z"] == tw.angular.z, (line, tw)
    assert line["motif"] == motifs[k][2].data
print(f"mimic drive: {len(ticks)} lines equal the MCAP's /teacher/cmd_vel, then a stop")
print("1 passed, 0 failed")
