#include "copycat/sim/env.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "copycat/common/check.h"
#include "copycat/common/paths.h"

namespace copycat::sim {
namespace {

// Warnings after which MuJoCo has reset or clamped the state: the episode is no longer
// physically meaningful.
constexpr int kInstabilityWarnings[] = {mjWARN_BADQACC, mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADCTRL};

int InstabilityCount(const mjData& d) {
  int n = 0;
  for (int w : kInstabilityWarnings) n += d.warning[w].number;
  return n;
}

}  // namespace

void EnvOptions::Validate() const {
  if (robot_file.empty()) {
    MakeTask(robot);  // throws for an unknown robot name
  } else {
    COPYCAT_CHECK_ARG(FileExists(robot_file), "env.robot_file '", robot_file, "' does not exist");
  }
  COPYCAT_CHECK_ARG(frame_skip >= 0, "env.frame_skip is ", frame_skip,
                    "; expected >= 1, or 0 for the protocol's");
  COPYCAT_CHECK_ARG(max_episode_steps >= 0, "env.max_episode_steps is ", max_episode_steps,
                    "; expected >= 1, or 0 for the protocol's");
}

Timing ResolveTiming(const EnvOptions& options, const RobotSpec& spec, double timestep_s) {
  Timing t;
  if (spec.own_timing) {  // a robot file's: the same under either protocol
    t.frame_skip = options.frame_skip > 0 ? options.frame_skip : spec.gym_frame_skip;
    t.max_episode_steps = options.max_episode_steps > 0 ? options.max_episode_steps : spec.gym_episode_steps;
    t.reward_scale = 1.0;
    t.dt_s = timestep_s * t.frame_skip;
    return t;
  }
  const bool paper = options.protocol == Protocol::kPaper;
  t.frame_skip = options.frame_skip > 0 ? options.frame_skip : (paper ? 1 : spec.gym_frame_skip);
  t.max_episode_steps = options.max_episode_steps > 0
                            ? options.max_episode_steps
                            : (paper ? 500 * spec.gym_frame_skip : spec.gym_episode_steps);
  t.reward_scale = paper ? 1.0 / spec.gym_frame_skip : 1.0;
  t.dt_s = timestep_s * t.frame_skip;
  return t;
}

std::unique_ptr<Task> MakeEnvTask(const EnvOptions& options) {
  return options.robot_file.empty() ? MakeTask(options.robot) : MakeRobotFileTask(options.robot_file);
}

std::string ResolveModelPath(const EnvOptions& options) {
  if (!options.robot_file.empty()) return MakeRobotFileTask(options.robot_file)->spec().model_file;
  if (!options.model_path.empty()) return options.model_path;
  return FindDataFile(MakeTask(options.robot)->spec().model_file);
}

SharedMjModel LoadEnvModel(const EnvOptions& options) {
  options.Validate();
  UniqueMjModel model = LoadMjModel(ResolveModelPath(options));
  MakeEnvTask(options)->Bind(*model);  // reject a model of another robot early
  return SharedMjModel(model.release(), MjModelDeleter());
}

Env::Env(const EnvOptions& options) : Env(options, LoadEnvModel(options)) {}

Env::Env(const EnvOptions& options, SharedMjModel model)
    : options_(options), task_(MakeEnvTask(options)), model_(std::move(model)) {
  options_.Validate();
  // A robot file's robot goes by the file's name (what a recording and a policy record).
  if (!options_.robot_file.empty()) options_.robot = task_->spec().name;
  COPYCAT_CHECK_ARG(model_ != nullptr, options_.robot, ": no model given");
  task_->Bind(*model_);
  data_ = MakeMjData(model_.get());
  timing_ = ResolveTiming(options_, task_->spec(), model_->opt.timestep);
  action_buffer_.assign(action_dim(), 0.0);
}

void Env::Reset(uint64_t seed) {
  rng_.Seed(seed);
  Reset();
}

void Env::ComputeDerived() {
  if (options_.contact_forces == ContactForces::kMujoco150 && task_->spec().uses_contact_forces) {
    mj_rnePostConstraint(model_.get(), data_.get());
  }
}

void Env::Reset() {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  task_->ApplyResetNoise(*m, *d, rng_);
  mj_forward(m, d);
  ComputeDerived();
  episode_step_ = 0;
  done_ = false;
}

StepResult Env::Step(const double* action, int size) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const std::string& name = task_->spec().name;
  const int nu = action_dim();
  if (size != nu) {
    throw InvalidArgument(StrCat(name, ": action has ", size, " elements; expected ", nu));
  }
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(action[i])) {
      throw InvalidArgument(StrCat(name, ": action[", i, "] is ", action[i], "; expected a finite number"));
    }
  }
  if (done_) {
    throw FailedPrecondition(StrCat(name,
                                    ": Step() called after the episode ended (or before the first Reset()); "
                                    "call Reset() first"));
  }

  const double* used = action;
  if (options_.clip_actions) {
    for (int i = 0; i < size; ++i) {
      action_buffer_[i] = std::clamp(action[i], action_low(i), action_high(i));
    }
    used = action_buffer_.data();
  }

  const double before = task_->BeforeStep(*m, *d, used);
  task_->ApplyCommand(*m, used, *d);
  const int warnings_before = InstabilityCount(*d);
  for (int k = 0; k < timing_.frame_skip; ++k) mj_step(m, d);
  ComputeDerived();

  StepResult r;
  r.reward = task_->Reward(*m, *d, used, before, timing_.dt_s) * timing_.reward_scale;
  r.terminated = !task_->Healthy(*m, *d);
  r.unstable = InstabilityCount(*d) != warnings_before;
  ++episode_step_;
  r.truncated = !r.terminated && (episode_step_ >= timing_.max_episode_steps || r.unstable);
  if (r.unstable) ++unstable_steps_;
  done_ = r.done();
  return r;
}

int Env::obs_dim(ObsMode mode) const {
  return mode == ObsMode::kFull ? task_->spec().full_obs_dim : task_->spec().positions_obs_dim;
}

void Env::Observe(ObsMode mode, double* out) const {
  if (mode == ObsMode::kFull) {
    task_->FullObservation(*model_, *data_, out);
  } else {
    task_->PositionObservation(*model_, *data_, out);
  }
}

std::vector<double> Env::Observe(ObsMode mode) const {
  std::vector<double> out(obs_dim(mode));
  Observe(mode, out.data());
  return out;
}

}  // namespace copycat::sim

namespace copycat::sim {

std::string Env::SaveState() const {
  const mjData& d = *data_;
  const std::string rng_state = rng_.SaveState();
  std::string out;
  auto put = [&out](const void* p, size_t n) { out.append(static_cast<const char*>(p), n); };
  const int32_t nbuffer = d.nbuffer;
  put(&nbuffer, sizeof(nbuffer));
  // The info header: everything before the buffer pointers (sizes, warnings, time, ...).
  put(&d, offsetof(mjData, buffer));
  put(d.buffer, static_cast<size_t>(d.nbuffer));
  put(&episode_step_, sizeof(episode_step_));
  put(&done_, sizeof(done_));
  put(&unstable_steps_, sizeof(unstable_steps_));
  const uint64_t n = rng_state.size();
  put(&n, sizeof(n));
  out += rng_state;
  return out;
}

void Env::RestoreState(const std::string& bytes) {
  mjData& d = *data_;
  size_t pos = 0;
  auto get = [&](void* p, size_t n) {
    COPYCAT_CHECK_ARG(pos + n <= bytes.size(), task_->spec().name, ": saved env state is truncated");
    std::memcpy(p, bytes.data() + pos, n);
    pos += n;
  };
  int32_t nbuffer = 0;
  get(&nbuffer, sizeof(nbuffer));
  COPYCAT_CHECK_ARG(nbuffer == d.nbuffer, task_->spec().name, ": saved env state has a ", nbuffer,
                    "-byte arena; this model's is ", d.nbuffer, " (another model?)");
  // Keep this mjData's own pointers: copy the header fields, then the arena.
  void* buffer = d.buffer;
  mjtNum* stack = d.stack;
  get(&d, offsetof(mjData, buffer));
  get(d.buffer, static_cast<size_t>(d.nbuffer));
  d.buffer = buffer;
  d.stack = stack;
  get(&episode_step_, sizeof(episode_step_));
  get(&done_, sizeof(done_));
  get(&unstable_steps_, sizeof(unstable_steps_));
  uint64_t n = 0;
  get(&n, sizeof(n));
  COPYCAT_CHECK_ARG(pos + n == bytes.size(), task_->spec().name, ": saved env state has a bad length");
  COPYCAT_CHECK_ARG(rng_.RestoreState(bytes.substr(pos, n)), task_->spec().name,
                    ": saved env state has an unreadable random-number state");
}

}  // namespace copycat::sim
