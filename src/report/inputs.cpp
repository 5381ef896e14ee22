#include "cramq/report/inputs.h"

#include <filesystem>
#include <fstream>

#if CRAMQ_REPORT_HAS_IMPORTER
#include "cramq/store/importer.h"
#endif

namespace cramq::report {

bool is_database_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char header[16] = {};
  if (!in.read(header, sizeof header)) return false;
  return std::string(header, sizeof header) == std::string("SQLite format 3\0", 16);
}

Result<Input> open_input(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return Status::not_found(path + ": no such file or directory");
  Input input;
  input.path = path;
  input.collection = std::filesystem::is_directory(status) || is_database_file(path);
  if (!std::filesystem::is_directory(status) && is_database_file(path)) {
    auto db = store::Database::open(path, store::OpenMode::kReadOnly);
    if (!db) return db.status();
    input.db = std::move(*db);
    return input;
  }
#if CRAMQ_REPORT_HAS_IMPORTER
  auto logs = store::list_logs(path);
  if (!logs) return logs.status();
  if (logs->empty()) return Status::invalid_argument(path + ": directory holds no *.cramlog files");
  std::vector<store::ImportOutcome> outcomes;
  auto db = store::import_to_temporary(*logs, &outcomes);
  if (!db) return db.status();
  for (const store::ImportOutcome& o : outcomes) {
    input.warnings.insert(input.warnings.end(), o.warnings.begin(), o.warnings.end());
  }
  input.db = std::move(*db);
  input.imported = true;
  return input;
#else
  return Status::not_supported(path +
                               ": this cramq was built without the log importer; import the log first");
#endif
}

}  // namespace cramq::report
