#include "config_load.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include "config_check.h"
#include "crc32c.h"
#include "gait_search_rules.h"
#include "options.pb.h"

namespace fishrl {
namespace {

class Collector : public google::protobuf::io::ErrorCollector {
 public:
  explicit Collector(std::string source) : source_(std::move(source)) {}
  void AddError(int line, int column, const std::string& message) override {
    errors_.push_back(source_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " +
                      message);
  }
  void AddWarning(int line, int column, const std::string& message) override {
    AddError(line, column, message);
  }
  std::vector<std::string> errors_;

 private:
  std::string source_;
};

std::string where(const std::string& source, int line, int col) {
  if (line < 0) return source + ": ";
  return source + ":" + std::to_string(line) + ":" + std::to_string(col) + ": ";
}

// Rules across fields that a per-field range cannot say.
std::vector<std::string> cross_checks(const RunConfig& c, const std::string& source) {
  std::vector<std::string> e;
  const auto& n = c.network();
  if (n.reconnect_min_ms() > n.reconnect_max_ms())
    e.push_back(source + ": field network.reconnect_min_ms: must not exceed network.reconnect_max_ms (" +
                std::to_string(n.reconnect_max_ms()) + ")");
  if (n.bind().rfind("tcp://", 0) != 0 && n.bind().rfind("ipc://", 0) != 0 &&
      n.bind().rfind("inproc://", 0) != 0)
    e.push_back(source + ": field network.bind: '" + n.bind() +
                "' is not a ZeroMQ endpoint; use tcp://HOST:PORT or ipc://PATH");
  const auto& p = c.policy();
  if (p.arch() == PolicyConfig::TRANSFORMER && p.d_model() % p.heads() != 0)
    e.push_back(source + ": field policy.d_model: " + std::to_string(p.d_model()) +
                " must be a multiple of policy.heads (" + std::to_string(p.heads()) + ")");
  return e;
}

// "FILE:LINE:COL: field a.b[2].c: " for a rule's field path; the line is that of the deepest part of the path
// written in the text (a default has none, so its enclosing message is named).
std::string where_path(const std::string& source, const google::protobuf::TextFormat::ParseInfoTree* tree,
                       const FieldPath& path) {
  const google::protobuf::Descriptor* d = RunConfig::descriptor();
  std::string name;
  int line = -1, col = -1;
  for (const auto& [field, index] : path) {
    if (!name.empty()) name += '.';
    name += field;
    if (index >= 0) name += '[' + std::to_string(index) + ']';
    const auto* f = d ? d->FindFieldByName(field) : nullptr;
    if (!f) break;
    if (tree) {
      const auto loc = tree->GetLocation(f, f->is_repeated() ? std::max(index, 0) : -1);
      if (loc.line >= 0) line = loc.line + 1, col = loc.column + 1;
      tree =
          f->message_type() ? tree->GetTreeForNested(f, f->is_repeated() ? std::max(index, 0) : -1) : nullptr;
    }
    d = f->message_type();
  }
  return where(source, line, col) + "field " + name + ": ";
}

}  // namespace

RunConfig parse_config_text(const std::string& text, const std::string& source,
                            const std::function<void(RunConfig&)>& adjust) {
  RunConfig cfg;
  google::protobuf::TextFormat::Parser parser;
  Collector collector(source);
  google::protobuf::TextFormat::ParseInfoTree tree;
  parser.RecordErrorsTo(&collector);
  parser.WriteLocationsTo(&tree);
  parser.AllowUnknownField(false);
  parser.AllowUnknownExtension(false);
  if (!parser.ParseFromString(text, &cfg)) {
    std::string msg = "bad config " + source + ":";
    for (auto& e : collector.errors_) msg += "\n  " + e;
    if (collector.errors_.empty()) msg += "\n  could not parse (protobuf text format expected)";
    throw ConfigError(msg);
  }
  if (adjust) adjust(cfg);
  std::vector<std::string> errors;
  for (auto& p : check_ranges(cfg, &tree))
    errors.push_back(where(source, p.line, p.column) + "field " + p.path + ": " + p.message);
  for (auto& e : cross_checks(cfg, source)) errors.push_back(e);
  for (auto& p : gait_search_rules(cfg)) errors.push_back(where_path(source, &tree, p.path) + p.message);
  if (!errors.empty()) {
    std::string msg = "bad config " + source + ":";
    for (auto& e : errors) msg += "\n  " + e;
    throw ConfigError(msg);
  }
  return cfg;
}

RunConfig load_config_file(const std::string& path, const std::function<void(RunConfig&)>& adjust) {
  std::ifstream in(path);
  if (!in)
    throw ConfigError("cannot read config file '" + path +
                      "': check the path (configs live in deploy/configs/)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config_text(ss.str(), path, adjust);
}

std::string text_with_defaults(const google::protobuf::Message& msg) {
  std::unique_ptr<google::protobuf::Message> full(msg.New());
  full->CopyFrom(msg);
  std::function<void(google::protobuf::Message*)> fill = [&](google::protobuf::Message* m) {
    const auto* d = m->GetDescriptor();
    const auto* r = m->GetReflection();
    for (int i = 0; i < d->field_count(); ++i) {
      const auto* f = d->field(i);
      if (f->is_repeated() || f->containing_oneof()) {
        if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated() &&
            r->HasField(*m, f))
          fill(r->MutableMessage(m, f));
        continue;
      }
      if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) {
        if (r->HasField(*m, f) || !f->options().GetExtension(presence)) fill(r->MutableMessage(m, f));
      } else if (!r->HasField(*m, f)) {
        switch (f->cpp_type()) {
          case google::protobuf::FieldDescriptor::CPPTYPE_INT32:
            r->SetInt32(m, f, f->default_value_int32());
            break;
          case google::protobuf::FieldDescriptor::CPPTYPE_INT64:
            r->SetInt64(m, f, f->default_value_int64());
            break;
          case google::protobuf::FieldDescriptor::CPPTYPE_UINT32:
            r->SetUInt32(m, f, f->default_value_uint32());
            break;
          case google::protobuf::FieldDescriptor::CPPTYPE_UINT64:
            r->SetUInt64(m, f, f->default_value_uint64());
            break;
          case google::protobuf::FieldDescriptor::CPPTYPE_FLOAT:
            r->SetFloat(m, f, f->default_value_float());
            break;
          case google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE:
            r->SetDouble(m, f, f->default_value_double());
            break;
          case google::protobuf::FieldDescriptor::CPPTYPE_BOOL:
            r->SetBool(m, f, f->default_value_bool());
            break;
          case google::protobuf::FieldDescriptor::CPPTYPE_ENUM:
            r->SetEnum(m, f, f->default_value_enum());
            break;
          case google::protobuf::FieldDescriptor::CPPTYPE_STRING:
            r->SetString(m, f, f->default_value_string());
            break;
          default:
            break;
        }
      }
    }
  };
  fill(full.get());
  std::string out;
  google::protobuf::TextFormat::PrintToString(*full, &out);
  return out;
}

// Defaults too: a saved config must say what the run used, not what the user typed.
std::string config_to_text(const RunConfig& cfg) { return text_with_defaults(cfg); }

// The network section (endpoints, heartbeats, keys) says where a run listens, not what it computes: a resume
// on another port (run-local.sh picks a free one each start) is the same run.
std::string config_hash(const RunConfig& cfg) {
  RunConfig what = cfg;
  what.clear_network();
  std::ostringstream s;
  s << std::hex << std::setw(8) << std::setfill('0') << crc32c(config_to_text(what));
  return s.str();
}

}  // namespace fishrl
