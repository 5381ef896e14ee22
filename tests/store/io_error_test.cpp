// SQLite I/O errors injected during import (issue 14, "fault injection"): a test VFS, registered as the
// default, forwards to the real one but fails every write after the first N. Whatever N, the import
// fails with an error (never a crash, never "ok"), and the database is what it was before: the same
// rows in every table and a clean integrity check, and the same log imports once the disk is back.
#include <sqlite3.h>

#include <cstring>
#include <iostream>

#include "cramq/store/database.h"
#include "cramq/store/importer.h"
#include "store_test_util.h"

namespace cramq::store::testing {
namespace {

// -1: never fail; otherwise the number of writes still allowed.
int g_writes_left = -1;
sqlite3_vfs* g_real = nullptr;

struct FaultFile {
  sqlite3_file base;
  sqlite3_file* real;  // follows this struct in the same allocation
};

sqlite3_file* real(sqlite3_file* f) {
  return reinterpret_cast<FaultFile*>(f)->real;
}

bool fail_now() {
  if (g_writes_left < 0) return false;
  if (g_writes_left == 0) return true;
  --g_writes_left;
  return false;
}

int f_close(sqlite3_file* f) {
  return real(f)->pMethods->xClose(real(f));
}
int f_read(sqlite3_file* f, void* p, int n, sqlite3_int64 o) {
  return real(f)->pMethods->xRead(real(f), p, n, o);
}
int f_write(sqlite3_file* f, const void* p, int n, sqlite3_int64 o) {
  if (fail_now()) return SQLITE_IOERR_WRITE;
  return real(f)->pMethods->xWrite(real(f), p, n, o);
}
int f_truncate(sqlite3_file* f, sqlite3_int64 size) {
  if (fail_now()) return SQLITE_IOERR_TRUNCATE;
  return real(f)->pMethods->xTruncate(real(f), size);
}
int f_sync(sqlite3_file* f, int flags) {
  if (fail_now()) return SQLITE_IOERR_FSYNC;
  return real(f)->pMethods->xSync(real(f), flags);
}
int f_size(sqlite3_file* f, sqlite3_int64* size) {
  return real(f)->pMethods->xFileSize(real(f), size);
}
int f_lock(sqlite3_file* f, int l) {
  return real(f)->pMethods->xLock(real(f), l);
}
int f_unlock(sqlite3_file* f, int l) {
  return real(f)->pMethods->xUnlock(real(f), l);
}
int f_check(sqlite3_file* f, int* out) {
  return real(f)->pMethods->xCheckReservedLock(real(f), out);
}
int f_control(sqlite3_file* f, int op, void* arg) {
  return real(f)->pMethods->xFileControl(real(f), op, arg);
}
int f_sector(sqlite3_file* f) {
  return real(f)->pMethods->xSectorSize(real(f));
}
int f_device(sqlite3_file* f) {
  return real(f)->pMethods->xDeviceCharacteristics(real(f));
}
int f_shm_map(sqlite3_file* f, int region, int size, int extend, void volatile** p) {
  return real(f)->pMethods->xShmMap(real(f), region, size, extend, p);
}
int f_shm_lock(sqlite3_file* f, int offset, int n, int flags) {
  return real(f)->pMethods->xShmLock(real(f), offset, n, flags);
}
void f_shm_barrier(sqlite3_file* f) {
  real(f)->pMethods->xShmBarrier(real(f));
}
int f_shm_unmap(sqlite3_file* f, int del) {
  return real(f)->pMethods->xShmUnmap(real(f), del);
}

const sqlite3_io_methods kMethods = {2,        f_close,   f_read,     f_write,       f_truncate,  f_sync,
                                     f_size,   f_lock,    f_unlock,   f_check,       f_control,   f_sector,
                                     f_device, f_shm_map, f_shm_lock, f_shm_barrier, f_shm_unmap, nullptr,
                                     nullptr};

int v_open(sqlite3_vfs*, sqlite3_filename name, sqlite3_file* f, int flags, int* out_flags) {
  auto* ff = reinterpret_cast<FaultFile*>(f);
  ff->real = reinterpret_cast<sqlite3_file*>(ff + 1);
  ff->base.pMethods = nullptr;
  int rc = g_real->xOpen(g_real, name, ff->real, flags, out_flags);
  if (rc == SQLITE_OK && ff->real->pMethods != nullptr) ff->base.pMethods = &kMethods;
  return rc;
}

sqlite3_vfs g_vfs;

class FaultVfs {
 public:
  FaultVfs() {
    g_real = sqlite3_vfs_find(nullptr);
    g_vfs = *g_real;
    g_vfs.zName = "cramq-fault";
    g_vfs.szOsFile = static_cast<int>(sizeof(FaultFile)) + g_real->szOsFile;
    g_vfs.xOpen = v_open;
    sqlite3_vfs_register(&g_vfs, /*makeDflt=*/1);
  }
  ~FaultVfs() {
    g_writes_left = -1;
    sqlite3_vfs_unregister(&g_vfs);
    sqlite3_vfs_register(g_real, 1);
  }
};

std::vector<std::int64_t> counts_of(const std::string& path) {
  auto db = Database::open(path, OpenMode::kReadOnly);
  EXPECT_TRUE(db.is_ok()) << db.status().to_string();
  if (!db.is_ok()) return {};
  EXPECT_EQ(rows((*db)->handle(), "PRAGMA integrity_check"), Rows{{"ok"}});
  return table_counts((*db)->handle());
}

TEST(StoreIoErrors, ImportFailsCleanlyAtEveryWrite) {  // #14 structural fix: fault injection
  TempDir dir;
  const std::string a = dir.file("a.cramlog");
  const std::string b = dir.file("b.cramlog");
  write_pose_log(a, 1, 3, 50);
  write_pose_log(b, 2, 4, 300);
  FaultVfs vfs;
  bool succeeded = false;
  int failures = 0;
  for (int n = 0; n < 2000 && !succeeded; n += (n < 60 ? 1 : 13)) {
    const std::string path = dir.file("db-" + std::to_string(n) + ".sqlite");
    {
      auto db = Database::open(path, OpenMode::kCreate);
      ASSERT_TRUE(db.is_ok()) << db.status().to_string();
      auto first = import_log(**db, a);
      ASSERT_TRUE(first.is_ok()) << first.status().to_string();
    }
    const std::vector<std::int64_t> before = counts_of(path);
    {
      auto db = Database::open(path, OpenMode::kReadWrite);
      ASSERT_TRUE(db.is_ok()) << db.status().to_string();
      g_writes_left = n;
      auto second = import_log(**db, b);
      g_writes_left = -1;
      ASSERT_TRUE(n > 0 || !second.is_ok()) << "the fault VFS is not in use";
      if (second.is_ok()) {
        succeeded = true;
        EXPECT_FALSE(second->already_present);
        continue;
      }
      ++failures;
      EXPECT_EQ(second.status().code(), StatusCode::kIOError) << n << ": " << second.status().to_string();
    }
    EXPECT_EQ(counts_of(path), before) << "writes allowed: " << n;
    // The disk is back: the same log imports.
    auto db = Database::open(path, OpenMode::kReadWrite);
    ASSERT_TRUE(db.is_ok()) << db.status().to_string();
    auto again = import_log(**db, b);
    ASSERT_TRUE(again.is_ok()) << n << ": " << again.status().to_string();
    EXPECT_FALSE(again->already_present) << n;
  }
  EXPECT_TRUE(succeeded) << "the import never got enough writes";
  EXPECT_GT(failures, 10);  // the import writes many times: the early ones all failed
  std::cout << "import failed cleanly at " << failures << " write counts\n";
}

}  // namespace
}  // namespace cramq::store::testing
