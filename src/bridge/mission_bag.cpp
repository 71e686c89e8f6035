#include "cubesat_adcs/bridge/mission_bag.h"

#include <sys/statvfs.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace adcs::bridge {

namespace {
// Checked every this many bytes written: a chunk (768 kB before compression) and the index
// must still fit when the recording stops, which min_free_bytes (8 MB by default) leaves.
constexpr std::size_t kCheckEveryBytes = 256 * 1024;
}  // namespace

MissionBag::MissionBag(std::string path, double min_free_bytes, std::string min_free_key)
    : path_(std::filesystem::absolute(path).string()),
      min_free_key_(std::move(min_free_key)),
      min_free_bytes_(min_free_bytes) {
  checkSpace(kCheckEveryBytes);
  if (!failure_.empty()) throw std::runtime_error(failure_);
  try {
    bag_.open(path_, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot write the bag " + path_ + ": " + e.what());
  }
  bag_.setCompression(rosbag::compression::LZ4);
}

bool MissionBag::write(const std::string& topic,
                       const ros::MessageEvent<topic_tools::ShapeShifter const>& event,
                       const ros::Time& t) {
  const bool ok = guard([&] {
    const auto& header = event.getConnectionHeader();
    const auto latching = header.find("latching");
    if (latching != header.end() && latching->second == "1") {
      bag_.write(topic, t, *event.getConstMessage(), boost::make_shared<ros::M_string>(header));
    } else {
      bag_.write(topic, t, *event.getConstMessage());
    }
  });
  if (ok) checkSpace(event.getConstMessage()->size());
  return ok && failure_.empty();
}

void MissionBag::fail(const std::string& why) {
  if (failure_.empty()) failure_ = "cannot write the bag " + path_ + ": " + why;
}

double MissionBag::freeBytes() const {
  struct statvfs s {};
  const std::string dir = std::filesystem::path(path_).parent_path().string();
  if (statvfs(dir.c_str(), &s) != 0) return INFINITY;  // unknown: a write will tell
  return static_cast<double>(s.f_bavail) * static_cast<double>(s.f_frsize);
}

void MissionBag::checkSpace(std::size_t bytes_written) {
  unchecked_bytes_ += bytes_written;
  if (unchecked_bytes_ < kCheckEveryBytes) return;
  unchecked_bytes_ = 0;
  const double free = freeBytes();
  if (free >= min_free_bytes_) return;
  char text[160];
  std::snprintf(text, sizeof(text), "its file system is full (%.1f MB free, below %s = %.1f MB)",
                free / 1e6, min_free_key_.c_str(), min_free_bytes_ / 1e6);
  fail(text);
}

}  // namespace adcs::bridge
