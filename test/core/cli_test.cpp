// The `copycat` executable end to end: exit codes, stdout/stderr separation, messages.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "copycat/il/policy.h"
#include "copycat/il/trainer.h"
#include "copycat/nn/checkpoint.h"
#include "copycat/nn/gemm.h"

namespace {

struct CliRun {
  int code = -1;
  std::string out;  // stdout only; stderr goes to a file
  std::string err;
};

// `env`: assignments put before the command (e.g. "COPYCAT_GEMM_KERNEL=eigen").
CliRun Copycat(const std::string& args, const std::string& env = "") {
  const std::string err_path = ::testing::TempDir() + "/cli_test_stderr.txt";
  const std::string cmd =
      (env.empty() ? "" : env + " ") + std::string(COPYCAT_CLI) + " " + args + " 2>" + err_path;
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* f = fopen(err_path.c_str(), "r")) {
    while ((n = fread(buf.data(), 1, buf.size(), f)) > 0) r.err.append(buf.data(), n);
    fclose(f);
  }
  return r;
}

// One argument quoted for the shell popen runs (the test's own shell, not copycat's).
std::string ShellQuote(const std::string& a) {
  std::string q = "'";
  for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

TEST(Cli, AnOutputPathIsNeverShellText) {
  const std::string parent = ::testing::TempDir() + "/cli_noshell_" + std::to_string(::getpid());
  std::system(("mkdir -p " + ShellQuote(parent)).c_str());
  const std::string config = parent + "/grid.yaml";
  std::ofstream(config) << "experiment: {source: smooth, robots: [hopper], methods: [bc_oh], seeds: [0]}\n";
  // Quotes, spaces, $() and a newline: a shell would run the touch commands.
  const std::string out =
      parent + "/x'; touch " + parent + "/INJECTED; echo '$(touch " + parent + "/INJECTED2) a\nb";
  const CliRun r =
      Copycat("experiment --config " + ShellQuote(config) + " --out " + ShellQuote(out) + " --report");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Exists(out + "/results.csv")) << r.err;  // written where it was asked, name and all
  EXPECT_FALSE(Exists(parent + "/INJECTED"));
  EXPECT_FALSE(Exists(parent + "/INJECTED2"));
  std::system(("rm -rf " + ShellQuote(parent)).c_str());
}

// Peak resident memory (MB) of the children waited for so far.
double ChildrenPeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_maxrss / 1024.0;
}

TEST(Cli, CraftedCheckpointsAreRefusedBeforeTheyAllocate) {
  const std::string dir = ::testing::TempDir() + "/cli_crafted_" + std::to_string(::getpid());
  std::system(("mkdir -p " + ShellQuote(dir)).c_str());
  // A 1 MB file whose blob claims 2 GiB (checksum fixed up, so only the claim is wrong).
  {
    copycat::nn::Checkpoint c;
    c.kind = "expert/trpo";
    std::string noise(1 << 20, '\0');
    uint64_t x = 88172645463325252ull;
    for (char& ch : noise) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      ch = static_cast<char>(x);
    }
    c.blobs.emplace_back("state", noise);
    std::string bytes = c.Serialize();
    const size_t at = bytes.find("state") + 5;
    const uint64_t claim = uint64_t{2} << 30;
    std::memcpy(&bytes[at], &claim, 8);
    const uint64_t sum = copycat::nn::Fnv1a(bytes.data(), bytes.size() - 8);
    std::memcpy(&bytes[bytes.size() - 8], &sum, 8);
    std::ofstream(dir + "/blob.ckpt", std::ios::binary) << bytes;
  }
  // A small policy whose metadata says width 12000.
  {
    copycat::il::PolicyInfo info;
    info.method = "bc_oh";
    info.obs_dim = 5;
    info.act_dim = 3;
    copycat::il::FcaOptions o;
    copycat::il::ApplyMethod("bc_oh", &o);
    o.width = 16;
    o.embedding = 4;
    copycat::il::Policy(info, o, 1).Save(dir + "/small.ckpt");
    copycat::nn::Checkpoint c = copycat::nn::Checkpoint::Load(dir + "/small.ckpt");
    const size_t w = c.metadata.find("width: 16");
    ASSERT_NE(w, std::string::npos) << c.metadata;
    c.metadata.replace(w, 9, "width: 12000");
    c.Save(dir + "/width.ckpt");
  }
  const CliRun blob = Copycat("evaluate --policy " + ShellQuote(dir + "/blob.ckpt") + " --episodes 1");
  EXPECT_EQ(blob.code, 1);
  EXPECT_NE(blob.err.find("blob 'state' claims 2147483648 bytes"), std::string::npos) << blob.err;
  const CliRun width = Copycat("evaluate --policy " + ShellQuote(dir + "/width.ckpt") + " --episodes 1");
  EXPECT_EQ(width.code, 1);
  EXPECT_NE(width.err.find("model.width 12000"), std::string::npos) << width.err;
  EXPECT_LT(ChildrenPeakRssMb(), 300.0);  // every copycat this test binary has run so far
  std::system(("rm -rf " + ShellQuote(dir)).c_str());
}

TEST(Cli, HelpListsTheCommands) {
  const CliRun r = Copycat("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("envs"), std::string::npos);
  EXPECT_NE(r.out.find("bench"), std::string::npos);
  EXPECT_EQ(Copycat("envs --help").code, 0);
  EXPECT_EQ(Copycat("bench --help").code, 0);
}

TEST(Cli, EnvsPrintsOneRowPerRobot) {
  const CliRun r = Copycat("envs");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* robot : {"hopper", "walker2d", "half_cheetah", "ant", "humanoid", "reacher"}) {
    EXPECT_NE(r.out.find(std::string("| ") + robot), std::string::npos) << robot;
  }
  EXPECT_NE(r.out.find("skip 1, dt 0.002 s, limit 2000, reward x 0.25"), std::string::npos);
}

TEST(Cli, CountsMustBePositiveAndRobotsKnown) {
  for (const char* bad : {"0", "-5"}) {
    const CliRun r = Copycat(std::string("pipeline --iterations ") + bad);
    EXPECT_EQ(r.code, 1) << bad;
    EXPECT_NE(r.err.find(std::string("copycat pipeline: error: --iterations is ") + bad +
                         "; expected an integer in 1..1000000000"),
              std::string::npos)
        << r.err;
  }
  const CliRun e = Copycat("evaluate --policy x.ckpt --episodes 0");
  EXPECT_NE(e.err.find("--episodes is 0; expected an integer in 1..1000000"), std::string::npos) << e.err;
  // Bounded: a count whose scaled quantities would overflow (the report interval, the kept
  // checkpoints) is refused before any work, here before the bag is even read.
  for (const char* huge : {"3000000000000000", "1000000001"}) {
    const CliRun t = Copycat(std::string("train --method bc_oh --demos /nonexistent.bag --out /tmp/x.ckpt "
                                         "--iterations ") +
                             huge);
    EXPECT_EQ(t.code, 1);
    EXPECT_NE(t.err.find(std::string("copycat train: error: --iterations is ") + huge +
                         "; expected an integer in 1..1000000000"),
              std::string::npos)
        << t.err;
  }
  const CliRun digits = Copycat("train --method bc_oh --demos x.bag --iterations 30000000000000000000000");
  EXPECT_NE(digits.err.find("expected an integer (at most 19 digits)"), std::string::npos) << digits.err;
  // An output that cannot be written is refused before the recording, not after it.
  const CliRun dir_out = Copycat("record --env hopper --transitions 1000000 --out " + ::testing::TempDir());
  EXPECT_EQ(dir_out.code, 1);
  EXPECT_NE(dir_out.err.find("--out '" + ::testing::TempDir() + "' is a directory; expected a file name"),
            std::string::npos)
      << dir_out.err;
  EXPECT_EQ(dir_out.err.find("record hopper"), std::string::npos) << "it recorded first: " << dir_out.err;
  const CliRun seed = Copycat("record --env hopper --seed -1");
  EXPECT_NE(seed.err.find("--seed is -1; expected >= 0"), std::string::npos) << seed.err;
  const CliRun robot = Copycat("record --env hopperx --out /dev/null");
  EXPECT_EQ(robot.code, 1);
  EXPECT_NE(robot.err.find("unknown robot 'hopperx'; expected one of"), std::string::npos) << robot.err;
  const CliRun source = Copycat("pipeline --env hopperx");
  EXPECT_NE(source.err.find("unknown robot 'hopperx'"), std::string::npos) << source.err;
}

// A benchmark refuses, before it measures anything, an option it would ignore (another
// benchmark's), a duration that would measure nothing or never end, and out-of-range counts;
// trpo's documented --gym-steps 0 (no curves) is accepted. `envs` refuses the options its mode
// would ignore, `experiment` the Slurm launcher's options without --launcher slurm, and the
// data and training commands the options of another source, mode or method.
TEST(Cli, OptionsThatWouldBeIgnoredAndEmptyDurationsAreRefused) {
  const struct {
    const char* args;
    const char* error;
  } cases[] = {
      {"bench nn --robots hopper",
       "--robots is not an option of benchmark nn; benchmark nn takes --seconds, --repeats, --no-torch, "
       "--no-hscic"},
      {"bench ros --repeats 3", "--repeats is not an option of benchmark ros; benchmark ros takes --seconds"},
      {"bench envs --minutes 3", "--minutes is not an option of benchmark envs"},
      {"bench nn --seconds 0", "copycat bench: error: --seconds is 0; expected > 0"},
      {"bench envs --seconds -0.5", "--seconds is -0.5; expected > 0"},
      {"bench trpo --gym-steps -1", "--gym-steps is -1; expected an integer in 0..1000000000000"},
      // --gym-steps 0 passes; the error is the next option's.
      {"bench trpo --gym-steps 0 --minutes 0", "--minutes is 0; expected > 0"},
      {"bench train --iterations 0", "--iterations is 0; expected an integer in 1..1000000000"},
      {"bench nn --repeats 0", "--repeats is 0; expected an integer in 1..10000"},
      {"bench nn envs", "one benchmark at a time; got 'nn' and 'envs'"},
      {"bench nnx", "unknown benchmark 'nnx'; expected: envs, nn, trpo, train, ros"},
      // The same for envs' modes.
      {"envs --steps 100",
       "copycat envs: error: --steps is not an option of the robot table (no --check, --rollout or --urdf)"},
      {"envs --check --protocol gym",
       "--protocol is not an option of --check; --check takes --check, --steps"},
      {"envs --urdf hopper --seed 3", "--seed is not an option of --urdf"},
      {"envs --check --rollout hopper", "--check, --rollout and --urdf are separate modes; give one"},
      // And for experiment's Slurm launcher.
      {"experiment --partition short --list",
       "copycat experiment: error: --partition goes with --launcher slurm"},
      {"experiment --dry-run --list", "--dry-run goes with --launcher slurm"},
      {"experiment --launcher slurm --poll 3 --dry-run", "--poll goes with --wait"},
      // A source's, a mode's or a method's options with another (refused before any file is read).
      {"evaluate --robot r.yaml --policy p.ckpt --demos d.bag --episodes 5",
       "--episodes is not an option of --robot (tracking)"},
      {"evaluate --policy p.ckpt --all-demos", "--all-demos goes with --robot"},
      {"import-bag --robot r.yaml --in y.bag --protocol gym", "--protocol is not an option of --robot"},
      {"import-bag --env hopper --in y.bag --align linear",
       "--align is not an option of --env; --env takes --in, --env, --protocol, --expert, --out"},
      {"train --method bc_oh --demos x.bag --queries 5", "--queries goes with --method dagger"},
      {"train --method dagger --demos x.bag --precision bf16",
       "--precision is not an option of --method dagger"},
      {"record --robot r.yaml --expert e.ckpt --protocol gym", "--protocol goes with --env (a gym robot)"},
  };
  for (const auto& c : cases) {
    const CliRun r = Copycat(c.args);
    EXPECT_EQ(r.code, 1) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.error), std::string::npos) << c.args << ": " << r.err;
    EXPECT_EQ(r.out, "") << c.args;  // nothing measured
  }
}

// The cells of the markdown row whose first cell is `first` (trimmed), or none.
std::vector<std::string> MarkdownRow(const std::string& text, const std::string& first) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    std::string cell;
    std::getline(row, cell, '|');  // before the first bar
    while (std::getline(row, cell, '|')) {
      const size_t a = cell.find_first_not_of(' '), b = cell.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    }
    if (!cells.empty() && cells[0] == first) return cells;
  }
  return {};
}

// The main job's in-process pipeline on a tiny schedule: the comparison table has the expert,
// BC-OH and FCA, and each of the paper's claims reads the table's own numbers and says yes
// exactly when they point the paper's way.
// --precision takes fp32 or bf16 and says so; bf16 where this CPU lacks it is refused naming the
// fallback option (the training itself is Train.Bf16TrainsReproducibly...).
TEST(Cli, APrecisionIsNamedAndAnUnknownOneListsTheKnown) {
  const CliRun r = Copycat("train --method bc_oh --demos /nonexistent.bag --precision fp16");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--precision: unknown value 'fp16'; expected one of: fp32, bf16"), std::string::npos)
      << r.err;
  const CliRun e = Copycat("experiment --config " + std::string(COPYCAT_SOURCE_DIR) +
                           "/config/experiments/bf16_study.yaml --precision fp16 --list");
  EXPECT_NE(e.code, 0);
  EXPECT_NE(e.err.find("--precision: unknown value 'fp16'; expected one of: fp32, bf16"), std::string::npos)
      << e.err;
}

TEST(Cli, PipelinePrintsTheComparisonAndClaimsFromItsOwnNumbers) {
  const std::string dir = ::testing::TempDir() + "/cli_pipeline_" + std::to_string(::getpid());
  const CliRun r = Copycat("pipeline --env hopper --transitions 2000 --iterations 200 --episodes 2 --out " +
                           ShellQuote(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  // The schedule next to the claims: the methods trained at once, one per core (two here).
  EXPECT_NE(r.out.find("200 iterations per method (the paper: 300000)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Schedule: 200 iterations per method, "), std::string::npos) << r.out;
  const auto expert = MarkdownRow(r.out, "expert"), bc = MarkdownRow(r.out, "bc_oh"),
             fca = MarkdownRow(r.out, "fca");
  ASSERT_GE(expert.size(), 5u) << r.out;
  ASSERT_GE(bc.size(), 5u) << r.out;
  ASSERT_GE(fca.size(), 5u) << r.out;
  EXPECT_EQ(expert[2], "1.000");
  // Columns: policy, return, normalized return, predictability, equal-sample predictability.
  const double e_pred = std::stod(expert[4]), b_pred = std::stod(bc[4]), f_pred = std::stod(fca[4]);
  const double b_norm = std::stod(bc[2]), f_norm = std::stod(fca[2]);
  const auto claim = [&](const std::string& start) {
    std::istringstream in(r.out);
    for (std::string line; std::getline(in, line);) {
      if (line.find("| " + start) == 0) return line;
    }
    return std::string();
  };
  const std::string c1 = claim("1. bc_oh is more predictable than the expert"),
                    c2 = claim("2. fca has a higher normalized return than bc_oh"),
                    c3 = claim("3. fca's actions are less predictable than bc_oh's");
  ASSERT_FALSE(c1.empty() || c2.empty() || c3.empty()) << r.out;
  const auto says = [](const std::string& line, bool yes, const std::string& numbers) {
    return line.find(std::string(yes ? "| yes (" : "| no (") + numbers + ")") != std::string::npos;
  };
  EXPECT_TRUE(says(c1, b_pred < e_pred, bc[4] + " vs " + expert[4])) << c1;
  EXPECT_TRUE(says(c2, f_norm > b_norm, fca[2] + " vs " + bc[2])) << c2;
  EXPECT_TRUE(says(c3, f_pred > b_pred, fca[4] + " vs " + bc[4])) << c3;
  std::system(("rm -rf " + ShellQuote(dir)).c_str());
}

TEST(Cli, AnyIterationCountFromOneTrainsAndAnEmptyTestSplitIsAWarning) {
  const std::string dir = ::testing::TempDir() + "/cli_iters_" + std::to_string(::getpid());
  std::system(("mkdir -p " + ShellQuote(dir)).c_str());
  const std::string bag = dir + "/one.bag";
  const CliRun rec = Copycat("record --env hopper --protocol gym --transitions 200 --out " + ShellQuote(bag));
  ASSERT_EQ(rec.code, 0) << rec.err;  // one episode (up to 1000 steps)
  for (const char* method : {"bc_oh", "fca"}) {
    for (const char* n : {"1", "2", "7"}) {
      const CliRun r = Copycat(std::string("train --method ") + method + " --iterations " + n + " --demos " +
                               ShellQuote(bag) + " --out " + ShellQuote(dir + "/p.ckpt"));
      if (std::string(method) == "fca" && std::string(n) == "1") {  // two stages need two iterations
        EXPECT_EQ(r.code, 1);
        EXPECT_NE(r.err.find("needs >= 2 (one per stage)"), std::string::npos) << r.err;
        continue;
      }
      EXPECT_EQ(r.code, 0) << method << " " << n << ": " << r.err;
      EXPECT_NE(r.err.find("the test split is empty"), std::string::npos) << r.err;
    }
  }
  std::system(("rm -rf " + ShellQuote(dir)).c_str());
}

TEST(Cli, EnvsCheckPasses) {
  const CliRun r = Copycat("envs --check --steps 100");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("all robots OK"), std::string::npos);
}

TEST(Cli, RolloutIsSeededCsv) {
  const CliRun a = Copycat("envs --rollout hopper --protocol gym --steps 5 --seed 3");
  ASSERT_EQ(a.code, 0) << a.err;
  std::istringstream lines(a.out);
  std::string header, line;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("step,a0,a1,a2,reward,done,o0,", 0), 0u) << header;
  int rows = 0, fields = 0;
  while (std::getline(lines, line)) {
    ++rows;
    fields = 1;
    for (char c : line) fields += c == ',';
  }
  EXPECT_EQ(rows, 5);
  EXPECT_EQ(fields, 1 + 3 + 2 + 11);
  EXPECT_EQ(a.out, Copycat("envs --rollout hopper --protocol gym --steps 5 --seed 3").out);
  EXPECT_NE(a.out, Copycat("envs --rollout hopper --protocol gym --steps 5 --seed 4").out);
}

TEST(Cli, BadInputIsAClearErrorOnStderr) {
  CliRun r = Copycat("envs --rollout spider");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("unknown robot 'spider'"), std::string::npos) << r.err;
  r = Copycat("envs --bogus");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("unknown option '--bogus'"), std::string::npos) << r.err;
  r = Copycat("envs --rollout hopper --steps many");
  EXPECT_NE(r.err.find("--steps is 'many'; expected an integer"), std::string::npos) << r.err;
  r = Copycat("envs --rollout hopper --protocol gymnasium");
  EXPECT_NE(r.err.find("gym, paper"), std::string::npos) << r.err;
  EXPECT_EQ(Copycat("frobnicate").code, 2);
}

TEST(Cli, RecordTrainEvaluateChain) {
  const std::string dir = ::testing::TempDir() + "/cli_chain";
  const std::string expert = std::string(COPYCAT_SOURCE_DIR) + "/experts/hopper/expert.ckpt";
  CliRun r = Copycat("record --env hopper --expert " + expert + " --transitions 300 --seed 1 --out " + dir +
                     "/d.bag");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("recorded hopper"), std::string::npos);
  r = Copycat("train --method bc_oh --demos " + dir + "/d.bag --iterations 200 --out " + dir + "/p.ckpt");
  ASSERT_EQ(r.code, 0) << r.err;
  // COPYCAT_GEMM_KERNEL: the default kernel named gives the same bits; another one (if this
  // build has one) the same training on other roundings; a kernel this build lacks, or an
  // unknown name, is an error that names it.
  const auto kernels = copycat::nn::AvailableGemmKernels();
  const auto params = [](const std::string& path) {
    const auto policy = copycat::il::Policy::Load(path);
    std::vector<copycat::nn::Mat> p;
    for (const auto& param : policy->model().Params()) p.push_back(*param.value);
    return p;
  };
  const std::string best = copycat::nn::Name(kernels.back());
  r = Copycat("train --method bc_oh --demos " + dir + "/d.bag --iterations 200 --out " + dir + "/best.ckpt",
              "COPYCAT_GEMM_KERNEL=" + best);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(params(dir + "/best.ckpt"), params(dir + "/p.ckpt")) << best;
  r = Copycat("train --method bc_oh --demos " + dir + "/d.bag --iterations 200 --out " + dir + "/eigen.ckpt",
              "COPYCAT_GEMM_KERNEL=eigen");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(params(dir + "/eigen.ckpt") == params(dir + "/p.ckpt"), kernels.size() == 1) << best;
  r = Copycat("envs", "COPYCAT_GEMM_KERNEL=avx1024");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown GEMM kernel 'avx1024'; expected one of: eigen, avx2, avx512"),
            std::string::npos)
      << r.err;
  if (kernels.back() != copycat::nn::GemmKernel::kAvx512) {
    r = Copycat("envs", "COPYCAT_GEMM_KERNEL=avx512");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("'avx512' is not built into this binary"), std::string::npos) << r.err;
  }
  r = Copycat("evaluate --policy " + dir + "/p.ckpt --episodes 2 --predictability --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"policy\"", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"robot\": \"hopper\""), std::string::npos);
  EXPECT_NE(r.out.find("\"action_predictability_mse\": "), std::string::npos) << r.out;
  // Valid JSON (yaml-cpp reads JSON): a locomotion robot reports a finite forward speed.
  const YAML::Node j = YAML::Load(r.out);
  EXPECT_EQ(j["episodes"].as<int>(), 2);
  EXPECT_TRUE(std::isfinite(j["mean_forward_speed"].as<double>())) << r.out;
  EXPECT_TRUE(std::isfinite(j["action_predictability_mse"].as<double>())) << r.out;
  EXPECT_EQ(j["predictability_seed"].as<int>(), 0);
  // The measurement's own seed: --seed's by default; another one moves the predictability of
  // the very same episodes, never the return.
  const YAML::Node same =
      YAML::Load(Copycat("evaluate --policy " + dir +
                         "/p.ckpt --episodes 2 --predictability --predictability-seed 0 --json")
                     .out);
  EXPECT_EQ(same["action_predictability_equal_mse"].as<double>(),
            j["action_predictability_equal_mse"].as<double>());
  const YAML::Node other =
      YAML::Load(Copycat("evaluate --policy " + dir +
                         "/p.ckpt --episodes 2 --predictability --predictability-seed 5 --json")
                     .out);
  EXPECT_EQ(other["predictability_seed"].as<int>(), 5);
  EXPECT_EQ(other["mean_return"].as<double>(), j["mean_return"].as<double>());
  EXPECT_NE(other["action_predictability_equal_mse"].as<double>(),
            j["action_predictability_equal_mse"].as<double>());
  r = Copycat("evaluate --policy " + dir + "/p.ckpt --episodes 2 --predictability-seed 5");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--predictability-seed needs --predictability"), std::string::npos) << r.err;
  // The training run left its curve (and its PNG) beside the policy.
  std::ifstream curve(dir + "/p.curve.csv");
  std::string header;
  std::getline(curve, header);
  EXPECT_EQ(header, "iteration,bc,kl,adversary,d,penalty,total,test_bc,lr_factor,its_per_s,elapsed_s");
  EXPECT_TRUE(Exists(dir + "/p.curve.png"));
  // The trace: one row per step of each episode, its rewards summing to the returns.
  r = Copycat("evaluate --policy " + dir + "/p.ckpt --episodes 2 --json --trace " + dir + "/trace.csv");
  ASSERT_EQ(r.code, 0) << r.err;
  const YAML::Node traced = YAML::Load(r.out);
  std::ifstream trace(dir + "/trace.csv");
  std::getline(trace, header);
  EXPECT_EQ(header, "episode,step,obs_0,obs_1,obs_2,obs_3,obs_4,act_0,act_1,act_2,reward,done");
  int steps = 0, dones = 0;
  double reward = 0;
  for (std::string line; std::getline(trace, line); ++steps) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 12u) << line;
    reward += std::stod(f[10]);
    dones += f[11] == "1";
  }
  EXPECT_EQ(dones, 2);
  EXPECT_NEAR(steps, 2 * traced["mean_length"].as<double>(), 1e-9);
  EXPECT_NEAR(reward, 2 * traced["mean_return"].as<double>(), 1e-6 * std::abs(reward) + 1e-6);
  // Reacher does not travel: null, not a bare nan.
  r = Copycat("evaluate --policy " + std::string(COPYCAT_SOURCE_DIR) +
              "/experts/reacher/expert.ckpt --episodes 1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(YAML::Load(r.out)["mean_forward_speed"].IsNull()) << r.out;
  // Bad inputs: an unknown method, a missing bag, an expert for another robot.
  r = Copycat("train --method gail --demos " + dir + "/d.bag");
  EXPECT_NE(r.err.find("unknown method 'gail'; expected one of: bc_so"), std::string::npos) << r.err;
  r = Copycat("train --method fca --demos " + dir + "/nope.bag");
  EXPECT_NE(r.err.find("nope.bag"), std::string::npos) << r.err;
  r = Copycat("record --env walker2d --expert " + expert + " --out " + dir + "/w.bag");
  EXPECT_NE(r.err.find("is for 'hopper'"), std::string::npos) << r.err;
  EXPECT_EQ(r.code, 1);
}

TEST(Cli, EvaluateRunsTheAdversaryProbeOnABag) {
  const std::string dir = ::testing::TempDir() + "/cli_probe";
  const std::string expert = std::string(COPYCAT_SOURCE_DIR) + "/experts/reacher/expert.ckpt";
  // Reacher's gym episodes are 50 steps: 300 transitions are 6 episodes, 5 of them to fit on.
  CliRun r = Copycat("record --env reacher --protocol gym --expert " + expert +
                     " --transitions 300 --seed 1 --out " + dir + "/d.bag");
  ASSERT_EQ(r.code, 0) << r.err;
  r = Copycat("train --method bc_oh --demos " + dir + "/d.bag --iterations 100 --out " + dir + "/p.ckpt");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string probe = "evaluate --policy " + dir + "/p.ckpt --episodes 1 --probe " + dir + "/d.bag" +
                            " --probe-epochs 20 --json";
  r = Copycat(probe);
  ASSERT_EQ(r.code, 0) << r.err;
  const YAML::Node j = YAML::Load(r.out);
  // 6 episodes x 49 windows (the first step has no previous action): 1 episode held out.
  EXPECT_EQ(j["probe_train_windows"].as<int>(), 5 * 49) << r.out;
  EXPECT_EQ(j["probe_test_windows"].as<int>(), 49) << r.out;
  for (const char* key :
       {"probe_prev_from_embedding_and_action", "probe_prev_from_embedding_and_action_train",
        "probe_prev_from_action", "test_bc"}) {
    EXPECT_TRUE(std::isfinite(j[key].as<double>()) && j[key].as<double>() >= 0) << key << ": " << r.out;
  }
  // Seeded: the same command gives the same numbers.
  EXPECT_EQ(Copycat(probe).out, r.out);
  EXPECT_FALSE(j["probe_embedding_standardized"].as<bool>()) << r.out;
  // The standardised embedding: another fit from [e_t, a_t], the same a_t-only bound and BC loss.
  const CliRun st = Copycat(probe + " --probe-standardize");
  ASSERT_EQ(st.code, 0) << st.err;
  const YAML::Node js = YAML::Load(st.out);
  EXPECT_TRUE(js["probe_embedding_standardized"].as<bool>()) << st.out;
  EXPECT_NE(js["probe_prev_from_embedding_and_action"].as<double>(),
            j["probe_prev_from_embedding_and_action"].as<double>());
  EXPECT_EQ(js["probe_prev_from_action"].as<double>(), j["probe_prev_from_action"].as<double>());
  EXPECT_EQ(js["test_bc"].as<double>(), j["test_bc"].as<double>());
  r = Copycat("evaluate --policy " + dir + "/p.ckpt --episodes 1 --probe-standardize");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--probe-standardize needs --probe"), std::string::npos) << r.err;
  // Not for an expert, and not on too few episodes.
  r = Copycat("evaluate --policy " + expert + " --episodes 1 --probe " + dir + "/d.bag");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--probe needs an imitation policy"), std::string::npos) << r.err;
  r = Copycat("record --env reacher --protocol gym --expert " + expert + " --transitions 50 --seed 1 --out " +
              dir + "/one.bag");
  ASSERT_EQ(r.code, 0) << r.err;
  r = Copycat("evaluate --policy " + dir + "/p.ckpt --episodes 1 --probe " + dir + "/one.bag");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("needs at least 2 demonstration episodes"), std::string::npos) << r.err;
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(Cli, TrainExpertCheckpointsSelectsAndResumes) {
  const std::string dir = ::testing::TempDir() + "/cli_train_expert";
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  std::ofstream(dir + "/tiny.yaml") << "trpo:\n"
                                       "  env: {robot: reacher, protocol: gym}\n"
                                       "  policy: {hidden: [8]}\n"
                                       "  value_hidden: [8]\n"
                                       "  num_envs: 2\n"
                                       "  threads: 1\n"
                                       "  steps_per_iteration: 200\n"
                                       "  total_env_steps: 600\n"
                                       "  checkpoint_every: 1\n";
  const std::string out = dir + "/run";
  CliRun r = Copycat("train-expert --config " + dir + "/tiny.yaml --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("trained reacher: 3 iterations, 600 env steps"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("20-episode check: best snapshot"), std::string::npos) << r.err;
  for (const char* f : {"state.ckpt", "last.ckpt", "expert.ckpt", "best_paper_return.txt"}) {
    EXPECT_TRUE(std::ifstream(out + "/" + f).good()) << f;
  }
  std::vector<std::string> curve = Lines(out + "/curve.csv");
  ASSERT_EQ(curve.size(), 4u);  // header + 3 iterations
  EXPECT_EQ(curve[0].rfind("iteration,env_steps,", 0), 0u);
  EXPECT_EQ(curve[3].rfind("3,600,", 0), 0u) << curve[3];
  // The expert it wrote is a reacher expert that evaluate takes.
  r = Copycat("evaluate --policy " + out + "/expert.ckpt --episodes 1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"robot\": \"reacher\""), std::string::npos);
  // --resume continues where the state left off: the curve goes on, nothing repeated.
  r = Copycat("train-expert --config " + dir + "/tiny.yaml --out " + out + " --resume --total-steps 1000");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("resumed " + out + "/state.ckpt at iteration 3"), std::string::npos) << r.err;
  curve = Lines(out + "/curve.csv");
  ASSERT_EQ(curve.size(), 6u);
  EXPECT_EQ(curve[4].rfind("4,800,", 0), 0u) << curve[4];
  EXPECT_EQ(curve[5].rfind("5,1000,", 0), 0u) << curve[5];
  // A config for another robot than --env names is refused, naming both.
  r = Copycat("train-expert --env hopper --config " + dir + "/tiny.yaml --out " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is for robot 'reacher', not 'hopper'"), std::string::npos) << r.err;
}

}  // namespace

namespace {

// `copycat robot init` on a model none of the six robots is, then `check` on what it wrote; a
// second init does not overwrite it; a bad robot file is one error line naming the key.
TEST(Cli, RobotInitWritesAFileThatCheckReadsBack) {
  const std::string dir = ::testing::TempDir() + "/cli_robot_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string model = std::string(COPYCAT_SOURCE_DIR) + "/test/data/robots/three_link_arm.xml";
  CliRun r = Copycat("robot init --model " + model + " --out " + dir + "/arm.yaml --frame-skip 5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("control period 0.01 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| 2       | wrist_motor    | effort | -0.5 | 0.5  |"), std::string::npos) << r.out;
  r = Copycat("robot check --robot " + dir + "/arm.yaml");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("| target_y"), std::string::npos) << r.out;
  r = Copycat("robot urdf --robot " + dir + "/arm.yaml");  // robot.launch's robot_description
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("<robot name="), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"shoulder\""), std::string::npos) << r.out;
  r = Copycat("robot init --model " + model + " --out " + dir + "/arm.yaml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("exists; pass --force to overwrite it"), std::string::npos) << r.err;
  {
    std::ifstream in(dir + "/arm.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    s.replace(s.find("- shoulder"), 10, "- shouldr");
    std::ofstream(dir + "/typo.yaml") << s;
  }
  r = Copycat("robot check --robot " + dir + "/typo.yaml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(
      r.err.find("robot.observe[0]: the model has no joint 'shouldr'; its hinge and slide joints: shoulder"),
      std::string::npos)
      << r.err;
  std::filesystem::remove_all(dir);
}

// A robot file with a task, end to end from the command line: TRPO on its reward, demonstrations
// recorded from that expert, bc_oh trained on them, closed-loop tracking with the task's return.
TEST(Cli, TrainExpertRecordTrainEvaluateOnARobotFile) {
  const std::string dir = ::testing::TempDir() + "/cli_robot_expert_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const std::string data = std::string(COPYCAT_SOURCE_DIR) + "/test/data/robots/";
  const std::string reach = data + "three_link_arm_reach.yaml";
  CliRun r = Copycat("train-expert --robot " + reach + " --out " + dir + "/expert --total-steps 32000");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("trained three_link_arm_reach: 2 iterations, 32000 env steps"), std::string::npos)
      << r.out;
  r = Copycat("record --robot " + reach + " --expert " + dir +
              "/expert/expert.ckpt --transitions 1000 --out " + dir + "/demos.bag");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("recorded three_link_arm_reach: 5 episodes, 1000 transitions"), std::string::npos)
      << r.out;
  r = Copycat("train --method bc_oh --demos " + dir + "/demos.bag --iterations 200 --out " + dir +
              "/bc.ckpt");
  ASSERT_EQ(r.code, 0) << r.err;
  r = Copycat("evaluate --robot " + reach + " --policy " + dir + "/bc.ckpt --demos " + dir +
              "/demos.bag --json");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* key :
       {"\"policy_rmse\": ", "\"zero_rmse\": ", "\"replay_rmse\": 0,", "\"policy_return\": "}) {
    EXPECT_NE(r.out.find(key), std::string::npos)
        << key << " in " << r.out;  // a recording of the sim replays exactly
  }
  // What cannot work says why: returns of a robot file's policy without its file, no task, no
  // expert, an expert of another robot.
  r = Copycat("evaluate --policy " + dir + "/bc.ckpt");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not one of the six gym robots: a robot file's policy is evaluated in closed loop"),
            std::string::npos)
      << r.err;
  r = Copycat("train-expert --robot " + data + "three_link_arm.yaml");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("has no task: TRPO needs a reward"), std::string::npos) << r.err;
  r = Copycat("record --robot " + reach);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--robot needs --expert"), std::string::npos) << r.err;
  r = Copycat("record --robot " + data + "three_link_arm.yaml --expert " + dir + "/expert/expert.ckpt");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("is for 'three_link_arm_reach', not 'three_link_arm'"), std::string::npos) << r.err;
  r = Copycat("record --robot " + reach + " --env hopper --expert x");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("one of --env (a gym robot) or --robot (a robot file) is required"), std::string::npos)
      << r.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
