// trainer_node: trains an offline method from a demonstration bag with the same code path as
// `copycat train` (il::ResolveTrainOptions + il::Train), publishing ~progress at each report
// (latched) and, with ~evaluate_episodes, evaluating the expert and the trained policy under
// the paper protocol and publishing the comparison on ~result. Exits when done.
#include <std_msgs/String.h>
#include <sys/stat.h>

#include <ctime>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"
#include "copycat/experiment/experiment.h"
#include "copycat/il/trainer.h"
#include "copycat/rl/trpo.h"
#include "copycat_imitation/TrainProgress.h"
#include "copycat_ros/demo_bag.h"
#include "copycat_ros/node_params.h"

namespace copycat_ros {
namespace {

// Waits (up to wait_s) until the bag is complete and readable: the recorder writes its
// metadata when it closes the bag.
// A bag older than the node (a previous run's) does not count while waiting.
copycat::data::DemoSet WaitForDemos(const std::string& path, double wait_s) {
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(wait_s);
  const std::time_t started = std::time(nullptr);
  for (;;) {
    try {
      struct stat st {};
      COPYCAT_CHECK_ARG(wait_s <= 0 || (::stat(path.c_str(), &st) == 0 && st.st_mtime >= started), "bag '",
                        path, "' is not there (waited ", wait_s, " s, ~wait_for_demos_s)");
      return ReadDemoBag(path);
    } catch (const copycat::InvalidArgument& e) {
      if (wait_s <= 0 || ros::WallTime::now() > until || !ros::ok()) throw;
      COPYCAT_WALL_THROTTLE(INFO, 10.0, "trainer_node: waiting for demonstrations in %s", path.c_str());
      ros::WallDuration(0.5).sleep();
    }
  }
}

int Main() {
  ros::NodeHandle pnh("~");
  NodeParams p(pnh);
  const std::string method = p.Get<std::string>("method", "fca");
  const std::string demos_path = p.Get<std::string>("demos", "demos.bag");
  const std::string config = p.Get<std::string>("config", "");
  const std::string out = p.Get<std::string>("out", "policy.ckpt");
  const int iterations = p.Get("iterations", 0);
  const int seed = p.Get("seed", -1);
  const double wait_s = p.Get("wait_for_demos_s", 0.0);
  const int episodes = p.Get("evaluate_episodes", 0);
  p.CheckNoUnknown();
  {  // the method and its config before waiting for (and reading) the demonstrations
    copycat::il::FcaOptions probe;
    copycat::il::ApplyMethod(method, &probe);
    if (!config.empty()) copycat::il::ResolveTrainOptions(method, config, "", iterations);
    COPYCAT_CHECK_ARG(iterations >= 0 && iterations <= copycat::il::kMaxIterations, "~iterations is ", iterations,
                      "; expected 0 (the config's) .. ", copycat::il::kMaxIterations);
  }
  ros::Publisher progress = pnh.advertise<copycat_imitation::TrainProgress>("progress", 10, true);
  ros::Publisher result = pnh.advertise<std_msgs::String>("result", 1, true);

  const copycat::data::DemoSet demos = WaitForDemos(demos_path, wait_s);
  COPYCAT_CHECK_ARG(!demos.episodes.empty(), "~demos '", demos_path, "' holds no finished episode");
  copycat::il::TrainOptions o = copycat::il::ResolveTrainOptions(method, config, demos.env.robot, iterations);
  if (seed >= 0) o.seed = static_cast<uint64_t>(seed);
  copycat::MakeParentDirs(out);
  ROS_INFO("trainer_node: %s on %s (%lld transitions), %lld iterations -> %s", method.c_str(),
           demos.env.robot.c_str(), static_cast<long long>(demos.transitions()),
           static_cast<long long>(o.iterations), out.c_str());
  copycat_imitation::TrainProgress msg;
  msg.method = method;
  msg.iterations = o.iterations;
  const copycat::il::TrainResult r =
      copycat::il::Train(demos, o, out, [&](const copycat::il::TrainProgress& tp) {
        msg.header.stamp = ros::Time::now();
        msg.iteration = tp.iteration;
        msg.bc = tp.train.bc;
        msg.adversary = tp.train.adversary;
        msg.kl = tp.train.kl;
        msg.test_bc = tp.test_bc;
        msg.iterations_per_s = tp.iteration / std::max(tp.elapsed_s, 1e-9);
        msg.eta_s = (o.iterations - tp.iteration) / msg.iterations_per_s;
        progress.publish(msg);
      });
  msg.done = true;
  msg.checkpoint = out;
  progress.publish(msg);
  ROS_INFO("trainer_node: done, %s, %.0f it/s -> %s", copycat::il::TestLossText(r).c_str(),
           r.iterations_per_s, out.c_str());

  if (episodes > 0) {
    copycat::experiment::ExpertComparison cmp(copycat::rl::ShippedExpertPath(demos.env.robot), episodes,
                                              /*eval_seed=*/1000, /*predictability_seed=*/0);
    cmp.AddPolicy(method, r.kept);
    std_msgs::String s;
    s.data = cmp.ToMarkdown();
    result.publish(s);
    ROS_INFO("trainer_node: evaluation (%d episodes, seed 1000)\n%s", episodes, s.data.c_str());
    ros::WallDuration(0.5).sleep();  // let latched subscribers receive it
  }
  return 0;
}

}  // namespace
}  // namespace copycat_ros

int main(int argc, char** argv) {
  return copycat_ros::RunNode("trainer_node", argc, argv, &copycat_ros::Main);
}
