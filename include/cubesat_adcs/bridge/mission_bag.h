// The mission recorder's bag file (rosbag, LZ4): every write checked, and the file system
// watched so that a recording that cannot go on stops while the bag can still be closed and
// indexed (readable without `rosbag reindex`). Tested by test_lossless_recording (a full
// tmpfs).
#pragma once

#include <ros/message_event.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>

#include <string>

namespace adcs::bridge {

class MissionBag {
 public:
  /// Opens `path` for writing; throws std::runtime_error naming the bag when it cannot be
  /// written or its file system has less than `min_free_bytes` free. `min_free_key` names
  /// the parameter in messages.
  MissionBag(std::string path, double min_free_bytes, std::string min_free_key);

  const std::string& path() const { return path_; }
  bool isOpen() const { return bag_.isOpen(); }
  /// The reason the bag failed ("" while it has not).
  const std::string& failure() const { return failure_; }

  /// A message as received, at bag time t; a latched connection keeps its header (a replay
  /// republishes it latched). False when the write failed or the file system fell below
  /// min_free_bytes (checked every 256 kB written): failure() says why, nothing more goes in.
  bool write(const std::string& topic,
             const ros::MessageEvent<topic_tools::ShapeShifter const>& event, const ros::Time& t);
  /// A message of the recorder's own (metadata, its final status), optionally latched.
  template <class M>
  bool write(const std::string& topic, const ros::Time& t, const M& m,
             const boost::shared_ptr<ros::M_string>& header = {}) {
    return guard([&] { bag_.write(topic, t, m, header); });
  }
  /// Writes `last` (once) and the index; a failure to close is recorded in failure(). After
  /// the file system fell below min_free_bytes `last` still goes in (that margin is kept for
  /// it and the index); after a failed write it does not.
  template <class M>
  void close(const std::string& topic, const ros::Time& t, const M& last) {
    if (!bag_.isOpen()) return;
    if (!write_failed_) {
      try {
        bag_.write(topic, t, last);
      } catch (const rosbag::BagException& e) {
        fail(e.what());
      }
    }
    try {
      bag_.close();
    } catch (const rosbag::BagException& e) {
      fail(std::string("cannot close it (rosbag reindex may recover it): ") + e.what());
    }
  }

 private:
  template <class F>
  bool guard(F&& f) {
    if (!failure_.empty()) return false;
    try {
      f();
    } catch (const rosbag::BagException& e) {
      write_failed_ = true;
      fail(e.what());
      return false;
    }
    return true;
  }
  void fail(const std::string& why);
  void checkSpace(std::size_t bytes_written);
  double freeBytes() const;

  rosbag::Bag bag_;
  std::string path_, min_free_key_, failure_;
  double min_free_bytes_;
  std::size_t unchecked_bytes_ = 0;
  bool write_failed_ = false;  ///< a write threw (not merely the free-space guard)
};

}  // namespace adcs::bridge
