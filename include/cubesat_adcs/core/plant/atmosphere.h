// Exponential atmosphere of the report's table 9 / eq. (18) with docs/model.md's row rule.
#pragma once

#include <vector>

#include "cubesat_adcs/core/common/param_source.h"
#include "cubesat_adcs/core/common/param_table.h"

namespace adcs {

struct AtmosphereRow {
  double altitude_m;      ///< reference altitude h(k) [m]
  double density_kg_m3;   ///< nominal density rho(k) [kg/m^3]
  double scale_height_m;  ///< H(k) [m]
};

/// The bounds of a row; the keys are the columns of "environment/atmosphere/..." (lists, one
/// element per row), which loadAtmosphere checks element by element against them.
const ParamTable<AtmosphereRow>& atmosphereRowTable();

class ExponentialAtmosphere {
 public:
  /// Rows must be sorted by strictly increasing altitude and within atmosphereRowTable();
  /// else throws std::invalid_argument.
  explicit ExponentialAtmosphere(std::vector<AtmosphereRow> rows);
  /// rho(h) = rho(k) exp(-(h - h(k)) / H(k)) with the row of the largest h(k) <= h; below
  /// the first row the first row, above the last row the last row [kg/m^3].
  double density_kg_m3(double altitude_m) const;
  const std::vector<AtmosphereRow>& rows() const { return rows_; }

 private:
  std::vector<AtmosphereRow> rows_;
};

/// Load "environment/atmosphere/{altitude_km, density_kg_km3, scale_height_km}".
ExponentialAtmosphere loadAtmosphere(const ParamReader& atmosphere);

}  // namespace adcs
