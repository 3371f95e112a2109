// The method registry (il/methods.h), and the methods that are options of the FCA model alone:
// the paper's baselines, FCA and its ablations, and the successors RAP and PALR.
#include "copycat/il/methods.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "copycat/common/check.h"
#include "copycat/il/trainer.h"

namespace copycat::il {
namespace {

struct Registry {
  std::mutex mutex;
  std::vector<std::unique_ptr<const MethodInfo>> methods;  // in registration order; FindMethod's
                                                           // references stay valid as it grows
};

Registry& TheRegistry() {
  static Registry r;
  return r;
}

const MethodInfo* Lookup(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& m : r.methods)
    if (m->name == name) return m.get();
  return nullptr;
}

}  // namespace

bool RegisterMethod(MethodInfo method) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const bool duplicate =
      std::any_of(r.methods.begin(), r.methods.end(), [&](const auto& m) { return m->name == method.name; });
  if (method.name.empty() || duplicate || !method.apply) {
    std::fprintf(stderr, "copycat: method '%s' registered %s\n", method.name.c_str(),
                 method.name.empty() ? "without a name"
                 : duplicate         ? "twice"
                                     : "without its options");
    std::abort();
  }
  r.methods.push_back(std::make_unique<const MethodInfo>(std::move(method)));
  return true;
}

void UnregisterMethod(const std::string& name) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.methods.erase(
      std::remove_if(r.methods.begin(), r.methods.end(), [&](const auto& m) { return m->name == name; }),
      r.methods.end());
}

std::vector<std::string> MethodNames() {
  std::vector<const MethodInfo*> sorted;
  {
    Registry& r = TheRegistry();
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& m : r.methods) sorted.push_back(m.get());
  }
  // One file registers each of the first two families, in its own order; the successors come
  // from several files, whose order of static initialisation is not defined: by name.
  std::stable_sort(sorted.begin(), sorted.end(), [](const MethodInfo* a, const MethodInfo* b) {
    if (a->family != b->family) return a->family < b->family;
    return a->family == MethodFamily::kSuccessor && a->name < b->name;
  });
  std::vector<std::string> names;
  for (const MethodInfo* m : sorted) names.push_back(m->name);
  return names;
}

const MethodInfo& FindMethod(const std::string& name) {
  if (const MethodInfo* m = Lookup(name)) return *m;
  throw InvalidArgument(StrCat("unknown method '", name, "'; expected one of: ", Join(MethodNames())));
}

bool IsBaseline(const std::string& method) {
  const MethodInfo* m = Lookup(method);
  return m != nullptr && m->family == MethodFamily::kBaseline;
}

void ApplyMethod(const std::string& method, FcaOptions* model) { FindMethod(method).apply(model); }

std::unique_ptr<MethodHooks> MethodHooksFor(const TrainOptions& options) {
  const MethodInfo& m = FindMethod(options.method);
  return m.hooks ? m.hooks(options) : std::make_unique<MethodHooks>();
}

namespace {

void TwoStage(FcaOptions* o) { o->ib_recipe = IbRecipe::kTwoStage; }

// The bottleneck methods follow the appendix's two stages (TCA, then IB-F on its E);
// fca_joint is the one-stage variant, fca_frozen_encoder keeps E fixed in stage 2.
const bool kRegistered = [] {
  const auto paper = [](const char* name, MethodFamily family, std::function<void(FcaOptions*)> apply) {
    RegisterMethod({name, family, std::move(apply), nullptr, nullptr});
  };
  using F = FcaOptions;
  constexpr MethodFamily kBase = MethodFamily::kBaseline, kFca = MethodFamily::kFca;
  paper("bc_so", kBase, [](F* o) {
    WithoutBottleneckOrAdversary(o);
    o->mask_history = true;
  });
  paper("bc_oh", kBase, WithoutBottleneckOrAdversary);
  paper("bc_oh_rnn", kBase, [](F* o) {
    WithoutBottleneckOrAdversary(o);
    o->encoder = EncoderType::kGru;
  });
  paper("dropout_bc", kBase, [](F* o) {
    WithoutBottleneckOrAdversary(o);
    if (o->input_dropout == 0) o->input_dropout = 0.5;
  });
  paper("fca", kFca, TwoStage);
  paper("fca_no_adversary", kFca, [](F* o) {
    o->adversary = false;
    TwoStage(o);
  });
  paper("fca_no_tca", kFca, [](F* o) {
    o->target_conditioned = false;
    TwoStage(o);
  });
  paper("fca_no_ib", kFca, [](F* o) { o->bottleneck = false; });
  // The paper's Table 4 "w/o IB & TCA": the unconditioned adversary alone.
  paper("fca_no_ib_no_tca", kFca, [](F* o) {
    o->bottleneck = false;
    o->target_conditioned = false;
  });
  paper("fca_joint", kFca, [](F* o) { o->ib_recipe = IbRecipe::kJoint; });
  paper("fca_frozen_encoder", kFca, [](F* o) {
    TwoStage(o);
    o->stage2_frozen_encoder = true;
  });
  // RAP: BC with residual branches (il/fca.h). PALR: BC with the HSCIC penalty, at the PALR
  // paper's beta unless the config sets one; palr_b64 is the same at this protocol's batch (its
  // config).
  const auto palr = [](F* o) {
    WithoutBottleneckOrAdversary(o);
    if (o->hscic_weight == 0) o->hscic_weight = 10;
  };
  paper("rap", MethodFamily::kSuccessor, [](F* o) {
    WithoutBottleneckOrAdversary(o);
    o->residual_branches = true;
  });
  paper("palr", MethodFamily::kSuccessor, palr);
  paper("palr_b64", MethodFamily::kSuccessor, palr);
  return true;
}();

}  // namespace
}  // namespace copycat::il
