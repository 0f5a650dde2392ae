#include "server/localization/options.h"

#include "absl/strings/str_cat.h"

namespace hyselam::localization {

config::LocalizationOptions WithDefaults(config::LocalizationOptions o) {
  if (o.colours() == 0) o.set_colours(8);
  if (o.descriptor_kind().empty()) o.set_descriptor_kind("lbp_hsv");
  if (o.regions() == 0) o.set_regions(3);
  if (o.bands() == 0) o.set_bands(1);
  if (!o.has_soft_hues()) o.set_soft_hues(true);
  if (o.normalisation().empty()) o.set_normalisation("sqrt");
  if (o.colour_constancy().empty()) o.set_colour_constancy("planckian");
  if (!o.has_lbp_threshold()) o.set_lbp_threshold(5);
  if (!o.has_smoothing()) o.set_smoothing(2);
  if (o.black_value() == 0) o.set_black_value(0.2);
  if (o.grey_saturation() == 0) o.set_grey_saturation(0.2);
  if (o.white_value() == 0) o.set_white_value(0.75);
  if (o.min_signatures() == 0) o.set_min_signatures(5);
  if (o.default_kernel().empty()) o.set_default_kernel("rbf");
  if (o.holdout_fraction() == 0) o.set_holdout_fraction(0.2);
  if (o.folds() == 0) o.set_folds(3);
  if (o.stay_probability() == 0) o.set_stay_probability(0.98);
  if (o.place_length_m() == 0) o.set_place_length_m(2);
  if (o.independent_frames_m() == 0) o.set_independent_frames_m(1);
  if (o.assumed_speed_m_s() == 0) o.set_assumed_speed_m_s(0.5);
  if (!o.has_jump_probability()) o.set_jump_probability(0.001);
  if (!o.has_observation_floor()) o.set_observation_floor(0.3);
  if (o.stay_probability_away_from_doors() == 0) o.set_stay_probability_away_from_doors(0.998);
  if (!o.has_door_crossing_probability()) o.set_door_crossing_probability(0.3);
  if (o.door_radius() == 0) o.set_door_radius(0.25);
  if (o.lost_after_frames() == 0) o.set_lost_after_frames(5);
  if (o.max_pixels() == 0) o.set_max_pixels(16'000'000);
  return o;
}

absl::StatusOr<Kernel> ParseKernel(absl::string_view name) {
  if (name == "linear") return Kernel::kLinear;
  if (name == "rbf") return Kernel::kRbf;
  return absl::InvalidArgumentError(
      absl::StrCat("unknown kernel '", name, "': use linear or rbf"));
}

absl::StatusOr<DescriptorOptions> DescriptorOptionsFrom(
    const config::LocalizationOptions& o) {
  DescriptorOptions d;
  if (o.descriptor_kind() == "lbp_hsv") {
    d.kind = DescriptorKind::kLbpByHsv;
  } else if (o.descriptor_kind() == "lbp_grey") {
    d.kind = DescriptorKind::kGreyLbp;
  } else if (o.descriptor_kind() == "hsv_hist") {
    d.kind = DescriptorKind::kHsvHistogram;
  } else {
    return absl::InvalidArgumentError(
        absl::StrCat("localization.descriptor_kind: unknown descriptor '",
                     o.descriptor_kind(), "': use lbp_hsv, lbp_grey or hsv_hist"));
  }
  if (o.normalisation() == "sqrt") {
    d.normalisation = Normalisation::kSqrt;
  } else if (o.normalisation() == "l1") {
    d.normalisation = Normalisation::kL1;
  } else {
    return absl::InvalidArgumentError(absl::StrCat(
        "localization.normalisation: unknown normalisation '",
        o.normalisation(), "': use sqrt or l1"));
  }
  if (o.colour_constancy() == "planckian") {
    d.colour_constancy = ColourConstancy::kPlanckianGreyWorld;
  } else if (o.colour_constancy() == "grey_world") {
    d.colour_constancy = ColourConstancy::kGreyWorld;
  } else if (o.colour_constancy() == "none") {
    d.colour_constancy = ColourConstancy::kNone;
  } else {
    return absl::InvalidArgumentError(absl::StrCat(
        "localization.colour_constancy: unknown method '",
        o.colour_constancy(), "': use planckian, grey_world or none"));
  }
  d.hues = o.colours();
  d.regions = o.regions();
  d.bands = o.bands();
  d.soft_hues = o.soft_hues();
  d.lbp_threshold = o.lbp_threshold();
  d.smoothing = o.smoothing();
  d.black_value = o.black_value();
  d.grey_saturation = o.grey_saturation();
  d.white_value = o.white_value();
  d.heading_weight = o.heading_weight();
  if (absl::Status s = ValidateDescriptorOptions(d); !s.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("localization: ", s.message()));
  }
  return d;
}

absl::StatusOr<TrainOptions> TrainOptionsFrom(
    const config::LocalizationOptions& o) {
  TrainOptions t;
  absl::StatusOr<Kernel> kernel = ParseKernel(o.default_kernel());
  if (!kernel.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("localization.default_kernel: ", kernel.status().message()));
  }
  t.kernel = *kernel;
  t.c = o.svm_c();
  t.gamma = o.rbf_gamma();
  t.min_samples_per_class = o.min_signatures();
  t.holdout_fraction = o.holdout_fraction();
  t.folds = o.folds();
  if (t.min_samples_per_class < 3) {
    return absl::InvalidArgumentError("localization.min_signatures must be at least 3");
  }
  if (!(t.holdout_fraction > 0 && t.holdout_fraction < 0.9)) {
    return absl::InvalidArgumentError("localization.holdout_fraction must be in (0, 0.9)");
  }
  if (t.folds < 2 || t.folds > 10) {
    return absl::InvalidArgumentError("localization.folds must be 2 to 10");
  }
  if (!(t.c >= 0) || !(t.gamma >= 0)) {
    return absl::InvalidArgumentError("localization.svm_c and rbf_gamma must be >= 0");
  }
  return t;
}

absl::StatusOr<FilterOptions> FilterOptionsFrom(const config::LocalizationOptions& o) {
  FilterOptions f;
  f.stay_probability = o.stay_probability();
  f.place_length_m = o.place_length_m();
  f.assumed_speed_m_s = o.assumed_speed_m_s();
  f.independent_frames_m = o.independent_frames_m();
  f.jump_probability = o.jump_probability();
  f.observation_floor = o.observation_floor();
  f.stay_probability_away_from_doors = o.stay_probability_away_from_doors();
  f.door_crossing_probability = o.door_crossing_probability();
  f.door_radius = o.door_radius();
  f.lost_after_frames = o.lost_after_frames();
  if (absl::Status s = ValidateFilterOptions(f); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("localization: ", s.message()));
  }
  return f;
}

absl::Status ValidateLocalizationOptions(const config::LocalizationOptions& o) {
  if (auto d = DescriptorOptionsFrom(o); !d.ok()) return d.status();
  if (auto t = TrainOptionsFrom(o); !t.ok()) return t.status();
  if (auto f = FilterOptionsFrom(o); !f.ok()) return f.status();
  if (o.max_pixels() < 9) {
    return absl::InvalidArgumentError("localization.max_pixels must be at least 9");
  }
  return absl::OkStatus();
}

}  // namespace hyselam::localization
