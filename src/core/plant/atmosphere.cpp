#include "cubesat_adcs/core/plant/atmosphere.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace adcs {

ExponentialAtmosphere::ExponentialAtmosphere(std::vector<AtmosphereRow> rows)
    : rows_(std::move(rows)) {
  if (rows_.empty()) throw std::invalid_argument("atmosphere: the table has no rows");
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const AtmosphereRow& r = rows_[i];
    if (!(r.density_kg_m3 > 0.0) || !(r.scale_height_m > 0.0) || !std::isfinite(r.altitude_m)) {
      throw std::invalid_argument("atmosphere: row " + std::to_string(i) +
                                  " needs positive density and scale height");
    }
    if (i > 0 && !(r.altitude_m > rows_[i - 1].altitude_m)) {
      throw std::invalid_argument("atmosphere: altitudes must increase (row " + std::to_string(i) +
                                  ")");
    }
  }
}

double ExponentialAtmosphere::density_kg_m3(double h) const {
  std::size_t k = 0;
  while (k + 1 < rows_.size() && rows_[k + 1].altitude_m <= h) ++k;
  const AtmosphereRow& r = rows_[k];
  return r.density_kg_m3 * std::exp(-(h - r.altitude_m) / r.scale_height_m);
}

ExponentialAtmosphere loadAtmosphere(const ParamReader& a) {
  const auto h = a.numbers("altitude_km");
  const auto rho = a.numbers("density_kg_km3", static_cast<int>(h.size()));
  const auto H = a.numbers("scale_height_km", static_cast<int>(h.size()));
  // A scale on every tabulated density (solar activity, model error; a Monte Carlo
  // dispersion of the truth), 1 for the table as the report gives it.
  const double scale = a.has("density_scale") ? a.inRange("density_scale", 0.0, 100.0) : 1.0;
  std::vector<AtmosphereRow> rows;
  for (std::size_t i = 0; i < h.size(); ++i) {
    rows.push_back({h[i] * 1e3, rho[i] * 1e-9 * scale, H[i] * 1e3});
  }
  try {
    return ExponentialAtmosphere(std::move(rows));
  } catch (const std::invalid_argument& e) {
    a.fail("altitude_km", e.what());
  }
}

}  // namespace adcs
