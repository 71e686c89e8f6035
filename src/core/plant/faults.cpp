#include "cubesat_adcs/core/plant/faults.h"

#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace adcs {

namespace {

struct KindName {
  FaultKind kind;
  const char* name;
};

constexpr std::array<KindName, 5> kKinds{
    {{FaultKind::JET_STUCK_OFF, "jet_stuck_off"},
     {FaultKind::JET_STUCK_ON, "jet_stuck_on"},
     {FaultKind::WHEEL_FAILED, "wheel_failed"},
     {FaultKind::STAR_TRACKER_BLACKOUT, "star_tracker_blackout"},
     {FaultKind::GYRO_BIAS_STEP, "gyro_bias_step"}}};

}  // namespace

const char* faultKindName(FaultKind kind) {
  for (const auto& k : kKinds) {
    if (k.kind == kind) return k.name;
  }
  throw std::invalid_argument("kind: unknown fault kind " + std::to_string(static_cast<int>(kind)));
}

FaultKind faultKindFromName(const std::string& name) {
  for (const auto& k : kKinds) {
    if (name == k.name) return k.kind;
  }
  std::string known;
  for (const auto& k : kKinds) known += std::string(known.empty() ? "" : ", ") + k.name;
  throw std::invalid_argument("kind: unknown fault '" + name + "' (one of " + known + ")");
}

bool faultNeedsUnit(FaultKind kind) {
  return kind == FaultKind::JET_STUCK_OFF || kind == FaultKind::JET_STUCK_ON ||
         kind == FaultKind::WHEEL_FAILED;
}

std::string Fault::describe() const {
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << faultKindName(kind);
  if (faultNeedsUnit(kind)) os << (kind == FaultKind::WHEEL_FAILED ? " rw_" : " jet_") << unit;
  if (kind == FaultKind::GYRO_BIAS_STEP) {
    os << std::setprecision(4) << " [" << bias_rad_s.x() * kRadToDeg << ", "
       << bias_rad_s.y() * kRadToDeg << ", " << bias_rad_s.z() * kRadToDeg << "] deg/s"
       << std::setprecision(1);
  }
  os << " from " << start_s << " s";
  if (std::isfinite(duration_s)) {
    os << " for " << duration_s << " s";
  } else {
    os << " to the end";
  }
  return os.str();
}

void validate(const Fault& f) {
  faultKindName(f.kind);  // throws on an unknown kind
  if (faultNeedsUnit(f.kind)) {
    if (f.unit < 1 || f.unit > 4) {
      throw std::invalid_argument("unit: " + std::string(faultKindName(f.kind)) +
                                  " needs a unit 1..4, got " + std::to_string(f.unit));
    }
  } else if (f.unit != 0) {
    throw std::invalid_argument("unit: " + std::string(faultKindName(f.kind)) +
                                " takes no unit, got " + std::to_string(f.unit));
  }
  if (!(std::isfinite(f.start_s) && f.start_s >= 0.0)) {
    throw std::invalid_argument("start_s: must be a non-negative sim time");
  }
  if (!(f.duration_s > 0.0) || std::isnan(f.duration_s)) {
    throw std::invalid_argument("duration_s: must be positive (inf: to the end)");
  }
  if (!f.bias_rad_s.allFinite()) throw std::invalid_argument("bias_rad_s: must be finite");
  if (f.kind != FaultKind::GYRO_BIAS_STEP && !f.bias_rad_s.isZero(0.0)) {
    throw std::invalid_argument("bias_rad_s: only gyro_bias_step takes a bias");
  }
}

Fault parseFault(const std::string& spec) {
  std::istringstream in(spec);
  std::string word;
  if (!(in >> word)) throw std::invalid_argument("fault: empty specification");
  Fault f;
  f.kind = faultKindFromName(word);
  bool have_start = false;
  while (in >> word) {
    const auto eq = word.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument("fault '" + spec + "': expected key=value, got '" + word + "'");
    }
    const std::string key = word.substr(0, eq), value = word.substr(eq + 1);
    if (key == "unit") {
      const double u = parseFiniteNumber(value, "unit");
      if (u != std::floor(u)) throw std::invalid_argument("unit: must be a whole number");
      f.unit = static_cast<int>(u);
    } else if (key == "start") {
      f.start_s = parseFiniteNumber(value, "start");
      have_start = true;
    } else if (key == "duration") {
      f.duration_s = parseFiniteNumber(value, "duration");
    } else if (key == "bias_deg_s") {
      std::istringstream parts(value);
      std::string part;
      std::vector<double> b;
      while (std::getline(parts, part, ',')) b.push_back(parseFiniteNumber(part, "bias_deg_s"));
      if (b.size() != 3) throw std::invalid_argument("bias_deg_s: needs three components x,y,z");
      f.bias_rad_s = Vec3(b[0], b[1], b[2]) * kDegToRad;
    } else {
      throw std::invalid_argument("fault '" + spec + "': unknown key '" + key +
                                  "' (unit, start, duration, bias_deg_s)");
    }
  }
  if (!have_start) throw std::invalid_argument("fault '" + spec + "': start=<s> is required");
  validate(f);
  return f;
}

FaultSchedule::FaultSchedule(const std::vector<Fault>& faults) {
  for (const Fault& f : faults) add(f);
}

void FaultSchedule::add(const Fault& fault) {
  validate(fault);
  faults_.push_back(fault);
}

std::vector<Fault> FaultSchedule::activeAt(double t_s) const {
  std::vector<Fault> active;
  for (const Fault& f : faults_) {
    if (f.activeAt(t_s)) active.push_back(f);
  }
  return active;
}

ActuatorCommand FaultSchedule::applyToActuators(const ActuatorCommand& commanded,
                                                double t_s) const {
  ActuatorCommand u = commanded;
  for (const Fault& f : faults_) {
    if (!f.activeAt(t_s)) continue;
    const auto i = static_cast<std::size_t>(f.unit - 1);
    switch (f.kind) {
      case FaultKind::JET_STUCK_OFF:
        u.jet_on[i] = false;
        break;
      case FaultKind::JET_STUCK_ON:
        u.jet_on[i] = true;
        break;
      case FaultKind::WHEEL_FAILED:
        u.h_dot_rw_Nm(f.unit - 1) = 0.0;
        break;
      case FaultKind::STAR_TRACKER_BLACKOUT:
      case FaultKind::GYRO_BIAS_STEP:
        break;
    }
  }
  return u;
}

bool FaultSchedule::starTrackerBlackout(double t_s) const {
  for (const Fault& f : faults_) {
    if (f.kind == FaultKind::STAR_TRACKER_BLACKOUT && f.activeAt(t_s)) return true;
  }
  return false;
}

Vec3 FaultSchedule::gyroBias_rad_s(double t_s) const {
  Vec3 b = Vec3::Zero();
  for (const Fault& f : faults_) {
    if (f.kind == FaultKind::GYRO_BIAS_STEP && f.activeAt(t_s)) b += f.bias_rad_s;
  }
  return b;
}

FaultSchedule loadFaultSchedule(const ParamReader& mission) {
  FaultSchedule s;
  if (!mission.has("faults")) return s;
  const std::vector<std::string> specs = mission.textList("faults");
  for (std::size_t i = 0; i < specs.size(); ++i) {
    try {
      s.add(parseFault(specs[i]));
    } catch (const std::invalid_argument& e) {
      mission.fail("faults", "entry " + std::to_string(i) + " ('" + specs[i] + "'): " + e.what());
    }
  }
  return s;
}

StatusReport FaultSchedule::report(double t_s) const {
  const std::vector<Fault> active = activeAt(t_s);
  std::string list;
  for (const Fault& f : active) list += (list.empty() ? "" : "; ") + f.describe();
  StatusReport r(active.empty() ? StatusReport::Level::kOk : StatusReport::Level::kWarn,
                 active.empty() ? "no active fault" : "injected fault active: " + list);
  r.add("scheduled faults", faults_.size()).add("active faults", active.size());
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    r.add("fault " + std::to_string(i + 1), faults_[i].describe());
  }
  return r;
}

}  // namespace adcs
