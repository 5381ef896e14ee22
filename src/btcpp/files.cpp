// Reading the two loggers' files (upstream/bt_file_logger_v2.cpp, upstream/bt_sqlite_logger.cpp) and
// offering their runs as an EpisodeSource.
#include <sqlite3.h>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "cramq/btcpp/btcpp.h"
#include "episode_builder.h"

namespace cramq::btcpp {

namespace {

constexpr std::string_view kBtlogMagic = "BTCPP4-FileLogger2";
constexpr std::size_t kTransitionBytes = 9;  // 6-byte timestamp offset (µs), 2-byte uid, 1-byte status

std::uint64_t little_endian(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

struct Run {
  std::string name;           // episode name
  std::string xml;            // .btdb: the session's tree XML (a .btlog's is read in place)
  std::int64_t start_us = 0;  // wall clock of t = 0
  log::Uuid uuid{};
  nlohmann::json metadata;
  // Transitions: absolute µs, uid, status, extra_data.
  struct T {
    std::int64_t us;
    std::uint16_t uid;
    std::uint8_t status;
    std::string extra;
  };
  std::vector<T> transitions;
  // Parsed when the file is opened: a bad XML fails the whole file, before any import.
  std::shared_ptr<const Tree> tree;
  bool torn = false;
  std::vector<std::pair<std::uint64_t, std::string>> truncations;
  std::uint64_t file_bytes = 0;
};

class RunSource : public source::EpisodeSource {
 public:
  RunSource(std::string path, std::vector<Run> runs, std::shared_ptr<const Mapping> mapping)
      : path_(std::move(path)), runs_(std::move(runs)), mapping_(std::move(mapping)), notes_(runs_.size()) {}

  std::size_t episodes() const override { return runs_.size(); }

  Result<std::unique_ptr<log::Reader>> open(std::size_t index, log::Reporter* reporter) override {
    if (index >= runs_.size())
      return Status::invalid_argument(path_ + ": no episode " + std::to_string(index));
    const Run& run = runs_[index];
    EpisodeBuilder builder(*run.tree, mapping_.get());
    builder.episode().records.reserve(run.transitions.size() * 2);
    for (const Run::T& t : run.transitions) {
      builder.transition((t.us - run.start_us) * 1000, t.uid, static_cast<NodeStatus>(t.status), t.extra);
    }
    BuiltEpisode episode = builder.finish(run.torn);
    episode.header.uuid = run.uuid;
    episode.header.wall_clock_start_ns = run.start_us * 1000;
    nlohmann::json meta = run.metadata;
    meta["name"] = run.name;
    meta["tasks"] = episode.tasks;
    meta["tasks_open"] = episode.tasks_open;
    meta["transitions"] = run.transitions.size();
    episode.header.metadata_json = meta.dump();
    episode.stats.file_bytes = run.file_bytes;
    episode.truncations = run.truncations;
    notes_[index] = episode.notes;
    return make_reader(std::move(episode), reporter);
  }

  std::vector<std::string> notes(std::size_t index) const override {
    return index < notes_.size() ? notes_[index] : std::vector<std::string>{};
  }

 private:
  std::string path_;
  std::vector<Run> runs_;
  std::shared_ptr<const Mapping> mapping_;
  std::vector<std::vector<std::string>> notes_;
};

bool valid_status(std::uint8_t s) {
  return s <= 4;
}

// A read-only SQLite handle that closes itself.
struct Db {
  sqlite3* handle = nullptr;
  ~Db() { sqlite3_close(handle); }
};

struct Stmt {
  sqlite3_stmt* handle = nullptr;
  ~Stmt() { sqlite3_finalize(handle); }
};

Status parse_tree(const std::string& path, Run& run, std::string_view xml) {
  Result<std::shared_ptr<const Tree>> tree = shared_tree_xml(xml);
  if (!tree)
    return Status::corruption(path + ": " + run.name + ": " + tree.status().message() + "; nothing imported");
  run.tree = std::move(tree).value();
  return Status::ok();
}

Status parse_trees(const std::string& path, std::vector<Run>& runs) {
  for (Run& run : runs) CRAMQ_RETURN_IF_ERROR(parse_tree(path, run, run.xml));
  return Status::ok();
}

}  // namespace

Result<std::unique_ptr<source::EpisodeSource>> open_btlog(const std::string& path,
                                                          std::shared_ptr<const Mapping> mapping) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return Status::not_found(path + ": no such file");
    return Status::io_error(path + ": cannot open: " + std::strerror(errno));
  }
  std::vector<std::uint8_t> bytes;
  // One read of the whole file where its size is known (a regular file); a stream byte by byte else.
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0 && in) {
    bytes.resize(static_cast<std::size_t>(size));
    in.read(reinterpret_cast<char*>(bytes.data()), size);
    bytes.resize(static_cast<std::size_t>(in.gcount()));
  } else {
    in.clear();
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::size_t header = kBtlogMagic.size() + 1 + 4;
  if (bytes.size() < kBtlogMagic.size() ||
      std::memcmp(bytes.data(), kBtlogMagic.data(), kBtlogMagic.size()) != 0) {
    return Status::corruption(path +
                              ": byte 0: not a BehaviorTree.CPP FileLogger2 log (no \"BTCPP4-FileLogger2\")");
  }
  if (bytes.size() < header) {
    return Status::corruption(path + ": byte " + std::to_string(bytes.size()) +
                              ": the file ends inside its header");
  }
  const std::uint8_t protocol = bytes[kBtlogMagic.size()];
  if (protocol != 1) {
    return Status::not_supported(path + ": byte " + std::to_string(kBtlogMagic.size()) +
                                 ": FileLogger2 protocol " + std::to_string(protocol) +
                                 " (this cramq reads 1)");
  }
  const auto xml_size = static_cast<std::int32_t>(little_endian(bytes.data() + kBtlogMagic.size() + 1, 4));
  if (xml_size <= 0 || header + static_cast<std::size_t>(xml_size) + 8 > bytes.size()) {
    return Status::corruption(path + ": byte " + std::to_string(kBtlogMagic.size() + 1) + ": tree XML of " +
                              std::to_string(xml_size) + " bytes does not fit in the file's " +
                              std::to_string(bytes.size()) + " bytes");
  }
  Run run;
  run.file_bytes = bytes.size();
  run.name = std::filesystem::path(path).filename().string();
  const std::string_view xml(reinterpret_cast<const char*>(bytes.data() + header),
                             static_cast<std::size_t>(xml_size));
  std::size_t at = header + static_cast<std::size_t>(xml_size);
  run.start_us = static_cast<std::int64_t>(little_endian(bytes.data() + at, 8));
  at += 8;
  run.uuid = name_uuid({"btlog\n", std::to_string(run.start_us), "\n", xml});
  run.metadata = {{"executor", "BehaviorTree.CPP"}, {"logger", "FileLogger2"}};
  const std::size_t count = (bytes.size() - at) / kTransitionBytes;
  run.transitions.reserve(count);
  for (std::size_t i = 0; i < count; ++i, at += kTransitionBytes) {
    const std::uint8_t* p = bytes.data() + at;
    const std::uint8_t status = p[8];
    if (!valid_status(status)) {
      // The writer writes whole transitions; a bad status is damage, not a tear: keep what came before.
      run.torn = true;
      run.truncations.emplace_back(at, "byte " + std::to_string(at) + ": transition with status " +
                                           std::to_string(status) +
                                           " (not a BT::NodeStatus); the rest ignored");
      break;
    }
    run.transitions.push_back(Run::T{run.start_us + static_cast<std::int64_t>(little_endian(p, 6)),
                                     static_cast<std::uint16_t>(little_endian(p + 6, 2)),
                                     status,
                                     {}});
  }
  if (!run.torn && at < bytes.size()) {
    run.torn = true;
    run.truncations.emplace_back(at, "byte " + std::to_string(at) + ": the file ends inside a transition (" +
                                         std::to_string(bytes.size() - at) + " of its 9 bytes)");
  }
  CRAMQ_RETURN_IF_ERROR(parse_tree(path, run, xml));
  std::vector<Run> runs;
  runs.push_back(std::move(run));
  return std::unique_ptr<source::EpisodeSource>(new RunSource(path, std::move(runs), std::move(mapping)));
}

Result<std::unique_ptr<source::EpisodeSource>> open_btdb(const std::string& path,
                                                         std::shared_ptr<const Mapping> mapping) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::not_found(path + ": no such file");
  // A hot journal beside the file means the writer died inside a transaction. Reading the file as it
  // is would see that transaction's half-written pages; SQLite rolls it back on open, which needs
  // write access: do it on a private copy.
  std::string file = path;
  std::filesystem::path scratch;
  const std::string journal = path + "-journal";
  if (std::filesystem::exists(journal, ec) && std::filesystem::file_size(journal, ec) > 0) {
    scratch =
        std::filesystem::temp_directory_path(ec) / ("cramq-btdb-" + std::to_string(::getpid()) + "-" +
                                                    std::to_string(reinterpret_cast<std::uintptr_t>(&file)));
    std::filesystem::create_directories(scratch, ec);
    const auto copy = scratch / std::filesystem::path(path).filename();
    std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing, ec);
    if (!ec) {
      std::filesystem::copy_file(journal, copy.string() + "-journal",
                                 std::filesystem::copy_options::overwrite_existing, ec);
    }
    // The copies must be writable for SQLite to roll the journal back (the originals may not be).
    for (const auto& f : {copy, std::filesystem::path(copy.string() + "-journal")}) {
      if (!ec)
        std::filesystem::permissions(f, std::filesystem::perms::owner_write,
                                     std::filesystem::perm_options::add, ec);
    }
    if (ec) return Status::io_error(path + ": cannot copy it with its journal to roll back: " + ec.message());
    file = copy.string();
  }
  struct Cleanup {
    std::filesystem::path dir;
    ~Cleanup() {
      std::error_code e;
      if (!dir.empty()) std::filesystem::remove_all(dir, e);
    }
  } cleanup{scratch};

  Db db;
  // The connection never leaves this function: no mutex around each SQLite call.
  const int flags = (scratch.empty() ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE) | SQLITE_OPEN_NOMUTEX;
  if (sqlite3_open_v2(file.c_str(), &db.handle, flags, nullptr) != SQLITE_OK) {
    return Status::io_error(path + ": cannot open: " + sqlite3_errmsg(db.handle));
  }
  auto fail = [&](const std::string& what) {
    return Status::corruption(path + ": " + what + ": " + sqlite3_errmsg(db.handle) + "; nothing imported");
  };
  if (sqlite3_exec(db.handle, "BEGIN", nullptr, nullptr, nullptr) != SQLITE_OK) return fail("cannot read");
  {
    // Damaged pages anywhere: reported now, before any session is imported.
    Stmt check;
    if (sqlite3_prepare_v2(db.handle, "PRAGMA quick_check", -1, &check.handle, nullptr) != SQLITE_OK) {
      return fail("not a readable SQLite database");
    }
    int rc = sqlite3_step(check.handle);
    if (rc != SQLITE_ROW) return fail("not a readable SQLite database");
    const std::string verdict = reinterpret_cast<const char*>(sqlite3_column_text(check.handle, 0));
    if (verdict != "ok") {
      return Status::corruption(path + ": damaged SQLite database (quick_check: " + verdict +
                                "); nothing imported");
    }
  }
  std::vector<Run> runs;
  std::vector<std::int64_t> sessions;  // by run: its session_id, for the rows below
  std::vector<std::string> dates;      // by run: its date, for its UUID
  {
    Stmt defs;
    if (sqlite3_prepare_v2(db.handle,
                           "SELECT session_id, date, xml_tree FROM Definitions ORDER BY session_id", -1,
                           &defs.handle, nullptr) != SQLITE_OK) {
      return fail("not a BehaviorTree.CPP SqliteLogger database (no Definitions table)");
    }
    int rc;
    while ((rc = sqlite3_step(defs.handle)) == SQLITE_ROW) {
      Run run;
      const std::int64_t session = sqlite3_column_int64(defs.handle, 0);
      const char* date = reinterpret_cast<const char*>(sqlite3_column_text(defs.handle, 1));
      const char* xml = reinterpret_cast<const char*>(sqlite3_column_text(defs.handle, 2));
      run.xml = xml ? xml : "";
      run.name = std::filesystem::path(path).filename().string();
      run.metadata = {{"executor", "BehaviorTree.CPP"},
                      {"logger", "SqliteLogger"},
                      {"session", session},
                      {"date", date ? date : ""}};
      runs.push_back(std::move(run));
      sessions.push_back(session);
      dates.emplace_back(date ? date : "");
    }
    if (rc != SQLITE_DONE) return fail("cannot read Definitions");
  }
  if (runs.size() > 1) {
    for (std::size_t i = 0; i < runs.size(); ++i) runs[i].name += "#" + std::to_string(sessions[i]);
  }
  {
    Stmt rows;
    // In timestamp order, each row to its session's run: SqliteLogger's timestamp is the table's
    // INTEGER PRIMARY KEY, so this is a scan in rowid order with no sort, and each run gets its
    // transitions in timestamp order.
    if (sqlite3_prepare_v2(db.handle,
                           "SELECT session_id, timestamp, node_uid, state, extra_data FROM Transitions "
                           "ORDER BY timestamp",
                           -1, &rows.handle, nullptr) != SQLITE_OK) {
      return fail("not a BehaviorTree.CPP SqliteLogger database (no Transitions table)");
    }
    // The first bad row in (session, timestamp) order is the one reported, as a sorted read would.
    bool bad = false;
    std::int64_t bad_session = 0, bad_timestamp = 0;
    std::string bad_message;
    std::size_t k = 0;
    int rc;
    while ((rc = sqlite3_step(rows.handle)) == SQLITE_ROW) {
      const std::int64_t session = sqlite3_column_int64(rows.handle, 0);
      if (k >= runs.size() || sessions[k] != session) {
        k = static_cast<std::size_t>(std::lower_bound(sessions.begin(), sessions.end(), session) -
                                     sessions.begin());
        if (k == runs.size() || sessions[k] != session) continue;
      }
      const std::int64_t timestamp = sqlite3_column_int64(rows.handle, 1);
      const std::int64_t state = sqlite3_column_int64(rows.handle, 3);
      const std::int64_t uid = sqlite3_column_int64(rows.handle, 2);
      if (state < 0 || state > 4 || uid < 0 || uid > 0xffff) {
        if (!bad || session < bad_session || (session == bad_session && timestamp < bad_timestamp)) {
          bad = true;
          bad_session = session;
          bad_timestamp = timestamp;
          bad_message = path + ": session " + std::to_string(session) + ": transition at " +
                        std::to_string(timestamp) + " has node_uid " + std::to_string(uid) + ", state " +
                        std::to_string(state) + " (not a BT::NodeStatus); nothing imported";
        }
        continue;
      }
      const char* extra = reinterpret_cast<const char*>(sqlite3_column_text(rows.handle, 4));
      runs[k].transitions.push_back(Run::T{timestamp, static_cast<std::uint16_t>(uid),
                                           static_cast<std::uint8_t>(state), extra ? extra : ""});
    }
    // A read error first: the sorted read met it before any row.
    if (rc != SQLITE_DONE) return fail("cannot read Transitions");
    if (bad) return Status::corruption(bad_message);
  }
  sqlite3_exec(db.handle, "COMMIT", nullptr, nullptr, nullptr);
  const auto bytes = std::filesystem::file_size(path, ec);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    Run& run = runs[i];
    // The session's clock starts at its first transition (SqliteLogger stores absolute µs).
    run.start_us = run.transitions.empty() ? 0 : run.transitions.front().us;
    run.uuid = name_uuid({"btdb\n", std::to_string(sessions[i]), "\n", dates[i], "\n", run.xml, "\n",
                          std::to_string(run.start_us)});
    run.file_bytes = ec ? 0 : bytes;
  }
  CRAMQ_RETURN_IF_ERROR(parse_trees(path, runs));
  return std::unique_ptr<source::EpisodeSource>(new RunSource(path, std::move(runs), std::move(mapping)));
}

}  // namespace cramq::btcpp
