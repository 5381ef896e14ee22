// PostgreSQL URLs as database arguments: what names one, and the refusal of passwords in them.
#pragma once

#include <string>

#include "cramq/core/status.h"

namespace cramq::store::postgres {

// InvalidArgument when libpq cannot parse `url` or it carries a password (in the user part or as a
// `password=` parameter): a command line is visible to every user of the machine in `ps`. The
// message does not repeat the URL, so the password is not printed either.
Status check_url(const std::string& url);

}  // namespace cramq::store::postgres
