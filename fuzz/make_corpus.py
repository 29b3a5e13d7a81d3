"""Writes the seed corpus of the fuzz targets from a simulated bag.

    build/apps/ealio_sim --scene demo --sensor avia+vlp16 --duration 3 --seed 3 --out /tmp/seed
    /usr/bin/python3 fuzz/make_corpus.py /tmp/seed/sequence.bag fuzz/corpus

Seeds are cut from real messages and kept small (a few dozen points a scan) so that the fuzzer
spends its time mutating structure, not copying point arrays:
  fuzz_bag_reader   short bags with the topics of config/sim_avia.yaml: uncompressed, bz2 and
                    lz4 chunks, one cut short (no index: the sequential scanner), one with the
                    IMU topic of the wrong type
  fuzz_livox        serialized livox_ros_driver/CustomMsg
  fuzz_pointcloud2  serialized sensor_msgs/PointCloud2 in the layouts of the common drivers
                    (Velodyne, Ouster, Hesai, Livox), organized, big-endian, with NaN points
  fuzz_tf           serialized tf2_msgs/TFMessage: the rig's /tf_static, one transform, none
  fuzz_config       config/*.yaml
  fuzz_ros2_bag     the messages of the short bags as rosbag2 files: an SQLite .db3, an MCAP
                    with one uncompressed chunk and a summary, and each cut short
  fuzz_cdr          one CDR message of each type read, after a byte naming the type
Files named regression_* are inputs that once crashed, hung or misled a target (see
test/io/fuzz_regression_test.cc and test/lio/config_fuzz_regression_test.cc); they are kept.
"""
import glob
import math
import os
import shutil
import sqlite3
import struct
import sys
import zlib

import rosbag

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)
POINTS = 48  # points kept per scan


def read_string(b, pos):
    n = struct.unpack_from("<I", b, pos)[0]
    return b[pos + 4:pos + 4 + n], pos + 4 + n


def header_end(b):
    """Byte offset just past a std_msgs/Header (seq, stamp, frame_id)."""
    return read_string(b, 12)[1]


def cut_livox(b, keep):
    """A CustomMsg with `keep` of its points, spread over the scan's time."""
    pos = header_end(b)
    head = b[:pos + 8]  # header, timebase
    count = struct.unpack_from("<I", b, pos + 16)[0]
    lidar_id = b[pos + 12:pos + 16]  # lidar_id + rsvd[3]
    points = b[pos + 20:pos + 20 + 19 * count]
    step = max(1, count // keep) if keep else 1
    kept = [points[19 * i:19 * i + 19] for i in range(0, count, step)][:keep]
    return head + struct.pack("<I", len(kept)) + lidar_id + struct.pack("<I", len(kept)) + \
        b"".join(kept)


def velodyne_points(b, keep):
    """(stamp_sec, stamp_nsec, [(x, y, z, intensity, ring, time)]) of a Velodyne-layout cloud."""
    sec, nsec = struct.unpack_from("<II", b, 4)
    pos = header_end(b)
    height, width = struct.unpack_from("<II", b, pos)
    pos += 8
    nfields = struct.unpack_from("<I", b, pos)[0]
    pos += 4
    for _ in range(nfields):
        pos = read_string(b, pos)[1] + 9
    point_step = struct.unpack_from("<I", b, pos + 1)[0]
    data = read_string(b, pos + 9)[0]
    n = height * width
    step = max(1, n // keep)
    out = []
    for i in range(0, n, step)[:keep]:
        out.append(struct.unpack_from("<ffffHf", data, i * point_step))
    return sec, nsec, out


def cloud(sec, nsec, fields, rows, height=1, big_endian=False, pad=0):
    """Serializes a PointCloud2: fields = [(name, datatype, struct code)], rows = tuples."""
    fmt = {1: "b", 2: "B", 3: "h", 4: "H", 5: "i", 6: "I", 7: "f", 8: "d"}
    order = ">" if big_endian else "<"
    offset, desc = 0, b""
    for name, datatype in fields:
        desc += struct.pack("<I", len(name)) + name.encode() + \
            struct.pack("<IBI", offset, datatype, 1)
        offset += struct.calcsize(fmt[datatype])
    point_step = offset + pad
    packed = [struct.pack(order + "".join(fmt[d] for _, d in fields), *r) + b"\0" * pad
              for r in rows]
    width = len(rows) // height
    frame = b"lidar"
    msg = struct.pack("<III", 0, sec, nsec) + struct.pack("<I", len(frame)) + frame
    msg += struct.pack("<II", height, width) + struct.pack("<I", len(fields)) + desc
    data = b"".join(packed)
    msg += struct.pack("<BII", big_endian, point_step, point_step * width)
    msg += struct.pack("<I", len(data)) + data + b"\x01"
    return msg


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def pointcloud2_seeds(bag, out):
    raw = next(bag.read_messages(topics=["/velodyne_points"], raw=True)).message[1]
    sec, nsec, pts = velodyne_points(raw, POINTS)
    F32, F64, U8, U16, U32 = 7, 8, 2, 4, 6
    velodyne = [("x", F32), ("y", F32), ("z", F32), ("intensity", F32), ("ring", U16),
                ("time", F32)]
    write(out + "/velodyne", cloud(sec, nsec, velodyne, pts))
    write(out + "/velodyne_bigendian", cloud(sec, nsec, velodyne, pts, big_endian=True))
    nan = [(math.nan,) + p[1:] if i % 5 == 0 else p for i, p in enumerate(pts)]
    write(out + "/velodyne_nan", cloud(sec, nsec, velodyne, nan))
    ouster = [("x", F32), ("y", F32), ("z", F32), ("intensity", F32), ("t", U32),
              ("reflectivity", U16), ("ring", U8)]
    write(out + "/ouster_organized",
          cloud(sec, nsec, ouster,
                [(x, y, z, i, int(t * 1e9), int(i), r) for x, y, z, i, r, t in pts],
                height=2, pad=5))
    hesai = [("x", F32), ("y", F32), ("z", F32), ("intensity", F32), ("timestamp", F64),
             ("ring", U16)]
    stamp = sec + nsec * 1e-9
    write(out + "/hesai",
          cloud(sec, nsec, hesai, [(x, y, z, i, stamp + t, r) for x, y, z, i, r, t in pts]))
    livox = [("x", F32), ("y", F32), ("z", F32), ("reflectivity", F32), ("tag", U8),
             ("line", U8), ("offset_time", U32)]
    write(out + "/livox",
          cloud(sec, nsec, livox, [(x, y, z, i, 0, r % 6, int(t * 1e9)) for x, y, z, i, r, t
                                   in pts]))
    write(out + "/no_time", cloud(sec, nsec, velodyne[:4], [p[:4] for p in pts]))


def livox_seeds(bag, out):
    raw = next(bag.read_messages(topics=["/livox/lidar"], raw=True)).message[1]
    write(out + "/scan", cut_livox(raw, POINTS))
    write(out + "/scan_large", cut_livox(raw, 400))
    write(out + "/empty", cut_livox(raw, 0))


def tf_seeds(bag, out):
    raw = next(bag.read_messages(topics=["/tf_static"], raw=True)).message[1]
    write(out + "/tf_static", raw)
    count = struct.unpack_from("<I", raw, 0)[0]
    # One TransformStamped: header (seq, stamp, frame_id), child_frame_id, 7 doubles.
    end = read_string(raw, read_string(raw, 4 + 12)[1])[1] + 7 * 8
    write(out + "/one", struct.pack("<I", 1) + raw[4:end] if count else raw)
    write(out + "/empty", struct.pack("<I", 0))


def small_bag(bag, path, compression, imu_as=None):
    """The first IMU samples, scans and poses of `bag`, scans cut to POINTS points."""
    counts = {"/livox/imu": 24, "/livox/lidar": 2, "/gt_poses": 3}
    with rosbag.Bag(path, "w", compression=compression, chunk_threshold=4096) as b:
        for topic, msg, t, conn in bag.read_messages(topics=list(counts), raw=True,
                                                     return_connection_header=True):
            if counts[topic] == 0:
                continue
            counts[topic] -= 1
            datatype, data, md5, _, pytype = msg
            if topic == "/livox/lidar":
                data = cut_livox(data, POINTS)
            header = {k: v for k, v in conn.items() if k in
                      ("topic", "type", "md5sum", "message_definition")}
            if topic == "/livox/imu" and imu_as is not None:
                header["type"], header["md5sum"] = imu_as
            b.write(topic, (datatype, data, md5, pytype), t, raw=True, connection_header=header)
            if not any(counts.values()):
                break


def bag_seeds(bag, out):
    small_bag(bag, out + "/none.bag", "none")
    small_bag(bag, out + "/bz2.bag", "bz2")
    small_bag(bag, out + "/lz4.bag", "lz4")
    with open(out + "/none.bag", "rb") as f:
        data = f.read()
    write(out + "/truncated.bag", data[:len(data) * 2 // 3])
    small_bag(bag, out + "/wrong_type.bag", "none",
              imu_as=("geometry_msgs/PoseStamped", "d3812c3cbc69362b77dc0b19b345f8f5"))


# ---- rosbag2: CDR (XCDR1, little-endian) and the two storages ----------------------------

# Type byte of a fuzz_cdr input, ROS2 type, and the ROS1 topic it is taken from.
CDR_TYPES = [(0, "sensor_msgs/msg/Imu", "/livox/imu"),
             (2, "livox_ros_driver2/msg/CustomMsg", "/livox/lidar"),
             (3, "geometry_msgs/msg/PoseStamped", "/gt_poses")]


class Cdr:
    """A CDR message: 4-byte encapsulation header, primitives aligned to their size."""

    def __init__(self):
        self.b = bytearray(b"\x00\x01\x00\x00")

    def put(self, fmt, *values):
        size = struct.calcsize("<" + fmt[0])
        while (len(self.b) - 4) % size:
            self.b.append(0)
        self.b += struct.pack("<" + fmt, *values)

    def string(self, s):
        self.put("I", len(s) + 1)
        self.b += s + b"\0"


def to_cdr(topic, b):
    """The ROS1 serialization `b` of an Imu, CustomMsg or PoseStamped as CDR."""
    c = Cdr()
    sec, nsec = struct.unpack_from("<II", b, 4)
    frame, pos = read_string(b, 12)
    c.put("i", sec)
    c.put("I", nsec)
    c.string(frame)
    if topic == "/livox/lidar":
        timebase, point_num, lidar_id, n = struct.unpack_from("<QIB3xI", b, pos)
        c.put("Q", timebase)
        c.put("I", point_num)
        c.put("BBBB", lidar_id, 0, 0, 0)
        c.put("I", n)
        for i in range(n):
            c.put("Ifff", *struct.unpack_from("<Ifff", b, pos + 20 + 19 * i))
            c.b += b[pos + 20 + 19 * i + 16:pos + 20 + 19 * i + 19]
    else:
        count = 37 if topic == "/livox/imu" else 7
        for v in struct.unpack_from("<%dd" % count, b, pos):
            c.put("d", v)
    return bytes(c.b)


def small_ros2_messages(bag):
    """(topic, ROS2 type, time ns, CDR) of the messages small_bag keeps."""
    counts = {"/livox/imu": 24, "/livox/lidar": 2, "/gt_poses": 3}
    types = {topic: name for _, name, topic in CDR_TYPES}
    out = []
    for topic, msg, t in bag.read_messages(topics=list(counts), raw=True):
        if counts[topic] == 0:
            continue
        counts[topic] -= 1
        data = msg[1] if topic != "/livox/lidar" else cut_livox(msg[1], POINTS)
        out.append((topic, types[topic], t.to_nsec(), to_cdr(topic, data)))
        if not any(counts.values()):
            break
    return out


def write_db3(path, messages):
    if os.path.exists(path):
        os.remove(path)
    db = sqlite3.connect(path)
    db.execute("CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
               " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)")
    db.execute("CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
               " timestamp INTEGER NOT NULL, data BLOB NOT NULL)")
    db.execute("CREATE INDEX timestamp_idx ON messages (timestamp ASC)")
    ids = {}
    for topic, name, t, data in messages:
        if topic not in ids:
            ids[topic] = len(ids) + 1
            db.execute("INSERT INTO topics VALUES (?, ?, ?, 'cdr', '')", (ids[topic], topic, name))
        db.execute("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)",
                   (ids[topic], t, data))
    db.commit()
    db.close()


def mcap_record(op, content):
    return struct.pack("<BQ", op, len(content)) + content


def mcap_string(s):
    return struct.pack("<I", len(s)) + s


def write_mcap(path, messages):
    """magic, Header, Schemas, Channels, one uncompressed Chunk, DataEnd, a summary (Schemas,
    Channels, Statistics), Footer, magic."""
    magic = b"\x89MCAP0\r\n"
    ids, definitions, chunk = {}, b"", b""
    for topic, name, t, data in messages:
        if topic not in ids:
            ids[topic] = len(ids) + 1
            definitions += mcap_record(0x03, struct.pack("<H", ids[topic]) + mcap_string(
                name.encode()) + mcap_string(b"ros2msg") + mcap_string(b""))
            definitions += mcap_record(0x04, struct.pack("<HH", ids[topic], ids[topic]) +
                                       mcap_string(topic.encode()) + mcap_string(b"cdr") +
                                       struct.pack("<I", 0))
        chunk += mcap_record(0x05, struct.pack("<HIQQ", ids[topic], 0, t, t) + data)
    times = [m[2] for m in messages]
    body = mcap_record(0x01, mcap_string(b"ros2") + mcap_string(b"make_corpus")) + definitions
    body += mcap_record(0x06, struct.pack("<QQQI", min(times), max(times), len(chunk),
                                          zlib.crc32(chunk)) + mcap_string(b"") +
                        struct.pack("<Q", len(chunk)) + chunk)
    body += mcap_record(0x0F, struct.pack("<I", 0))
    summary_start = len(magic) + len(body)
    stats = struct.pack("<QHIIIIQQ", len(messages), len(ids), len(ids), 0, 0, 1, min(times),
                        max(times)) + struct.pack("<I", 0)
    body += definitions + mcap_record(0x0B, stats)
    body += mcap_record(0x02, struct.pack("<QQI", summary_start, 0, 0))
    write(path, magic + body + magic)


def ros2_seeds(bag, out):
    messages = small_ros2_messages(bag)
    write_db3(out + "/small.db3", messages)
    write_mcap(out + "/small.mcap", messages)
    for name in ("small.db3", "small.mcap"):
        with open(out + "/" + name, "rb") as f:
            data = f.read()
        write(out + "/cut_" + name, data[:len(data) * 2 // 3])


def cdr_seeds(bag, out):
    messages = small_ros2_messages(bag)
    for type_byte, name, topic in CDR_TYPES:
        data = next(m[3] for m in messages if m[0] == topic)
        write(out + "/" + name.split("/")[-1], bytes([type_byte]) + data)


def fresh_dir(out):
    """`out`, emptied of everything but the regression inputs."""
    os.makedirs(out, exist_ok=True)
    for name in os.listdir(out):
        if not name.startswith("regression_"):
            os.remove(os.path.join(out, name))


def main(bag_path, out_root):
    with rosbag.Bag(bag_path) as bag:
        for name, make in (("fuzz_bag_reader", bag_seeds), ("fuzz_livox", livox_seeds),
                           ("fuzz_pointcloud2", pointcloud2_seeds), ("fuzz_tf", tf_seeds),
                           ("fuzz_ros2_bag", ros2_seeds), ("fuzz_cdr", cdr_seeds)):
            out = os.path.join(out_root, name)
            fresh_dir(out)
            make(bag, out)
    out = os.path.join(out_root, "fuzz_config")
    fresh_dir(out)
    for f in sorted(glob.glob(os.path.join(SOURCE, "config/*.yaml"))):
        shutil.copy(f, out)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: make_corpus.py SEQUENCE.bag OUT_DIR")
    main(sys.argv[1], sys.argv[2])
