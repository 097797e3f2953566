#include "gaits_csv.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

namespace fishrl {
namespace {

constexpr size_t kFieldsV1 = 19, kFields = 20;
constexpr std::string_view kOptimiserTag = "cmaes ";

std::string shortest(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  size_t start = 0;
  while (true) {
    const size_t c = line.find(',', start);
    f.push_back(line.substr(start, c == std::string::npos ? std::string::npos : c - start));
    if (c == std::string::npos) return f;
    start = c + 1;
  }
}

template <class T>
bool parse(const std::string& s, T* out) {
  const char* end = s.data() + s.size();
  auto r = std::from_chars(s.data(), end, *out);
  return r.ec == std::errc() && r.ptr == end;
}

std::string where(const std::string& path, int line) { return path + ":" + std::to_string(line) + ": "; }

}  // namespace

std::string first_stage_tag(GaitSearch::Method m) {
  std::string t = GaitSearch::Method_Name(m);
  for (char& c : t) c = char(std::tolower(static_cast<unsigned char>(c)));
  return t;
}

std::string optimiser_stage_tag(uint32_t generation) {
  return std::string(kOptimiserTag) + std::to_string(generation);
}

uint32_t optimiser_generation(const std::string& stage) {
  if (!stage.starts_with(kOptimiserTag)) return 0;
  uint32_t k = 0;
  return parse(stage.substr(kOptimiserTag.size()), &k) ? k : 0;
}

GaitPerformance GaitResult::performance() const { return {ct, eta, ret, early_stop.empty()}; }

std::string gaits_csv_row(const GaitResult& r) {
  std::string stop = r.early_stop;
  for (char& c : stop)
    if (c == ',')
      c = ';';
    else if (c == '\n' || c == '\r')
      c = ' ';
  const Gait& g = r.gait;
  std::ostringstream s;
  s << g.index;
  for (double a : g.amplitude) s << ',' << shortest(a);
  s << ',' << shortest(g.omega);
  for (double p : g.phase) s << ',' << shortest(p);
  for (double v : {r.ct, r.cl, r.cp, r.eta, r.st, r.ret}) s << ',' << shortest(v);
  s << ',' << r.steps << ',' << stop << ',' << r.episode_id << ',' << r.stage;
  return s.str();
}

GaitsCsv read_gaits_csv(const std::string& path) {
  GaitsCsv out;
  std::ifstream in(path, std::ios::binary);
  if (!in) return out;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.empty()) return out;
  size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      out.torn_tail = true;  // written up to a crash: the row is redone
      break;
    }
    std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      out.v1 = line == kGaitsCsvHeaderV1;
      if (line != kGaitsCsvHeader && !out.v1)
        throw GaitsCsvError(where(path, 1) + "not a gaits.csv of this fishrl (header '" + line.substr(0, 80) +
                            "', expected '" + kGaitsCsvHeader + "'): move it away or use another --run-dir");
      out.complete_bytes = pos;
      continue;
    }
    if (line.empty()) {
      out.complete_bytes = pos;
      continue;
    }
    const auto f = split(line);
    const size_t fields = out.v1 ? kFieldsV1 : kFields;
    if (f.size() != fields)
      throw GaitsCsvError(where(path, line_no) + "expected " + std::to_string(fields) + " fields, found " +
                          std::to_string(f.size()) +
                          ": the file is damaged; delete that line to redo the gait");
    GaitResult r;
    r.line = line_no;
    bool ok = parse(f[0], &r.gait.index);
    for (int i = 0; i < 4; ++i) ok = parse(f[1 + i], &r.gait.amplitude[i]) && ok;
    ok = parse(f[5], &r.gait.omega) && ok;
    for (int i = 0; i < 4; ++i) ok = parse(f[6 + i], &r.gait.phase[i]) && ok;
    double* metrics[] = {&r.ct, &r.cl, &r.cp, &r.eta, &r.st, &r.ret};
    for (int i = 0; i < 6; ++i) ok = parse(f[10 + i], metrics[i]) && ok;
    ok = parse(f[16], &r.steps) && ok;
    r.early_stop = f[17];
    ok = parse(f[18], &r.episode_id) && ok;
    if (!ok)
      throw GaitsCsvError(where(path, line_no) +
                          "a field is not a number: the file is damaged; delete that line "
                          "to redo the gait");
    if (!out.v1) r.stage = f[19];
    if (r.stage.starts_with(kOptimiserTag) && !r.from_optimiser())
      throw GaitsCsvError(where(path, line_no) + "stage '" + r.stage +
                          "' is not 'cmaes K' with a generation K >= 1: the file is damaged; delete that "
                          "line to redo the gait");
    out.rows.push_back(std::move(r));
    out.complete_bytes = pos;
  }
  return out;
}

MatchedResults match_results(const GaitsCsv& csv, const GaitList& list, const std::string& path) {
  MatchedResults out;
  out.done.assign(list.gaits.size(), nullptr);
  for (const auto& r : csv.rows) {
    if (r.from_optimiser()) continue;
    const uint64_t i = r.gait.index;
    if (i >= list.listed)
      throw GaitsCsvError(
          where(path, r.line) + "gait " + std::to_string(i) + " is beyond this search's " +
          std::to_string(list.listed) +
          " gaits: the file was made with another job.gait_search. Use a new --run-dir, or run "
          "with the config that made it");
    // A row written before canonical forms has its raw phases (p2 = pi on A2 = 0, p = -1): same gait.
    const uint64_t kept = list.kept_index(i);
    const size_t k = list.position(kept);
    const Gait& want = list.gaits.at(k);
    if (!r.gait.canonical().same_parameters(want))
      throw GaitsCsvError(
          where(path, r.line) + "gait " + std::to_string(i) + " was " + r.gait.describe() +
          " but job.gait_search now gives " + want.describe() +
          (kept != i ? " (as gait " + std::to_string(kept) + ", which it repeats)" : std::string()) +
          ": the file was made with another job.gait_search. Use a new --run-dir, or run with "
          "the config that made it");
    if (kept != i)
      ++out.repeat_rows;
    else if (!out.done[k])
      out.done[k] = &r;
  }
  return out;
}

void write_gaits_file(const std::string& path, const std::vector<const GaitResult*>& rows) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << kGaitsCsvHeader << '\n';
    for (const auto* r : rows) out << gaits_csv_row(*r) << '\n';
    out.flush();
    if (!out)
      throw std::runtime_error("cannot write " + tmp + ": check space and permissions of the run dir");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + std::strerror(errno));
}

GaitRank gait_rank(GaitSearch::Rank r) {
  switch (r) {
    case GaitSearch::CT:
      return GaitRank::kCt;
    case GaitSearch::ETA:
      return GaitRank::kEta;
    default:
      return GaitRank::kReturn;
  }
}

std::vector<GaitResult> best_gait_results(const std::string& path, GaitRank by, size_t n, GaitStages stages) {
  std::ifstream probe(path);
  if (!probe) throw GaitsCsvError("cannot read " + path + ": is it the run directory of a GAITS job?");
  return best_gait_results(read_gaits_csv(path), by, n, stages);
}

std::vector<GaitResult> best_gait_results(const GaitsCsv& csv, GaitRank by, size_t n, GaitStages stages) {
  // One result per gait index (a resumed run never repeats one; a hand-merged file might).
  std::map<uint64_t, const GaitResult*> by_index;
  for (const auto& r : csv.rows)
    if (stages == GaitStages::kAll || !r.from_optimiser()) by_index.emplace(r.gait.index, &r);
  std::vector<const GaitResult*> rows;
  std::vector<GaitPerformance> perf;
  for (const auto& [i, r] : by_index) {
    rows.push_back(r);
    perf.push_back(r->performance());
  }
  std::vector<GaitResult> best;
  for (size_t k : best_gaits(perf, by, n)) best.push_back(*rows[k]);
  return best;
}

}  // namespace fishrl
