#include "copycat/hdf5/robomimic.h"

#include <hdf5.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>

#include "copycat/common/check.h"
#include "copycat/common/json.h"
#include "copycat/common/options.h"
#include "copycat/common/yaml_text.h"
#include "copycat/data/recording.h"
#include "copycat/sim/env.h"
#include "copycat/sim/robot_file.h"

namespace copycat::hdf5 {
namespace {

// An HDF5 handle closed by its own close function.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// HDF5 prints its own error stack to stderr by default; every failure here is reported once,
// as an exception naming the file and the item.
void Quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

class Writer {
 public:
  explicit Writer(const std::string& path) : path_(path), partial_(path + ".partial") {
    Quiet();
    file_ = H5Fcreate(partial_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    Check(file_, "cannot be created");
  }
  ~Writer() {
    if (file_ >= 0) H5Fclose(file_);
  }

  hid_t file() const { return file_; }

  hid_t Group(hid_t parent, const std::string& name) {
    const hid_t g = H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    Check(g, "group " + name + " cannot be created");
    groups_.push_back(g);
    return g;
  }

  // rows x cols float64 from `data`, stored row-major (column t of an Eigen matrix is row t).
  void Matrix(hid_t parent, const std::string& name, const double* data, hsize_t rows, hsize_t cols) {
    const hsize_t dims[2] = {rows, cols};
    Write(parent, name, data, dims, cols == 0 ? 1 : 2, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
  }
  void Vector(hid_t parent, const std::string& name, const double* data, hsize_t n) {
    const hsize_t dims[1] = {n};
    Write(parent, name, data, dims, 1, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
  }
  void Ints(hid_t parent, const std::string& name, const int64_t* data, hsize_t n) {
    const hsize_t dims[1] = {n};
    Write(parent, name, data, dims, 1, H5T_STD_I64LE, H5T_NATIVE_INT64);
  }

  void IntAttr(hid_t obj, const std::string& name, int64_t v) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    Check(a.get(), "attribute " + name + " cannot be created");
    Check(H5Awrite(a.get(), H5T_NATIVE_INT64, &v), "attribute " + name + " cannot be written");
  }
  void StringAttr(hid_t obj, const std::string& name, const std::string& v) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), H5T_VARIABLE);
    H5Tset_cset(type.get(), H5T_CSET_UTF8);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    Check(a.get(), "attribute " + name + " cannot be created");
    const char* s = v.c_str();
    Check(H5Awrite(a.get(), type.get(), &s), "attribute " + name + " cannot be written");
  }

  void Close() {
    for (auto it = groups_.rbegin(); it != groups_.rend(); ++it) H5Gclose(*it);
    groups_.clear();
    const herr_t r = H5Fclose(file_);
    file_ = -1;
    Check(r, "cannot be closed (a full disk?)");
    if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
      std::remove(partial_.c_str());
      throw InvalidArgument(StrCat("hdf5 '", path_, "': cannot move the finished file into place"));
    }
  }

 private:
  void Write(hid_t parent, const std::string& name, const void* data, const hsize_t* dims, int rank,
             hid_t file_type, hid_t mem_type) {
    Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
    Handle d(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose);
    Check(d.get(), "dataset " + name + " cannot be created");
    if (dims[0] > 0)
      Check(H5Dwrite(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
            "dataset " + name + " cannot be written");
  }
  void Check(int64_t r, const std::string& what) {
    if (r >= 0) return;
    if (file_ >= 0) H5Fclose(file_);
    file_ = -1;
    std::remove(partial_.c_str());
    throw InvalidArgument(
        StrCat("hdf5 '", path_, "': ", what, "; the previous file at that path, if any, is untouched"));
  }

  std::string path_, partial_;
  hid_t file_ = -1;
  std::vector<hid_t> groups_;
};

}  // namespace

std::vector<ObsKey> ObsKeysOf(const sim::EnvOptions& env) {
  const sim::Env probe(env);
  const int np = probe.obs_dim(sim::ObsMode::kPositions);
  if (env.robot_file.empty()) return {{"joint_positions", np}};
  const sim::RobotFile r = sim::LoadRobotFile(env.robot_file);
  std::vector<ObsKey> keys = {{"joint_positions", static_cast<int>(r.observe.size())}};
  if (!r.observe_velocities.empty())
    keys.push_back({"joint_velocities", static_cast<int>(r.observe_velocities.size())});
  return keys;
}

void WriteRobomimic(const data::DemoSet& set, const std::string& path) {
  const std::vector<ObsKey> keys = ObsKeysOf(set.env);
  const sim::Env probe(set.env);
  Writer w(path);
  const hid_t root = w.Group(w.file(), "data");
  w.IntAttr(root, "total", set.transitions());
  JsonObject kwargs;
  kwargs.Add("protocol", EnumToString(set.env.protocol))
      .Add("control_period_s", probe.timing().dt_s)
      .Add("robot_file", set.env.robot_file)
      .Add("copycat_env", EmitYaml(SaveOptions(set.env)));
  JsonObject env_args;
  env_args.Add("env_name", probe.spec().name).Add("type", 2).Add("env_kwargs", kwargs);
  w.StringAttr(root, "env_args", env_args.Finish());
  w.StringAttr(root, "copycat_metadata", data::Metadata(set));
  for (size_t e = 0; e < set.episodes.size(); ++e) {
    const data::Episode& ep = set.episodes[e];
    const hsize_t n = static_cast<hsize_t>(ep.length());
    const hid_t demo = w.Group(root, StrCat("demo_", e));
    w.IntAttr(demo, "num_samples", static_cast<int64_t>(n));
    w.IntAttr(demo, "terminated", ep.terminated ? 1 : 0);
    const hid_t obs = w.Group(demo, "obs");
    int row = 0;
    for (const ObsKey& k : keys) {
      const Eigen::MatrixXd part = ep.positions.middleRows(row, k.dim);  // k.dim x n, contiguous columns
      w.Matrix(obs, k.name, part.data(), n, static_cast<hsize_t>(k.dim));
      row += k.dim;
    }
    w.Matrix(demo, "actions", ep.actions.data(), n, static_cast<hsize_t>(ep.actions.rows()));
    w.Matrix(demo, "states", ep.full.data(), n, static_cast<hsize_t>(ep.full.rows()));
    if (set.rewards_known) w.Vector(demo, "rewards", ep.rewards.data(), n);
    std::vector<int64_t> dones(n, 0);
    if (n > 0) dones.back() = 1;
    w.Ints(demo, "dones", dones.data(), n);
  }
  w.Close();
}

namespace {

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {
    Quiet();
    struct stat st {};
    COPYCAT_CHECK_ARG(::stat(path.c_str(), &st) == 0, "hdf5 '", path, "' does not exist");
    COPYCAT_CHECK_ARG(!S_ISDIR(st.st_mode), "hdf5 '", path, "' is a directory; expected an HDF5 file");
    file_size_ = static_cast<uint64_t>(st.st_size);
    COPYCAT_CHECK_ARG(H5Fis_hdf5(path.c_str()) > 0, "hdf5 '", path, "' is not an HDF5 file");
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    COPYCAT_CHECK_ARG(file_ >= 0, "hdf5 '", path, "' cannot be opened (a truncated or corrupt file?)");
  }
  ~Reader() {
    if (file_ >= 0) H5Fclose(file_);
  }

  hid_t file() const { return file_; }

  bool Exists(hid_t parent, const std::string& name) const {
    return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0 &&
           H5Oexists_by_name(parent, name.c_str(), H5P_DEFAULT) > 0;
  }

  // The names of the links in a group.
  std::vector<std::string> Names(hid_t group, const std::string& what) const {
    H5G_info_t info;
    COPYCAT_CHECK_ARG(H5Gget_info(group, &info) >= 0, "hdf5 '", path_, "': ", what, " cannot be listed");
    std::vector<std::string> out;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
      const ssize_t n =
          H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
      COPYCAT_CHECK_ARG(n >= 0 && n < 4096, "hdf5 '", path_, "': ", what, ": a member's name cannot be read");
      std::string s(static_cast<size_t>(n) + 1, '\0');
      H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), s.size(), H5P_DEFAULT);
      s.resize(static_cast<size_t>(n));
      out.push_back(s);
    }
    return out;
  }

  // A float dataset of rank `rank` (rows, and cols when 2) read as float64, row-major.
  std::vector<double> Floats(hid_t parent, const std::string& name, const std::string& what, int rank,
                             hsize_t* rows, hsize_t* cols) const {
    COPYCAT_CHECK_ARG(Exists(parent, name), "hdf5 '", path_, "': ", what, " is missing");
    Handle d(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose);
    COPYCAT_CHECK_ARG(d.ok(), "hdf5 '", path_, "': ", what, " is not a dataset");
    Handle type(H5Dget_type(d.get()), H5Tclose);
    const H5T_class_t c = H5Tget_class(type.get());
    COPYCAT_CHECK_ARG(c == H5T_FLOAT || c == H5T_INTEGER, "hdf5 '", path_, "': ", what,
                      " is not numeric; expected floating-point values");
    Handle space(H5Dget_space(d.get()), H5Sclose);
    const int r = H5Sget_simple_extent_ndims(space.get());
    COPYCAT_CHECK_ARG(r == rank, "hdf5 '", path_, "': ", what, " has rank ", r, "; expected ", rank,
                      rank == 2 ? " (samples x values)" : " (one value per sample)");
    hsize_t dims[2] = {0, 1};
    H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    *rows = dims[0];
    if (cols != nullptr) *cols = rank == 2 ? dims[1] : 1;
    // Bounded memory: what a dataset claims must fit in what the file holds (with room for
    // compression), before anything is allocated for it.
    const long double bytes = static_cast<long double>(dims[0]) * (rank == 2 ? dims[1] : 1) * 8;
    COPYCAT_CHECK_ARG(bytes <= 64.0L * file_size_ + (1 << 20), "hdf5 '", path_, "': ", what, " claims ",
                      dims[0], rank == 2 ? StrCat(" x ", dims[1]) : std::string(), " values (", bytes,
                      " bytes) in a file of ", file_size_, " bytes; not a valid file");
    std::vector<double> out(static_cast<size_t>(dims[0] * (rank == 2 ? dims[1] : 1)));
    if (!out.empty()) {
      COPYCAT_CHECK_ARG(H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0,
                        "hdf5 '", path_, "': ", what, " cannot be read");
    }
    return out;
  }

  int64_t IntAttr(hid_t obj, const std::string& name, int64_t fallback) const {
    if (H5Aexists(obj, name.c_str()) <= 0) return fallback;
    Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
    int64_t v = fallback;
    if (!a.ok() || H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0) return fallback;
    return v;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  uint64_t file_size_ = 0;
  hid_t file_ = -1;
};

}  // namespace

data::DemoSet ReadRobomimic(const std::string& path, const sim::EnvOptions& env,
                            const std::vector<std::string>& obs_keys_in) {
  const sim::Env probe(env);
  const int np = probe.obs_dim(sim::ObsMode::kPositions), nf = probe.obs_dim(sim::ObsMode::kFull);
  const int nu = probe.action_dim();
  std::vector<std::string> obs_keys = obs_keys_in;
  if (obs_keys.empty()) {
    for (const ObsKey& k : ObsKeysOf(env)) obs_keys.push_back(k.name);
  }
  Reader r(path);
  COPYCAT_CHECK_ARG(r.Exists(r.file(), "data"), "hdf5 '", path, "': no group 'data'; not a robomimic file");
  Handle root(H5Gopen2(r.file(), "data", H5P_DEFAULT), H5Gclose);
  COPYCAT_CHECK_ARG(root.ok(), "hdf5 '", path, "': 'data' is not a group");
  // demo_<i>, in the order of i (as robomimic sorts them).
  std::vector<std::pair<long, std::string>> demos;
  for (const std::string& n : r.Names(root.get(), "data")) {
    if (n.rfind("demo_", 0) != 0) continue;
    char* end = nullptr;
    const long i = std::strtol(n.c_str() + 5, &end, 10);
    COPYCAT_CHECK_ARG(end != n.c_str() + 5 && *end == '\0', "hdf5 '", path, "': data/", n,
                      ": expected demo_<number>");
    demos.emplace_back(i, n);
  }
  std::sort(demos.begin(), demos.end());
  COPYCAT_CHECK_ARG(!demos.empty(), "hdf5 '", path, "': data holds no demo_<i> group");
  data::DemoSet set;
  set.env = probe.options();
  bool rewards = true;
  std::unique_ptr<data::JointStateDecoder> decoder;
  std::unique_ptr<sim::RobotFile> robot;
  for (const auto& [index, name] : demos) {
    const std::string at = "data/" + name;
    Handle demo(H5Gopen2(root.get(), name.c_str(), H5P_DEFAULT), H5Gclose);
    COPYCAT_CHECK_ARG(demo.ok(), "hdf5 '", path, "': ", at, " is not a group");
    hsize_t n = 0, cols = 0;
    const std::vector<double> actions = r.Floats(demo.get(), "actions", at + "/actions", 2, &n, &cols);
    COPYCAT_CHECK_ARG(static_cast<int>(cols) == nu, "hdf5 '", path, "': ", at, "/actions has ", cols,
                      " values per sample; '", probe.spec().name, "' takes ", nu);
    COPYCAT_CHECK_ARG(n >= 1, "hdf5 '", path, "': ", at, " has no samples");
    const int64_t claimed = r.IntAttr(demo.get(), "num_samples", static_cast<int64_t>(n));
    COPYCAT_CHECK_ARG(claimed == static_cast<int64_t>(n), "hdf5 '", path, "': ", at, " says num_samples ",
                      claimed, " but its actions have ", n);
    data::Episode ep;
    const int T = static_cast<int>(n);
    ep.actions = Eigen::Map<const Eigen::MatrixXd>(actions.data(), nu, T);
    ep.positions.resize(np, T);
    COPYCAT_CHECK_ARG(r.Exists(demo.get(), "obs"), "hdf5 '", path, "': ", at, "/obs is missing");
    Handle obs(H5Gopen2(demo.get(), "obs", H5P_DEFAULT), H5Gclose);
    int row = 0;
    for (const std::string& k : obs_keys) {
      const std::string what = at + "/obs/" + k;
      if (!r.Exists(obs.get(), k)) {
        throw InvalidArgument(StrCat("hdf5 '", path, "': ", what, " is missing; ", at,
                                     "/obs has: ", Join(r.Names(obs.get(), at + "/obs"))));
      }
      hsize_t rows = 0, d = 0;
      const std::vector<double> v = r.Floats(obs.get(), k, what, 2, &rows, &d);
      COPYCAT_CHECK_ARG(rows == n, "hdf5 '", path, "': ", what, " has ", rows,
                        " samples, the demo's actions ", n, " (ragged lengths)");
      COPYCAT_CHECK_ARG(row + static_cast<int>(d) <= np, "hdf5 '", path,
                        "': the obs keys give more than the ", np, " values '", probe.spec().name,
                        "' observes (at ", what, ")");
      ep.positions.middleRows(row, static_cast<Eigen::Index>(d)) =
          Eigen::Map<const Eigen::MatrixXd>(v.data(), static_cast<Eigen::Index>(d), T);
      row += static_cast<int>(d);
    }
    COPYCAT_CHECK_ARG(row == np, "hdf5 '", path, "': the obs keys give ", row, " values per sample; '",
                      probe.spec().name, "' observes ", np);
    if (r.Exists(demo.get(), "states")) {
      hsize_t rows = 0, d = 0;
      const std::vector<double> s = r.Floats(demo.get(), "states", at + "/states", 2, &rows, &d);
      COPYCAT_CHECK_ARG(rows == n, "hdf5 '", path, "': ", at, "/states has ", rows, " samples, the actions ",
                        n, " (ragged lengths)");
      COPYCAT_CHECK_ARG(static_cast<int>(d) == nf, "hdf5 '", path, "': ", at, "/states has ", d,
                        " values per sample; '", probe.spec().name, "' has ", nf, " ([qpos, qvel])");
      ep.full = Eigen::Map<const Eigen::MatrixXd>(s.data(), nf, T);
    } else {
      // Without states, a robot file's full state from the observed joints (data/recording.h).
      COPYCAT_CHECK_ARG(!env.robot_file.empty(), "hdf5 '", path, "': ", at, "/states is missing; ",
                        probe.spec().name, "'s demonstrations need the full state");
      if (!decoder) {
        robot = std::make_unique<sim::RobotFile>(sim::LoadRobotFile(env.robot_file));
        decoder = std::make_unique<data::JointStateDecoder>(*robot, *probe.model());
      }
      ep.full.resize(nf, T);
      std::vector<double> q(robot->observe.size()), v, out(static_cast<size_t>(decoder->dim()));
      std::string why;
      for (int t = 0; t < T; ++t) {
        for (size_t j = 0; j < q.size(); ++j) q[j] = ep.positions(static_cast<Eigen::Index>(j), t);
        COPYCAT_CHECK_ARG(
            decoder->Decode(robot->observe, q, v, out.data(), &why) == data::JointStateDecoder::Result::kGood,
            "hdf5 '", path, "': ", at, "/states is missing and cannot be rebuilt from the obs: ", why);
        ep.full.col(t) = Eigen::Map<const Eigen::VectorXd>(out.data() + decoder->obs_dim(), nf);
      }
    }
    if (r.Exists(demo.get(), "rewards")) {
      hsize_t rows = 0;
      const std::vector<double> rw = r.Floats(demo.get(), "rewards", at + "/rewards", 1, &rows, nullptr);
      COPYCAT_CHECK_ARG(rows == n, "hdf5 '", path, "': ", at, "/rewards has ", rows, " samples, the actions ",
                        n, " (ragged lengths)");
      ep.rewards = Eigen::Map<const Eigen::VectorXd>(rw.data(), T);
    } else {
      rewards = false;
      ep.rewards.setZero(T);
    }
    ep.terminated = r.IntAttr(demo.get(), "terminated", 0) != 0;
    const auto finite = [&](const Eigen::MatrixXd& m, const std::string& key) {
      for (int t = 0; t < m.cols(); ++t) {
        for (int i = 0; i < m.rows(); ++i) {
          COPYCAT_CHECK_ARG(std::isfinite(m(i, t)), "hdf5 '", path, "': ", at, "/", key, " holds ", m(i, t),
                            " at sample ", t, ", value ", i);
        }
      }
    };
    finite(ep.positions, "obs");
    finite(ep.actions, "actions");
    finite(ep.full, "states");
    finite(ep.rewards.transpose(), "rewards");
    set.episodes.push_back(std::move(ep));
  }
  set.rewards_known = rewards;
  const int64_t total = r.IntAttr(root.get(), "total", set.transitions());
  COPYCAT_CHECK_ARG(total == set.transitions(), "hdf5 '", path, "': data says total ", total,
                    " but its demos hold ", set.transitions(), " samples");
  YAML::Node p;
  p["source"]["robomimic"] = path;
  p["source"]["obs_keys"] = Join(obs_keys);
  p["source"]["demos"] = static_cast<int64_t>(demos.size());
  set.provenance = EmitYaml(p);
  return set;
}

}  // namespace copycat::hdf5
