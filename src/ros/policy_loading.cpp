#include "copycat_ros/policy_loading.h"

#include <sys/stat.h>

#include <cstdio>

#include "copycat/common/check.h"
#include "copycat/nn/checkpoint.h"

namespace copycat_ros {

using copycat::StrCat;
using Response = copycat_imitation::LoadPolicy::Response;

void LoadPolicyCheckpoint(const std::string& path, Response* res, LoadedPolicy* out) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) {
    res->status = Response::NOT_FOUND;
    res->message = StrCat("policy checkpoint '", path, "' does not exist");
    return;
  }
  LoadedPolicy l;
  try {
    const copycat::nn::Checkpoint c = copycat::nn::Checkpoint::Load(path);
    if (c.kind.rfind("policy/", 0) != 0) {
      res->status = Response::INCOMPATIBLE;
      res->message = StrCat("'", path, "' holds '", c.kind, "', not an imitation policy (policy/*)");
      return;
    }
    l.policy = copycat::il::Policy::FromCheckpoint(c);
    const std::string bytes = c.Serialize();
    char buf[20];
    std::snprintf(buf, sizeof(buf), "%016llx",
                  static_cast<unsigned long long>(copycat::nn::Fnv1a(bytes.data(), bytes.size())));
    l.checksum = buf;
  } catch (const std::exception& e) {
    res->status = Response::CORRUPT;
    res->message = e.what();
    return;
  }
  res->status = Response::OK;
  *out = std::move(l);
}

void ProbePolicy(const std::string& path, copycat::il::Policy& policy, const copycat::nn::Mat& window,
                 Response* res) {
  const copycat::nn::Mat& a = policy.Act(window);
  if (a.allFinite()) return;
  res->status = Response::CORRUPT;
  res->message = StrCat("'", path,
                        "' rejected: its action on a probe window from the current state is not "
                        "finite (first value ",
                        a(0, 0), ")");
}

}  // namespace copycat_ros
