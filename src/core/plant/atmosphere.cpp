#include "cubesat_adcs/core/plant/atmosphere.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cubesat_adcs/core/common/param_table.h"

namespace adcs {

const ParamTable<AtmosphereRow>& atmosphereRowTable() {
  using R = AtmosphereRow;
  static const ParamTable<R> table{
      "AtmosphereRow",
      {{"altitude_km", "altitude_m", &R::altitude_m, units::km(), Bounds::any(),
        "reference altitude h(k)"},
       {"density_kg_km3",
        "density_kg_m3",
        &R::density_kg_m3,
        {"kg/km^3", [](double v) { return v * 1e-9; }, [](double v) { return v * 1e9; }},
        Bounds::positive(),
        "nominal density rho(k) (times density_scale)"},
       {"scale_height_km", "scale_height_m", &R::scale_height_m, units::km(), Bounds::positive(),
        "scale height H(k)"}}};
  return table;
}

ExponentialAtmosphere::ExponentialAtmosphere(std::vector<AtmosphereRow> rows)
    : rows_(std::move(rows)) {
  if (rows_.empty()) throw std::invalid_argument("atmosphere: the table has no rows");
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const AtmosphereRow& r = rows_[i];
    try {
      validateFields(atmosphereRowTable(), r);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("atmosphere: row " + std::to_string(i) + ": " + e.what());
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
  // Each column (one element per row) against its member's bounds, named by its key.
  for (const Field<AtmosphereRow>& f : atmosphereRowTable().fields) {
    const std::string key = f.key;
    checkElements(a, key, key == "altitude_km" ? h : key == "density_kg_km3" ? rho : H, f.bounds);
  }
  // A scale on every tabulated density (solar activity, model error; a Monte Carlo
  // dispersion of the truth), 1 for the table as the report gives it. Above 0: a density of
  // 0 is no exponential atmosphere (the rows' check refuses it).
  const double scale =
      a.has("density_scale") ? a.bounded("density_scale", Bounds::openClosed(0.0, 100.0)) : 1.0;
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
