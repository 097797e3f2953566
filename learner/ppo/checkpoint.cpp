#include "checkpoint.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "learner_state.h"
#include "weights_blob.h"

namespace fs = std::filesystem;

namespace fishrl::ppo {

// ---------------------------------------------------------------------------------------------- files

void write_file_atomic(const std::string& path, std::string_view bytes) {
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  fs::create_directories(dir);
  std::string tmp_name =
      p.filename().string();  // ".NAME.tmp" (built by append: GCC 12 -Wrestrict false alarm)
  tmp_name.insert(tmp_name.begin(), '.');
  tmp_name.append(".tmp");
  const std::string tmp = (dir / tmp_name).string();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create " + tmp + ": " + std::strerror(errno));
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(e));
    }
    done += size_t(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot fsync " + tmp + ": " + std::strerror(errno));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + std::strerror(e));
  }
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);  // make the rename itself durable
    ::close(dfd);
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string checkpoint_path(const std::string& dir, uint64_t iteration) {
  char name[64];
  std::snprintf(name, sizeof name, "ckpt_%09llu.fishckpt", static_cast<unsigned long long>(iteration));
  return (fs::path(dir) / name).string();
}

std::string best_checkpoint_path(const std::string& dir) {
  return (fs::path(dir) / "best.fishckpt").string();
}

std::vector<std::string> list_checkpoints(const std::string& dir) {
  std::vector<std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.size() == 5 + 9 + 9 && n.rfind("ckpt_", 0) == 0 && n.ends_with(".fishckpt"))
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());  // zero-padded: lexical order is iteration order
  return out;
}

std::string latest_checkpoint(const std::string& dir) {
  auto all = list_checkpoints(dir);
  return all.empty() ? std::string() : all.back();
}

std::string checkpoint_file(const std::string& dir_or_file) {
  if (!fs::is_directory(dir_or_file)) return dir_or_file;
  std::string path = latest_checkpoint(dir_or_file);
  if (path.empty()) throw std::runtime_error("no checkpoint (ckpt_*.fishckpt) in " + dir_or_file);
  return path;
}

void prune_checkpoints(const std::string& dir, uint32_t keep_last) {
  auto all = list_checkpoints(dir);
  for (size_t i = 0; i + keep_last < all.size(); ++i) {
    std::error_code ec;
    fs::remove(all[i], ec);
    if (ec) spdlog::warn("cannot remove old checkpoint {}: {}", all[i], ec.message());
  }
}

// ---------------------------------------------------------------------------------------------- contents

namespace {

// Format 2: the transformer is the banded one (relative-position bias, key/value caches). Format 1 held the
// per-window transformer (absolute age embedding); its MLP policies are the same module and still load.
constexpr int64_t kFormat = 2;

torch::Tensor doubles(const std::vector<double>& v) { return torch::tensor(v, torch::kDouble); }

std::vector<double> to_doubles(const torch::Tensor& t) {
  auto c = t.to(torch::kDouble).contiguous();
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

void write_rms(torch::serialize::OutputArchive& ar, const std::string& name, const RunningMeanStd& r) {
  ar.write(name + "_mean", doubles(r.mean));
  ar.write(name + "_var", doubles(r.var));
  ar.write(name + "_count", doubles({r.count}));
}

void read_rms(torch::serialize::InputArchive& ar, const std::string& name, RunningMeanStd& r) {
  torch::Tensor m, v, c;
  ar.read(name + "_mean", m);
  ar.read(name + "_var", v);
  ar.read(name + "_count", c);
  if (m.numel() != int64_t(r.mean.size()))
    throw std::runtime_error("checkpoint: " + name + " has dimension " + std::to_string(m.numel()) +
                             ", expected " + std::to_string(r.mean.size()));
  r.mean = to_doubles(m);
  r.var = to_doubles(v);
  r.count = to_doubles(c).at(0);
}

torch::Tensor bytes_tensor(const std::string& v) {
  auto t = torch::empty({int64_t(v.size())}, torch::kUInt8);
  if (!v.empty()) std::memcpy(t.data_ptr<uint8_t>(), v.data(), v.size());
  return t;
}

std::string read_string(torch::serialize::InputArchive& ar, const std::string& key) {
  c10::IValue v;
  ar.read(key, v);
  return v.toStringRef();
}

// Loads a checkpoint's archive (payload already unframed) and checks its format and that it holds a policy
// of architecture `arch`. Throws std::runtime_error, or c10::Error from LibTorch.
void open_archive(torch::serialize::InputArchive& ar, std::string_view payload, const std::string& arch) {
  ar.load_from(payload.data(), payload.size());
  c10::IValue fmt;
  ar.read("format", fmt);
  const std::string saved = read_string(ar, "architecture");
  const bool mlp = saved.rfind("mlp ", 0) == 0;
  if (fmt.toInt() != kFormat && !(fmt.toInt() == 1 && mlp))
    throw std::runtime_error("checkpoint format " + std::to_string(fmt.toInt()) + " (" + saved +
                             ") cannot be read by this build, which reads format " + std::to_string(kFormat) +
                             (fmt.toInt() == 1
                                  ? " (format 1's per-window transformer was replaced by the banded "
                                    "transformer; retrain, or resume with a format-1 build)"
                                  : "") +
                             " and format-1 MLP checkpoints");
  if (saved != arch)
    throw std::runtime_error("checkpoint holds another policy architecture:\n  checkpoint: " + saved +
                             "\n  config:     " + arch);
}

uint64_t saved_version(torch::serialize::InputArchive& ar) {
  torch::Tensor counters;
  ar.read("counters", counters);
  return uint64_t(counters.contiguous().data_ptr<int64_t>()[2]);
}

// Adam's state by the parameters' position, not by LibTorch's key: Optimizer::save keys each parameter's
// state by its TensorImpl's address, so two processes with the same state wrote different bytes (the entries
// in another order), and no two checkpoints of one run could be compared. Checkpoints written with
// Optimizer::save (before this layout) still load.
std::string adam_key(size_t group, size_t param) {
  return "adam_" + std::to_string(group) + "_" + std::to_string(param);
}

void write_adam(torch::serialize::OutputArchive& ar, torch::optim::Adam& opt) {
  int64_t params = 0;
  for (size_t g = 0; g < opt.param_groups().size(); ++g) {
    auto& group = opt.param_groups()[g];
    ar.write(adam_key(g, 0) + "_lr",
             doubles({static_cast<torch::optim::AdamOptions&>(group.options()).lr()}));
    for (size_t j = 0; j < group.params().size(); ++j, ++params) {
      auto it = opt.state().find(c10::guts::to_string(group.params()[j].unsafeGetTensorImpl()));
      if (it == opt.state().end()) continue;  // not stepped yet
      auto& st = static_cast<torch::optim::AdamParamState&>(*it->second);
      const std::string k = adam_key(g, j);
      ar.write(k + "_step", torch::tensor(std::vector<int64_t>{st.step()}, torch::kLong));
      ar.write(k + "_exp_avg", st.exp_avg());
      ar.write(k + "_exp_avg_sq", st.exp_avg_sq());
      if (st.max_exp_avg_sq().defined()) ar.write(k + "_max_exp_avg_sq", st.max_exp_avg_sq());
    }
  }
  ar.write("adam_params", torch::tensor(std::vector<int64_t>{params}, torch::kLong));
}

void read_adam(torch::serialize::InputArchive& ar, torch::optim::Adam& opt) {
  torch::Tensor count;
  if (!ar.try_read("adam_params", count)) {
    torch::serialize::InputArchive optim;
    ar.read("optimizer", optim);
    opt.load(optim);
    return;
  }
  int64_t params = 0;
  for (auto& group : opt.param_groups()) params += int64_t(group.params().size());
  if (count.item<int64_t>() != params)
    throw std::runtime_error("checkpoint's optimizer holds " + std::to_string(count.item<int64_t>()) +
                             " parameters, this policy has " + std::to_string(params));
  opt.state().clear();
  for (size_t g = 0; g < opt.param_groups().size(); ++g) {
    auto& group = opt.param_groups()[g];
    torch::Tensor lr;
    if (ar.try_read(adam_key(g, 0) + "_lr", lr))
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(to_doubles(lr).at(0));
    for (size_t j = 0; j < group.params().size(); ++j) {
      const std::string k = adam_key(g, j);
      torch::Tensor step, m, v, vmax;
      if (!ar.try_read(k + "_step", step)) continue;
      ar.read(k + "_exp_avg", m);
      ar.read(k + "_exp_avg_sq", v);
      auto st = std::make_unique<torch::optim::AdamParamState>();
      st->step(step.item<int64_t>());
      st->exp_avg(m);
      st->exp_avg_sq(v);
      if (ar.try_read(k + "_max_exp_avg_sq", vmax)) st->max_exp_avg_sq(vmax);
      opt.state()[c10::guts::to_string(group.params()[j].unsafeGetTensorImpl())] = std::move(st);
    }
  }
}

}  // namespace

std::string encode_checkpoint(const LearnerState& s, const std::map<std::string, std::string>& extras) {
  torch::serialize::OutputArchive ar;
  ar.write("format", c10::IValue(kFormat));
  ar.write("architecture", c10::IValue(s.net->architecture()));
  ar.write("config_hash", c10::IValue(s.config_hash));

  torch::serialize::OutputArchive model;
  s.net->save(model);
  ar.write("model", model);
  write_adam(ar, *s.opt);

  write_rms(ar, "obs_rms", s.obs_rms);
  write_rms(ar, "return_rms", s.reward_scaler.return_rms);
  std::vector<int64_t> ids;
  std::vector<double> rets;
  for (auto& [id, r] : s.reward_scaler.running_return) ids.push_back(int64_t(id)), rets.push_back(r);
  ar.write("running_return_ids", torch::tensor(ids, torch::kLong));
  ar.write("running_return_values", doubles(rets));

  ar.write("generator", s.gen.get_state());
  ar.write("counters", torch::tensor(std::vector<int64_t>{int64_t(s.iteration), int64_t(s.global_step),
                                                          int64_t(s.version), s.has_best ? 1 : 0},
                                     torch::kLong));
  ar.write("best_metric", doubles({s.best_metric}));

  std::string keys;  // one key per line; values under extra_value_<position>
  int i = 0;
  for (auto& [k, v] : extras) {
    if (k.find('\n') != std::string::npos)
      throw std::invalid_argument("checkpoint extra keys cannot hold newlines");
    keys += k + "\n";
    ar.write("extra_value_" + std::to_string(i++), bytes_tensor(v));  // binary-safe
  }
  ar.write("extra_keys", c10::IValue(keys));

  std::ostringstream os;
  ar.save_to(os);
  return policy::frame_payload("FRC1", policy::architecture_hash(s.net->architecture()), os.str());
}

std::map<std::string, std::string> decode_checkpoint(LearnerState& s, const std::string& bytes) {
  std::string_view payload = policy::unframe_payload("FRC1", 0, bytes);
  torch::serialize::InputArchive ar;
  std::map<std::string, std::string> extras;
  try {
    open_archive(ar, payload, s.net->architecture());
    const std::string hash = read_string(ar, "config_hash");
    if (hash != s.config_hash)
      spdlog::warn(
          "checkpoint was written with another policy/ppo/bc config (hash {} vs {}); continuing with the "
          "current config",
          hash, s.config_hash);

    torch::serialize::InputArchive model;
    ar.read("model", model);
    s.net->load(model);
    read_adam(ar, *s.opt);

    read_rms(ar, "obs_rms", s.obs_rms);
    read_rms(ar, "return_rms", s.reward_scaler.return_rms);
    torch::Tensor ids, rets;
    ar.read("running_return_ids", ids);
    ar.read("running_return_values", rets);
    s.reward_scaler.running_return.clear();
    auto rv = to_doubles(rets);
    auto ic = ids.contiguous();
    for (int64_t k = 0; k < ic.numel(); ++k)
      s.reward_scaler.running_return[uint64_t(ic.data_ptr<int64_t>()[k])] = rv[k];

    torch::Tensor gen_state, counters, best;
    ar.read("generator", gen_state);
    s.gen.set_state(gen_state);
    ar.read("counters", counters);
    auto c = counters.contiguous();
    const int64_t* cp = c.data_ptr<int64_t>();
    s.iteration = uint64_t(cp[0]), s.global_step = uint64_t(cp[1]), s.version = uint64_t(cp[2]);
    s.has_best = cp[3] != 0;
    ar.read("best_metric", best);
    s.best_metric = to_doubles(best).at(0);

    std::stringstream keys(read_string(ar, "extra_keys"));
    std::string k;
    for (int i = 0; std::getline(keys, k); ++i) {
      torch::Tensor t;
      ar.read("extra_value_" + std::to_string(i), t);
      auto tc = t.contiguous();
      extras[k] = std::string(reinterpret_cast<const char*>(tc.data_ptr<uint8_t>()), size_t(tc.numel()));
    }
  } catch (const c10::Error& e) {
    throw std::runtime_error(std::string("checkpoint does not load: ") + e.what_without_backtrace());
  }
  return extras;
}

CheckpointPolicy load_checkpoint_policy(const std::string& dir_or_file, const PolicyConfig& policy,
                                        const EnvShape& shape) {
  const std::string bytes = read_file(checkpoint_file(dir_or_file));
  std::string_view payload = policy::unframe_payload("FRC1", 0, bytes);
  policy::ActorCritic net(policy, shape.obs_dim, shape.act_dim, shape.low, shape.high);
  CheckpointPolicy out;
  try {
    torch::serialize::InputArchive ar, model;
    open_archive(ar, payload, net->architecture());
    ar.read("model", model);
    net->load(model);
    net->eval();
    out.version = saved_version(ar);
  } catch (const c10::Error& e) {
    throw std::runtime_error(std::string("checkpoint does not load: ") + e.what_without_backtrace());
  }
  out.blob = net->to_blob();
  return out;
}

}  // namespace fishrl::ppo
