// The conversion layer (bridge/{common,plant,fsw,ground}/msg_conversions): every converter
// round-trips a core struct through its message unchanged, and rejects a message with a bad
// field, a per-unit array among them whose length is not the configuration's, with a
// BadMessage that names the field. No ROS master is needed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "cubesat_adcs/bridge/common/msg_conversions.h"
#include "cubesat_adcs/bridge/fsw/msg_conversions.h"
#include "cubesat_adcs/bridge/ground/msg_conversions.h"
#include "cubesat_adcs/bridge/names.h"
#include "cubesat_adcs/bridge/plant/msg_conversions.h"
#include "cubesat_adcs/bridge/record_plan.h"
#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/frames.h"
#include "cubesat_adcs/core/common/rotations.h"

namespace adcs::bridge {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
// The mission epoch (2024-09-22T12:44:00Z, UNIX 1727009040 s) and the 0.1 s tick.
const TickClock kClock(1727009040.0, 0.1);
const long kTick = 12345;
// The jets and wheels of the nominal configuration.
const UnitCounts kUnits = unitCounts(JetSet(), WheelSet());

/// A topic of the registry as the recorder names it (resolved in the root namespace).
std::string resolved(const char* topic) { return std::string("/") + topic; }

Mat3 someRotation() { return R3(0.3) * R1(-0.7) * R2(1.1); }

template <class F>
void expectBadField(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no BadMessage for " << field;
  } catch (const BadMessage& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Conversions, TruthStateRoundTrip) {
  TruthSample t;
  t.tick = kTick;
  t.t_s = kClock.time_s(kTick);
  t.state.t_s = t.t_s;
  t.state.A_BN = someRotation();
  t.state.omega_BN_B = Vec3(1e-3, -2e-3, 3e-3);
  t.state.h_rw_Nms = Vec4(1e-3, -2e-3, 3e-3, -4e-3);
  t.state.propellant_used_kg = 3.1e-3;
  t.environment.orbit.r_N = Vec3(6.8e6, 1e5, -2e5);
  t.environment.orbit.v_N = Vec3(10.0, 7600.0, 800.0);
  t.environment.orbit.true_anomaly_rad = 1.25;
  t.environment.sun_dir_N = Vec3(1.0, 2.0, 2.0) / 3.0;
  t.environment.lit_fraction = 0.5;
  t.environment.b_N_T = Vec3(2e-5, -1e-5, 3e-5);
  t.environment.gmst_rad = 4.0;
  t.H_N_Nms = Vec3(1e-4, 2e-4, -3e-4);
  t.sensor_faults.star_tracker_blackout = true;
  t.sensor_faults.gyro_bias_rad_s = Vec3(1e-3, 0.0, 0.0);
  const TruthSample back = fromMsg(toMsg(t, kClock.stamp(kTick)), kClock, kUnits);
  EXPECT_EQ(back.tick, kTick);
  EXPECT_EQ(back.t_s, t.t_s);
  EXPECT_EQ(back.state.A_BN, t.state.A_BN);
  EXPECT_EQ(back.state.omega_BN_B, t.state.omega_BN_B);
  EXPECT_EQ(back.state.h_rw_Nms, t.state.h_rw_Nms);
  EXPECT_EQ(back.state.propellant_used_kg, t.state.propellant_used_kg);
  EXPECT_EQ(back.environment.orbit.r_N, t.environment.orbit.r_N);
  EXPECT_EQ(back.environment.orbit.v_N, t.environment.orbit.v_N);
  EXPECT_EQ(back.environment.sun_dir_N, t.environment.sun_dir_N);
  EXPECT_EQ(back.environment.b_N_T, t.environment.b_N_T);
  EXPECT_EQ(back.H_N_Nms, t.H_N_Nms);
  EXPECT_TRUE(back.sensor_faults.star_tracker_blackout);
  EXPECT_EQ(back.sensor_faults.gyro_bias_rad_s, t.sensor_faults.gyro_bias_rad_s);

  cubesat_adcs::TruthState m = toMsg(t, kClock.stamp(kTick));
  m.omega_BN_B.y = kNaN;
  expectBadField([&] { fromMsg(m, kClock, kUnits); }, "omega_BN_B");
  m = toMsg(t, kClock.stamp(kTick));
  m.A_BN[0] = 2.0;
  expectBadField([&] { fromMsg(m, kClock, kUnits); }, "A_BN");
  m = toMsg(t, kClock.stamp(kTick));
  m.tick = kTick + 1;
  expectBadField([&] { fromMsg(m, kClock, kUnits); }, "tick");
  m = toMsg(t, kClock.stamp(kTick));
  m.header.stamp += ros::Duration(0.05);
  expectBadField([&] { fromMsg(m, kClock, kUnits); }, "header.stamp");
  m = toMsg(t, kClock.stamp(kTick));
  m.sun_dir_N.x = 2.0;
  expectBadField([&] { fromMsg(m, kClock, kUnits); }, "sun_dir_N");
  m = toMsg(t, kClock.stamp(kTick));
  m.r_N.x = 1000.0;
  m.r_N.y = m.r_N.z = 0.0;
  expectBadField([&] { fromMsg(m, kClock, kUnits); }, "r_N");
}

TEST(Conversions, GyroRoundTripFollowsRep145) {
  GyroMeasurement g;
  g.omega_B_rad_s = Vec3(0.1, -0.2, 0.3);
  const sensor_msgs::Imu m = toMsg(g, kClock.stamp(kTick), 1e-4);
  EXPECT_EQ(m.orientation_covariance[0], -1.0);  // REP 145: no orientation
  EXPECT_DOUBLE_EQ(m.angular_velocity_covariance[4], 1e-8);
  EXPECT_EQ(fromMsg(m).omega_B_rad_s, g.omega_B_rad_s);
  sensor_msgs::Imu bad = m;
  bad.angular_velocity.z = kNaN;
  expectBadField([&] { fromMsg(bad); }, "angular_velocity");
  bad = m;
  bad.angular_velocity_covariance[8] = kNaN;
  expectBadField([&] { fromMsg(bad); }, "angular_velocity_covariance");
}

TEST(Conversions, StarTrackerRoundTrip) {
  StarTrackerMeasurement s;
  s.valid = true;
  s.sun_in_fov = false;
  for (int i = 0; i < kStarsPerSample; ++i) {
    s.v_N[i] = Vec3(1.0, 0.1 * i, -0.2).normalized();
    s.s_B[i] = someRotation() * s.v_N[i];
  }
  const StarTrackerMeasurement back = fromMsg(toMsg(s, kClock.stamp(kTick)));
  EXPECT_TRUE(back.valid);
  for (int i = 0; i < kStarsPerSample; ++i) {
    EXPECT_EQ(back.v_N[i], s.v_N[i]);
    EXPECT_EQ(back.s_B[i], s.s_B[i]);
  }
  cubesat_adcs::StarTrackerMeasurement m = toMsg(s, kClock.stamp(kTick));
  m.s_B[1].x = 3.0;
  expectBadField([&] { fromMsg(m); }, "s_B");
  m = toMsg(s, kClock.stamp(kTick));
  m.v_N[2].y = kNaN;
  expectBadField([&] { fromMsg(m); }, "v_N");
  // An invalid sample carries zeros, which are finite and not unit: accepted.
  StarTrackerMeasurement blind;
  EXPECT_FALSE(fromMsg(toMsg(blind, kClock.stamp(kTick))).valid);
}

TEST(Conversions, WheelsAndActuatorCommandRoundTrip) {
  EXPECT_EQ(kUnits.jets, 4u);
  EXPECT_EQ(kUnits.wheels, 4u);
  WheelMeasurement w;
  w.h_rw_Nms = Vec4(1e-3, 2e-3, -3e-3, 4e-3);
  EXPECT_EQ(fromMsg(toMsg(w, kClock.stamp(kTick)), kUnits).h_rw_Nms, w.h_rw_Nms);
  cubesat_adcs::WheelMeasurement wm = toMsg(w, kClock.stamp(kTick));
  wm.h_rw[3] = kNaN;
  expectBadField([&] { fromMsg(wm, kUnits); }, "h_rw");

  ActuatorCommand c;
  c.jet_on = {true, false, true, false};
  c.h_dot_rw_Nm = Vec4(1e-4, -1e-4, 2e-4, -2e-4);
  c.T_jets_B = Vec3(1e-4, 2e-4, 3e-4);
  c.T_p_B = Vec3(-1e-5, 2e-5, -3e-5);
  c.propellant_rate_kg_s = 6.8e-6;
  c.latch_valve_open = false;
  // The hardware command carries the jets, the wheel rates and the latch valve, no torque.
  const cubesat_adcs::ActuatorCommand hw = toMsg(c, kClock.stamp(kTick));
  EXPECT_EQ(hw.header.stamp, kClock.stamp(kTick));
  EXPECT_EQ(hw.header.frame_id, names::frame::kBody);
  const ActuatorCommand back = fromMsg(hw, kUnits);
  EXPECT_EQ(back.jet_on, c.jet_on);
  EXPECT_EQ(back.h_dot_rw_Nm, c.h_dot_rw_Nm);
  EXPECT_FALSE(back.latch_valve_open);
  EXPECT_EQ(back.T_jets_B, Vec3::Zero());
  EXPECT_EQ(back.T_p_B, Vec3::Zero());
  EXPECT_EQ(back.propellant_rate_kg_s, 0.0);
  cubesat_adcs::ActuatorCommand bad_hw = hw;
  bad_hw.h_dot_rw[0] = std::numeric_limits<double>::infinity();
  expectBadField([&] { fromMsg(bad_hw, kUnits); }, "h_dot_rw");

  // The record (fsw/allocation, sim/applied_command): the same command with its torques.
  const cubesat_adcs::ActuationRecord r = recordMsg(c, kClock.stamp(kTick));
  EXPECT_EQ(r.header, hw.header);
  EXPECT_EQ(r.jet_on, hw.jet_on);
  EXPECT_EQ(r.h_dot_rw, hw.h_dot_rw);
  EXPECT_EQ(r.latch_valve_open, hw.latch_valve_open);
  const ActuatorCommand record = fromMsg(r, kUnits);
  EXPECT_EQ(record.jet_on, c.jet_on);
  EXPECT_EQ(record.h_dot_rw_Nm, c.h_dot_rw_Nm);
  EXPECT_FALSE(record.latch_valve_open);
  EXPECT_EQ(record.T_jets_B, c.T_jets_B);
  EXPECT_EQ(record.T_p_B, c.T_p_B);
  EXPECT_EQ(record.propellant_rate_kg_s, c.propellant_rate_kg_s);
  cubesat_adcs::ActuationRecord m = r;
  m.propellant_rate = -1.0;
  expectBadField([&] { fromMsg(m, kUnits); }, "propellant_rate");
  m = r;
  m.delivered_torque_B.x = kNaN;
  expectBadField([&] { fromMsg(m, kUnits); }, "delivered_torque_B");
  m = r;
  m.jet_torque_B.z = kNaN;
  expectBadField([&] { fromMsg(m, kUnits); }, "jet_torque_B");
  m = r;
  m.h_dot_rw[0] = std::numeric_limits<double>::infinity();
  expectBadField([&] { fromMsg(m, kUnits); }, "h_dot_rw");
}

FaultStatus someFaultStatus() {
  FaultStatus s;
  s.t_s = kClock.time_s(kTick);
  s.jet_fault_detected = true;
  s.jet_stuck_open = {false, true, false, false};
  s.jet_stuck_closed = {false, false, false, true};
  s.wheel_failed = {false, false, true, false};
  s.residual_Nm = 2e-4;
  s.bound_Nm = 1e-5;
  s.threshold_Nm = 1e-4;
  FaultDeclaration d;
  d.kind = FaultDeclaration::Kind::kWheelFailed;
  d.unit = 3;
  d.t_s = s.t_s;
  d.text = "wheel 3 failed";
  s.declared.push_back(d);
  return s;
}

TEST(Conversions, FaultStatusRoundTrip) {
  const FaultStatus s = someFaultStatus();
  const FaultStatus back = fromMsg(toMsg(s, kClock.stamp(kTick)), kClock, kUnits);
  EXPECT_EQ(back.t_s, s.t_s);
  EXPECT_TRUE(back.jet_fault_detected);
  EXPECT_EQ(back.jet_stuck_open, s.jet_stuck_open);
  EXPECT_EQ(back.jet_stuck_closed, s.jet_stuck_closed);
  EXPECT_EQ(back.wheel_failed, s.wheel_failed);
  EXPECT_EQ(back.residual_Nm, s.residual_Nm);
  ASSERT_EQ(back.declared.size(), 1u);
  EXPECT_EQ(back.declared[0].unit, 3);
  EXPECT_EQ(back.declared[0].text, "wheel 3 failed");
  cubesat_adcs::FaultStatus m = toMsg(s, kClock.stamp(kTick));
  m.residual = -1.0;
  expectBadField([&] { fromMsg(m, kClock, kUnits); }, "residual");
  m = toMsg(s, kClock.stamp(kTick));
  m.declared[0].unit = 5;
  expectBadField([&] { fromMsg(m, kClock, kUnits); }, "declared[0].unit");
}

/// BadMessage naming `field`, its length `size` and the configuration's 4.
template <class F>
void expectBadLength(F&& f, const std::string& field, std::size_t size) {
  expectBadField(std::forward<F>(f),
                 field + ": " + std::to_string(size) + " elements, the configuration has 4");
}

// Issue 25's variable-length arrays: every per-jet and per-wheel array must have the
// configuration's length; a shorter or longer one is refused naming the field and both
// lengths (the node counts it and integrates nothing of it).
TEST(Conversions, PerUnitArraysOfAnotherLengthAreRejected) {
  for (const std::size_t size : {0u, 3u, 5u, 12u}) {
    SCOPED_TRACE(size);
    WheelMeasurement w;
    cubesat_adcs::WheelMeasurement wm = toMsg(w, kClock.stamp(kTick));
    wm.h_rw.resize(size);
    expectBadLength([&] { fromMsg(wm, kUnits); }, "h_rw", size);

    cubesat_adcs::ActuatorCommand hw = toMsg(ActuatorCommand(), kClock.stamp(kTick));
    hw.jet_on.resize(size);
    expectBadLength([&] { fromMsg(hw, kUnits); }, "jet_on", size);
    hw = toMsg(ActuatorCommand(), kClock.stamp(kTick));
    hw.h_dot_rw.resize(size);
    expectBadLength([&] { fromMsg(hw, kUnits); }, "h_dot_rw", size);

    cubesat_adcs::ActuationRecord r = recordMsg(ActuatorCommand(), kClock.stamp(kTick));
    r.jet_on.resize(size);
    expectBadLength([&] { fromMsg(r, kUnits); }, "jet_on", size);
    r = recordMsg(ActuatorCommand(), kClock.stamp(kTick));
    r.h_dot_rw.resize(size);
    expectBadLength([&] { fromMsg(r, kUnits); }, "h_dot_rw", size);

    TruthSample t;
    t.tick = kTick;
    t.state.A_BN = Mat3::Identity();
    t.environment.orbit.r_N = Vec3(6.8e6, 0.0, 0.0);
    t.environment.sun_dir_N = Vec3::UnitX();
    cubesat_adcs::TruthState ts = toMsg(t, kClock.stamp(kTick));
    ts.h_rw.resize(size);
    expectBadLength([&] { fromMsg(ts, kClock, kUnits); }, "h_rw", size);

    const cubesat_adcs::FaultStatus f = toMsg(someFaultStatus(), kClock.stamp(kTick));
    for (const char* field : {"jet_stuck_open", "jet_stuck_closed", "wheel_failed"}) {
      cubesat_adcs::FaultStatus bad = f;
      const std::string name = field;
      auto& flags = name == "jet_stuck_open"     ? bad.jet_stuck_open
                    : name == "jet_stuck_closed" ? bad.jet_stuck_closed
                                                 : bad.wheel_failed;
      flags.resize(size);
      expectBadLength([&] { fromMsg(bad, kClock, kUnits); }, name, size);
    }
  }
}

// The node base's one entry point picks the conversion each message has: the counts where it
// has per-unit arrays, the clock where its core struct carries a time.
TEST(Conversions, TickEntryPointChecksTheUnitCounts) {
  cubesat_adcs::ActuationRecord r = recordMsg(ActuatorCommand(), kClock.stamp(kTick));
  EXPECT_EQ(fromTickMsg(r, kClock, kUnits).jet_on, ActuatorCommand().jet_on);
  r.jet_on.pop_back();
  expectBadLength([&] { fromTickMsg(r, kClock, kUnits); }, "jet_on", 3);
  const UnitCounts three_wheels{4, 3};
  const cubesat_adcs::FaultStatus f = toMsg(someFaultStatus(), kClock.stamp(kTick));
  try {
    fromTickMsg(f, kClock, three_wheels);
    ADD_FAILURE() << "no BadMessage";
  } catch (const BadMessage& e) {
    EXPECT_EQ(std::string(e.what()), "wheel_failed: 4 elements, the configuration has 3");
  }
  EXPECT_EQ(fromTickMsg(f, kClock, kUnits).t_s, kClock.time_s(kTick));
}

TEST(Conversions, AttitudeEstimateRoundTrip) {
  AttitudeEstimate e;
  e.t_s = kClock.time_s(kTick);
  e.attitude_valid = true;
  e.attitude_source = AttitudeSource::GYRO_PROPAGATION;
  e.A_BN = someRotation();
  e.omega_BN_B = Vec3(1e-3, 2e-3, 3e-3);
  e.omega_gyro_B = Vec3(1.1e-3, 2.1e-3, 3.1e-3);
  e.d_est_B = Vec3(1e-7, -1e-7, 2e-7);
  e.time_since_fix_s = 4.5;
  e.gyro_bias_B = Vec3(1e-6, -2e-6, 3e-6);
  e.attitude_covariance_rad2 << 4e-10, 1e-11, 0.0, 1e-11, 9e-10, 0.0, 0.0, 0.0, 7e-9;
  const AttitudeEstimate back = fromMsg(toMsg(e, kClock.stamp(kTick)), kClock);
  EXPECT_EQ(back.gyro_bias_B, e.gyro_bias_B);
  EXPECT_EQ(back.attitude_covariance_rad2, e.attitude_covariance_rad2);
  EXPECT_EQ(back.t_s, e.t_s);
  EXPECT_EQ(back.attitude_source, e.attitude_source);
  EXPECT_EQ(back.A_BN, e.A_BN);
  EXPECT_EQ(back.omega_BN_B, e.omega_BN_B);
  EXPECT_EQ(back.omega_gyro_B, e.omega_gyro_B);
  EXPECT_EQ(back.d_est_B, e.d_est_B);
  EXPECT_EQ(back.time_since_fix_s, e.time_since_fix_s);
  // No fix yet: +infinity travels as -1.
  AttitudeEstimate none;
  none.time_since_fix_s = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isinf(fromMsg(toMsg(none, kClock.stamp(0)), kClock).time_since_fix_s));
  cubesat_adcs::AttitudeEstimate m = toMsg(e, kClock.stamp(kTick));
  m.source = 7;
  expectBadField([&] { fromMsg(m, kClock); }, "source");
  m = toMsg(e, kClock.stamp(kTick));
  m.orientation.w = 3.0;
  expectBadField([&] { fromMsg(m, kClock); }, "orientation");
  m = toMsg(e, kClock.stamp(kTick));
  m.disturbance_B.z = kNaN;
  expectBadField([&] { fromMsg(m, kClock); }, "disturbance_B");
  m = toMsg(e, kClock.stamp(kTick));
  m.A_BN[4] = kNaN;
  expectBadField([&] { fromMsg(m, kClock); }, "A_BN");
  m = toMsg(e, kClock.stamp(kTick));
  m.attitude_covariance[1] = 5e-10;  // not symmetric
  expectBadField([&] { fromMsg(m, kClock); }, "attitude_covariance");
  m = toMsg(e, kClock.stamp(kTick));
  m.gyro_bias_B.y = kNaN;
  expectBadField([&] { fromMsg(m, kClock); }, "gyro_bias_B");
}

TEST(Conversions, TorqueCommandRoundTrip) {
  TorqueCommand c;
  c.t_s = kClock.time_s(kTick);
  c.mode = Mode::DESATURATION;
  c.T_c_B = Vec3(1e-4, -2e-4, 3e-4);
  c.actuators = ActuatorConfig::kWheelsAndJets;
  c.desaturate = true;
  c.target = PointingTarget::LVLH;
  c.A_TN = someRotation();
  c.error_angle_rad = 0.01;
  c.sunlit = false;
  c.pericenter_crossed = true;
  const TorqueCommand back = fromMsg(toMsg(c, kClock.stamp(kTick)), kClock);
  EXPECT_EQ(back.t_s, c.t_s);
  EXPECT_EQ(back.mode, c.mode);
  EXPECT_EQ(back.T_c_B, c.T_c_B);
  EXPECT_EQ(back.actuators, c.actuators);
  EXPECT_EQ(back.desaturate, c.desaturate);
  EXPECT_EQ(back.target, c.target);
  EXPECT_EQ(back.A_TN, c.A_TN);
  EXPECT_EQ(back.error_angle_rad, c.error_angle_rad);
  EXPECT_EQ(back.sunlit, c.sunlit);
  EXPECT_EQ(back.pericenter_crossed, c.pericenter_crossed);
  c.error_angle_rad = kNaN;  // no target known: NaN travels
  EXPECT_TRUE(std::isnan(fromMsg(toMsg(c, kClock.stamp(kTick)), kClock).error_angle_rad));
  cubesat_adcs::TorqueCommand m = toMsg(c, kClock.stamp(kTick));
  m.mode = 9;
  expectBadField([&] { fromMsg(m, kClock); }, "mode");
  m = toMsg(c, kClock.stamp(kTick));
  m.target = 3;
  expectBadField([&] { fromMsg(m, kClock); }, "target");
  m = toMsg(c, kClock.stamp(kTick));
  m.actuators = 5;
  expectBadField([&] { fromMsg(m, kClock); }, "actuators");
  m = toMsg(c, kClock.stamp(kTick));
  m.error_angle = -0.5;
  expectBadField([&] { fromMsg(m, kClock); }, "error_angle");
}

TEST(Conversions, FaultRequestRoundTrip) {
  Fault f;
  f.kind = FaultKind::GYRO_BIAS_STEP;
  f.start_s = 100.0;
  f.duration_s = 30.0;
  f.bias_rad_s = Vec3(1e-3, 0.0, -1e-3);
  const Fault back = fromMsg(toMsg(f));
  EXPECT_EQ(back.kind, f.kind);
  EXPECT_EQ(back.start_s, f.start_s);
  EXPECT_EQ(back.duration_s, f.duration_s);
  EXPECT_EQ(back.bias_rad_s, f.bias_rad_s);
  Fault forever;
  forever.kind = FaultKind::WHEEL_FAILED;
  forever.unit = 2;
  EXPECT_TRUE(std::isinf(fromMsg(toMsg(forever)).duration_s));  // duration 0: to the end
  cubesat_adcs::InjectFault::Request req = toMsg(f);
  req.kind = 9;
  try {
    fromMsg(req);
    ADD_FAILURE() << "unknown kind accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kind"), std::string::npos);
  }
  req = toMsg(forever);
  req.unit = 7;
  EXPECT_THROW(fromMsg(req), std::invalid_argument);
  const cubesat_adcs::InjectFault::Response yes = faultReply(f);
  EXPECT_TRUE(yes.accepted);
  EXPECT_EQ(yes.start, 100.0);
  EXPECT_EQ(yes.reason, "scheduled: " + f.describe());
  const cubesat_adcs::InjectFault::Response no = faultReply(std::nullopt, "unit: 7");
  EXPECT_FALSE(no.accepted);
  EXPECT_EQ(no.reason, "unit: 7");
}

TEST(Conversions, ModeStatusRoundTrip) {
  const ModeChange c{{Mode::SUN_POINTING, Mode::EARTH_POINTING, 4617.2, "entered eclipse"}, true};
  const cubesat_adcs::ModeStatus m = toMsg(c, kClock);
  EXPECT_EQ(m.header.stamp, kClock.stamp(46172));
  EXPECT_EQ(m.previous_mode, cubesat_adcs::ModeStatus::MODE_SUN_POINTING);
  EXPECT_EQ(m.mode, cubesat_adcs::ModeStatus::MODE_EARTH_POINTING);
  EXPECT_EQ(m.mode_name, "EARTH_POINTING");
  EXPECT_EQ(m.reason, "entered eclipse");
  EXPECT_TRUE(m.commanded);
  const ModeChange back = fromMsg(m, kClock);
  EXPECT_EQ(back.transition.from, c.transition.from);
  EXPECT_EQ(back.transition.to, c.transition.to);
  EXPECT_EQ(back.transition.t_s, kClock.time_s(46172));
  EXPECT_EQ(back.transition.reason, c.transition.reason);
  EXPECT_TRUE(back.commanded);
  auto bad = m;
  bad.mode = 99;
  expectBadField([&] { fromMsg(bad, kClock); }, "mode");
  bad = m;
  bad.previous_mode = 7;
  expectBadField([&] { fromMsg(bad, kClock); }, "previous_mode");
  bad = m;
  bad.header.stamp += ros::Duration(0.05);
  expectBadField([&] { fromMsg(bad, kClock); }, "header.stamp");
}

TEST(Conversions, ModeNamesAreTheRegistrys) {
  // The numbers are tied at compile time (msg_conversions.cpp); the names the core spells
  // (modeName, mode_name of fsw/mode) are those of the registry, names.yaml "modes".
  ASSERT_EQ(names::mode::kNames.size(), static_cast<std::size_t>(kModeCount));
  for (int i = 0; i < kModeCount; ++i) {
    EXPECT_STREQ(modeName(static_cast<Mode>(i)), names::mode::kNames[i]) << "mode " << i;
  }
}

TEST(Conversions, GetStatusDescribesTheModeStage) {
  ModeStage stage(loadOnboardConfig(loadConfigDirectory(ADCS_CONFIG_DIR)),
                  ActuatorConfig::kWheelsAndJets);
  ASSERT_TRUE(stage.command(Mode::SAFE).accepted);
  const cubesat_adcs::GetStatus::Response res = statusMsg(stage, kClock);
  EXPECT_EQ(res.status.previous_mode, cubesat_adcs::ModeStatus::MODE_DETUMBLE_COARSE);
  EXPECT_EQ(res.status.mode, cubesat_adcs::ModeStatus::MODE_SAFE);
  EXPECT_TRUE(res.status.commanded);
  EXPECT_EQ(res.status.header.stamp, kClock.stamp(0));
  EXPECT_EQ(res.ticks, 0u);
  EXPECT_EQ(res.time_in_mode, 0.0);
}

// The diagnostic levels of diagnostic_msgs/DiagnosticStatus (OK 0, WARN 1, ERROR 2).
TEST(Conversions, DiagnosticStatusFromAReport) {
  diagnostic_msgs::DiagnosticStatus d;
  d.name = "gyro: inputs";
  d.values.resize(3);  // stale values of an earlier report are replaced
  StatusReport r(StatusReport::Level::kWarn, "rejected malformed input messages");
  r.add("rejected messages", 2).add("stale", false);
  toMsg(r, d);
  EXPECT_EQ(d.name, "gyro: inputs");
  EXPECT_EQ(d.level, 1);
  EXPECT_EQ(d.message, "rejected malformed input messages");
  ASSERT_EQ(d.values.size(), 2u);
  EXPECT_EQ(d.values[0].key, "rejected messages");
  EXPECT_EQ(d.values[0].value, "2");
  EXPECT_EQ(d.values[1].value, "False");
  toMsg(StatusReport(StatusReport::Level::kOk, "ok"), d);
  EXPECT_EQ(d.level, 0);
  toMsg(StatusReport(StatusReport::Level::kError, "stale"), d);
  EXPECT_EQ(d.level, 2);
}

// README "Bags": full has every topic at every tick, minimal only what the analysis cannot
// do without, default the rest decimated; the handshake waits for every topic but the two
// that only appear once the graph runs.
TEST(RecordPlan, ProfilesHoldWhatTheReadmeSays) {
  const auto plan = [](RecordProfile p) {
    std::map<std::string, RecordRate> m;
    for (const RecordedTopic& t : recordPlan(p)) {
      EXPECT_EQ(t.waited,
                t.name != names::topic::kDiagnostics && t.name != names::topic::kRosoutAgg)
          << t.name;
      m[t.name] = t.rate;
    }
    return m;
  };
  const auto full = plan(RecordProfile::kFull), normal = plan(RecordProfile::kDefault),
             minimal = plan(RecordProfile::kMinimal);
  EXPECT_EQ(full.size(), 19u);
  for (const auto& [name, rate] : full) EXPECT_EQ(rate, RecordRate::kEvery) << name;
  const std::map<std::string, RecordRate> expected_minimal = {
      {names::topic::kTruthState, RecordRate::kEvery},
      {names::topic::kAppliedCommand, RecordRate::kEvery},
      {names::topic::kMode, RecordRate::kEvery},
      {names::topic::kMissionStatus, RecordRate::kEvery}};
  EXPECT_EQ(minimal, expected_minimal);
  EXPECT_EQ(normal.count(names::topic::kClock), 0u);
  EXPECT_EQ(normal.count(names::topic::kTf), 0u);
  EXPECT_EQ(normal.count(names::topic::kGyro), 0u);
  EXPECT_EQ(normal.at(names::topic::kAttitude), RecordRate::kOneHertz);
  EXPECT_EQ(normal.at(names::topic::kAllocation), RecordRate::kOneHertz);
  EXPECT_EQ(normal.at(names::topic::kEstimatorHealth), RecordRate::kOneHertz);
  EXPECT_EQ(normal.at(names::topic::kFaults), RecordRate::kEvery);  // no declaration missed
  EXPECT_EQ(normal.at(names::topic::kDisturbances), RecordRate::kOneHertz);
  EXPECT_EQ(normal.at(names::topic::kDiagnostics), RecordRate::kOnChange);
  EXPECT_EQ(normal.at(names::topic::kTruthState), RecordRate::kEvery);
  EXPECT_EQ(normal.at(names::topic::kTfStatic), RecordRate::kEvery);
}

Mat3 rotationOf(const geometry_msgs::TransformStamped& t) {
  const auto& q = t.transform.rotation;
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
}

Vec3 originOf(const geometry_msgs::TransformStamped& t) {
  return Vec3(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
}

// tf's convention: a transform parent <- child maps child coordinates into the parent's,
// p_parent = R p_child + origin, so R is the child's DCM from the parent transposed
// (A_BN^T for the body). Checked against the core DCMs (frames.h) of one state.
TEST(Conversions, FramesFollowTfConventions) {
  TruthSample t;
  t.tick = kTick;
  t.state.A_BN = someRotation();
  t.environment.orbit.r_N = Vec3(6.9e6, 1.0e5, -2.0e5);
  t.environment.orbit.v_N = Vec3(100.0, 7.5e3, 1.0e3);
  t.environment.sun_dir_N = Vec3(0.2, 0.9, 0.4).normalized();
  t.environment.gmst_rad = 1.234;
  const auto frames = frameTransforms(t, kClock.stamp(kTick));
  ASSERT_EQ(frames.size(), 4u);
  const Mat3 L = A_LN(t.environment.orbit.r_N, t.environment.orbit.v_N);
  const std::vector<std::pair<std::string, Mat3>> expected = {
      {names::frame::kEcef, A_EN(t.environment.gmst_rad)},
      {names::frame::kLvlh, L},
      {names::frame::kSun, A_SN(t.environment.sun_dir_N, L.row(1).transpose())},
      {names::frame::kBody, t.state.A_BN}};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].header.frame_id, names::frame::kEci);
    EXPECT_EQ(frames[i].child_frame_id, expected[i].first);
    EXPECT_EQ(frames[i].header.stamp, kClock.stamp(kTick));
    EXPECT_LT((rotationOf(frames[i]) - expected[i].second.transpose()).norm(), 1e-12)
        << expected[i].first;
    const Vec3 origin = i == 0 ? Vec3::Zero() : t.environment.orbit.r_N;
    EXPECT_EQ(originOf(frames[i]), origin) << expected[i].first;
  }

  // The fixed frames: star tracker p_B = A_BS p_S; a jet's x axis along its thrust at its
  // position; a wheel's x axis along its spin axis (config/actuators.yaml, sensors.yaml).
  const PlantConfig plant = loadPlantConfig(loadConfigDirectory(ADCS_CONFIG_DIR));
  const auto fixed = staticFrameTransforms(plant, kClock.stamp(0));
  ASSERT_EQ(fixed.size(), 9u);
  EXPECT_EQ(fixed[0].child_frame_id, names::frame::kStarTracker);
  EXPECT_LT((rotationOf(fixed[0]) - plant.star_tracker.A_BS).norm(), 1e-12);
  for (std::size_t j = 0; j < 4; ++j) {
    const auto& jet = fixed[1 + 2 * j];
    const auto& wheel = fixed[2 + 2 * j];
    EXPECT_EQ(jet.header.frame_id, names::frame::kBody);
    EXPECT_EQ(jet.child_frame_id, names::frame::kJetPrefix + std::to_string(j + 1));
    EXPECT_LT((rotationOf(jet).col(0) - plant.jets.direction_B[j].normalized()).norm(), 1e-12);
    EXPECT_LT((originOf(jet) - plant.jets.position_B[j]).norm(), 1e-15);
    EXPECT_EQ(wheel.child_frame_id, names::frame::kWheelPrefix + std::to_string(j + 1));
    const Vec3 axis = plant.wheels.A_rw.col(static_cast<int>(j)).normalized();
    EXPECT_LT((rotationOf(wheel).col(0) - axis).norm(), 1e-12);
    EXPECT_LT(std::abs(rotationOf(wheel).determinant() - 1.0), 1e-12);
  }
}

TEST(Conversions, EstimatedBodyFrameSitsAtTheOnboardPosition) {
  AttitudeEstimate e;
  e.A_BN = someRotation();
  const Vec3 r_N(6.9e6, 1.0e5, -2.0e5);
  const auto tf = estimateTransform(e, r_N, kClock.stamp(kTick));
  EXPECT_EQ(tf.header.frame_id, names::frame::kEci);
  EXPECT_EQ(tf.child_frame_id, names::frame::kBodyEstimate);
  EXPECT_LT((rotationOf(tf) - e.A_BN.transpose()).norm(), 1e-12);  // as body's (above)
  EXPECT_EQ(originOf(tf), r_N);
}

TEST(Conversions, MissionStatusCarriesTheRunStatus) {
  RunStatus r;
  r.state = RunState::kAborted;
  r.reason = "why";
  r.ticks_done = 7;
  r.ticks_total = 9;
  r.commands_held = 1;
  r.commands_rejected = 2;
  r.commands_untrusted = 3;
  r.commands_late = 4;
  r.realtime_factor = 12.5;
  auto m = toMsg(r, kClock.stamp(kTick));
  EXPECT_EQ(m.state, cubesat_adcs::MissionStatus::ABORTED);
  EXPECT_EQ(m.header.stamp, kClock.stamp(kTick));
  EXPECT_EQ(m.reason, "why");
  EXPECT_EQ(m.ticks_done, 7u);
  EXPECT_EQ(m.ticks_total, 9u);
  EXPECT_EQ(m.commands_held, 1u);
  EXPECT_EQ(m.commands_rejected, 2u);
  EXPECT_EQ(m.commands_untrusted, 3u);
  EXPECT_EQ(m.commands_late, 4u);
  EXPECT_EQ(m.realtime_factor, 12.5);
  EXPECT_EQ(m.jitter_p99_us, 0.0);  // unpaced: no pacing fields
  PacingReport p;
  p.jitter_p50_us = 1.0;
  p.jitter_p99_us = 2.0;
  p.jitter_max_us = 3.0;
  p.ticks_started_late = 5;
  p.degraded = true;
  p.degraded_reason = "late";
  r.pacing = p;
  m = toMsg(r, kClock.stamp(kTick));
  EXPECT_EQ(m.jitter_p50_us, 1.0);
  EXPECT_EQ(m.jitter_p99_us, 2.0);
  EXPECT_EQ(m.jitter_max_us, 3.0);
  EXPECT_EQ(m.ticks_started_late, 5u);
  EXPECT_TRUE(m.degraded);
  EXPECT_EQ(m.degraded_reason, "late");
  EXPECT_EQ(clockMsg(kClock.stamp(kTick)).clock, kClock.stamp(kTick));
  r.recorded = true;
  r.ticks_recorded = 6;
  r.record_wait_s = 0.25;
  m = toMsg(r, kClock.stamp(kTick));
  EXPECT_TRUE(m.recorded);
  EXPECT_EQ(m.ticks_recorded, 6u);
  EXPECT_EQ(m.record_wait_s, 0.25);
}

TEST(Conversions, RecorderStatusCarriesTheLedger) {
  const std::string state = resolved(names::topic::kTruthState),
                    applied = resolved(names::topic::kAppliedCommand),
                    command = resolved(names::topic::kActuatorCommand);
  RecordLedger ledger(state, applied, 50, 10);
  ledger.arrived(state, 0, true);
  ledger.arrived(state, 1, true);
  ledger.arrived(applied, 0, true);
  ledger.refused(command);
  auto m = toMsg(ledger, 50, "/tmp/m.bag", kClock);
  EXPECT_EQ(m.state, cubesat_adcs::RecorderStatus::RECORDING);
  EXPECT_EQ(m.recorded_through, 1);
  EXPECT_EQ(m.header.stamp, kClock.stamp(1));
  EXPECT_EQ(m.final_tick, 50);
  EXPECT_EQ(m.bag, "/tmp/m.bag");
  EXPECT_EQ(m.messages_written, 3u);
  EXPECT_EQ(m.messages_refused, 1u);
  ASSERT_EQ(m.topics.size(), 3u);  // sorted by name
  EXPECT_EQ(m.topics[0], command);
  EXPECT_EQ(m.refused[0], 1u);
  EXPECT_EQ(m.written[2], 2u);  // /sim/state
  const RecordProgress p = fromMsg(m);
  EXPECT_EQ(p.state, RecordState::kRecording);
  EXPECT_EQ(p.through, 1);
  ledger.fail("cannot write the bag /tmp/m.bag: disk full");
  m = toMsg(ledger, 50, "/tmp/m.bag", kClock);
  EXPECT_EQ(m.state, cubesat_adcs::RecorderStatus::FAILED);
  EXPECT_EQ(fromMsg(m).reason, "cannot write the bag /tmp/m.bag: disk full");
  // Malformed: each names its field.
  auto bad = m;
  bad.state = 7;
  expectBadField([&] { fromMsg(bad); }, "state");
  bad = m;
  bad.recorded_through = 51;
  expectBadField([&] { fromMsg(bad); }, "recorded_through");
  bad = m;
  bad.recorded_through = -2;
  expectBadField([&] { fromMsg(bad); }, "recorded_through");
  bad = m;
  bad.written.pop_back();
  expectBadField([&] { fromMsg(bad); }, "arrays of different sizes");
}

TEST(Conversions, MetadataDescribesTheRun) {
  const MapParamSource params = loadConfigDirectory(ADCS_CONFIG_DIR);
  const PlantConfig plant = loadPlantConfig(params);
  const auto m = metadataMsg(plant, params, "jets", "v1", kClock.stamp(0));
  EXPECT_EQ(m.software_version, "v1");
  EXPECT_EQ(m.actuators, "jets");
  EXPECT_EQ(m.epoch_utc, plant.epoch_utc);
  EXPECT_EQ(m.control_period, plant.control_period_s);
  EXPECT_EQ(m.orbit_period, plant.orbitPeriod_s());
  EXPECT_EQ(m.seed, plant.mission.seed);
  EXPECT_NE(m.plant_config_yaml.find("mission"), std::string::npos);
  EXPECT_NE(m.onboard_config_yaml.find("estimator"), std::string::npos);
  // config/ has no plant/ or onboard/ override: both sides see the nominal values.
  EXPECT_EQ(m.plant_config_yaml, m.onboard_config_yaml);
}

TEST(Conversions, HeaderStampOfASerializedMessage) {
  cubesat_adcs::WheelMeasurement w = toMsg(WheelMeasurement{}, kClock.stamp(kTick));
  topic_tools::ShapeShifter shifter;
  std::vector<std::uint8_t> buf(ros::serialization::serializationLength(w));
  ros::serialization::OStream out(buf.data(), static_cast<std::uint32_t>(buf.size()));
  ros::serialization::serialize(out, w);
  ros::serialization::IStream in(buf.data(), static_cast<std::uint32_t>(buf.size()));
  shifter.read(in);
  EXPECT_EQ(headerStamp(shifter), kClock.stamp(kTick));
  EXPECT_EQ(headerStamp(topic_tools::ShapeShifter()), ros::Time());  // empty: no header
}

TEST(TickClockTest, StampsAreOnTheGrid) {
  EXPECT_EQ(kClock.tickOf(kClock.stamp(kTick)), kTick);
  EXPECT_EQ(kClock.stamp(0).toNSec(), 1727009040ULL * 1000000000ULL);
  expectBadField([&] { kClock.tickOf(kClock.stamp(1) + ros::Duration(1e-3)); }, "header.stamp");
  expectBadField([&] { kClock.tickOf(ros::Time(1000.0)); }, "header.stamp");
}

// ---- estimator health
TEST(Conversions, EstimatorHealthRoundTrip) {
  EstimatorHealth h;
  h.t_s = kClock.time_s(kTick);
  h.type = EstimatorType::kMekf;
  h.attitude_source = AttitudeSource::GYRO_PROPAGATION;
  h.star_sample_tested = true;
  h.nis = 31.5;
  h.nis_threshold = 27.86;
  h.window_mean_nis = 6.1;
  h.window_mean_bound = 8.9;
  h.window_fill = 50;
  h.accepted_samples = 123456;
  h.rejected_samples = 7;
  h.bias_change_events = 2;
  h.rejected_fixes = 1;
  const cubesat_adcs::EstimatorHealth m = toMsg(h, kClock.stamp(kTick));
  EXPECT_EQ(m.header.stamp, kClock.stamp(kTick));
  EXPECT_EQ(m.header.frame_id, names::frame::kEci);
  EXPECT_EQ(m.estimator_type, cubesat_adcs::EstimatorHealth::TYPE_MEKF);
  EXPECT_EQ(m.source, cubesat_adcs::AttitudeEstimate::SOURCE_GYRO_PROPAGATION);
  const EstimatorHealth back = fromMsg(m, kClock);
  EXPECT_EQ(back.t_s, h.t_s);
  EXPECT_EQ(back.type, h.type);
  EXPECT_EQ(back.attitude_source, h.attitude_source);
  EXPECT_EQ(back.star_sample_tested, h.star_sample_tested);
  EXPECT_EQ(back.nis, h.nis);
  EXPECT_EQ(back.nis_threshold, h.nis_threshold);
  EXPECT_EQ(back.window_mean_nis, h.window_mean_nis);
  EXPECT_EQ(back.window_mean_bound, h.window_mean_bound);
  EXPECT_EQ(back.window_fill, h.window_fill);
  EXPECT_EQ(back.accepted_samples, h.accepted_samples);
  EXPECT_EQ(back.rejected_samples, h.rejected_samples);
  EXPECT_EQ(back.bias_change_events, h.bias_change_events);
  EXPECT_EQ(back.rejected_fixes, h.rejected_fixes);

  cubesat_adcs::EstimatorHealth bad = m;
  bad.estimator_type = 2;
  expectBadField([&] { fromMsg(bad, kClock); }, "estimator_type");
  bad = m;
  bad.source = 3;
  expectBadField([&] { fromMsg(bad, kClock); }, "source");
  bad = m;
  bad.nis = kNaN;
  expectBadField([&] { fromMsg(bad, kClock); }, "nis");
  bad = m;
  bad.nis_threshold = -1.0;
  expectBadField([&] { fromMsg(bad, kClock); }, "nis_threshold");
  bad = m;
  bad.window_fill = kMaxChangeWindowSamples + 1;
  expectBadField([&] { fromMsg(bad, kClock); }, "window_fill");
  bad = m;
  bad.header.stamp = kClock.stamp(kTick) + ros::Duration(0.05);  // off the tick grid
  EXPECT_THROW(fromMsg(bad, kClock), BadMessage);
}

}  // namespace
}  // namespace adcs::bridge
