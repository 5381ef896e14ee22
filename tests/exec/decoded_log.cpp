#include "decoded_log.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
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
    if (top->end == kOpenEnd) continue;  // never ended (a crash): TaskEnd(tt, t) has no answer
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

bool DecodedLog::descends_from(log::TaskId task, log::TaskId ancestor) const {
  for (log::TaskId t = tasks.at(task).parent; t != log::kNoTask; t = tasks.at(t).parent) {
    if (t == ancestor) return true;
  }
  return false;
}

namespace {
// "Achieve(F(a, b))" -> {a, b} for a goal of functor F, else empty.
std::vector<std::string> goal_args(const std::string& goal, const std::string& functor) {
  const std::string prefix = "Achieve(" + functor + "(";
  if (goal.rfind(prefix, 0) != 0) return {};
  std::string inner = goal.substr(prefix.size(), goal.size() - prefix.size() - 2);
  std::vector<std::string> args;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= inner.size(); ++i) {
    if (i == inner.size() || inner[i] == ',') {
      std::string a = inner.substr(start, i - start);
      while (!a.empty() && a.front() == ' ') a.erase(a.begin());
      args.push_back(a);
      start = i + 1;
    }
  }
  return args;
}
}  // namespace

std::vector<std::string> DecodedLog::q1_navigated_to_grasp() const {
  std::vector<std::string> rows;
  for (const auto& [nav_id, nav] : tasks) {
    const auto loc = goal_args(nav.goal, "Loc");
    if (loc.size() != 2 || loc[0] != "Robot") continue;
    for (const auto& [grasp_id, grasp] : tasks) {
      const auto obj = goal_args(grasp.goal, "ObjectInHand");
      if (obj.size() == 1 && descends_from(nav_id, grasp_id)) rows.push_back(obj[0] + " at " + loc[1]);
    }
  }
  std::sort(rows.begin(), rows.end());
  return rows;
}

std::vector<std::string> DecodedLog::q2_grasped_green() const {
  std::vector<std::string> rows;
  for (const auto& [id, t] : tasks) {
    const auto obj = goal_args(t.goal, "ObjectInHand");
    if (obj.size() != 1 || t.outcome != log::TaskStatus::kDone) continue;
    const TimeNs te = t.end;
    bool green = false;
    for (const auto& [d, value] : resolved_to) {
      if (value != obj[0] || resolved_at.at(d) > te) continue;
      // The newest description in d's equate chain as of te (the chain runs through equated_with).
      std::vector<log::DesignatorId> chain{d};
      for (bool grew = true; grew;) {
        grew = false;
        for (const auto& [newer, older] : equated_with) {
          const bool has_newer = std::find(chain.begin(), chain.end(), newer) != chain.end();
          const bool has_older = std::find(chain.begin(), chain.end(), older) != chain.end();
          if (has_newer != has_older) {
            chain.push_back(has_newer ? older : newer);
            grew = true;
          }
        }
      }
      log::DesignatorId newest = 0;
      for (log::DesignatorId c : chain) {
        if (designator_created.at(c) <= te &&
            (newest == 0 || designator_created.at(c) >= designator_created.at(newest)))
          newest = c;
      }
      const auto& props = designator_properties.at(newest);
      green = green || std::find(props.begin(), props.end(), "Color(Green)") != props.end();
    }
    if (green) rows.push_back(obj[0]);
  }
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  return rows;
}

std::vector<std::string> DecodedLog::q4_robot_at_failure() const {
  std::vector<std::string> rows;
  for (const DecodedFailure& f : failures) {
    const TimeNs t = tasks.at(f.task).end;
    const Pose* at = nullptr;
    for (const auto& [pt, pose] : robot_poses) {
      if (pt <= t) at = &pose;
    }
    char xy[64] = "(no pose)";
    if (at != nullptr) std::snprintf(xy, sizeof xy, "(%.2f, %.2f)", at->position.x(), at->position.y());
    rows.push_back(f.class_name + " by " + tasks.at(f.task).name + " at " + xy);
  }
  std::sort(rows.begin(), rows.end());
  return rows;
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
      d.designator_created[dc->designator] = dc->t;
    } else if (auto* dq = std::get_if<log::DesignatorEquate>(&record)) {
      d.equated_with[dq->designator] = dq->previous;
    } else if (auto* dr = std::get_if<log::DesignatorResolve>(&record)) {
      d.resolved_to[dr->designator] = r.term(dr->value).to_string();
      d.resolved_at[dr->designator] = dr->t;
    } else if (auto* p = std::get_if<log::PoseSample>(&record)) {
      ++d.poses_per_frame[std::string(r.symbol(p->frame))];
      if (r.symbol(p->frame) == "Robot") d.robot_poses.emplace_back(p->t, p->pose);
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
