#include "config_check.h"

#include <cmath>
#include <sstream>

#include "options.pb.h"

namespace fishrl {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;
using google::protobuf::TextFormat;

std::string range_text(const google::protobuf::FieldOptions& o) {
  std::ostringstream s;
  s << "allowed range: ";
  if (o.HasExtension(fishrl::min_exclusive))
    s << "(" << o.GetExtension(fishrl::min_exclusive);
  else if (o.HasExtension(fishrl::min))
    s << "[" << o.GetExtension(fishrl::min);
  else
    s << "(-inf";
  s << ", ";
  if (o.HasExtension(fishrl::max))
    s << o.GetExtension(fishrl::max) << "]";
  else
    s << "inf)";
  return s.str();
}

double numeric_value(const Message& msg, const Reflection* r, const FieldDescriptor* f, int index, bool* ok) {
  *ok = true;
  const bool rep = f->is_repeated();
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
      return rep ? r->GetRepeatedInt32(msg, f, index) : r->GetInt32(msg, f);
    case FieldDescriptor::CPPTYPE_INT64:
      return double(rep ? r->GetRepeatedInt64(msg, f, index) : r->GetInt64(msg, f));
    case FieldDescriptor::CPPTYPE_UINT32:
      return rep ? r->GetRepeatedUInt32(msg, f, index) : r->GetUInt32(msg, f);
    case FieldDescriptor::CPPTYPE_UINT64:
      return double(rep ? r->GetRepeatedUInt64(msg, f, index) : r->GetUInt64(msg, f));
    case FieldDescriptor::CPPTYPE_FLOAT:
      return rep ? r->GetRepeatedFloat(msg, f, index) : r->GetFloat(msg, f);
    case FieldDescriptor::CPPTYPE_DOUBLE:
      return rep ? r->GetRepeatedDouble(msg, f, index) : r->GetDouble(msg, f);
    default:
      *ok = false;
      return 0;
  }
}

void check(const Message& msg, const TextFormat::ParseInfoTree* tree, const std::string& prefix,
           std::vector<FieldProblem>& out) {
  const auto* d = msg.GetDescriptor();
  const auto* r = msg.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    const std::string path = prefix.empty() ? f->name() : prefix + "." + f->name();
    const int n = f->is_repeated() ? r->FieldSize(msg, f) : 1;
    for (int k = 0; k < n; ++k) {
      const std::string kpath = f->is_repeated() ? path + "[" + std::to_string(k) + "]" : path;
      auto loc = tree ? tree->GetLocation(f, f->is_repeated() ? k : -1) : TextFormat::ParseLocation{};
      if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
        if (!f->is_repeated() && !r->HasField(msg, f)) {
          // Unset sub-messages still carry defaults that must be in range (they are, by construction),
          // so only set ones are walked.
          continue;
        }
        const Message& sub = f->is_repeated() ? r->GetRepeatedMessage(msg, f, k) : r->GetMessage(msg, f);
        const auto* subtree = tree ? tree->GetTreeForNested(f, f->is_repeated() ? k : -1) : nullptr;
        check(sub, subtree, kpath, out);
        continue;
      }
      bool ok = false;
      const double v = numeric_value(msg, r, f, k, &ok);
      if (!ok) continue;
      const auto& o = f->options();
      std::string why;
      if (!std::isfinite(v))
        why = "value is not finite";
      else if (o.HasExtension(fishrl::min) && v < o.GetExtension(fishrl::min))
        why = "value too small";
      else if (o.HasExtension(fishrl::min_exclusive) && v <= o.GetExtension(fishrl::min_exclusive))
        why = "value too small";
      else if (o.HasExtension(fishrl::max) && v > o.GetExtension(fishrl::max))
        why = "value too large";
      if (why.empty()) continue;
      std::ostringstream m;
      m << why << " (" << v << "); " << range_text(o);
      if (o.HasExtension(fishrl::help)) m << "; " << o.GetExtension(fishrl::help);
      out.push_back(
          {kpath, loc.line >= 0 ? loc.line + 1 : -1, loc.column >= 0 ? loc.column + 1 : -1, m.str()});
    }
  }
}

}  // namespace

std::vector<FieldProblem> check_ranges(const Message& msg, const TextFormat::ParseInfoTree* tree,
                                       const std::string& prefix) {
  std::vector<FieldProblem> out;
  check(msg, tree, prefix, out);
  return out;
}

}  // namespace fishrl
