// See fault_records.hpp.
#include "host_sim/app/fault_records.hpp"

#include "host_sim/app/shard_csv_merge.hpp"
#include "host_sim/app/shard_values.hpp"

namespace loom::host {
namespace {

constexpr const char* kFaultHeader =
    "flight,control,kind,onset_s,duration_s,flew,reached,time_to_safe_s,bound_s,recovered,handover_due,handover_s,"
    "handover_bound_s,handover_ok,collision,other_faults,wall_s,error";
constexpr std::size_t kFaultFields = 18;
constexpr const char* kStackedHeader =
    "item,seed,flight,group,injections,flew,raised,other_faults,wall_s,handover_due,handover_s,handover_bound_s,"
    "handed_over,collision,recovered,end_ok,failed,verdicts,error";
constexpr std::size_t kStackedFields = 19;

// "KIND:ONSET:DURATION;..." (kinds as their numbers).
std::string injections_text(const std::vector<FaultInjection>& injections) {
  std::string text;
  for (const FaultInjection& f : injections)
    text += (text.empty() ? "" : ";") + std::to_string(int(f.kind)) + ":" + exact_real_text(f.onset_s) + ":" +
            exact_real_text(f.duration_s);
  return text;
}

// "RUNS:JUDGED:REACHED:ONSET:TIME:BOUND;..." per injection.
std::string verdicts_text(const std::vector<StackedFaultVerdict>& verdicts) {
  std::string text;
  for (const StackedFaultVerdict& v : verdicts)
    text += (text.empty() ? "" : ";") + std::to_string(v.runs) + ":" + std::to_string(v.judged_runs) + ":" +
            std::to_string(v.reached_runs) + ":" + exact_real_text(v.worst_onset_s) + ":" +
            exact_real_text(v.worst_time_s) + ":" + exact_real_text(v.worst_bound_s);
  return text;
}

// The ';'-separated parts of `text` (none when it is empty), each of
// `fields` ':'-separated fields, read by `one`.
template <typename T>
bool read_list(const std::string& text, std::size_t fields, bool (*one)(FieldReader*, T*), std::vector<T>* out) {
  out->clear();
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = text.find(';', start);
    std::string part = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    for (char& c : part) c = c == ':' ? ',' : c;
    FieldReader f(part, fields);
    T item;
    if (!one(&f, &item) || !f.ok()) return false;
    out->push_back(item);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return true;
}

bool read_injection(FieldReader* f, FaultInjection* out) {
  int kind = 0;
  f->integer(0, kInjectedFaultCount - 1, &kind);
  out->kind = static_cast<InjectedFault>(kind);
  f->real(&out->onset_s);
  return f->real(&out->duration_s);
}

bool read_verdict(FieldReader* f, StackedFaultVerdict* v) {
  f->integer(0, 1 << 30, &v->runs);
  f->integer(0, 1 << 30, &v->judged_runs);
  f->integer(0, 1 << 30, &v->reached_runs);
  f->real(&v->worst_onset_s);
  f->real(&v->worst_time_s);
  return f->real(&v->worst_bound_s);
}

bool read_bits(FieldReader* f, std::uint32_t* bits) {
  long long v = 0;
  if (!f->integer(&v) || v < 0 || v > 0xffffffffll) return false;
  *bits = static_cast<std::uint32_t>(v);
  return true;
}

}  // namespace

std::string fault_records_csv(const std::vector<FaultFlightRecord>& records) {
  std::string csv = std::string(kFaultHeader) + "\n";
  for (const FaultFlightRecord& r : records) {
    FieldWriter w;
    w.integer(r.flight).integer(r.control).integer(int(r.injection.kind)).real(r.injection.onset_s);
    w.real(r.injection.duration_s).integer(r.flew).integer(r.reached).real(r.time_to_safe_s).real(r.bound_s);
    w.integer(r.recovered).integer(r.handover_due).real(r.handover_s).real(r.handover_bound_s);
    w.integer(r.handover_ok).integer(r.collision).integer(r.other_faults).real(r.wall_s).text(r.error);
    csv += w.row() + "\n";
  }
  return csv;
}

bool read_fault_record(const std::string& row, FaultFlightRecord* r) {
  FieldReader f(row, kFaultFields);
  int kind = 0;
  f.integer(0, 1 << 30, &r->flight);
  f.flag(&r->control);
  f.integer(0, kInjectedFaultCount - 1, &kind);
  r->injection.kind = static_cast<InjectedFault>(kind);
  f.real(&r->injection.onset_s);
  f.real(&r->injection.duration_s);
  f.flag(&r->flew);
  f.flag(&r->reached);
  f.real(&r->time_to_safe_s);
  f.real(&r->bound_s);
  f.flag(&r->recovered);
  f.integer(-1, 1, &r->handover_due);
  f.real(&r->handover_s);
  f.real(&r->handover_bound_s);
  f.flag(&r->handover_ok);
  f.flag(&r->collision);
  read_bits(&f, &r->other_faults);
  f.real(&r->wall_s);
  f.text(&r->error);
  return f.ok();
}

std::string stacked_records_csv(const std::vector<StackedFlightRecord>& records, std::uint32_t first_seed,
                                int per_seed) {
  std::string csv = std::string(kStackedHeader) + "\n";
  for (const StackedFlightRecord& r : records) {
    const StackedVerdict& v = r.verdict;
    FieldWriter w;
    w.integer(static_cast<long long>(r.seed - first_seed) * per_seed + r.index).integer(r.seed).integer(r.index).integer(r.group);
    w.text(injections_text(r.injections)).integer(r.flew).integer(r.raised).integer(r.other_faults).real(r.wall_s);
    w.integer(v.handover_due).real(v.handover_s).real(v.handover_bound_s).integer(v.handed_over).integer(v.collision);
    w.integer(v.recovered).integer(v.end_ok).integer(v.failed).text(verdicts_text(v.faults)).text(r.error);
    csv += w.row() + "\n";
  }
  return csv;
}

bool read_stacked_record(const std::string& row, StackedFlightRecord* r) {
  FieldReader f(row, kStackedFields);
  long long item = 0, seed = 0;
  std::string injections, verdicts;
  StackedVerdict& v = r->verdict;
  f.integer(&item);
  f.integer(&seed);
  r->seed = std::uint32_t(seed);
  f.integer(0, 1 << 30, &r->index);
  f.integer(-1, 1 << 30, &r->group);
  f.text(&injections);
  f.flag(&r->flew);
  read_bits(&f, &r->raised);
  read_bits(&f, &r->other_faults);
  f.real(&r->wall_s);
  f.integer(-1, 1, &v.handover_due);
  f.real(&v.handover_s);
  f.real(&v.handover_bound_s);
  f.flag(&v.handed_over);
  f.flag(&v.collision);
  f.flag(&v.recovered);
  f.flag(&v.end_ok);
  read_bits(&f, &v.failed);
  f.text(&verdicts);
  f.text(&r->error);
  const int groups = static_cast<int>(stacked_groups().size());
  return f.ok() && seed >= 0 && seed <= 0xffffffffll && r->group < groups &&
         read_list(injections, 3, read_injection, &r->injections) && read_list(verdicts, 6, read_verdict, &v.faults);
}

bool read_fault_records(const std::string& csv, long long items, std::vector<FaultFlightRecord>* records,
                        std::string* error) {
  return read_item_rows(csv, items, read_fault_record, records, error);
}

bool read_stacked_records(const std::string& csv, long long items, std::vector<StackedFlightRecord>* records,
                          std::string* error) {
  return read_item_rows(csv, items, read_stacked_record, records, error);
}

}  // namespace loom::host
