// Unit tests of the sensor models: STIM300 gyro (report eq. 7) and Terma T1 star tracker
// (report eqs. 8-11), with the docs/model.md "Sensors" parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/common/random.h"
#include "cubesat_adcs/core/plant/gyro.h"
#include "cubesat_adcs/core/plant/star_tracker.h"

namespace adcs {
namespace {

// docs/model.md "Sensors" / report tables 4-5: the values of config/sensors.yaml.
constexpr double kArw_deg_sqrt_h = 0.15;
constexpr double kRrw_deg_h_sqrt_h = 0.3;
constexpr double kBias0_deg_h = 1.0;
constexpr double kAccuracy_deg = 0.0027778;
constexpr double kEarthRadius_m = 6378137.0;  // R = 6378.137 km, docs/model.md "Orbit"
// Hand conversions: 1 deg/sqrt(h) = (pi/180)/60 rad/sqrt(s); 1 deg/h/sqrt(h) =
// (pi/180)/(3600*60) rad/s/sqrt(s); 1 deg/h = (pi/180)/3600 rad/s.
const double kArw_rad_sqrt_s = kArw_deg_sqrt_h * (kPi / 180.0) / 60.0;
const double kRrw_rad_s_sqrt_s = kRrw_deg_h_sqrt_h * (kPi / 180.0) / (3600.0 * 60.0);
const double kBias0_rad_s = kBias0_deg_h * (kPi / 180.0) / 3600.0;
const Vec3 kR_N_m(6878137.0, 0.0, 0.0);  // a point of the docs/model.md orbit (perigee) [m]

// The content of config/sensors.yaml, flattened as a YAML/ROS source would deliver it.
MapParamSource sensorSource() {
  MapParamSource s;
  s.set("sensors/gyro/sample_rate_hz", 10.0);
  s.set("sensors/gyro/arw_deg_sqrt_h", kArw_deg_sqrt_h);
  s.set("sensors/gyro/rrw_deg_h_sqrt_h", kRrw_deg_h_sqrt_h);
  s.set("sensors/gyro/initial_bias_deg_h", std::vector<double>{1.0, 1.0, 1.0});
  s.set("sensors/star_tracker/rate_hz", 10.0);
  s.set("sensors/star_tracker/stars_per_sample", 3.0);
  s.set("sensors/star_tracker/fov_deg", 20.0);
  s.set("sensors/star_tracker/accuracy_deg", kAccuracy_deg);
  s.set("sensors/star_tracker/a_b_s", std::vector<double>{0, 1, 0, -1, 0, 0, 0, 0, 1});
  s.set("sensors/star_tracker/sun_exclusion_half_angle_deg", 10.0);
  s.set("sensors/star_tracker/earth_limb_exclusion", false);
  s.set("sensors/star_tracker/earth_limb_margin_deg", 10.0);
  return s;
}

GyroParams defaultGyro() {
  const MapParamSource s = sensorSource();
  return loadGyroParams(ParamReader(s, "sensors"));
}

StarTrackerParams defaultStarTracker() {
  const MapParamSource s = sensorSource();
  return loadStarTrackerParams(ParamReader(s, "sensors"), kEarthRadius_m);
}

template <typename F>
void expectConfigErrorNaming(F f, const std::string& key) {
  try {
    f();
    ADD_FAILURE() << "expected ConfigError naming " << key;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

Mat3 randomRotation(NormalSource& n) {
  const double w = n.normal(), x = n.normal(), y = n.normal(), z = n.normal();
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

double angleBetween(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Overlapping Allan deviation at cluster size m of rate samples y with period ts:
// theta_k = ts sum y, AVAR = sum (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2 / (2 tau^2 (N-2m)).
double allanDeviation(const std::vector<double>& y, double ts, int m) {
  std::vector<double> theta(y.size() + 1, 0.0);
  for (std::size_t k = 0; k < y.size(); ++k) theta[k + 1] = theta[k] + ts * y[k];
  const double tau = m * ts;
  const std::size_t n = theta.size();
  double sum = 0.0;
  for (std::size_t k = 0; k + 2 * m < n; ++k) {
    const double d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
    sum += d * d;
  }
  return std::sqrt(sum / (2.0 * tau * tau * static_cast<double>(n - 2 * m)));
}

// ---------------------------------------------------------------------------- gyro

TEST(Gyro, LoaderConvertsDatasheetUnits) {
  const GyroParams p = defaultGyro();
  EXPECT_DOUBLE_EQ(p.sample_rate_hz, 10.0);
  EXPECT_NEAR(p.arw_rad_sqrt_s, kArw_rad_sqrt_s, 1e-20);      // 4.3633e-5 rad/sqrt(s)
  EXPECT_NEAR(p.rrw_rad_s_sqrt_s, kRrw_rad_s_sqrt_s, 1e-23);  // 2.4241e-8 rad/s/sqrt(s)
  EXPECT_LE((p.initial_bias_rad_s - Vec3::Constant(kBias0_rad_s)).norm(), 1e-20);
  EXPECT_NEAR(p.arw_rad_sqrt_s, 4.36332e-5, 1e-10);
  EXPECT_NEAR(kBias0_rad_s, 4.84814e-6, 1e-11);
}

TEST(Gyro, NoiselessGyroReturnsTruthPlusInitialBias) {
  GyroParams p = defaultGyro();
  p.arw_rad_sqrt_s = 0.0;
  p.rrw_rad_s_sqrt_s = 0.0;
  GyroModel gyro(p, 7);
  const Vec3 w(0.1, -0.2, 0.3);
  // Report eq. (7) with n = 0 and a frozen bias: w_gyro = w + b(0) = w + [1,1,1] deg/h.
  EXPECT_LE((gyro.bias_rad_s() - Vec3::Constant(kBias0_rad_s)).norm(), 1e-20);
  for (int k = 0; k < 5; ++k) {
    EXPECT_LE((gyro.sample(w) - (w + Vec3::Constant(kBias0_rad_s))).norm(), 1e-17);
  }
  EXPECT_DOUBLE_EQ(gyro.samplePeriod_s(), 0.1);
  // Fault hook: the step appears in the next sample.
  gyro.addBiasStep(Vec3(1e-3, 0.0, -1e-3));
  EXPECT_LE((gyro.sample(w) - (w + Vec3::Constant(kBias0_rad_s) + Vec3(1e-3, 0.0, -1e-3))).norm(),
            1e-17);
}

TEST(Gyro, WhiteNoiseAndBiasIncrementsMatchConfiguredDensities) {
  GyroParams p = defaultGyro();
  p.sample_rate_hz = 100.0;
  GyroModel gyro(p, 2024);
  const double ts = gyro.samplePeriod_s();
  constexpr int kN = 200000;
  double sum_n2 = 0.0, sum_db = 0.0, sum_db2 = 0.0;
  const Vec3 w(0.01, 0.02, -0.03);
  for (int k = 0; k < kN; ++k) {
    const Vec3 b = gyro.bias_rad_s();
    const Vec3 n = gyro.sample(w) - w - b;  // eq. (7): the white part alone
    const Vec3 db = gyro.bias_rad_s() - b;  // one random-walk step
    sum_n2 += n.squaredNorm();
    sum_db += db.sum();
    sum_db2 += db.squaredNorm();
  }
  const double count = 3.0 * kN;
  // docs/model.md "Sensors": sigma_n = ARW / sqrt(t_s), sigma_db = RRW sqrt(t_s). Sample std of
  // 6e5 normals has a relative spread 1/sqrt(2 * 6e5) = 0.09 %, so 2 % / 5 % cannot be
  // missed by chance.
  const double sigma_n = std::sqrt(sum_n2 / count);
  const double sigma_db = std::sqrt(sum_db2 / count);
  EXPECT_NEAR(sigma_n / (kArw_rad_sqrt_s / std::sqrt(ts)), 1.0, 0.02) << sigma_n;
  EXPECT_NEAR(sigma_db / (kRrw_rad_s_sqrt_s * std::sqrt(ts)), 1.0, 0.05) << sigma_db;
  EXPECT_LE(std::abs(sum_db / count), 5.0 * kRrw_rad_s_sqrt_s * std::sqrt(ts / count));
}

TEST(Gyro, AllanDeviationAtOneSecondMatchesArw) {
  GyroParams p = defaultGyro();
  p.sample_rate_hz = 100.0;
  GyroModel gyro(p, 99);
  constexpr int kN = 200000;  // 2000 s at 100 Hz
  std::vector<std::vector<double>> y(3, std::vector<double>(kN));
  for (int k = 0; k < kN; ++k) {
    const Vec3 s = gyro.sample(Vec3::Zero());
    for (int a = 0; a < 3; ++a) y[a][k] = s(a);
  }
  const double tau = 1.0;
  // White rate noise gives AVAR = ARW^2 / tau, a rate random walk RRW^2 tau / 3 (IEEE Std
  // 952 closed forms); the constant b(0) drops out of the second difference.
  const double expected = std::sqrt(kArw_rad_sqrt_s * kArw_rad_sqrt_s / tau +
                                    kRrw_rad_s_sqrt_s * kRrw_rad_s_sqrt_s * tau / 3.0);
  for (int a = 0; a < 3; ++a) {
    const double adev = allanDeviation(y[a], gyro.samplePeriod_s(), 100);
    EXPECT_NEAR(adev / expected, 1.0, 0.10) << "axis " << a << " adev " << adev;
  }
}

TEST(Gyro, SampleRateLimits) {
  GyroParams p = defaultGyro();
  for (double ok : {1.0, 10.0, 2000.0}) {
    p.sample_rate_hz = ok;
    EXPECT_NO_THROW(GyroModel(p, 1)) << ok;
  }
  for (double bad : {0.0, 0.5, 2001.0, -10.0, std::nan("")}) {
    p.sample_rate_hz = bad;
    EXPECT_THROW(GyroModel(p, 1), std::invalid_argument) << bad;
  }
  p = defaultGyro();
  p.arw_rad_sqrt_s = -1.0;
  EXPECT_THROW(GyroModel(p, 1), std::invalid_argument);
  MapParamSource s = sensorSource();
  s.set("sensors/gyro/sample_rate_hz", 2001.0);
  expectConfigErrorNaming([&] { loadGyroParams(ParamReader(s, "sensors")); },
                          "sensors/gyro/sample_rate_hz");
  s = sensorSource();
  s.set("sensors/gyro/sample_rate_hz", 2000.0);
  EXPECT_DOUBLE_EQ(loadGyroParams(ParamReader(s, "sensors")).sample_rate_hz, 2000.0);
  s.set("sensors/gyro/arw_deg_sqrt_h", -0.1);
  expectConfigErrorNaming([&] { loadGyroParams(ParamReader(s, "sensors")); },
                          "sensors/gyro/arw_deg_sqrt_h");
  GyroModel gyro(defaultGyro(), 1);
  EXPECT_THROW(gyro.sample(Vec3(std::nan(""), 0, 0)), std::invalid_argument);
}

TEST(Gyro, SeedsAreReproducibleAndDistinct) {
  GyroModel a(defaultGyro(), 5), b(defaultGyro(), 5), c(defaultGyro(), 6);
  const Vec3 w(0.0, 0.1, 0.0);
  bool differs = false;
  for (int k = 0; k < 10; ++k) {
    const Vec3 ya = a.sample(w), yb = b.sample(w), yc = c.sample(w);
    EXPECT_EQ(ya, yb);
    differs = differs || ya != yc;
  }
  EXPECT_TRUE(differs);
}

// -------------------------------------------------------------------- star tracker

TEST(StarTracker, LoaderConvertsUnitsAndMountsBoresightOnMinusY) {
  const StarTrackerParams p = defaultStarTracker();
  EXPECT_NEAR(p.fov_half_angle_rad, 10.0 * kPi / 180.0, 1e-15);  // table 5: 20 deg circular
  EXPECT_NEAR(p.sigma_rad, kAccuracy_deg * kPi / 180.0, 1e-18);
  EXPECT_NEAR(p.sun_exclusion_half_angle_rad, 10.0 * kPi / 180.0, 1e-15);
  EXPECT_FALSE(p.earth_limb_exclusion);
  EXPECT_DOUBLE_EQ(p.earth_radius_m, 6378137.0);
  const StarTrackerModel st(p, 1);
  // Eq. (8): A_B/S [1,0,0] = [0,-1,0] (docs/model.md "Frames": boresight is body -y).
  EXPECT_LE((st.boresight_B() - Vec3(0.0, -1.0, 0.0)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(st.samplePeriod_s(), 0.1);
}

TEST(StarTracker, StarsLieInsideTheFovConeAroundTheTrueBoresight) {
  StarTrackerModel st(defaultStarTracker(), 11);
  NormalSource rnd(makeGenerator(3, "test"));
  const double half_fov = 10.0 * kDegToRad;  // report table 5
  double max_alpha = 0.0;
  for (int k = 0; k < 500; ++k) {
    const Mat3 A = randomRotation(rnd);
    const Vec3 bore_N = A.transpose() * Vec3(0.0, -1.0, 0.0);
    // Sun opposite the boresight: never excluded.
    const StarTrackerMeasurement m = st.measure(A, -bore_N, kR_N_m);
    ASSERT_TRUE(m.valid);
    for (int i = 0; i < kStarsPerSample; ++i) {
      EXPECT_NEAR(m.v_N[i].norm(), 1.0, 1e-14);
      EXPECT_NEAR(m.s_B[i].norm(), 1.0, 1e-14);
      const double alpha = angleBetween(m.v_N[i], bore_N);
      EXPECT_LE(alpha, half_fov + 1e-12);
      max_alpha = std::max(max_alpha, alpha);
    }
  }
  // alpha ~ U[0, FOV/2]: among 1500 stars the largest is within 0.1 deg of the edge
  // with probability 1 - (0.99)^1500 > 0.9999999.
  EXPECT_GT(max_alpha, half_fov - 0.1 * kDegToRad);
}

TEST(StarTracker, NoiselessBodyVectorsAreTheTrueAttitudeTimesCatalogue) {
  StarTrackerParams p = defaultStarTracker();
  p.sigma_rad = 0.0;
  StarTrackerModel st(p, 12);
  NormalSource rnd(makeGenerator(4, "test"));
  for (int k = 0; k < 200; ++k) {
    const Mat3 A = randomRotation(rnd);
    const StarTrackerMeasurement m = st.measure(A, A.transpose() * Vec3(0, 1, 0), kR_N_m);
    ASSERT_TRUE(m.valid);
    // Eqs. (10)-(11) with A_err = I: s_B = A_BS v_S = A_BN v_N, to the rounding of two 3x3
    // products and a normalisation (a few ulps).
    for (int i = 0; i < kStarsPerSample; ++i) EXPECT_LE((m.s_B[i] - A * m.v_N[i]).norm(), 4e-15);
  }
}

TEST(StarTracker, NoisyStarErrorMatchesAccuracy) {
  const StarTrackerParams p = defaultStarTracker();
  StarTrackerModel st(p, 13);
  const Mat3 A = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  double sum2 = 0.0;
  int count = 0;
  for (int k = 0; k < 5000; ++k) {
    const StarTrackerMeasurement m = st.measure(A, A.transpose() * Vec3(0, 1, 0), kR_N_m);
    for (int i = 0; i < kStarsPerSample; ++i) {
      const double e = angleBetween(m.s_B[i], A * m.v_N[i]);
      sum2 += e * e;
      ++count;
    }
  }
  // Eq. (11): s - v = phi x v to first order with phi ~ N(0, sigma^2 I): two perpendicular
  // components, E[angle^2] = 2 sigma^2. 15000 draws of a chi^2_2 -> 0.8 % spread of rms.
  const double rms = std::sqrt(sum2 / count);
  EXPECT_NEAR(rms / (std::sqrt(2.0) * p.sigma_rad), 1.0, 0.05) << rms * kRadToDeg * 3600 << "\"";
}

TEST(StarTracker, SunExclusionBoundary) {
  StarTrackerModel st(defaultStarTracker(), 14);
  const Mat3 A = Eigen::AngleAxisd(-1.1, Vec3(0.3, -1, 2).normalized()).toRotationMatrix();
  const Vec3 bore_B(0.0, -1.0, 0.0);
  for (double azimuth_deg : {0.0, 77.0, 190.0, 300.0}) {
    // An axis perpendicular to the boresight, turned by the azimuth about it.
    const Vec3 perp = Eigen::AngleAxisd(azimuth_deg * kDegToRad, bore_B) * Vec3(1.0, 0.0, 0.0);
    for (double angle_deg : {0.0, 5.0, 9.99, 10.01, 30.0, 180.0}) {
      const Vec3 sun_B = Eigen::AngleAxisd(angle_deg * kDegToRad, perp) * bore_B;
      const StarTrackerMeasurement m = st.measure(A, 1.5e11 * (A.transpose() * sun_B), kR_N_m);
      // docs/model.md "Sensors": blinded while the Sun-boresight angle is below 10 deg.
      const bool inside = angle_deg < 10.0;
      EXPECT_EQ(m.sun_in_fov, inside) << azimuth_deg << " " << angle_deg;
      EXPECT_EQ(m.valid, !inside) << azimuth_deg << " " << angle_deg;
      if (inside) {
        for (int i = 0; i < kStarsPerSample; ++i) {
          EXPECT_EQ(m.v_N[i], Vec3::Zero());
          EXPECT_EQ(m.s_B[i], Vec3::Zero());
        }
      }
    }
  }
}

TEST(StarTracker, EarthLimbExclusionIsOptional) {
  StarTrackerParams p = defaultStarTracker();
  const Mat3 A = Mat3::Identity();
  const Vec3 bore_B(0.0, -1.0, 0.0);
  const Vec3 sun_N(0.0, 1.0, 0.0);  // opposite the boresight
  // Earth angular radius asin(R/r) + margin, r = 6878.137 km: 68.03 + 10 deg.
  const double limit = std::asin(6378.137 / 6878.137) + 10.0 * kDegToRad;
  for (double delta_deg : {-0.01, 0.01}) {
    const Vec3 earth_B = Eigen::AngleAxisd(limit + delta_deg * kDegToRad, Vec3(0, 0, 1)) * bore_B;
    const Vec3 r_N = -6878137.0 * (A.transpose() * earth_B);
    const bool inside = delta_deg < 0.0;
    p.earth_limb_exclusion = false;
    StarTrackerModel off(p, 15);
    const StarTrackerMeasurement m_off = off.measure(A, sun_N, r_N);
    EXPECT_EQ(m_off.earth_in_fov, inside);
    EXPECT_TRUE(m_off.valid);  // off by default (docs/model.md "Sensors")
    p.earth_limb_exclusion = true;
    StarTrackerModel on(p, 15);
    const StarTrackerMeasurement m_on = on.measure(A, sun_N, r_N);
    EXPECT_EQ(m_on.earth_in_fov, inside);
    EXPECT_EQ(m_on.valid, !inside);
  }
}

TEST(StarTracker, BlackoutAndRandomStreamIndependentOfValidity) {
  StarTrackerModel a(defaultStarTracker(), 21), b(defaultStarTracker(), 21);
  const Mat3 A = Mat3::Identity();
  const Vec3 sun_away(0.0, 1.0, 0.0);
  b.setBlackout(true);
  EXPECT_FALSE(b.measure(A, sun_away, kR_N_m).valid);
  EXPECT_FALSE(b.measure(A, Vec3(0.0, -1.0, 0.0), kR_N_m).valid);
  b.setBlackout(false);
  a.measure(A, sun_away, kR_N_m);
  a.measure(A, sun_away, kR_N_m);
  // Both models have drawn two samples, so the third is the same star set.
  const StarTrackerMeasurement ma = a.measure(A, sun_away, kR_N_m);
  const StarTrackerMeasurement mb = b.measure(A, sun_away, kR_N_m);
  ASSERT_TRUE(mb.valid);
  for (int i = 0; i < kStarsPerSample; ++i) {
    EXPECT_EQ(ma.v_N[i], mb.v_N[i]);
    EXPECT_EQ(ma.s_B[i], mb.s_B[i]);
  }
}

TEST(StarTracker, SeedsAreReproducibleAndDistinct) {
  StarTrackerModel a(defaultStarTracker(), 31), b(defaultStarTracker(), 31),
      c(defaultStarTracker(), 32);
  const Mat3 A = Mat3::Identity();
  const Vec3 sun(0.0, 1.0, 0.0);
  for (int k = 0; k < 5; ++k) {
    const StarTrackerMeasurement ma = a.measure(A, sun, kR_N_m);
    const StarTrackerMeasurement mb = b.measure(A, sun, kR_N_m);
    const StarTrackerMeasurement mc = c.measure(A, sun, kR_N_m);
    for (int i = 0; i < kStarsPerSample; ++i) {
      EXPECT_EQ(ma.v_N[i], mb.v_N[i]);
      EXPECT_EQ(ma.s_B[i], mb.s_B[i]);
      EXPECT_NE(ma.v_N[i], mc.v_N[i]);
    }
  }
}

TEST(StarTracker, RejectsInvalidParametersAndInputs) {
  StarTrackerParams p = defaultStarTracker();
  p.A_BS(0, 1) = -p.A_BS(0, 1);  // a reflection
  EXPECT_THROW(StarTrackerModel(p, 1), std::invalid_argument);
  p = defaultStarTracker();
  p.sigma_rad = -1e-6;
  EXPECT_THROW(StarTrackerModel(p, 1), std::invalid_argument);
  p = defaultStarTracker();
  p.fov_half_angle_rad = 0.0;
  EXPECT_THROW(StarTrackerModel(p, 1), std::invalid_argument);
  p = defaultStarTracker();
  p.rate_hz = 11.0;
  EXPECT_THROW(StarTrackerModel(p, 1), std::invalid_argument);

  MapParamSource s = sensorSource();
  s.set("sensors/star_tracker/stars_per_sample", 4.0);
  expectConfigErrorNaming([&] { loadStarTrackerParams(ParamReader(s, "sensors"), kEarthRadius_m); },
                          "sensors/star_tracker/stars_per_sample");
  s = sensorSource();
  s.set("sensors/star_tracker/a_b_s", std::vector<double>{0, 1, 0, 1, 0, 0, 0, 0, 1});
  expectConfigErrorNaming([&] { loadStarTrackerParams(ParamReader(s, "sensors"), kEarthRadius_m); },
                          "sensors/star_tracker/a_b_s");
  s = sensorSource();
  s.set("sensors/star_tracker/rate_hz", 20.0);
  expectConfigErrorNaming([&] { loadStarTrackerParams(ParamReader(s, "sensors"), kEarthRadius_m); },
                          "sensors/star_tracker/rate_hz");
  s = sensorSource();
  s.erase("sensors/star_tracker/fov_deg");
  expectConfigErrorNaming([&] { loadStarTrackerParams(ParamReader(s, "sensors"), kEarthRadius_m); },
                          "sensors/star_tracker/fov_deg");

  StarTrackerModel st(defaultStarTracker(), 1);
  const Mat3 A = Mat3::Identity();
  EXPECT_THROW(st.measure(A, Vec3::Zero(), kR_N_m), std::invalid_argument);
  EXPECT_THROW(st.measure(A, Vec3(0, 1, 0), Vec3(1000.0, 0, 0)), std::invalid_argument);
  EXPECT_THROW(st.measure(Mat3::Constant(std::nan("")), Vec3(0, 1, 0), kR_N_m),
               std::invalid_argument);
}

}  // namespace
}  // namespace adcs
