// Scenario definitions: the initial world of each scenario and its top-level plan.
#include "scenario_setup.h"

#include <string_view>

namespace cramq::exec {
namespace {

struct CatalogEntry {
  const char* type;
  const char* color;
  bool holds_liquid;
};

// Object k of a scenario is catalog[k % size] with number k / size + 1 (Cup1, Plate1, ..., Cup2, ...).
// Colours are fixed so that the answers in sample_logs/README.md stay put; some objects are green.
constexpr CatalogEntry kCatalog[] = {
    {"Cup", "Green", true}, {"Plate", "White", false}, {"Bowl", "Green", false},
    {"Mug", "Red", true},   {"Glass", "Clear", true},  {"Spoon", "Silver", false},
};
constexpr std::size_t kCatalogSize = sizeof kCatalog / sizeof kCatalog[0];
constexpr const char* kSecondColors[] = {"Blue", "Green", "Yellow", "White", "Green", "Silver"};

SimObject catalog_object(std::size_t k, Random& rng) {
  const CatalogEntry& e = kCatalog[k % kCatalogSize];
  const std::size_t number = k / kCatalogSize + 1;
  SimObject o;
  o.type = e.type;
  o.name = std::string(e.type) + std::to_string(number);
  o.color = number == 1 ? e.color : kSecondColors[(k + number) % kCatalogSize];
  if (e.holds_liquid && rng.chance(0.5)) o.contents = "Liquid";
  return o;
}

int objects_at(const World& world, std::string_view place) {
  int n = 0;
  for (const SimObject& o : world.objects()) n += o.place == place ? 1 : 0;
  return n;
}

void place(World& world, SimObject object, std::string_view place_name) {
  world.objects().push_back(std::move(object));
  world.put_object(world.objects().back(), *world.find_place(place_name), objects_at(world, place_name));
}

std::string random_source(Random& rng) {
  // Where things are kept before the table is set; now and then one is on the table already.
  const double r = rng.uniform();
  if (r < 0.35) return "Counter";
  if (r < 0.65) return "Cupboard";
  if (r < 0.8) return "Sink";
  if (r < 0.9) return "Stove";
  return "Table";
}

}  // namespace

Setup make_setup(const ScenarioOptions& options, Random& rng) {
  Setup s;
  s.world = World::kitchen();
  const auto n = static_cast<std::size_t>(options.objects);
  if (options.scenario == "set-table") {
    s.routine = "set-table";
    for (std::size_t k = 0; k < n; ++k) {
      SimObject o = catalog_object(k, rng);
      const std::string from = random_source(rng);
      s.placements.push_back(Placement{o.name, "Table", {from}});
      place(s.world, std::move(o), from);
    }
    s.bug_same_object_twice = options.bug == "same-object-twice";
  } else if (options.scenario == "clean-table") {
    s.routine = "clean-table";
    SimObject butter;
    butter.name = "Butter1";
    butter.type = "Butter";
    butter.color = "Yellow";
    // The paper's failure: sometimes the butter is behind something and cannot be perceived.
    butter.hidden = rng.chance(0.3);
    s.placements.push_back(Placement{butter.name, "Fridge", {"Table"}});
    place(s.world, std::move(butter), "Table");
    for (std::size_t k = 0; k + 1 < n; ++k) {
      SimObject o = catalog_object(k, rng);
      s.placements.push_back(Placement{o.name, "Sink", {"Table"}});
      place(s.world, std::move(o), "Table");
    }
  } else {  // fetch-cup
    s.routine = "fetch-cup";
    static const char* const kSearch[] = {"Cupboard", "Counter", "Sink"};
    SimObject cup = catalog_object(0, rng);
    const std::string where = kSearch[rng.below(3)];
    s.placements.push_back(Placement{cup.name, "Table", {"Cupboard", "Counter", "Sink"}});
    place(s.world, std::move(cup), where);
    for (std::size_t k = 1; k < n; ++k) place(s.world, catalog_object(k, rng), random_source(rng));
  }
  return s;
}

}  // namespace cramq::exec
