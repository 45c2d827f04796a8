#!/usr/bin/python3
"""The ROS command-line tools a user types work on a simulated line run (test/ros/ros_tools.test).

During launch/line_run.launch (join:=false) this node:
  - runs `rosrun tf2_tools echo.py map base_link` and `rosrun stand_in_line sil --help` (both
    harmless: the robot's pose, the CLI's usage) and
    `rosrun stand_in_line join_line _site:=...` (the robot's goal, so that line_state flows);
  - `rostopic echo -n1` on /scan, /people and /line_state (the package's own message, loaded from
    the devel space's generated Python), `rostopic hz` over a bounded window on the left image;
  - loads the Python message class of every topic the run publishes (what rostopic, rosbag and
    rospy need: python3-*-msgs, scripts/deps.sh);
  - records /joint_states and /tf for several sim seconds: no two joint_states name a joint at
    one stamp, and no child frame is sent twice for one stamp (TF_REPEATED_DATA otherwise).
Every wait is bounded (wall-time limits) and waits on sim-time events where it can.
"""

import collections
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import roslib.message
import roslib.packages
import rospkg
import rospy
import rostest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool
from tf2_msgs.msg import TFMessage

PKG = "stand_in_line"


def run(args, timeout_s):
    """Runs a command (bounded by timeout(1) as well as by Python), returns (rc, stdout+stderr)."""
    cmd = ["timeout", "--signal=INT", "--kill-after=5", str(timeout_s)] + args
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       timeout=timeout_s + 15, check=False)
    return p.returncode, p.stdout.decode(errors="replace")


def rosrun(exe):
    """`rosrun stand_in_line EXE`. rosrun skips <package>/build/ (rosbash), where scripts/ build the
    devel space: there it is given the executable's path in the package instead."""
    pkg_dir = rospkg.RosPack().get_path(PKG)
    found = roslib.packages.find_node(PKG, exe)
    if found and os.path.realpath(found[0]).startswith(os.path.realpath(pkg_dir) + "/build/"):
        return ["rosrun", PKG, os.path.relpath(os.path.realpath(found[0]), os.path.realpath(pkg_dir))]
    return ["rosrun", PKG, exe]


class Recorder:
    """Joint_states and /tf stamps per joint / child frame, as they arrive."""

    def __init__(self):
        self.lock = threading.Lock()
        self.joint_stamps = collections.defaultdict(list)  # joint -> [stamp nsec]
        self.tf_stamps = collections.defaultdict(list)  # child frame -> [stamp nsec]
        rospy.Subscriber("/joint_states", JointState, self.on_joints, queue_size=1000)
        rospy.Subscriber("/tf", TFMessage, self.on_tf, queue_size=1000)
        self.perceiving = threading.Event()  # stereo/enable is true: the sim renders images
        rospy.Subscriber("/stereo/enable", Bool, self.on_enable, queue_size=10)

    def on_enable(self, msg):
        if msg.data:
            self.perceiving.set()
        else:
            self.perceiving.clear()

    def on_joints(self, msg):
        with self.lock:
            for name in msg.name:
                self.joint_stamps[name].append(msg.header.stamp.to_nsec())

    def on_tf(self, msg):
        with self.lock:
            for t in msg.transforms:
                self.tf_stamps[t.child_frame_id].append(t.header.stamp.to_nsec())

    def joint_span_s(self):
        with self.lock:
            stamps = [s for v in self.joint_stamps.values() for s in v]
        return (max(stamps) - min(stamps)) * 1e-9 if stamps else 0.0


def repeated(stamps_by_key):
    """{key: [stamps seen more than once]}."""
    out = {}
    for key, stamps in stamps_by_key.items():
        counts = collections.Counter(stamps)
        dup = sorted(s * 1e-9 for s, n in counts.items() if n > 1)
        if dup:
            out[key] = dup
    return out


class RosTools(unittest.TestCase):
    recorder = None
    join_line = None

    @classmethod
    def setUpClass(cls):
        rospy.init_node("ros_tools_rostest")
        cls.recorder = Recorder()
        # The sim runs: /clock moves (bounded by a wall-time limit).
        rospy.wait_for_message("/clock", Clock, timeout=120)
        # The robot's goal, as a user would send it, so that stand_in_line publishes line_state.
        site = rospy.get_param("~site")
        cls.join_log = tempfile.TemporaryFile()
        cls.join_line = subprocess.Popen(
            rosrun("join_line") + ["_site:=" + site],
            stdout=cls.join_log, stderr=subprocess.STDOUT, start_new_session=True)

    @classmethod
    def tearDownClass(cls):
        if cls.join_line and cls.join_line.poll() is None:
            os.killpg(cls.join_line.pid, signal.SIGINT)
            try:
                cls.join_line.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(cls.join_line.pid, signal.SIGKILL)
                cls.join_line.wait()
        cls.join_log.seek(0)
        print("join_line (rosrun) said:\n" + cls.join_log.read().decode(errors="replace"))

    def test_1_rosrun(self):
        # rosbash's rosrun, on a harmless tool: tf2_tools' echo.py prints the robot's pose in map
        # (navigation's map -> odom and the sim's odom -> base_link) until timeout ends it.
        rc, out = run(["rosrun", "tf2_tools", "echo.py", "map", "base_link"], 10)
        self.assertNotIn("Couldn't find executable", out)
        self.assertIn("Translation", out, "rosrun tf2_tools echo.py (rc %d):\n%s" % (rc, out))
        rc, out = run(rosrun("sil") + ["--help"], 60)
        self.assertEqual(rc, 0, out)
        self.assertIn("detect", out)  # the CLI's usage names its commands
        self.assertIn("trials", out)

    def echo_once(self, topic, expect):
        rc, out = run(["rostopic", "echo", "-n1", topic], 120)
        self.assertEqual(rc, 0, "rostopic echo -n1 %s: rc %d\n%s" % (topic, rc, out))
        self.assertNotIn("Cannot load message class", out)
        self.assertIn(expect, out, "rostopic echo -n1 %s:\n%s" % (topic, out))

    def test_2_echo_scan(self):
        self.echo_once("/scan", "angle_increment")

    def wait_perceiving(self):
        """Until the behaviour turns the cameras on (stereo/enable, latched; sim time runs)."""
        ok = self.recorder.perceiving.wait(timeout=180)
        self.assertTrue(ok, "stereo/enable never became true: is the line goal running?")

    def test_3_echo_people(self):
        self.wait_perceiving()
        self.echo_once("/people", "header")

    def test_4_echo_line_state(self):
        self.echo_once("/line_state", "robot_place")

    def test_5_hz_stereo(self):
        self.wait_perceiving()
        # A bounded window: timeout ends rostopic hz (status 124 or 130 on SIGINT); what counts
        # is that it received images and printed a rate, in ROS (sim) time under use_sim_time.
        rc, out = run(["rostopic", "hz", "-w", "3", "/stereo/left/image_rect"], 15)
        self.assertNotIn("Cannot load message class", out)
        rates = [float(line.split(":")[1]) for line in out.splitlines()
                 if line.strip().startswith("average rate:")]
        self.assertTrue(rates, "rostopic hz printed no rate (rc %d):\n%s" % (rc, out))
        # sim.launch: camera_rate_hz 1.25 of sim time. The median of the windows' rates, within a
        # factor 3: arrival times jitter by the wall-time delays times the real-time factor.
        rates.sort()
        median = rates[len(rates) // 2]
        self.assertGreater(median, 1.25 / 3, out)
        self.assertLess(median, 1.25 * 3, out)

    def test_6_every_topic_type_loads(self):
        topics = rospy.get_published_topics()
        self.assertGreater(len(topics), 10)
        missing = sorted({t for _, t in topics if roslib.message.get_message_class(t) is None})
        self.assertEqual(missing, [], "no Python message class for %s" % missing)
        # The package's own messages are among them (generated by genpy into the devel space).
        self.assertIn("stand_in_line_msgs/LineState", {t for _, t in topics})

    def test_7_one_joint_states_and_transform_per_stamp(self):
        # At least 8 s of sim time recorded (the line run moves the head meanwhile), bounded by
        # 180 s of wall time.
        limit = time.monotonic() + 180
        while self.recorder.joint_span_s() < 8.0 and time.monotonic() < limit:
            time.sleep(0.2)
        self.assertGreaterEqual(self.recorder.joint_span_s(), 8.0,
                                "joint_states did not cover 8 s of sim time")
        with self.recorder.lock:
            joints = dict(self.recorder.joint_stamps)
            frames = dict(self.recorder.tf_stamps)
        self.assertIn("pan_joint", joints)
        self.assertIn("tilt_joint", joints)
        self.assertIn("pan_link", frames)
        self.assertEqual(repeated(joints), {}, "joint_states repeat a stamp")
        self.assertEqual(repeated(frames), {}, "/tf repeats a stamp for a frame")

    def test_8_parameters_and_dynparam(self):
        # The options are on the parameter server, key by key (launch files' rosparam load).
        rc, out = run(["rosparam", "list"], 30)
        self.assertEqual(rc, 0, out)
        for name in ("/navigation/planner/inflation_margin_m", "/base_control/base_control/clearance_m",
                     "/stereo_vision/clustering/min_points", "/stand_in_line/line_model/max_bend_rad",
                     "/sim/simulation/control_period_s"):
            self.assertIn(name, out.split(), "rosparam list has no %s" % name)
        rc, out = run(["rosparam", "get", "/navigation/follower/max_v"], 30)
        self.assertEqual(rc, 0, out)
        self.assertAlmostEqual(float(out.strip()), 0.2)
        # dynamic_reconfigure's command-line client on base control's guard (a small change, and
        # back, in the middle of the run).
        dynparam = ["rosrun", "dynamic_reconfigure", "dynparam"]
        rc, out = run(dynparam + ["set", "/base_control", "slow_distance_m", "0.45"], 60)
        self.assertEqual(rc, 0, out)
        rc, out = run(dynparam + ["get", "/base_control"], 60)
        self.assertEqual(rc, 0, out)
        self.assertIn("'slow_distance_m': 0.45", out)
        rc, out = run(dynparam + ["set", "/base_control", "slow_distance_m", "0.4"], 60)
        self.assertEqual(rc, 0, out)


if __name__ == "__main__":
    rostest.rosrun(PKG, "ros_tools", RosTools, sys.argv)
