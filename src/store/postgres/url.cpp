#include "url.h"

#include <libpq-fe.h>

#include <cstring>

namespace cramq::store::postgres {

Status check_url(const std::string& url) {
  char* error = nullptr;
  PQconninfoOption* options = PQconninfoParse(url.c_str(), &error);
  if (options == nullptr) {
    std::string reason = error != nullptr ? error : "out of memory";
    PQfreemem(error);
    while (!reason.empty() && reason.back() == '\n') reason.pop_back();
    return Status::invalid_argument("database URL: not a PostgreSQL URL libpq can read: " + reason);
  }
  bool password = false;
  for (const PQconninfoOption* o = options; o->keyword != nullptr; ++o) {
    if (std::strcmp(o->keyword, "password") == 0 && o->val != nullptr) password = true;
  }
  PQconninfoFree(options);
  if (password) {
    return Status::invalid_argument(
        "database URL: holds a password, which every user of this machine can read in `ps`; remove it "
        "and give it in ~/.pgpass (or PGPASSFILE), a service file (PGSERVICE) or PGPASSWORD");
  }
  return Status::ok();
}

}  // namespace cramq::store::postgres
