"""Independent check of a bag written by ealio::io::BagWriter, with ROS's own Python reader.

Prints one line per topic: "<topic> <type> <count>", then a few field values of the first
message of each kind, so that the C++ test can compare them.
"""
import sys

import rosbag


def main(path):
    with rosbag.Bag(path) as bag:
        info = bag.get_type_and_topic_info()
        for topic in sorted(info.topics):
            t = info.topics[topic]
            print("topic %s %s %d" % (topic, t.msg_type, t.message_count))
        seen = set()
        for topic, msg, _ in bag.read_messages():
            if topic in seen:
                continue
            seen.add(topic)
            if topic == "/livox/lidar":
                p = msg.points[1]
                print("livox %d %d %.6f %d %d" % (msg.point_num, msg.timebase, p.x, p.offset_time,
                                                  p.line))
            elif topic == "/livox/imu":
                print("imu %.9f %.6f" % (msg.header.stamp.to_sec(), msg.linear_acceleration.z))
            elif topic == "/velodyne_points":
                names = ",".join(f.name for f in msg.fields)
                print("cloud %d %d %s" % (msg.width, msg.point_step, names))
            elif topic == "/gt_poses":
                print("pose %.6f %.6f" % (msg.pose.position.y, msg.pose.orientation.w))


if __name__ == "__main__":
    main(sys.argv[1])
