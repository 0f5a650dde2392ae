#include "server/gr2to/options.h"

namespace hyselam::gr2to {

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

}  // namespace hyselam::gr2to
