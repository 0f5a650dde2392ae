#include "server/gr2to/options.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace hyselam::gr2to {
namespace {

absl::Status InRange(const char* field, double value, double low, double high,
                     const char* unit) {
  if (std::isfinite(value) && value >= low && value <= high)
    return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat("gr2to.", field, " must be between ", low, " and ", high,
                   unit, ", not ", value));
}

}  // namespace

config::Gr2ToOptions WithDefaults(config::Gr2ToOptions o) {
  if (o.zmin() == 0 && o.zmax() == 0) {
    o.set_zmin(0.3);
    o.set_zmax(1.9);
  }
  if (o.no_min() == 0) o.set_no_min(1);
  if (o.p_max() == 0) o.set_p_max(0.45);
  if (o.p_min() == 0) o.set_p_min(0.55);
  if (o.door_min() == 0) o.set_door_min(0.6);
  if (o.door_max() == 0) o.set_door_max(1.9);
  if (o.speckle_area() == 0) o.set_speckle_area(0.02);
  if (o.min_place_area() == 0) o.set_min_place_area(1.5);
  if (o.max_cells() == 0) o.set_max_cells(100'000'000);
  if (o.clutter_area() == 0) o.set_clutter_area(2.0);
  if (o.clutter_extent() == 0) o.set_clutter_extent(2.5);
  if (o.max_opening() == 0) o.set_max_opening(3.0);
  if (o.door_depth() == 0) o.set_door_depth(0.6);
  return o;
}

absl::Status ValidateOptions(const config::Gr2ToOptions& o) {
  for (absl::Status status : {
           InRange("zmin", o.zmin(), -1000, 1000, " m"),
           InRange("zmax", o.zmax(), -1000, 1000, " m"),
           InRange("nf_max", o.nf_max(), 0, 10000, " cells"),
           InRange("no_min", o.no_min(), 0, 10000, " cells"),
           InRange("p_max", o.p_max(), 0, 1, ""),
           InRange("p_min", o.p_min(), 0, 1, ""),
           InRange("door_min", o.door_min(), 0.05, 20, " m"),
           InRange("door_max", o.door_max(), 0.05, 20, " m"),
           InRange("speckle_area", o.speckle_area(), 0, 10000, " m2"),
           InRange("min_place_area", o.min_place_area(), 0, 10000, " m2"),
           InRange("max_cells", static_cast<double>(o.max_cells()), 1, 1e10,
                   " cells"),
           InRange("clutter_area", o.clutter_area(), 0, 10000, " m2"),
           InRange("clutter_extent", o.clutter_extent(), 0, 100, " m"),
           InRange("max_opening", o.max_opening(), 0, 100, " m"),
           InRange("door_depth", o.door_depth(), 0, 100, " m"),
       }) {
    if (!status.ok()) return status;
  }
  if (o.zmin() >= o.zmax())
    return absl::InvalidArgumentError("gr2to.zmin must be below zmax");
  if (o.p_max() > o.p_min()) {
    return absl::InvalidArgumentError("gr2to.p_max must not be above p_min");
  }
  if (o.door_min() > o.door_max()) {
    return absl::InvalidArgumentError(
        "gr2to.door_min must not be above door_max");
  }
  return absl::OkStatus();
}

}  // namespace hyselam::gr2to
