#include "copycat/rl/import_expert.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "copycat/common/check.h"
#include "copycat/common/options.h"
#include "copycat/rl/trpo.h"
#include "copycat/sim/env.h"

namespace copycat::rl {
namespace {

std::vector<double> Numbers(const YAML::Node& n, size_t expected, const std::string& what) {
  COPYCAT_CHECK_ARG(n.IsSequence(), what, ": expected a list of ", expected, " numbers");
  COPYCAT_CHECK_ARG(n.size() == expected, what, " has ", n.size(), " numbers; expected ", expected);
  std::vector<double> v;
  v.reserve(expected);
  for (const auto& x : n) {
    double d = 0;
    try {
      d = x.as<double>();
    } catch (const YAML::Exception&) {
      throw InvalidArgument(StrCat(what, ": '", x.Scalar(), "' is not a number"));
    }
    COPYCAT_CHECK_ARG(std::isfinite(d), what, ": non-finite value ", d);
    v.push_back(d);
  }
  return v;
}

}  // namespace

void ImportCs294Expert(const std::string& path, const std::string& out) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InvalidArgument(StrCat("expert weights '", path, "': cannot be opened (", std::strerror(errno), ")"));
  } catch (const YAML::Exception& e) {
    throw InvalidArgument(StrCat("expert weights '", path, "': ", e.what()));
  }
  auto req = [&](const char* key) {
    COPYCAT_CHECK_ARG(root[key].IsDefined(), "expert weights '", path, "': missing key '", key, "'");
    return root[key];
  };
  const std::string robot = req("robot").as<std::string>();
  sim::EnvOptions eo;
  eo.robot = robot;
  eo.Validate();
  const sim::Env env(eo);
  const int obs_dim = env.obs_dim(sim::ObsMode::kFull);
  const int act_dim = env.action_dim();

  PolicyNetOptions po;
  po.obs_norm = ObsNorm::kCs294;
  po.activation = EnumFromString<nn::LayerType>(req("activation").as<std::string>(), path + ": activation");
  const YAML::Node layers = req("layers");
  COPYCAT_CHECK_ARG(layers.IsSequence() && layers.size() >= 2, "expert weights '", path,
                    "': layers must list at least one hidden layer and the output layer");
  po.hidden.clear();
  for (size_t i = 0; i + 1 < layers.size(); ++i) po.hidden.push_back(layers[i]["out"].as<int>());
  Rng rng(0);
  GaussianPolicy policy(obs_dim, act_dim, po, rng);

  std::vector<nn::Param> params = policy.mean_net().Params();
  COPYCAT_CHECK_ARG(params.size() == 2 * layers.size(), "expert weights '", path, "': ", layers.size(),
                    " layers do not match the policy's ", params.size() / 2);
  int in = obs_dim;
  for (size_t i = 0; i < layers.size(); ++i) {
    const std::string what = StrCat("expert weights '", path, "': layers[", i, "]");
    const int lin = layers[i]["in"].as<int>(), lout = layers[i]["out"].as<int>();
    const int want_out = i + 1 == layers.size() ? act_dim : po.hidden[i];
    COPYCAT_CHECK_ARG(lin == in && lout == want_out, what, " is ", lin, " x ", lout, "; expected ", in, " x ",
                      want_out, " (", robot, ": ", obs_dim, " observations, ", act_dim, " actions)");
    const std::vector<double> w = Numbers(layers[i]["W"], static_cast<size_t>(lin) * lout, what + ".W");
    const std::vector<double> b = Numbers(layers[i]["b"], static_cast<size_t>(lout), what + ".b");
    nn::Mat& W = *params[2 * i].value;  // out x in (y = W x)
    nn::Mat& B = *params[2 * i + 1].value;
    for (int r = 0; r < lin; ++r) {
      for (int c = 0; c < lout; ++c) W(c, r) = static_cast<nn::Scalar>(w[static_cast<size_t>(r) * lout + c]);
    }
    for (int c = 0; c < lout; ++c) B(c, 0) = static_cast<nn::Scalar>(b[c]);
    in = lout;
  }
  const std::vector<double> mean = Numbers(req("obs_mean"), obs_dim, path + ": obs_mean");
  const std::vector<double> std = Numbers(req("obs_std"), obs_dim, path + ": obs_std");
  const std::vector<double> log_std = Numbers(req("log_std"), act_dim, path + ": log_std");
  for (int i = 0; i < obs_dim; ++i) {
    COPYCAT_CHECK_ARG(std[i] >= 0, path, ": obs_std[", i, "] is ", std[i], "; expected >= 0");
    policy.obs_rms().mean()[i] = mean[i];
    policy.obs_rms().var()[i] = std[i] * std[i];
  }
  for (int i = 0; i < act_dim; ++i) policy.log_std()(i, 0) = static_cast<nn::Scalar>(log_std[i]);

  YAML::Node extra;
  extra["imported_from"] = root["source"].IsDefined() ? root["source"].as<std::string>() : path;
  SaveExpertCheckpoint(policy, robot, extra, out);
}

}  // namespace copycat::rl
