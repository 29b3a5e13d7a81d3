#!/usr/bin/python3
"""The live node against a real ROS master: a simulated bag played into ealio_ros gives the
trajectory ealio_run gives on the bag, and what it publishes agrees with itself.

Starts a private rosmaster on a free loopback port, ealio_ros with the simulator's config,
and this script as a ROS node that plays the bag's LiDAR and IMU topics at their own pace (as
`rosbag play` does, the IMU on a remapped name) and records the node's outputs; then stops the
node with SIGINT and compares its run folder with ealio_run's. The launch file is read by
roslaunch from the build tree. Every process it starts is stopped, on failure too.
"""

import argparse
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import time

LIDAR_TOPIC = "/livox/lidar"
IMU_TOPIC = "/livox/imu"
NODE = "/ealio"
# The IMU is played on another name and the node remapped to it, as a launch file's <remap>.
IMU_PLAYED_AS = "/sensors/imu"
POSITION_TOLERANCE = 1e-3  # m, node against ealio_run
MESSAGE_TOLERANCE = 1e-6  # m, the node's messages against its own trajectory.tum


def fail(message):
    print("live_node_test: FAILED: " + message, file=sys.stderr)
    sys.exit(1)


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def read_tum(path):
    poses = []
    with open(path) as f:
        for line in f:
            fields = line.split()
            if fields and not line.startswith("#"):
                poses.append([float(v) for v in fields])
    return poses


def run(cmd, log):
    with open(log, "w") as out:
        code = subprocess.call(cmd, stdout=out, stderr=subprocess.STDOUT)
    if code != 0:
        fail("%s exited with %d; its output is in %s" % (" ".join(cmd), code, log))


class Processes:
    """The processes this test started, stopped in reverse order whatever happens."""

    def __init__(self):
        self.procs = []

    def start(self, cmd, log, env):
        out = open(log, "w")
        # In the test's own process group: whatever stops the test stops them too.
        proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, env=env)
        self.procs.append((proc, out))
        return proc

    def stop_all(self):
        for proc, out in reversed(self.procs):
            if proc.poll() is None:
                proc.send_signal(signal.SIGINT)
                try:
                    proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
            out.close()


def wait_for(condition, timeout, what):
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            fail("timed out after %.0f s waiting for %s" % (timeout, what))
        time.sleep(0.02)


def cloud_summary(raw):
    """(stamp, frame_id, points) of a serialized sensor_msgs/PointCloud2, read as it starts:
    header (seq, stamp, frame_id), height, width."""
    import genpy
    _, secs, nsecs, frame_len = struct.unpack_from("<4I", raw._buff, 0)
    frame = raw._buff[16:16 + frame_len].decode()
    height, width = struct.unpack_from("<2I", raw._buff, 16 + frame_len)
    return genpy.Time(secs, nsecs), frame, height * width


class Recorder:
    """The node's outputs as they arrive."""

    def __init__(self, rospy):
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Odometry, Path
        from tf2_msgs.msg import TFMessage
        self.odometry, self.tf, self.diagnostics, self.scans, self.maps = [], [], [], [], []
        self.path = None
        self.subs = [
            rospy.Subscriber(NODE + "/odometry", Odometry, self.odometry.append, queue_size=10000),
            rospy.Subscriber("/tf", TFMessage, self.tf.append, queue_size=10000),
            rospy.Subscriber(NODE + "/path", Path, self.on_path, queue_size=10000),
            rospy.Subscriber(NODE + "/degeneracy", DiagnosticArray, self.diagnostics.append,
                             queue_size=10000),
            rospy.Subscriber(NODE + "/cloud_registered", rospy.AnyMsg,
                             lambda m: self.scans.append(cloud_summary(m)), queue_size=10000),
            rospy.Subscriber(NODE + "/map", rospy.AnyMsg,
                             lambda m: self.maps.append(cloud_summary(m)), queue_size=10000),
        ]

    def on_path(self, msg):
        self.path = msg

    def connected(self):
        return all(s.get_num_connections() > 0 for s in self.subs)


def raw_class(genpy, pytype):
    """A message class that publishes bytes as the bag holds them (no deserialization)."""

    def serialize(self, buff):
        buff.write(self.data)

    return type("Raw", (genpy.Message,), {
        "__slots__": ["data"], "_type": pytype._type, "_md5sum": pytype._md5sum,
        "_full_text": pytype._full_text, "_has_header": False, "serialize": serialize,
        "__init__": lambda self, data=b"": setattr(self, "data", data)})


def play(rospy, rosbag, genpy, bag_path):
    """Publishes the bag's LiDAR and IMU messages at the pace of their record times."""
    topics = [LIDAR_TOPIC, IMU_TOPIC]
    with rosbag.Bag(bag_path) as bag:
        pubs, classes = {}, {}
        for topic in topics:
            _, raw, _ = next(bag.read_messages(topics=[topic], raw=True))
            classes[topic] = raw_class(genpy, raw[4])
            name = IMU_PLAYED_AS if topic == IMU_TOPIC else topic
            pubs[topic] = rospy.Publisher(name, classes[topic], queue_size=100000)
        wait_for(lambda: all(p.get_num_connections() > 0 for p in pubs.values()), 20,
                 "ealio_ros to subscribe to %s and %s" % (LIDAR_TOPIC, IMU_PLAYED_AS))
        start_wall, start_bag, count = None, None, 0
        for topic, raw, t in bag.read_messages(topics=topics, raw=True):
            if start_wall is None:
                start_wall, start_bag = time.monotonic(), t.to_sec()
            delay = start_wall + (t.to_sec() - start_bag) - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            pubs[topic].publish(classes[topic](raw[1]))
            count += 1
    return count


def check_messages(rec, live, tum_poses):
    if len(rec.odometry) != len(tum_poses):
        fail("%d Odometry messages for %d poses in %s/trajectory.tum" %
             (len(rec.odometry), len(tum_poses), live))
    tf_by_stamp = {}
    for m in rec.tf:
        for t in m.transforms:
            if t.header.frame_id == "world" and t.child_frame_id == "imu":
                tf_by_stamp[t.header.stamp.to_nsec()] = t.transform
    if rec.path is None or len(rec.path.poses) != len(rec.odometry):
        fail("the last Path has %s poses, not one per Odometry (%d)" %
             ("no" if rec.path is None else len(rec.path.poses), len(rec.odometry)))
    for i, (odom, tum) in enumerate(zip(rec.odometry, tum_poses)):
        if odom.header.frame_id != "world" or odom.child_frame_id != "imu":
            fail("Odometry %d is of %s -> %s, not world -> imu" %
                 (i, odom.header.frame_id, odom.child_frame_id))
        p, q = odom.pose.pose.position, odom.pose.pose.orientation
        if abs(odom.header.stamp.to_sec() - tum[0]) > 1e-6:
            fail("Odometry %d is stamped %.6f, trajectory.tum says %.6f" %
                 (i, odom.header.stamp.to_sec(), tum[0]))
        if max(abs(a - b) for a, b in zip((p.x, p.y, p.z), tum[1:4])) > MESSAGE_TOLERANCE:
            fail("Odometry %d at (%f %f %f), trajectory.tum at %s" % (i, p.x, p.y, p.z, tum[1:4]))
        tf = tf_by_stamp.get(odom.header.stamp.to_nsec())
        if tf is None:
            fail("no world -> imu transform on /tf at the stamp of Odometry %d" % i)
        r = tf.rotation
        if (abs(tf.translation.x - p.x) + abs(tf.translation.y - p.y) + abs(tf.translation.z - p.z)
                + abs(r.x - q.x) + abs(r.y - q.y) + abs(r.z - q.z) + abs(r.w - q.w)) > 1e-9:
            fail("/tf and Odometry %d disagree" % i)
        pose = rec.path.poses[i]
        if (pose.header.stamp != odom.header.stamp or
                abs(pose.pose.position.x - p.x) + abs(pose.pose.position.y - p.y) > 1e-9):
            fail("Path pose %d disagrees with Odometry %d" % (i, i))
        cov = odom.pose.covariance
        if not (cov[0] > 0 and cov[35] > 0):
            fail("Odometry %d has no pose covariance" % i)
    if len(rec.diagnostics) != len(rec.odometry):
        fail("%d degeneracy messages for %d Odometry" % (len(rec.diagnostics), len(rec.odometry)))
    if [s[0] for s in rec.scans] != [o.header.stamp for o in rec.odometry]:
        fail("%d registered scans for %d Odometry, or at other stamps" %
             (len(rec.scans), len(rec.odometry)))
    if any(frame != "world" for _, frame, _ in rec.scans) or max(n for _, _, n in rec.scans) == 0:
        fail("the registered scans are not in the world frame, or empty")
    # One map at the first estimate, then one every 5 s of data (~map_period's default).
    if len(rec.maps) < 2 or rec.maps[-1][1] != "world" or rec.maps[-1][2] <= rec.maps[0][2]:
        fail("the map was published %d times, last with %s points" %
             (len(rec.maps), rec.maps[-1][2] if rec.maps else "no"))


def check_launch_file(build, config, out, env):
    """ros/launch/ealio.launch, as roslaunch reads it from the build tree's package."""
    env = dict(env, ROS_PACKAGE_PATH=os.path.join(build, "ros"))
    launch = ["roslaunch", "ealio", "ealio.launch", "config:=" + config, "out:=" + out]
    try:
        params = subprocess.run(launch[:1] + ["--dump-params"] + launch[1:], env=env, text=True,
                                capture_output=True, timeout=30)
        node_args = subprocess.run(launch[:1] + ["--args", NODE] + launch[1:], env=env, text=True,
                                   capture_output=True, timeout=30)
    except FileNotFoundError:
        fail("roslaunch is not installed (scripts/install_deps.sh installs python3-roslaunch)")
    if params.returncode != 0 or node_args.returncode != 0:
        fail("roslaunch cannot read ealio.launch: " + params.stderr + node_args.stderr)
    if NODE + "/config: " + config not in params.stdout:
        fail("ealio.launch does not pass config:=%s as %s/config:\n%s" %
             (config, NODE, params.stdout))
    if os.path.join(build, "ros", "ealio_ros") not in node_args.stdout:
        fail("roslaunch does not find the node in the build tree: " + node_args.stdout)


def on_sigterm(signum, frame):
    fail("stopped by signal %d" % signum)  # SystemExit: the processes are stopped on the way


def main():
    signal.signal(signal.SIGTERM, on_sigterm)
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    t_start = time.monotonic()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    config = os.path.join(args.source, "config", "sim_avia.yaml")
    sim, offline, live = (os.path.join(args.work, d) for d in ("sim", "offline", "live"))
    run([args.build + "/apps/ealio_sim", "--scene", "demo", "--duration", "8", "--seed", "11",
         "--out", sim], os.path.join(args.work, "sim.log"))
    bag = os.path.join(sim, "sequence.bag")
    run([args.build + "/apps/ealio_run", "--bag", bag, "--config", config, "--out", offline,
         "--progress=false"], os.path.join(args.work, "offline.log"))
    expected = read_tum(os.path.join(offline, "trajectory.tum"))
    if len(expected) < 10:
        fail("ealio_run estimated only %d poses on %s" % (len(expected), bag))

    port = free_port()
    env = dict(os.environ)
    env.update(ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
               ROS_HOME=os.path.join(args.work, "ros_home"),
               ROS_LOG_DIR=os.path.join(args.work, "ros_log"))
    env.pop("ROS_HOSTNAME", None)
    os.environ.clear()
    os.environ.update(env)
    check_launch_file(args.build, config, live, env)
    import genpy
    import rosbag
    import rosgraph
    import rospy

    procs = Processes()
    try:
        procs.start(["rosmaster", "--core", "-p", str(port)], os.path.join(args.work, "master.log"),
                    env)
        wait_for(lambda: rosgraph.Master("/live_node_test").is_online(), 20, "the ROS master")
        node = procs.start([args.build + "/ros/ealio_ros", "__name:=ealio", "_config:=" + config,
                            "_out:=" + live, IMU_TOPIC + ":=" + IMU_PLAYED_AS],
                           os.path.join(args.work, "node.log"), env)
        rospy.init_node("live_node_test", disable_signals=True)
        rec = Recorder(rospy)
        wait_for(lambda: rec.connected() or node.poll() is not None, 20,
                 "the node's publishers")
        if node.poll() is not None:
            fail("ealio_ros exited with %d at start; see %s/node.log" % (node.returncode,
                                                                        args.work))
        played = play(rospy, rosbag, genpy, bag)
        wait_for(lambda: len(rec.odometry) >= len(expected) or node.poll() is not None, 30,
                 "%d Odometry messages (have %d)" % (len(expected), len(rec.odometry)))
        time.sleep(0.2)  # what is still on its way: a count above ealio_run's must show
        node.send_signal(signal.SIGINT)
        try:
            code = node.wait(timeout=30)
        except subprocess.TimeoutExpired:
            fail("ealio_ros did not stop within 30 s of SIGINT")
        if code != 0:
            fail("ealio_ros exited with %d; see %s/node.log" % (code, args.work))
        got = read_tum(os.path.join(live, "trajectory.tum"))
        for name in ("scans.csv", "summary.json", "map.pcd"):
            if not os.path.isfile(os.path.join(live, name)):
                fail("the node's run folder has no " + name)
        if len(got) != len(expected):
            fail("the node estimated %d poses, ealio_run %d" % (len(got), len(expected)))
        worst = max(max(abs(a - b) for a, b in zip(g[1:4], e[1:4])) for g, e in zip(got, expected))
        if worst > POSITION_TOLERANCE:
            fail("the node's positions differ from ealio_run's by up to %.6f m" % worst)
        if any(abs(g[0] - e[0]) > 1e-9 for g, e in zip(got, expected)):
            fail("the node's pose times differ from ealio_run's")
        check_messages(rec, live, got)
    finally:
        if rospy.core.is_initialized():
            rospy.signal_shutdown("done")
        procs.stop_all()
    print("live_node_test: %d messages played, %d poses as ealio_run's (largest difference "
          "%.2g m); Odometry, /tf, Path, %d registered scans and %d degeneracy messages agree, "
          "%d maps (last %d points); %.1f s" %
          (played, len(got), worst, len(rec.scans), len(rec.diagnostics), len(rec.maps),
           rec.maps[-1][2], time.monotonic() - t_start))


if __name__ == "__main__":
    main()
