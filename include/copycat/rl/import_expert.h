// Experts trained elsewhere, brought into this project's expert checkpoint format. The one
// source today is the Berkeley CS294 homework-1 experts, which the paper's authors used
// (official_implementation_notes.md §5): a tanh MLP with openai/imitation's observation
// Standardizer, acting with its mean. scripts/import_cs294_experts.py turns their pickles
// into the plain YAML read here (weights as in the pickle: W is in x out, y = x W + b).
//
//   robot: hopper
//   source: "<where the weights came from>"
//   activation: tanh
//   obs_mean: [...]      # obs_dim numbers
//   obs_std: [...]       # sqrt(max(0, meansq - mean^2)), obs_dim numbers
//   log_std: [...]       # act_dim numbers (kept; the expert acts with its mean)
//   layers: [{in: 11, out: 64, W: [... in*out, row-major ...], b: [... out ...]}, ...]
#pragma once

#include <string>

namespace copycat::rl {

// Reads the YAML above, checks every size against the robot's full observation and action
// sizes (naming the field on a mismatch), and writes an "expert/trpo" checkpoint whose
// policy uses ObsNorm::kCs294. The file's `source` goes into the checkpoint's metadata.
void ImportCs294Expert(const std::string& weights_yaml, const std::string& out_ckpt);

}  // namespace copycat::rl
