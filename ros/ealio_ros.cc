// ealio_ros: the odometry live, as a ROS1 node. It subscribes to the config's LiDAR and IMU
// topics, feeds lio::Odometry in the order the messages arrive (one spinner thread, so the
// order is the callbacks' order) and publishes each scan's estimate. Messages are decoded as
// ealio_run decodes a bag (ros/live_input.h): a bag played into the node gives ealio_run's
// trajectory on that bag. On shutdown (SIGINT, SIGTERM, rosnode kill) it finishes the run
// folder as ealio_run does.
//
// Parameters (private): ~config (required: a YAML file of config/, as ealio_run's --config),
// ~mode (baseline, angle or full; default: the config's), ~out (the run folder; empty: none),
// ~world_frame (world), ~body_frame (imu), ~map_period (s of data between map messages, 0:
// none; 5), ~publish_scan (true), ~imu_queue (10000), ~lidar_queue (1000).
// Subscribed: the config's input.lidar_topic and input.imu_topic, by name (remappable).
// Published: ~odometry (nav_msgs/Odometry), ~path (nav_msgs/Path), ~cloud_registered
// (sensor_msgs/PointCloud2, world frame), ~map (sensor_msgs/PointCloud2, latched),
// ~degeneracy (diagnostic_msgs/DiagnosticArray) and /tf (tf2_msgs/TFMessage, world -> body).
#include <signal.h>

#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>
#include <topic_tools/shape_shifter.h>

#include "lio/config.h"
#include "lio/memory_retention.h"
#include "lio/odometry.h"
#include "lio/run_writer.h"
#include "ros/live_input.h"
#include "ros/ros_messages.h"

namespace ealio::ros1 {
namespace {

constexpr int kExitError = 1;
constexpr int kExitUsage = 2;

using ShapeShifterEvent = ros::MessageEvent<const topic_tools::ShapeShifter>;

struct Options {
  std::string config_path;
  std::string mode;
  std::string out;
  Frames frames;
  double map_period = 5.0;
  bool publish_scan = true;
  int imu_queue = 10000;
  int lidar_queue = 1000;
};

Options ReadOptions(const ros::NodeHandle& pnh) {
  Options o;
  pnh.getParam("config", o.config_path);
  pnh.getParam("mode", o.mode);
  pnh.getParam("out", o.out);
  pnh.getParam("world_frame", o.frames.world);
  pnh.getParam("body_frame", o.frames.body);
  pnh.getParam("map_period", o.map_period);
  pnh.getParam("publish_scan", o.publish_scan);
  pnh.getParam("imu_queue", o.imu_queue);
  pnh.getParam("lidar_queue", o.lidar_queue);
  if (o.config_path.empty()) throw std::invalid_argument("the parameter ~config is required");
  if (o.imu_queue < 1 || o.lidar_queue < 1) {
    throw std::invalid_argument("~imu_queue and ~lidar_queue must be at least 1");
  }
  return o;
}

lio::Config LoadNodeConfig(const Options& o) {
  lio::Config config = lio::LoadConfig(o.config_path);
  if (!o.mode.empty()) lio::ApplyMode(lio::ParseMode(o.mode), &config.odometry);
  config.input.gt_topic.clear();  // the odometry never reads the ground truth
  if (config.odometry.lidar_only.enabled) {
    throw std::invalid_argument(o.config_path +
                                " runs the LiDAR alone (input.imu_topic: none), "
                                "which the live node does not offer");
  }
  config.odometry.keep_scan_points = o.publish_scan;
  return config;
}

// The raw bytes of a message received as a ShapeShifter: its ROS1 serialization, as in a bag.
std::vector<std::uint8_t> Bytes(const topic_tools::ShapeShifter& msg) {
  std::vector<std::uint8_t> bytes(msg.size());
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  msg.write(stream);
  return bytes;
}

class Node {
 public:
  Node(const Options& options, const lio::Config& config)
      : options_(options), config_(config), odometry_(config.odometry) {}

  void Start(ros::NodeHandle* nh, ros::NodeHandle* pnh) {
    io::BagReaderParams input = config_.input;
    input.lidar_topic = nh->resolveName(config_.input.lidar_topic);
    input.imu_topic = nh->resolveName(config_.input.imu_topic);
    input_ = std::make_unique<LiveInput>(input);
    if (!options_.out.empty()) {
      const lio::RunInfo info{"live " + input.lidar_topic + " " + input.imu_topic,
                              options_.config_path,
                              lio::ToString(config_.odometry.estimator.mode),
                              "imu",
                              config_.odometry.estimator.window_size,
                              {},
                              ""};
      writer_ = std::make_unique<lio::RunWriter>(options_.out, info, Eigen::Isometry3d::Identity());
    }
    odometry_.SetCallback([this](const lio::Estimate& e) { OnEstimate(e); });
    odometry_pub_ = pnh->advertise<nav_msgs::Odometry>("odometry", 100);
    path_pub_ = pnh->advertise<nav_msgs::Path>("path", 10);
    scan_pub_ = pnh->advertise<sensor_msgs::PointCloud2>("cloud_registered", 10);
    map_pub_ = pnh->advertise<sensor_msgs::PointCloud2>("map", 1, /*latch=*/true);
    degeneracy_pub_ = pnh->advertise<diagnostic_msgs::DiagnosticArray>("degeneracy", 100);
    tf_pub_ = nh->advertise<tf2_msgs::TFMessage>("/tf", 100);
    path_.header.frame_id = options_.frames.world;
    lidar_sub_ = Subscribe(nh, input.lidar_topic, options_.lidar_queue);
    imu_sub_ = Subscribe(nh, input.imu_topic, options_.imu_queue);
    if (config_.input.start != 0.0 || config_.input.duration > 0.0) {
      ROS_WARN_STREAM("ealio_ros: input.start and input.duration of "
                      << options_.config_path << " select part of a bag; "
                      << "live, every message is used");
    }
    ROS_INFO_STREAM("ealio_ros: " << config_.name << " ("
                                  << lio::ToString(config_.odometry.estimator.mode) << "), LiDAR "
                                  << input.lidar_topic << ", IMU " << input.imu_topic);
  }

  // The run folder's map and summary; returns the exit code. After ros::spin, roscpp has shut
  // rosconsole down: these lines go to stderr directly.
  int Finish() {
    std::vector<std::string> notes;
    std::string status = status_;
    int code = status.rfind("error: ", 0) == 0 ? kExitError : 0;
    if (status.empty()) {
      status = scans_ > 0 ? "completed" : "failed";
      if (scans_ == 0) notes.push_back("no scan estimated before the node stopped");
    }
    if (!writer_) return code;
    try {
      writer_->WriteMap(odometry_.map());
      writer_->WriteSummary(status, notes);
    } catch (const std::exception& e) {
      std::cerr << "ealio_ros: could not finish " << options_.out << ": " << e.what() << "\n";
      return kExitError;
    }
    std::cerr << "ealio_ros: " << status << ", " << writer_->OneLineSummary() << " -> "
              << options_.out << " (trajectory.tum, scans.csv, map.pcd, summary.json)\n";
    return code;
  }

 private:
  // Any type is taken (ShapeShifter), so that a wrong one is named instead of never connecting.
  ros::Subscriber Subscribe(ros::NodeHandle* nh, const std::string& topic, int queue) {
    const boost::function<void(const ShapeShifterEvent&)> callback =
        [this, topic](const ShapeShifterEvent& event) { OnMessage(topic, event); };
    return nh->subscribe<topic_tools::ShapeShifter>(topic, static_cast<std::uint32_t>(queue),
                                                    callback, ros::VoidConstPtr(),
                                                    ros::TransportHints().tcpNoDelay());
  }

  void OnMessage(const std::string& topic, const ShapeShifterEvent& event) {
    if (!status_.empty()) return;  // stopped by an error: the node is shutting down
    const topic_tools::ShapeShifter& raw = *event.getConstMessage();
    std::vector<std::uint8_t> bytes = Bytes(raw);
    io::BagMessage msg;
    const bool ok = input_->Convert(topic, raw.getDataType(), raw.getMD5Sum(),
                                    event.getReceiptTime().toSec(), &bytes, &msg);
    for (const std::string& w : input_->TakeWarnings()) Warn(w);
    if (!ok) return;
    try {
      if (msg.kind == io::BagMessageKind::kImu) {
        last_gyro_ = msg.imu.gyro;
        odometry_.AddImu(msg.imu);
      } else if (msg.kind == io::BagMessageKind::kLidar) {
        odometry_.AddScan(msg.scan);
      }
    } catch (const std::exception& e) {  // the odometry cannot go on (its message says why)
      ROS_ERROR_STREAM("ealio_ros: " << e.what());
      status_ = std::string("error: ") + e.what();
      ros::requestShutdown();
    }
    for (const std::string& w : odometry_.TakeWarnings()) Warn(w);
  }

  void OnEstimate(const lio::Estimate& e) {
    ++scans_;
    if (writer_) writer_->Add(e);
    for (const std::string& w : e.warnings) ROS_WARN_STREAM("ealio_ros: " << w);
    odometry_pub_.publish(ToOdometry(e, last_gyro_, options_.frames, Uncertainty{}));
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(ToTransform(e, options_.frames));
    tf_pub_.publish(tf);
    path_.header.stamp = ros::Time(e.time);
    path_.poses.push_back(ToPoseStamped(e, options_.frames));
    path_pub_.publish(path_);
    degeneracy_pub_.publish(ToDiagnostics(e));
    // The clouds are built only for a listener: the map is a copy of every point it holds.
    if (options_.publish_scan && scan_pub_.getNumSubscribers() > 0) {
      scan_pub_.publish(ToWorldCloud(e, options_.frames));
    }
    if (options_.map_period > 0 && e.time >= next_map_time_ && map_pub_.getNumSubscribers() > 0) {
      map_pub_.publish(ToMapCloud(odometry_.map(), e.time, options_.frames.world));
      next_map_time_ = e.time + options_.map_period;
    }
  }

  void Warn(const std::string& w) {
    ROS_WARN_STREAM("ealio_ros: " << w);
    if (writer_) writer_->CountWarning();
  }

  Options options_;
  lio::Config config_;
  lio::Odometry odometry_;
  std::unique_ptr<LiveInput> input_;
  std::unique_ptr<lio::RunWriter> writer_;
  ros::Subscriber lidar_sub_, imu_sub_;
  ros::Publisher odometry_pub_, path_pub_, scan_pub_, map_pub_, degeneracy_pub_, tf_pub_;
  nav_msgs::Path path_;
  Eigen::Vector3d last_gyro_ = Eigen::Vector3d::Zero();
  double next_map_time_ = 0.0;
  int scans_ = 0;
  std::string status_;  // set by an error that stopped the odometry
};

// roscpp's own handler covers SIGINT only; SIGTERM (a supervisor's stop) finishes the run
// folder the same way.
void OnSignal(int) { ros::requestShutdown(); }

void InstallSignalHandlers() {
  struct sigaction action = {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int Main(int argc, char** argv) {
  ros::init(argc, argv, "ealio", ros::init_options::NoSigintHandler);
  InstallSignalHandlers();
  lio::RetainFreedMemory();  // no page faults on every scan's buffers, as in ealio_run
  ros::NodeHandle nh, pnh("~");
  Options options;
  lio::Config config;
  std::unique_ptr<Node> node;
  try {
    options = ReadOptions(pnh);
    config = LoadNodeConfig(options);
    node = std::make_unique<Node>(options, config);
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("ealio_ros: " << e.what());
    return kExitUsage;
  }
  try {
    node->Start(&nh, &pnh);
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("ealio_ros: " << e.what());
    return kExitError;
  }
  ros::spin();
  return node->Finish();
}

}  // namespace
}  // namespace ealio::ros1

int main(int argc, char** argv) { return ealio::ros1::Main(argc, argv); }
