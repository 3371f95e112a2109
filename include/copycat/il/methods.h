// The offline methods, one registry. Each method registers itself from its own source file
// (the FCA model's variants in il/methods.cpp, keyframe in il/keyframe.cpp, CCIL in
// il/ccil.cpp) with what sets it apart: the model options it implies on top of its config,
// the hooks of its extra phase (il/method_hooks.h), and what it refuses before a grid starts.
// Its config is config/methods/<name>.yaml. A new method is its own file, registering with
//
//   const bool kRegistered = RegisterMethod({"my_method", MethodFamily::kSuccessor,
//                                            [](FcaOptions* o) { ... }, MakeMyHooks});
//
// and its config; nothing else names it. (A method with a section of options of its own, as
// keyframe and ccil have, also adds that section to il::TrainOptions.)
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "copycat/il/fca.h"
#include "copycat/il/method_hooks.h"

namespace copycat::il {

struct TrainOptions;

enum class MethodFamily {
  kBaseline,   // the paper's behavioural-cloning baselines: nothing against copycat shortcuts
  kFca,        // FCA and its ablations
  kSuccessor,  // the methods after FCA (docs/methods.md)
};

struct MethodInfo {
  std::string name;
  MethodFamily family = MethodFamily::kSuccessor;
  // The model options the method implies on top of its config's (e.g. no bottleneck).
  std::function<void(FcaOptions*)> apply;
  // Its extra phase; empty: none (the default hooks, which add nothing).
  std::function<std::unique_ptr<MethodHooks>(const TrainOptions&)> hooks;
  // What it refuses on a robot before any data is recorded (InvalidArgument); empty: nothing.
  std::function<void(const std::string& robot, const TrainOptions&)> check_robot;
};

// Adds `method` (at static initialisation; aborts with a message on a duplicate or an empty
// name, a programming error). Returns true, for a namespace-scope `const bool`.
bool RegisterMethod(MethodInfo method);
// Removes a method registered by a test.
void UnregisterMethod(const std::string& name);
// The method called `name`; InvalidArgument naming every registered one otherwise.
const MethodInfo& FindMethod(const std::string& name);
// The registered names: the paper's baselines, FCA and its ablations (each family in the
// order its file registers them), then the successors by name.
std::vector<std::string> MethodNames();
// Whether `method` is one of the paper's baselines, the methods that do nothing against copycat
// shortcuts. Every other method (FCA and its ablations, the methods after it, DAgger, any
// unregistered name) is compared with BC-OH in an experiment's claims.
bool IsBaseline(const std::string& method);
// The options `method` implies, applied to `model`; InvalidArgument for an unknown method.
void ApplyMethod(const std::string& method, FcaOptions* model);
// The hooks of `options.method`: its own, or the defaults, which add nothing.
std::unique_ptr<MethodHooks> MethodHooksFor(const TrainOptions& options);

// For a method's `apply`: behavioural cloning, without the bottleneck and the adversary.
inline void WithoutBottleneckOrAdversary(FcaOptions* o) {
  o->bottleneck = false;
  o->adversary = false;
}

}  // namespace copycat::il
