// Text and JSON renderings of a BatchDiff, and the category names shared by both and by --fail-on.
#include <array>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cramq/report/diff.h"

namespace cramq::report {
namespace {

constexpr std::array<DiffCategory, kDiffCategoryCount> kAllCategories = {
    DiffCategory::kAdded,    DiffCategory::kMissing,   DiffCategory::kOutcome,
    DiffCategory::kFailures, DiffCategory::kRetries,   DiffCategory::kGoals,
    DiffCategory::kDuration, DiffCategory::kOccasions, DiffCategory::kEpisodes};

std::string episode_label(const EpisodeSummary& e) {
  return (e.name.empty() ? std::string("(unnamed)") : e.name) + " [" + e.uuid.substr(0, 8) + "]";
}

std::string describe(const Difference& d) {
  switch (d.category) {
    case DiffCategory::kAdded:
      return "only in B: " + d.b + (d.detail.empty() ? "" : " (" + d.detail + ")");
    case DiffCategory::kMissing:
      return "only in A: " + d.a + (d.detail.empty() ? "" : " (" + d.detail + ")");
    case DiffCategory::kFailures:
      return d.detail + " (" + d.a + " -> " + d.b + ")";
    case DiffCategory::kDuration:
      return d.a + " -> " + d.b + " (" + d.detail + ")";
    default:
      return d.a + " -> " + d.b + (d.detail.empty() ? "" : " (" + d.detail + ")");
  }
}

nlohmann::json episode_json(const EpisodeSummary& e) {
  return {{"uuid", e.uuid},
          {"name", e.name},
          {"scenario", e.scenario},
          {"duration_ns", e.duration},
          {"integrity", e.integrity}};
}

template <typename Counted>
nlohmann::json counts_json(const Counted& c) {
  nlohmann::json j = nlohmann::json::object();
  for (DiffCategory cat : kAllCategories) j[diff_category_name(cat)] = c.count(cat);
  return j;
}

}  // namespace

const char* diff_category_name(DiffCategory category) {
  switch (category) {
    case DiffCategory::kAdded:
      return "added";
    case DiffCategory::kMissing:
      return "missing";
    case DiffCategory::kOutcome:
      return "outcome";
    case DiffCategory::kFailures:
      return "failures";
    case DiffCategory::kRetries:
      return "retries";
    case DiffCategory::kGoals:
      return "goals";
    case DiffCategory::kDuration:
      return "duration";
    case DiffCategory::kOccasions:
      return "occasions";
    case DiffCategory::kEpisodes:
      return "episodes";
  }
  return "?";
}

Result<std::vector<DiffCategory>> parse_diff_categories(std::string_view list) {
  std::vector<DiffCategory> out;
  if (list == "none") return out;
  if (list == "all" || list == "any")
    return std::vector<DiffCategory>(kAllCategories.begin(), kAllCategories.end());
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const std::size_t comma = std::min(list.find(',', pos), list.size());
    const std::string_view name = list.substr(pos, comma - pos);
    bool found = false;
    for (DiffCategory c : kAllCategories) {
      if (name == diff_category_name(c)) {
        out.push_back(c);
        found = true;
      }
    }
    if (!found) {
      std::string known;
      for (DiffCategory c : kAllCategories)
        known += std::string(known.empty() ? "" : ", ") + diff_category_name(c);
      return Status::invalid_argument("unknown diff category '" + std::string(name) + "' at character " +
                                      std::to_string(pos + 1) + " (known: " + known + ", all, none)");
    }
    pos = comma + 1;
  }
  return out;
}

std::string format_diff_text(const BatchDiff& diff) {
  std::ostringstream out;
  for (const EpisodeDiff& pair : diff.pairs) {
    out << "A: " << episode_label(pair.a) << "   B: " << episode_label(pair.b) << "\n";
    std::size_t width = 0;
    for (const Difference& d : pair.differences) width = std::max(width, d.subject.size());
    for (const Difference& d : pair.differences) {
      std::string cat = diff_category_name(d.category);
      cat.resize(10, ' ');
      std::string subject = d.subject;
      subject.resize(std::min<std::size_t>(std::max(width, subject.size()), 200), ' ');
      out << "  " << cat << subject << "  " << describe(d) << "\n";
    }
    if (pair.differences.empty()) {
      out << "  no differences\n";
    } else {
      out << "  " << pair.differences.size()
          << (pair.differences.size() == 1 ? " difference:" : " differences:");
      const char* sep = " ";
      for (DiffCategory c : kAllCategories) {
        if (const std::size_t n = pair.count(c)) {
          out << sep << n << " " << diff_category_name(c);
          sep = ", ";
        }
      }
      out << "\n";
    }
  }
  for (const EpisodeSummary& e : diff.only_in_a) out << "episodes  only in A: " << episode_label(e) << "\n";
  for (const EpisodeSummary& e : diff.only_in_b) out << "episodes  only in B: " << episode_label(e) << "\n";
  if (diff.pairs.size() > 1 || !diff.only_in_a.empty() || !diff.only_in_b.empty()) {
    std::size_t differing = 0;
    for (const EpisodeDiff& p : diff.pairs) differing += p.differences.empty() ? 0 : 1;
    out << diff.pairs.size() << " pairs compared, " << differing << " differ; " << diff.only_in_a.size()
        << " only in A, " << diff.only_in_b.size() << " only in B\n";
  }
  return out.str();
}

std::string format_diff_json(const BatchDiff& diff) {
  nlohmann::json j;
  j["pairs"] = nlohmann::json::array();
  for (const EpisodeDiff& pair : diff.pairs) {
    nlohmann::json p;
    p["a"] = episode_json(pair.a);
    p["b"] = episode_json(pair.b);
    p["counts"] = counts_json(pair);
    p["differences"] = nlohmann::json::array();
    for (const Difference& d : pair.differences) {
      p["differences"].push_back({{"category", diff_category_name(d.category)},
                                  {"subject", d.subject},
                                  {"a", d.a},
                                  {"b", d.b},
                                  {"detail", d.detail}});
    }
    j["pairs"].push_back(std::move(p));
  }
  j["only_in_a"] = nlohmann::json::array();
  for (const EpisodeSummary& e : diff.only_in_a) j["only_in_a"].push_back(episode_json(e));
  j["only_in_b"] = nlohmann::json::array();
  for (const EpisodeSummary& e : diff.only_in_b) j["only_in_b"].push_back(episode_json(e));
  j["counts"] = counts_json(diff);
  // Replacement instead of an exception on invalid UTF-8 in a name: library code does not throw.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace cramq::report
