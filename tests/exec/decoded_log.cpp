#include "decoded_log.h"

#include <gtest/gtest.h>

#include <variant>

namespace cramq::exec::testing {

std::vector<const DecodedTask*> DecodedLog::top_level() const {
  std::vector<const DecodedTask*> result;
  for (const auto& [id, task] : tasks) {
    if (task.parent == log::kNoTask) result.push_back(&task);
  }
  return result;
}

bool DecodedLog::holds(const std::string& occasion, TimeNs t) const {
  auto it = occasions.find(occasion);
  if (it == occasions.end()) return false;
  for (const Interval& i : it->second) {
    if (i.begin <= t && t < i.end) return true;
  }
  return false;
}

std::vector<std::string> DecodedLog::unachieved_goals() const {
  std::vector<std::string> result;
  for (const DecodedTask* top : top_level()) {
    for (log::TaskId child_id : top->children) {
      const DecodedTask& child = tasks.at(child_id);
      if (child.goal.empty()) continue;
      std::string state = child.goal;
      if (state.rfind("Achieve(", 0) == 0) state = state.substr(8, state.size() - 9);
      if (!holds(state, top->end)) result.push_back(child.goal);
    }
  }
  return result;
}

DecodedLog decode_log(const std::string& path) {
  DecodedLog d;
  auto reader = log::Reader::open(path);
  if (!reader.is_ok()) {
    ADD_FAILURE() << "cannot open " << path << ": " << reader.status().to_string();
    return d;
  }
  log::Reader& r = **reader;
  d.header = r.header();
  log::Record record;
  while (true) {
    Result<bool> more = r.next(record);
    if (!more.is_ok()) {
      ADD_FAILURE() << more.status().to_string();
      break;
    }
    if (!*more) break;
    std::string line = log::record_type_name(record);
    if (auto* b = std::get_if<log::TaskBegin>(&record)) {
      DecodedTask& t = d.tasks[b->task];
      t.id = b->task;
      t.parent = b->parent;
      t.name = std::string(r.symbol(b->name));
      t.goal = b->goal == log::kNoTerm ? "" : r.term(b->goal).to_string();
      t.begin = b->t;
      if (b->parent != log::kNoTask) d.tasks[b->parent].children.push_back(b->task);
      line += " " + std::to_string(b->task) + " " + std::to_string(b->parent) + " " + t.name + " " + t.goal;
    } else if (auto* e = std::get_if<log::TaskEnd>(&record)) {
      d.tasks[e->task].end = e->t;
      d.tasks[e->task].outcome = e->outcome;
      line += " " + std::to_string(e->task) + " " + log::task_status_name(e->outcome);
    } else if (auto* f = std::get_if<log::Failure>(&record)) {
      DecodedFailure df{f->failure, f->task, std::string(r.symbol(f->class_name)), {}, f->t};
      for (const auto& a : f->attributes)
        df.attributes[std::string(r.symbol(a.name))] = r.term(a.value).to_string();
      d.failures.push_back(df);
      line += " " + df.class_name + " " + std::to_string(f->task);
    } else if (auto* ob = std::get_if<log::OccasionBegin>(&record)) {
      const std::string o = r.term(ob->occasion).to_string();
      d.occasions[o].push_back(Interval{ob->t, kOpenEnd});
      line += " " + o;
    } else if (auto* oe = std::get_if<log::OccasionEnd>(&record)) {
      const std::string o = r.term(oe->occasion).to_string();
      auto& list = d.occasions[o];
      if (!list.empty() && list.back().end == kOpenEnd) list.back().end = oe->t;
      line += " " + o;
    } else if (auto* ev = std::get_if<log::EventOccurred>(&record)) {
      d.events.emplace_back(r.term(ev->event).to_string(), ev->t);
      line += " " + d.events.back().first;
    } else if (auto* fl = std::get_if<log::FluentChange>(&record)) {
      d.fluents[std::string(r.symbol(fl->fluent))].emplace_back(fl->t, r.term(fl->value).to_string());
    } else if (auto* dc = std::get_if<log::DesignatorCreate>(&record)) {
      auto& props = d.designator_properties[dc->designator];
      for (log::TermId p : dc->properties) props.push_back(r.term(p).to_string());
    } else if (auto* dq = std::get_if<log::DesignatorEquate>(&record)) {
      d.equated_with[dq->designator] = dq->previous;
    } else if (auto* dr = std::get_if<log::DesignatorResolve>(&record)) {
      d.resolved_to[dr->designator] = r.term(dr->value).to_string();
    } else if (auto* p = std::get_if<log::PoseSample>(&record)) {
      ++d.poses_per_frame[std::string(r.symbol(p->frame))];
      line += " " + std::string(r.symbol(p->frame)) + " " + std::to_string(p->t) + " " +
              Term::pose(p->pose).to_string();
    }
    std::visit(
        [&](const auto& rec) {
          if constexpr (requires { rec.t; }) line += " @" + std::to_string(rec.t);
        },
        record);
    d.record_lines.push_back(std::move(line));
  }
  d.stats = r.stats();
  return d;
}

}  // namespace cramq::exec::testing
