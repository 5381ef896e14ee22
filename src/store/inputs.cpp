#include "cramq/store/inputs.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "cramq/log/format.h"
#include "cramq/source/episode_source.h"
#include "cramq/store/importer.h"

namespace cramq::store {

namespace {

// The first bytes of a regular file (fewer if it is shorter).
std::string head_of(int fd) {
  std::array<char, 16> buffer{};
  ssize_t n = ::pread(fd, buffer.data(), buffer.size(), 0);
  return n > 0 ? std::string(buffer.data(), static_cast<std::size_t>(n)) : std::string();
}

}  // namespace

Result<InputKind> classify_input(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return Status::not_found(path + ": no such file or directory");
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ELOOP) return Status::invalid_argument(path + ": symbolic link loop");
    if (errno == ENOENT) return Status::not_found(path + ": dangling symbolic link");
    return Status::invalid_argument(path + ": cannot be read: " + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) {
    if (::access(path.c_str(), R_OK | X_OK) != 0)
      return Status::invalid_argument(path + ": directory cannot be read: " + std::strerror(errno));
    return InputKind::kLogDirectory;
  }
  if (!S_ISREG(st.st_mode)) {
    return Status::invalid_argument(path + ": not a regular file or directory (a device, FIFO or socket)");
  }
  // Regular, so this open cannot block; O_NONBLOCK all the same, in case it changed since the stat.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Status::invalid_argument(path + ": cannot be read: " + std::strerror(errno));
  const std::string head = head_of(fd);
  ::close(fd);
  // A behaviour-tree .btdb is an SQLite file too, but of episodes to import.
  if (source::is_foreign_database(path)) return InputKind::kLog;
  if (head.size() >= 16 && head.compare(0, 16, std::string("SQLite format 3\0", 16)) == 0)
    return InputKind::kDatabase;
  const std::string magic(log::format::kFileMagic.begin(), log::format::kFileMagic.end());
  if (head.compare(0, magic.size(), magic) == 0 || source::is_episode_file(path)) return InputKind::kLog;
  return InputKind::kDatabase;
}

Result<OpenedInput> open_inputs(const std::vector<std::string>& paths, const ImportOptions& import_options) {
  if (paths.empty()) return Status::invalid_argument("no input: give a database, log files or a directory");
  std::vector<std::string> logs;
  OpenedInput input;
  for (const std::string& path : paths) {
    // A PostgreSQL URL names a database too (and no file to classify).
    Result<InputKind> kind =
        is_postgres_url(path) ? Result<InputKind>(InputKind::kDatabase) : classify_input(path);
    if (!kind) return kind.status();
    if (*kind == InputKind::kDatabase) {
      if (paths.size() != 1)
        return Status::invalid_argument(path +
                                        ": a database cannot be mixed with log files or other databases");
      auto db = Database::open(path, OpenMode::kReadOnly);
      if (!db) return db.status();
      input.db = std::move(*db);
      input.collection = true;
      return input;
    }
    if (*kind == InputKind::kLogDirectory) input.collection = true;
    auto listed = list_logs(path);
    if (!listed) return listed.status();
    if (listed->empty())
      return Status::invalid_argument(path + ": directory holds no *.cramlog, *.btlog or *.btdb files");
    logs.insert(logs.end(), listed->begin(), listed->end());
  }
  if (paths.size() > 1) input.collection = true;
  std::vector<ImportOutcome> outcomes;
  auto db = import_to_temporary(logs, &outcomes, import_options);
  if (!db) return db.status();
  for (const ImportOutcome& o : outcomes)
    input.warnings.insert(input.warnings.end(), o.warnings.begin(), o.warnings.end());
  input.db = std::move(*db);
  input.imported = true;
  return input;
}

}  // namespace cramq::store
