#pragma once
// The store's schema, as an ordered list of migrations applied by PRAGMA user_version.
#include "storage/sqlite.hpp"

namespace mitralsph::server::storage {

// Applies every migration newer than the file's user_version, each in its own transaction.
void migrate(Database& db);

}  // namespace mitralsph::server::storage
