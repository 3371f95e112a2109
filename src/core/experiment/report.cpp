// results.csv and the paper-form markdown tables of an experiment.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "copycat/common/rng.h"
#include "copycat/common/table.h"
#include "copycat/experiment/experiment.h"
#include "copycat/il/trainer.h"

namespace copycat::experiment {
namespace {

// The paper's Table 1 (return, mean and std over 5 seeds) and Table 2 (action
// predictability of the expert and BC-OH), for the rows this project runs.
struct PaperValue {
  double mean, std;
};
const std::map<std::string, std::map<std::string, PaperValue>>& PaperTable1() {
  static const std::map<std::string, std::map<std::string, PaperValue>> t = {
      {"bc_so",
       {{"ant", {1300, 148}},
        {"hopper", {275, 40}},
        {"humanoid", {587, 58}},
        {"reacher", {-79, 5}},
        {"walker2d", {363, 86}},
        {"half_cheetah", {-38, 36}}}},
      {"bc_oh",
       {{"ant", {1750, 146}},
        {"hopper", {293, 83}},
        {"humanoid", {565, 80}},
        {"reacher", {-64, 4}},
        {"walker2d", {592, 124}},
        {"half_cheetah", {820, 60}}}},
      {"bc_oh_rnn",
       {{"ant", {-311, 150}},
        {"hopper", {315, 32}},
        {"humanoid", {367, 64}},
        {"reacher", {-75, 5}},
        {"walker2d", {190, 14}},
        {"half_cheetah", {830, 398}}}},
      {"dropout_bc",
       {{"ant", {830, 330}},
        {"hopper", {223, 49}},
        {"humanoid", {577, 65}},
        {"reacher", {-80, 7}},
        {"walker2d", {283, 194}},
        {"half_cheetah", {406, 165}}}},
      {"fca_no_adversary",
       {{"ant", {2030, 88}},
        {"hopper", {473, 129}},
        {"humanoid", {638, 101}},
        {"reacher", {-70, 3}},
        {"walker2d", {962, 189}},
        {"half_cheetah", {1260, 68}}}},
      {"fca_no_tca",
       {{"ant", {1629, 287}},
        {"hopper", {322, 74}},
        {"humanoid", {607, 58}},
        {"reacher", {-55, 3}},
        {"walker2d", {1310, 333}},
        {"half_cheetah", {795, 398}}}},
      {"fca_no_ib",
       {{"ant", {1970, 107}},
        {"hopper", {683, 132}},
        {"humanoid", {696, 48}},
        {"reacher", {-57, 4}},
        {"walker2d", {929, 266}},
        {"half_cheetah", {1260, 44}}}},
      {"fca",
       {{"ant", {2150, 34}},
        {"hopper", {1086, 262}},
        {"humanoid", {671, 61}},
        {"reacher", {-54, 4}},
        {"walker2d", {1296, 288}},
        {"half_cheetah", {1250, 42}}}},
      {"expert",
       {{"ant", {2348, 5}},
        {"hopper", {1780, 0}},
        {"humanoid", {4963, 47}},
        {"reacher", {-10, 0}},
        {"walker2d", {2428, 2}},
        {"half_cheetah", {1336, 4}}}},
      {"dagger_100",
       {{"ant", {2090, 34}},
        {"hopper", {978, 216}},
        {"reacher", {-52, 4}},
        {"walker2d", {701, 133}},
        {"half_cheetah", {1080, 86}}}},
      {"dagger_1000",
       {{"ant", {2240, 14}},
        {"hopper", {1120, 203}},
        {"reacher", {-15, 2}},
        {"walker2d", {2170, 174}},
        {"half_cheetah", {1270, 22}}}},
      // The paper's footnote: on Humanoid its two DAgger rows used 100k and 500k queries.
      {"dagger_100000", {{"humanoid", {688, 47}}}},
      {"dagger_500000", {{"humanoid", {812, 99}}}},
  };
  return t;
}
const std::map<std::string, std::map<std::string, double>>& PaperTable2() {
  static const std::map<std::string, std::map<std::string, double>> t = {
      {"expert",
       {{"ant", 6.91e-2},
        {"hopper", 8.60e-3},
        {"humanoid", 6.93e-1},
        {"reacher", 1.46e-5},
        {"walker2d", 2.47e-2},
        {"half_cheetah", 9.81e-2}}},
      {"bc_oh",
       {{"ant", 0.66e-2},
        {"hopper", 1.07e-3},
        {"humanoid", 0.18e-1},
        {"reacher", 0.32e-5},
        {"walker2d", 0.46e-2},
        {"half_cheetah", 2.97e-2}}},
  };
  return t;
}

struct Stat {
  double mean = std::nan(""), std = std::nan("");
  int n = 0;
};

// Mean and population std over the finite values.
Stat Over(const std::vector<double>& v) {
  Stat s;
  double sum = 0, sq = 0;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    sum += x;
    sq += x * x;
    ++s.n;
  }
  if (s.n == 0) return s;
  s.mean = sum / s.n;
  s.std = std::sqrt(std::max(0.0, sq / s.n - s.mean * s.mean));
  return s;
}

class Grid {
 public:
  explicit Grid(const ExperimentSummary& s) : s_(s) {
    std::set<std::string> seen_r, seen_m;
    for (const auto& e : s.experts) {
      if (seen_r.insert(e.robot).second) robots_.push_back(e.robot);
    }
    for (const auto& c : s.cells) {
      if (seen_r.insert(c.robot).second) robots_.push_back(c.robot);
      if (seen_m.insert(c.method).second) methods_.push_back(c.method);
    }
  }
  const std::vector<std::string>& robots() const { return robots_; }
  const std::vector<std::string>& methods() const { return methods_; }
  std::vector<double> Values(const std::string& robot, const std::string& method,
                             double CellResult::*field) const {
    std::vector<double> v;
    for (const auto& c : s_.cells) {
      if (c.robot == robot && c.method == method && std::isfinite(c.*field)) v.push_back(c.*field);
    }
    return v;
  }
  Stat Of(const std::string& robot, const std::string& method, double CellResult::*field) const {
    return Over(Values(robot, method, field));
  }
  const ExpertReference* Expert(const std::string& robot) const {
    for (const auto& e : s_.experts) {
      if (e.robot == robot) return &e;
    }
    return nullptr;
  }

 private:
  const ExperimentSummary& s_;
  std::vector<std::string> robots_, methods_;
};

std::string Cell(const Stat& s, const char* fmt) {
  if (s.n == 0) return "-";
  return Format(fmt, s.mean) + " ± " + Format(fmt, s.std) + (s.n < 5 ? Format(" (n=%d)", s.n) : "");
}

std::string PaperReturn(const std::string& method, const std::string& robot) {
  const auto& t = PaperTable1();
  const auto m = t.find(method);
  if (m == t.end()) return "";
  const auto r = m->second.find(robot);
  if (r == m->second.end()) return "";
  return Format(" [%.0f ± %.0f]", r->second.mean, r->second.std);
}

std::vector<std::string> Header(const Grid& g, const std::string& first) {
  std::vector<std::string> h = {first};
  for (const auto& r : g.robots()) h.push_back(r);
  return h;
}

template <typename T>
std::string Csv(const T& v) {
  if constexpr (std::is_same_v<T, double>) return std::isfinite(v) ? Format("%.9g", v) : "";
  if constexpr (std::is_same_v<T, int64_t>) return std::to_string(v);
  if constexpr (std::is_same_v<T, std::string>) return v;
}

struct CsvRow {
  std::vector<std::string> keys, values;
  template <typename T>
  void operator()(const char* key, const T& v) {
    keys.push_back(key);
    values.push_back(Csv(v));
  }
};

double Mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

}  // namespace

Interval BootstrapMeanDifference(const std::vector<double>& a, const std::vector<double>& b, uint64_t seed,
                                 int resamples) {
  Interval r;
  if (a.empty() || b.empty()) return r;
  r.estimate = Mean(a) - Mean(b);
  Rng rng(seed);
  std::vector<double> d(static_cast<size_t>(resamples));
  for (int k = 0; k < resamples; ++k) {
    double sa = 0, sb = 0;
    for (size_t i = 0; i < a.size(); ++i) sa += a[rng.Below(a.size())];
    for (size_t i = 0; i < b.size(); ++i) sb += b[rng.Below(b.size())];
    d[static_cast<size_t>(k)] = sa / static_cast<double>(a.size()) - sb / static_cast<double>(b.size());
  }
  std::sort(d.begin(), d.end());
  r.low = d[static_cast<size_t>(std::floor(0.025 * (resamples - 1)))];
  r.high = d[static_cast<size_t>(std::ceil(0.975 * (resamples - 1)))];
  return r;
}

namespace {

// The claim that a's mean is above b's, both sampled over seeds.
Claim SeedsClaim(const std::string& robot, const std::string& a, const std::string& b, std::string claim,
                 std::string measure, const std::vector<double>& va, const std::vector<double>& vb) {
  Claim c;
  c.robot = robot;
  c.claim = std::move(claim);
  c.measure = std::move(measure);
  c.a = a;
  c.b = b;
  c.n_a = static_cast<int>(va.size());
  c.n_b = static_cast<int>(vb.size());
  c.difference = BootstrapMeanDifference(va, vb, 0);
  return c;
}

}  // namespace

std::vector<Claim> Claims(const ExperimentSummary& s) {
  const Grid g(s);
  std::vector<Claim> out;
  for (const auto& r : g.robots()) {
    const ExpertReference* e = g.Expert(r);
    const std::vector<double> bp = g.Values(r, "bc_oh", &CellResult::action_predictability_equal_mse);
    if (e != nullptr && !bp.empty() && std::isfinite(e->action_predictability_equal_mse)) {
      Claim c;
      c.robot = r;
      c.claim = "bc_oh more predictable than the expert";
      c.measure = "expert minus bc_oh equal-sample predictability MSE";
      c.a = "expert";
      c.b = "bc_oh";
      // With repeated measurements of the expert (expert_repeats), their noise enters the
      // interval; a single one is taken as exact.
      const std::vector<double>& ep = e->action_predictability_equal_repeats;
      const bool repeated = ep.size() >= 2;
      c.n_a = repeated ? static_cast<int>(ep.size()) : 1;
      c.a_fixed = !repeated;
      c.n_b = static_cast<int>(bp.size());
      c.difference = BootstrapMeanDifference(
          repeated ? ep : std::vector<double>{e->action_predictability_equal_mse}, bp, 0);
      out.push_back(c);
    }
    const std::vector<double> bn = g.Values(r, "bc_oh", &CellResult::normalized_return);
    for (const auto& m : g.methods()) {
      if (il::IsBaseline(m) || bn.empty()) continue;
      const std::vector<double> mn = g.Values(r, m, &CellResult::normalized_return);
      if (mn.empty()) continue;
      out.push_back(
          SeedsClaim(r, m, "bc_oh", m + " above bc_oh", m + " minus bc_oh normalized return", mn, bn));
    }
    // The paper's Table 5 and its arrow figure: FCA's actions are less predictable from its own
    // past than BC-OH's (a higher equal-sample predictability MSE).
    const std::vector<double> fp = g.Values(r, "fca", &CellResult::action_predictability_equal_mse);
    if (!fp.empty() && !bp.empty()) {
      out.push_back(SeedsClaim(r, "fca", "bc_oh", "fca less predictable than bc_oh",
                               "fca minus bc_oh equal-sample predictability MSE", fp, bp));
    }
    // The paper's §5: "Our full method performs best, or tied best across all six
    // environments, among purely offline imitation methods". Tested against the runner-up
    // by mean, once every one of the paper's offline methods has a cell on the robot.
    const std::vector<double> fn = g.Values(r, "fca", &CellResult::normalized_return);
    std::string runner_up;
    std::vector<double> rn;
    bool all = !fn.empty();
    for (const auto& m : PaperOfflineMethods()) {
      if (m == "fca") continue;
      const std::vector<double> v = g.Values(r, m, &CellResult::normalized_return);
      all = all && !v.empty();
      if (!v.empty() && (rn.empty() || Mean(v) > Mean(rn))) runner_up = m, rn = v;
    }
    if (all) {
      Claim c = SeedsClaim(r, "fca", runner_up, "fca best or tied best among the paper's offline methods",
                           "fca minus the runner-up " + runner_up + " normalized return", fn, rn);
      c.tie_holds = true;
      out.push_back(c);
    }
  }
  return out;
}

const std::vector<std::string>& PaperOfflineMethods() {
  static const std::vector<std::string> m = {
      "bc_so", "bc_oh", "bc_oh_rnn", "dropout_bc", "fca_no_adversary", "fca_no_tca", "fca_no_ib", "fca"};
  return m;
}

std::string Claim::Verdict() const {
  if (!std::isfinite(difference.estimate)) return "-";
  if (n_b < 2 || (!a_fixed && n_a < 2)) return Format("too few seeds (%d vs %d)", n_a, n_b);
  if (tie_holds) {
    if (difference.low > 0) return "yes (best)";
    return difference.high < 0 ? "no (below " + b + ")" : "yes (tied)";
  }
  if (difference.low > 0) return "yes";
  if (difference.high < 0) return "no (reversed)";
  return difference.estimate > 0 ? "not shown (interval spans 0)" : "no (interval spans 0)";
}

std::string ClaimsCsv(const ExperimentSummary& s) {
  std::string source;
  for (const auto& c : s.cells) source = c.source;
  std::string out = "source,robot,claim,measure,difference,ci95_low,ci95_high,n_a,n_b,verdict\n";
  for (const Claim& c : Claims(s)) {
    out += Format("%s,%s,%s,%s,%.6g,%.6g,%.6g,%d,%d,%s\n", source.c_str(), c.robot.c_str(), c.claim.c_str(),
                  c.measure.c_str(), c.difference.estimate, c.difference.low, c.difference.high, c.n_a, c.n_b,
                  c.Verdict().c_str());
  }
  return out;
}

std::string PaperComparisonCsv(const ExperimentSummary& s) {
  const Grid g(s);
  std::string out =
      "robot,method,seeds,normalized_return,ci95_low,ci95_high,paper_return,paper_expert_return,"
      "paper_normalized_return\n";
  const auto& t = PaperTable1();
  for (const auto& r : g.robots()) {
    for (const auto& m : g.methods()) {
      std::vector<double> v;
      for (double x : g.Values(r, m, &CellResult::normalized_return)) {
        if (std::isfinite(x)) v.push_back(x);
      }
      if (v.empty()) continue;
      // The interval of the mean over seeds: the bootstrap of the claims, against 0.
      const Interval ci = BootstrapMeanDifference(v, {0.0}, 0);
      double paper = std::nan(""), paper_expert = std::nan("");
      if (t.count(m) && t.at(m).count(r)) paper = t.at(m).at(r).mean;
      if (t.at("expert").count(r)) paper_expert = t.at("expert").at(r).mean;
      const double paper_norm = std::isfinite(paper) ? NormalizedReturn(paper, paper_expert) : std::nan("");
      out += StrCat(r, ",", m, ",", v.size(), ",", Csv(ci.estimate), ",", Csv(ci.low), ",", Csv(ci.high), ",",
                    Csv(paper), ",", Csv(paper_expert), ",", Csv(paper_norm), "\n");
    }
  }
  return out;
}

std::string ResultsCsv(const ExperimentSummary& s) {
  std::string out;
  for (size_t i = 0; i < s.cells.size(); ++i) {
    CsvRow row;
    CellResult::Fields(s.cells[i], row);
    double expert_return = std::nan(""), expert_pred = std::nan(""), expert_equal = std::nan("");
    for (const auto& e : s.experts) {
      if (e.robot == s.cells[i].robot) {
        expert_return = e.return_mean;
        expert_pred = e.action_predictability_mse;
        expert_equal = e.action_predictability_equal_mse;
      }
    }
    row("expert_return", expert_return);
    row("expert_action_predictability_mse", expert_pred);
    row("expert_action_predictability_equal_mse", expert_equal);
    if (i == 0) out += Join(row.keys, ",") + "\n";
    out += Join(row.values, ",") + "\n";
  }
  return out;
}

std::string ResultsMarkdown(const ExperimentSummary& s) {
  const Grid g(s);
  std::string md;
  int64_t fewest = 0, most = 0, checkpoints = 0;
  for (const auto& c : s.cells) {
    fewest = fewest == 0 ? c.iterations : std::min(fewest, c.iterations);
    most = std::max(most, c.iterations);
    checkpoints = std::max(checkpoints, c.checkpoints);
  }
  const std::string iterations =
      fewest == most ? Format("%lld", static_cast<long long>(most))
                     : Format("%lld to %lld", static_cast<long long>(fewest), static_cast<long long>(most));
  md += Format(
      "### Table 1: return per episode (paper protocol), mean ± std over seeds; [the paper's value]\n\n"
      "Each seed's return is the mean over its last %lld checkpoints (%s iterations per run).\n\n",
      static_cast<long long>(checkpoints), iterations.c_str());
  {
    Table t(Header(g, "method"));
    for (const auto& m : g.methods()) {
      std::vector<std::string> row = {m};
      for (const auto& r : g.robots())
        row.push_back(Cell(g.Of(r, m, &CellResult::return_mean), "%.0f") + PaperReturn(m, r));
      t.AddRow(row);
    }
    std::vector<std::string> row = {"expert (TRPO)"};
    for (const auto& r : g.robots()) {
      const ExpertReference* e = g.Expert(r);
      row.push_back(e ? Format("%.0f ± %.0f", e->return_mean, e->return_std) + PaperReturn("expert", r)
                      : "-");
    }
    t.AddRow(row);
    md += t.ToMarkdown() + "\n";
  }
  md += "### Normalized return (return / expert return), mean ± std over seeds\n\n";
  {
    Table t(Header(g, "method"));
    for (const auto& m : g.methods()) {
      std::vector<std::string> row = {m};
      for (const auto& r : g.robots())
        row.push_back(Cell(g.Of(r, m, &CellResult::normalized_return), "%.3f"));
      t.AddRow(row);
    }
    md += t.ToMarkdown() + "\n";
  }
  // Where FCA stands against each other method, ablations included (the paper's reading of its
  // ablations rests on these differences).
  if (std::find(g.methods().begin(), g.methods().end(), "fca") != g.methods().end()) {
    md +=
        "### fca minus each other method: normalized return, 95% bootstrap interval over seeds "
        "(10,000 resamples)\n\n";
    Table t(Header(g, "fca minus"));
    for (const auto& m : g.methods()) {
      if (m == "fca") continue;
      std::vector<std::string> row = {m};
      for (const auto& r : g.robots()) {
        const std::vector<double> a = g.Values(r, "fca", &CellResult::normalized_return),
                                  b = g.Values(r, m, &CellResult::normalized_return);
        const Interval d = BootstrapMeanDifference(a, b, 0);
        row.push_back(
            a.size() < 2 || b.size() < 2
                ? "-"
                : Format("%+.3f [%+.3f, %+.3f]", d.estimate, d.low, d.high) +
                      (a.size() < 5 || b.size() < 5 ? Format(" (n=%zu vs %zu)", a.size(), b.size()) : ""));
      }
      t.AddRow(row);
    }
    md += t.ToMarkdown() + "\n";
  }
  // Tables 2 and 4 in both predictability forms: expert and policies, [the paper's value].
  auto predictability_table = [&](double ExpertReference::*expert_field, double CellResult::*cell_field) {
    Table t(Header(g, "policy"));
    std::vector<std::string> row = {"expert"};
    for (const auto& r : g.robots()) {
      const ExpertReference* e = g.Expert(r);
      std::string paper;
      if (PaperTable2().at("expert").count(r)) paper = Format(" [%.2e]", PaperTable2().at("expert").at(r));
      std::string spread;  // the equal-sample form's repeated measurements, as a policy's seeds
      if (e && expert_field == &ExpertReference::action_predictability_equal_mse &&
          e->action_predictability_equal_repeats.size() >= 2) {
        spread = " ± " + Format("%.2e", Over(e->action_predictability_equal_repeats).std) +
                 Format(" (n=%zu)", e->action_predictability_equal_repeats.size());
      }
      row.push_back(e && std::isfinite(e->*expert_field) ? Format("%.2e", e->*expert_field) + spread + paper
                                                         : "-");
    }
    t.AddRow(row);
    for (const auto& m : g.methods()) {
      std::vector<std::string> r2 = {m};
      for (const auto& r : g.robots()) {
        std::string paper;
        const auto p = PaperTable2().find(m);
        if (p != PaperTable2().end() && p->second.count(r)) paper = Format(" [%.2e]", p->second.at(r));
        r2.push_back(Cell(g.Of(r, m, cell_field), "%.2e") + paper);
      }
      t.AddRow(r2);
    }
    return t.ToMarkdown() + "\n";
  };
  md +=
      "### Tables 2 and 4: action predictability (test MSE of a_t from a_{t-1..t-9}); [the paper's "
      "value]\n\n";
  md += predictability_table(&ExpertReference::action_predictability_mse,
                             &CellResult::action_predictability_mse);
  md +=
      "### Tables 2 and 4, equal-sample: the same metric with 8,000 training and 2,000 test samples for "
      "every policy and the expert (eval::EqualSamplePredictability); [the paper's value]\n\n";
  md += predictability_table(&ExpertReference::action_predictability_equal_mse,
                             &CellResult::action_predictability_equal_mse);
  md +=
      "### Table 3: adversary probe, test MSE of a_{t-1} from [e_t, a_t] (higher = less copycat "
      "information)\n\n";
  {
    Table t(Header(g, "features"));
    for (const auto& m : g.methods()) {
      std::vector<std::string> row = {"[e_t, a_t] of " + m};
      bool any = false;
      for (const auto& r : g.robots()) {
        const Stat st = g.Of(r, m, &CellResult::probe_prev_from_embedding_and_action);
        any = any || st.n > 0;
        row.push_back(Cell(st, "%.2e"));
      }
      if (any) t.AddRow(row);
    }
    std::vector<std::string> row = {"a_t alone (bound)"};
    for (const auto& r : g.robots()) {
      std::vector<double> v;
      for (const auto& c : s.cells) {
        if (c.robot == r) v.push_back(c.probe_prev_from_action);
      }
      row.push_back(Cell(Over(v), "%.2e"));
    }
    t.AddRow(row);
    md += t.ToMarkdown() + "\n";
  }
  md += "### Tables 5 and 7: test MSE of a_t on held-out trajectories\n\n";
  {
    Table t(Header(g, "method"));
    for (const auto& m : g.methods()) {
      std::vector<std::string> row = {m};
      for (const auto& r : g.robots()) row.push_back(Cell(g.Of(r, m, &CellResult::test_bc), "%.4f"));
      t.AddRow(row);
    }
    md += t.ToMarkdown() + "\n";
  }
  md += "### The paper's claims on these runs\n\n";
  {
    Table t({"robot", "BC-OH more predictable than the expert", "fca above bc_oh (normalized return)",
             "DAgger, 1k queries (Humanoid 500k), above bc_oh",
             "fca vs DAgger, 100 queries (Humanoid 100k)"});
    auto compare = [&](const std::string& r, const std::string& a, const std::string& b, const char* yes,
                       const char* no) {
      const Stat sa = g.Of(r, a, &CellResult::normalized_return),
                 sb = g.Of(r, b, &CellResult::normalized_return);
      if (sa.n == 0 || sb.n == 0) return std::string("-");
      const std::string seeds = sa.n < 5 || sb.n < 5 ? Format(", n=%d vs %d", sa.n, sb.n) : "";
      return Format("%s (%.3f vs %.3f%s)", sa.mean > sb.mean ? yes : no, sa.mean, sb.mean, seeds.c_str());
    };
    for (const auto& r : g.robots()) {
      const ExpertReference* e = g.Expert(r);
      // The equal-sample form where the grid measured it (records from before it have 0).
      const bool equal = e && e->action_predictability_equal_mse > 0;
      const Stat bp =
          g.Of(r, "bc_oh",
               equal ? &CellResult::action_predictability_equal_mse : &CellResult::action_predictability_mse);
      const double ep = !e      ? std::nan("")
                        : equal ? e->action_predictability_equal_mse
                                : e->action_predictability_mse;
      std::string c1 = "-";
      if (bp.n > 0 && std::isfinite(ep)) {
        c1 = Format("%s (%.2e vs %.2e%s)", bp.mean < ep ? "yes" : "no", bp.mean, ep,
                    equal ? ", equal-sample" : "");
      }
      // The paper's two DAgger budgets; on Humanoid they are 100k and 500k queries (its footnote).
      const bool humanoid = r == "humanoid";
      const std::string few = humanoid ? "dagger_100000" : "dagger_100",
                        many = humanoid ? "dagger_500000" : "dagger_1000";
      t.AddRow({r, c1, compare(r, "fca", "bc_oh", "yes", "no"), compare(r, many, "bc_oh", "yes", "no"),
                compare(r, "fca", few, "fca above", "fca below")});
    }
    md += t.ToMarkdown() + "\n";
  }
  md +=
      "### The claims with 95% bootstrap intervals of the difference over seeds (10,000 resamples; "
      "claim 1 on the equal-sample predictability)\n\n";
  {
    Table t({"robot", "claim", "difference", "95% interval", "seeds", "holds"});
    for (const Claim& c : Claims(s)) {
      const bool pred = c.measure.find("predictability") != std::string::npos;
      const char* fmt = pred ? "%.2e" : "%.3f";
      t.AddRow({c.robot, c.claim, Format(fmt, c.difference.estimate),
                "[" + Format(fmt, c.difference.low) + ", " + Format(fmt, c.difference.high) + "]",
                Format("%d vs %d", c.n_a, c.n_b), c.Verdict()});
    }
    md += t.ToMarkdown();
  }
  return md;
}

}  // namespace copycat::experiment
