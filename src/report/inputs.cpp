#include "cramq/report/inputs.h"

#if CRAMQ_REPORT_HAS_IMPORTER
#include "cramq/store/inputs.h"
#endif

namespace cramq::report {

Result<Input> open_input(const std::string& path) {
#if CRAMQ_REPORT_HAS_IMPORTER
  auto opened = store::open_inputs({path});
  if (!opened) return opened.status();
  Input input;
  input.path = path;
  input.db = std::move(opened->db);
  input.imported = opened->imported;
  input.collection = opened->collection;
  input.warnings = std::move(opened->warnings);
  return input;
#else
  auto db = store::Database::open(path, store::OpenMode::kReadOnly);
  if (!db) return db.status();
  Input input;
  input.path = path;
  input.db = std::move(*db);
  input.collection = true;
  return input;
#endif
}

}  // namespace cramq::report
