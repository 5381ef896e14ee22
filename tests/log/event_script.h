// Writes events of every type through a Writer and returns what a Reader must yield for them
// (describe() strings), so round-trip and damage tests compare field by field.
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "log_test_util.h"

namespace cramq::log::testing {

class EventScript {
 public:
  EventScript(Writer& w, std::uint64_t seed) : w_(w), rng_(seed) {
    frames_ = {w.symbol("Robot"), w.symbol("Cup1")};
    names_ = {w.symbol("achieve"), w.symbol("navigate"), w.symbol("perceive")};
    classes_ = {w.symbol("ObjectNotFound"), w.symbol("ManipulationFailed")};
    terms_.push_back(
        w.term(Term::compound("Achieve", {Term::compound("ObjectInHand", {Term::atom("Cup1")})})));
    terms_.push_back(w.term(Term::compound("Loc", {Term::atom("Robot"), Term::atom("Table")})));
    terms_.push_back(w.term(Term::compound("Color", {Term::atom("Green")})));
    terms_.push_back(w.integer(-42));
    terms_.push_back(w.real(2.5));
    terms_.push_back(w.string("a \"quoted\" string\n"));
    terms_.push_back(w.designator_ref(7));
    Pose p;
    p.position = {1.0, -2.0, 0.5};
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
    terms_.push_back(w.pose_term(p));
  }

  // One random event of a random type; the expected description is appended to expected().
  void random_event() { one(static_cast<int>(rng_() % 14)); }
  // One event of each type.
  void every_type() {
    for (int k = 0; k < 14; ++k) one(k);
  }
  // A smooth 100 Hz trajectory of `n` samples for frame Robot.
  void trajectory(int n) {
    for (int i = 0; i < n; ++i) {
      t_ += 10'000'000;
      double s = static_cast<double>(i) * 0.01;
      Eigen::Vector3d pos(1.0 + 0.4 * s, 2.0 - 0.1 * s, 0.0);
      Eigen::Quaterniond q(Eigen::AngleAxisd(0.2 * s, Eigen::Vector3d::UnitZ()));
      w_.pose(frames_[0], t_, pos, q);
      PoseSample e{frames_[0], t_, Pose{pos, q}};
      expected_.push_back(describe(e));
    }
  }

  const std::vector<std::string>& expected() const { return expected_; }

 private:
  template <typename T>
  T pick(const std::vector<T>& v) {
    return v[rng_() % v.size()];
  }

  void one(int kind) {
    // Mostly increasing times, sometimes going back (other threads, clock quirks): deltas are signed.
    t_ += static_cast<TimeNs>(rng_() % 3'000'000) - ((rng_() % 16 == 0) ? 5'000'000 : 0);
    TimeNs t = t_;
    switch (kind) {
      case 0: {
        TaskBegin e{w_.new_task_id(), rng_() % 2 ? kNoTask : 1, pick(names_),
                    rng_() % 3 ? pick(terms_) : kNoTerm, t};
        w_.task_begin(e.task, e.parent, e.name, e.goal, t);
        expected_.push_back(describe(e));
        break;
      }
      case 1: {
        TaskStatusChange e{rng_() % 1000, static_cast<TaskStatus>(1 + rng_() % 5), t};
        w_.task_status(e.task, e.status, t);
        expected_.push_back(describe(e));
        break;
      }
      case 2: {
        TaskEnd e{rng_() % 1000, static_cast<TaskStatus>(3 + rng_() % 3), rng_() % 2 ? pick(terms_) : kNoTerm,
                  t};
        w_.task_end(e.task, e.outcome, e.result, t);
        expected_.push_back(describe(e));
        break;
      }
      case 3: {
        Failure e{w_.new_failure_id(), rng_() % 1000, pick(classes_), {}, t};
        std::size_t n = rng_() % 4;
        for (std::size_t i = 0; i < n; ++i) e.attributes.push_back({pick(names_), pick(terms_)});
        w_.failure(e.failure, e.task, e.class_name, e.attributes, t);
        expected_.push_back(describe(e));
        break;
      }
      case 4: {
        FluentChange e{pick(names_), pick(terms_), t};
        w_.fluent(e.fluent, e.value, t);
        expected_.push_back(describe(e));
        break;
      }
      case 5: {
        DesignatorCreate e{w_.new_designator_id(), static_cast<DesignatorType>(1 + rng_() % 3), {}, t};
        std::size_t n = rng_() % 5;
        for (std::size_t i = 0; i < n; ++i) e.properties.push_back(pick(terms_));
        w_.designator_create(e.designator, e.type, e.properties, t);
        expected_.push_back(describe(e));
        break;
      }
      case 6: {
        DesignatorProperty e{1 + rng_() % 50, pick(terms_), rng_() % 2 == 0, t};
        w_.designator_property(e.designator, e.property, e.asserted, t);
        expected_.push_back(describe(e));
        break;
      }
      case 7: {
        DesignatorEquate e{1 + rng_() % 50, 1 + rng_() % 50, t};
        w_.designator_equate(e.designator, e.previous, t);
        expected_.push_back(describe(e));
        break;
      }
      case 8: {
        DesignatorResolve e{1 + rng_() % 50, pick(terms_), t};
        w_.designator_resolve(e.designator, e.value, t);
        expected_.push_back(describe(e));
        break;
      }
      case 9: {
        OccasionBegin e{pick(terms_), t};
        w_.occasion_begin(e.occasion, t);
        expected_.push_back(describe(e));
        break;
      }
      case 10: {
        OccasionEnd e{pick(terms_), t};
        w_.occasion_end(e.occasion, t);
        expected_.push_back(describe(e));
        break;
      }
      case 11: {
        EventOccurred e{pick(terms_), t};
        w_.event(e.event, t);
        expected_.push_back(describe(e));
        break;
      }
      case 12: {
        std::uniform_real_distribution<double> u(-10, 10);
        Eigen::Vector3d pos(u(rng_), u(rng_), u(rng_));
        Eigen::Quaterniond q = Eigen::Quaterniond::UnitRandom();
        SymbolId f = pick(frames_);
        w_.pose(f, t, pos, q);
        PoseSample e{f, t, Pose{pos, q}};
        expected_.push_back(describe(e));
        break;
      }
      case 13: {
        std::string text(rng_() % 40, 'x');
        for (char& c : text) c = static_cast<char>('a' + rng_() % 26);
        Annotation e{pick(names_), text, t};
        w_.annotation(e.key, e.text, t);
        expected_.push_back(describe(e));
        break;
      }
    }
  }

  Writer& w_;
  std::mt19937_64 rng_;
  TimeNs t_ = 0;
  std::vector<SymbolId> frames_, names_, classes_;
  std::vector<TermId> terms_;
  std::vector<std::string> expected_;
};

}  // namespace cramq::log::testing
