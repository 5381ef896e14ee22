// #13 item 4 (compile part): --timeout covers compilation. A program of 20,000 one-fact predicates
// compiles past a tiny deadline, and the run stops with a timeout that says it was compiling, not
// with an answer or an internal error. Compilation grows linearly in the program: counted in heap
// allocations (deterministic, unlike time) for programs of N and 4N clauses of several shapes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "cramq/datalog/engine.h"
#include "kitchen_db.h"

// Counts this test binary's operator new calls while `g_counting` is set.
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long long> g_allocations{0};
void* counted_alloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) {
  return counted_alloc(n);
}
void* operator new[](std::size_t n) {
  return counted_alloc(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace cramq::datalog::testing {
namespace {

// An engine on a kitchen database of its own, named `name`.
Result<std::unique_ptr<QueryEngine>> kitchen_engine(const std::string& name, const EngineOptions& options) {
  std::string path;
  {
    FixtureDb db(fixture_db_path(name));
    build_kitchen(db);
    path = db.path();
  }
  return open_engine_at(path, options);
}

TEST(CompileCost, TheDeadlineStopsCompilation) {
  EngineOptions options;
  options.timeout_seconds = 1e-6;
  auto engine = kitchen_engine("compile_deadline", options);
  ASSERT_TRUE(engine) << engine.status().message();
  std::string program;
  for (int i = 0; i < 20000; ++i) program += "P" + std::to_string(i) + "(" + std::to_string(i) + ").\n";
  program += "?- P19999(x).";
  auto r = (*engine)->run(program, "<many>", RunOptions{});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.status().code(), StatusCode::kTimeout);
  EXPECT_THAT(r.status().message(), ::testing::HasSubstr("while compiling"));
}

TEST(CompileCost, WithoutADeadlineTheSameProgramAnswers) {
  auto engine = kitchen_engine("compile_no_deadline", EngineOptions{});
  ASSERT_TRUE(engine) << engine.status().message();
  std::string program;
  for (int i = 0; i < 2000; ++i) program += "P" + std::to_string(i) + "(" + std::to_string(i) + ").\n";
  program += "?- P1999(x).";
  auto r = (*engine)->run(program, "<many>", RunOptions{});
  ASSERT_TRUE(r) << r.status().message();
  ASSERT_EQ(r->rows.size(), 1u);
  EXPECT_EQ(r->rows[0].back().text, "1999");
}

// Allocations of compiling (not running) `program` on the kitchen database.
long long compile_allocations(QueryEngine& engine, const std::string& program) {
  g_allocations = 0;
  g_counting = true;
  auto sql = engine.compile_sql(program, "<size>", RunOptions{});
  g_counting = false;
  EXPECT_TRUE(sql) << sql.status().message();
  return g_allocations.load();
}

// Programs of n clauses in the shapes a generated or a large hand-written program has.
std::string one_fact_predicates(int n) {
  std::string p;
  for (int i = 0; i < n; ++i) p += "P" + std::to_string(i) + "(" + std::to_string(i) + ").\n";
  return p + "?- P0(x).";
}
std::string rule_chain(int n) {
  std::string p = "P0(t) :- Task(t).\n";
  for (int i = 1; i < n; ++i)
    p += "P" + std::to_string(i) + "(t) :- P" + std::to_string(i - 1) + "(t), TaskStart(t, s), s >= 0.\n";
  return p + "?- P" + std::to_string(n - 1) + "(t).";
}
std::string facts_of_one_predicate(int n) {
  std::string p;
  for (int i = 0; i < n; ++i) p += "F(" + std::to_string(i) + ", Cup" + std::to_string(i % 7) + ").\n";
  return p + "?- F(x, Cup1).";
}
std::string many_rules_of_one_predicate(int n) {
  std::string p;
  for (int i = 0; i < n; ++i)
    p += "R(t) :- TaskGoal(t, g), TaskStart(t, s), s > " + std::to_string(i) + "ns.\n";
  return p + "?- R(t).";
}

TEST(CompileCost, CompilationGrowsLinearlyInTheProgram) {
  auto engine = kitchen_engine("compile_growth", EngineOptions{});
  ASSERT_TRUE(engine) << engine.status().message();
  struct Shape {
    const char* name;
    std::string (*make)(int);
  };
  const Shape shapes[] = {{"one-fact predicates", one_fact_predicates},
                          {"a chain of rules", rule_chain},
                          {"facts of one predicate", facts_of_one_predicate},
                          {"rules of one predicate", many_rules_of_one_predicate}};
  constexpr int kN = 500;
  for (const Shape& shape : shapes) {
    const long long small = compile_allocations(**engine, shape.make(kN));
    const long long large = compile_allocations(**engine, shape.make(4 * kN));
    ASSERT_GT(small, 0) << shape.name;
    const double growth = static_cast<double>(large) / static_cast<double>(small);
    EXPECT_LE(growth, 4.5) << shape.name << ": " << small << " allocations at " << kN << " clauses, " << large
                           << " at " << 4 * kN;
  }
}

}  // namespace
}  // namespace cramq::datalog::testing
