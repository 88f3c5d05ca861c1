// The whole evaluation of one estimated trajectory against its ground truth: association,
// alignment, ATE and Relative Error at several lengths, with the warnings a reader must see.
// This is what `vilivo eval` computes; metrics_json.h turns it into the metrics file.
#pragma once

#include <string>
#include <vector>

#include "eval/alignment.h"
#include "eval/association.h"
#include "eval/relative_error.h"
#include "eval/statistics.h"
#include "vilivo/core/tum.h"

namespace vilivo::eval {

struct EvalOptions {
  AlignmentType alignment = AlignmentType::kSe3;
  int align_frames = -1;                  // -1: all matched poses
  std::vector<double> lengths;            // metres; when empty, `percents` of the GT length
  std::vector<double> percents = {10, 20, 30, 40, 50};
  double max_time_difference = kDefaultMaxTimeDifference;
  double time_offset = 0.0;               // added to the ground-truth stamps
  std::string gt_name = "groundtruth";    // names used in errors and in the JSON
  std::string est_name = "estimate";
};

struct RelativeErrorAtLength {
  std::string label;      // "10%" when from a percentage, "5m" when given in metres
  double percent = -1.0;  // the percentage, or -1
  RelativeErrorSamples samples;
  ErrorStatistics trans_m, trans_perc, rot_deg, rot_deg_per_m, yaw_deg, gravity_deg;
};

struct EvalResult {
  EvalOptions options;
  std::size_t num_gt = 0, num_est = 0;
  std::vector<Match> matches;
  double gt_length = 0.0;          // path length of the whole ground truth (the % basis)
  double matched_gt_length = 0.0;  // path length over the matched ground-truth poses
  AlignmentResult alignment;
  std::vector<double> ate_timestamps;  // estimate stamps of the matches
  std::vector<double> ate_trans_m, ate_rot_deg;
  ErrorStatistics ate_trans, ate_rot;
  std::vector<RelativeErrorAtLength> relative_errors;
  std::vector<std::string> warnings;
};

// Validates the inputs (throws InputError naming gt_name / est_name: an empty trajectory, a
// non-finite pose, a rotation that is not orthonormal, no association, fewer than two matches,
// a non-positive length, a percentage outside (0, 100]) and evaluates. A length that yields no
// segment is reported in `warnings`, not thrown.
EvalResult evaluate(const Trajectory& gt, const Trajectory& est, const EvalOptions& options);

}  // namespace vilivo::eval
