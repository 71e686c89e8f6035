#include "cubesat_adcs/bridge/plant/msg_conversions.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cubesat_adcs/bridge/names.h"
#include "cubesat_adcs/core/common/frames.h"

namespace adcs::bridge {

// The core enums and the message constants are one definition: a change on either side
// that breaks the correspondence does not compile.
using FaultMsg = cubesat_adcs::InjectFault::Request;
static_assert(static_cast<int>(FaultKind::JET_STUCK_OFF) == FaultMsg::JET_STUCK_OFF);
static_assert(static_cast<int>(FaultKind::JET_STUCK_ON) == FaultMsg::JET_STUCK_ON);
static_assert(static_cast<int>(FaultKind::WHEEL_FAILED) == FaultMsg::WHEEL_FAILED);
static_assert(static_cast<int>(FaultKind::STAR_TRACKER_BLACKOUT) ==
              FaultMsg::STAR_TRACKER_BLACKOUT);
static_assert(static_cast<int>(FaultKind::GYRO_BIAS_STEP) == FaultMsg::GYRO_BIAS_STEP);
using StatusMsg = cubesat_adcs::MissionStatus;
static_assert(static_cast<int>(RunState::kWaiting) == StatusMsg::WAITING);
static_assert(static_cast<int>(RunState::kRunning) == StatusMsg::RUNNING);
static_assert(static_cast<int>(RunState::kComplete) == StatusMsg::COMPLETE);
static_assert(static_cast<int>(RunState::kAborted) == StatusMsg::ABORTED);
using RecorderMsg = cubesat_adcs::RecorderStatus;
static_assert(static_cast<int>(RecordState::kRecording) == RecorderMsg::RECORDING);
static_assert(static_cast<int>(RecordState::kFailed) == RecorderMsg::FAILED);
static_assert(static_cast<int>(RecordState::kClosed) == RecorderMsg::CLOSED);
// The record window must leave every queue of the graph room to spare (lockstep.h).
static_assert(2 * kMaxRecordWindowTicks <= names::kTickQueue);

// ------------------------------------------------------------------ the truth (sim/*)
cubesat_adcs::TruthState toMsg(const TruthSample& t, const ros::Time& stamp) {
  cubesat_adcs::TruthState s;
  s.header = header(stamp, names::frame::kEci);
  s.tick = static_cast<std::uint64_t>(t.tick);
  s.A_BN = toArray(t.state.A_BN);
  s.omega_BN_B = toMsg(t.state.omega_BN_B);
  s.h_rw = toMsgArray(t.state.h_rw_Nms);
  s.propellant_used = t.state.propellant_used_kg;
  const EnvironmentSample& e = t.environment;
  s.r_N = toPoint(e.orbit.r_N);
  s.v_N = toMsg(e.orbit.v_N);
  s.true_anomaly = e.orbit.true_anomaly_rad;
  s.sun_dir_N = toMsg(e.sun_dir_N);
  s.lit_fraction = e.lit_fraction;
  s.b_N = toMsg(e.b_N_T);
  s.gmst = e.gmst_rad;
  s.H_N = toMsg(t.H_N_Nms);
  s.star_tracker_blackout = t.sensor_faults.star_tracker_blackout;
  s.gyro_bias_fault_B = toMsg(t.sensor_faults.gyro_bias_rad_s);
  return s;
}

TruthSample fromMsg(const cubesat_adcs::TruthState& m, const TickClock& clock,
                    const UnitCounts& units) {
  TruthSample t;
  t.t_s = timeOf(m.header, clock, &t.tick);
  if (m.tick != static_cast<std::uint64_t>(t.tick)) {
    throw BadMessage("tick: " + std::to_string(m.tick) + " disagrees with header.stamp (tick " +
                     std::to_string(t.tick) + ")");
  }
  t.state.t_s = t.t_s;
  t.state.A_BN = dcmFromArray(m.A_BN, "A_BN");
  t.state.omega_BN_B = fromMsg(m.omega_BN_B, "omega_BN_B");
  t.state.h_rw_Nms = unitsFromMsg(m.h_rw, units.wheels, "h_rw");
  if (!(std::isfinite(m.propellant_used) && m.propellant_used >= 0.0)) {
    throw BadMessage("propellant_used: must be finite and non-negative");
  }
  t.state.propellant_used_kg = m.propellant_used;
  EnvironmentSample& e = t.environment;
  e.t_s = t.t_s;
  e.orbit.r_N = Vec3(m.r_N.x, m.r_N.y, m.r_N.z);
  if (!e.orbit.r_N.allFinite()) throw BadMessage("r_N: non-finite component");
  if (e.orbit.r_N.norm() < 6.0e6) throw BadMessage("r_N: inside the Earth");
  e.orbit.radius_m = e.orbit.r_N.norm();
  e.orbit.v_N = fromMsg(m.v_N, "v_N");
  e.orbit.true_anomaly_rad = finite(m.true_anomaly, "true_anomaly");
  e.sun_dir_N = unitFromMsg(m.sun_dir_N, "sun_dir_N");
  if (!(m.lit_fraction >= 0.0 && m.lit_fraction <= 1.0)) {
    throw BadMessage("lit_fraction: outside [0, 1]");
  }
  e.lit_fraction = m.lit_fraction;
  e.b_N_T = fromMsg(m.b_N, "b_N");
  e.gmst_rad = finite(m.gmst, "gmst");
  t.H_N_Nms = fromMsg(m.H_N, "H_N");
  t.sensor_faults.star_tracker_blackout = m.star_tracker_blackout;
  t.sensor_faults.gyro_bias_rad_s = fromMsg(m.gyro_bias_fault_B, "gyro_bias_fault_B");
  return t;
}

cubesat_adcs::Disturbances disturbancesMsg(const TruthSample& t, const ros::Time& stamp) {
  cubesat_adcs::Disturbances d;
  d.header = header(stamp, names::frame::kBody);
  d.gravity_gradient = toMsg(t.disturbances.gg_B);
  d.drag = toMsg(t.disturbances.ad_B);
  d.magnetic = toMsg(t.disturbances.mf_B);
  d.srp = toMsg(t.disturbances.srp_B);
  d.total = toMsg(t.disturbances.total_B());
  d.density = t.environment.density_kg_m3;
  d.gust_N = toMsg(t.environment.gust_N);
  return d;
}

namespace {

/// A frame whose x axis is `x_B`, for drawing jets and wheels: rows are the frame's axes.
Mat3 frameWithX(const Vec3& x_B) {
  const Vec3 x = x_B.normalized();
  const Vec3 helper = std::abs(x.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  const Vec3 y = helper.cross(x).normalized();
  Mat3 A;
  A.row(0) = x.transpose();
  A.row(1) = y.transpose();
  A.row(2) = x.cross(y).transpose();
  return A;
}

}  // namespace

std::vector<geometry_msgs::TransformStamped> frameTransforms(const TruthSample& t,
                                                             const ros::Time& stamp) {
  const Mat3 L = A_LN(t.environment.orbit.r_N, t.environment.orbit.v_N);
  const Vec3& r_N = t.environment.orbit.r_N;
  return {transform(stamp, names::frame::kEci, names::frame::kEcef, A_EN(t.environment.gmst_rad),
                    Vec3::Zero()),
          transform(stamp, names::frame::kEci, names::frame::kLvlh, L, r_N),
          transform(stamp, names::frame::kEci, names::frame::kSun,
                    A_SN(t.environment.sun_dir_N, L.row(1).transpose()), r_N),
          transform(stamp, names::frame::kEci, names::frame::kBody, t.state.A_BN, r_N)};
}

std::vector<geometry_msgs::TransformStamped> staticFrameTransforms(const PlantConfig& plant,
                                                                   const ros::Time& stamp) {
  std::vector<geometry_msgs::TransformStamped> frames;
  frames.push_back(transform(stamp, names::frame::kBody, names::frame::kStarTracker,
                             plant.star_tracker.A_BS.transpose(), Vec3::Zero()));
  for (std::size_t j = 0; j < 4; ++j) {
    const std::string n = std::to_string(j + 1);
    frames.push_back(transform(stamp, names::frame::kBody, names::frame::kJetPrefix + n,
                               frameWithX(plant.jets.direction_B[j]), plant.jets.position_B[j]));
    const Vec3 axis = plant.wheels.A_rw.col(static_cast<int>(j));
    frames.push_back(transform(stamp, names::frame::kBody, names::frame::kWheelPrefix + n,
                               frameWithX(axis), 0.03 * axis));
  }
  return frames;
}

// ------------------------------------------------------------------ faults
Fault fromMsg(const cubesat_adcs::InjectFault::Request& req) {
  if (req.kind > FaultMsg::GYRO_BIAS_STEP) {
    throw std::invalid_argument("kind: unknown fault kind " + std::to_string(req.kind));
  }
  Fault f;
  f.kind = static_cast<FaultKind>(req.kind);
  f.unit = req.unit;
  f.start_s = req.start;
  f.duration_s = req.duration == 0.0 ? std::numeric_limits<double>::infinity() : req.duration;
  f.bias_rad_s = Vec3(req.gyro_bias.x, req.gyro_bias.y, req.gyro_bias.z);
  validate(f);
  return f;
}

cubesat_adcs::InjectFault::Request toMsg(const Fault& f) {
  cubesat_adcs::InjectFault::Request req;
  req.kind = static_cast<std::uint8_t>(f.kind);
  req.unit = static_cast<std::uint8_t>(f.unit);
  req.start = f.start_s;
  req.duration = std::isfinite(f.duration_s) ? f.duration_s : 0.0;
  req.gyro_bias = toMsg(f.bias_rad_s);
  return req;
}

cubesat_adcs::InjectFault::Response faultReply(const std::optional<Fault>& scheduled,
                                               const std::string& refusal) {
  cubesat_adcs::InjectFault::Response res;
  res.accepted = scheduled.has_value();
  res.start = scheduled ? scheduled->start_s : 0.0;
  res.reason = scheduled ? "scheduled: " + scheduled->describe() : refusal;
  return res;
}

// ------------------------------------------------------------------ the run
rosgraph_msgs::Clock clockMsg(const ros::Time& stamp) {
  rosgraph_msgs::Clock c;
  c.clock = stamp;
  return c;
}

cubesat_adcs::MissionStatus toMsg(const RunStatus& s, const ros::Time& stamp) {
  cubesat_adcs::MissionStatus m;
  m.header.stamp = stamp;
  m.state = static_cast<std::uint8_t>(s.state);
  m.reason = s.reason;
  m.ticks_done = static_cast<std::uint64_t>(s.ticks_done);
  m.ticks_total = static_cast<std::uint64_t>(s.ticks_total);
  m.commands_held = static_cast<std::uint64_t>(s.commands_held);
  m.commands_rejected = static_cast<std::uint64_t>(s.commands_rejected);
  m.commands_untrusted = static_cast<std::uint64_t>(s.commands_untrusted);
  m.commands_late = static_cast<std::uint64_t>(s.commands_late);
  m.realtime_factor = s.realtime_factor;
  m.recorded = s.recorded;
  m.ticks_recorded = static_cast<std::uint64_t>(std::max(0L, s.ticks_recorded));
  m.record_wait_s = s.record_wait_s;
  if (s.pacing) {
    m.jitter_p50_us = s.pacing->jitter_p50_us;
    m.jitter_p99_us = s.pacing->jitter_p99_us;
    m.jitter_max_us = s.pacing->jitter_max_us;
    m.ticks_started_late = static_cast<std::uint64_t>(s.pacing->ticks_started_late);
    m.degraded = s.pacing->degraded;
    m.degraded_reason = s.pacing->degraded_reason;
  }
  return m;
}
cubesat_adcs::RecorderStatus toMsg(const RecordLedger& ledger, long final_tick,
                                   const std::string& bag, const TickClock& clock) {
  const RecordProgress p = ledger.progress();
  cubesat_adcs::RecorderStatus m;
  m.header.stamp = clock.stamp(std::max(0L, p.through));
  m.state = static_cast<std::uint8_t>(p.state);
  m.recorded_through = p.through;
  m.final_tick = final_tick;
  m.bag = bag;
  m.reason = p.reason;
  m.messages_written = static_cast<std::uint64_t>(ledger.written());
  m.messages_refused = static_cast<std::uint64_t>(ledger.refused());
  for (const auto& [topic, t] : ledger.topics()) {
    m.topics.push_back(topic);
    m.written.push_back(static_cast<std::uint64_t>(t.written));
    m.refused.push_back(static_cast<std::uint64_t>(t.untrusted));
    m.ticks_missing.push_back(static_cast<std::uint64_t>(t.missing));
  }
  return m;
}

RecordProgress fromMsg(const cubesat_adcs::RecorderStatus& m) {
  if (m.state > RecorderMsg::CLOSED) {
    throw BadMessage("state: unknown value " + std::to_string(m.state));
  }
  if (m.recorded_through < -1 || m.recorded_through > m.final_tick) {
    throw BadMessage("recorded_through: " + std::to_string(m.recorded_through) +
                     " outside -1..final_tick (" + std::to_string(m.final_tick) + ")");
  }
  const std::size_t n = m.topics.size();
  if (m.written.size() != n || m.refused.size() != n || m.ticks_missing.size() != n) {
    throw BadMessage("topics, written, refused, ticks_missing: arrays of different sizes");
  }
  RecordProgress p;
  p.state = static_cast<RecordState>(m.state);
  p.through = m.recorded_through;
  p.reason = m.reason;
  return p;
}

}  // namespace adcs::bridge
