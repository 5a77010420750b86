#include "app/token_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "auth/token.hpp"
#include "storage/tenant_store.hpp"

namespace mitralsph::server::app {

namespace {

constexpr const char* kUsage = R"(usage:
  mitralsph-server token create --data DIR --name NAME --role read|submit|admin [--tenant T]
      prints a new bearer token once (only its salted hash is stored); the tenant defaults
      to NAME
  mitralsph-server token list --data DIR
      id, name, role, tenant, created, revoked
  mitralsph-server token revoke --data DIR (--id ID | --name NAME)
      takes effect at the next request
)";

int usage(const std::string& error) {
  if (!error.empty()) std::fprintf(stderr, "mitralsph-server token: %s\n", error.c_str());
  std::fputs(kUsage, error.empty() ? stdout : stderr);
  return error.empty() ? 0 : 2;
}

bool validName(const std::string& s) {
  if (s.empty() || s.size() > 128) return false;
  for (unsigned char c : s)
    if (c < 0x21 || c > 0x7e) return false;
  return true;
}

}  // namespace

int runTokenCommand(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "-h" || args[0] == "--help")
    return usage(args.empty() ? "a subcommand is needed" : "");
  const std::string verb = args[0];
  std::map<std::string, std::string> opts;
  for (std::size_t i = 1; i < args.size(); ++i) {
    std::string key = args[i], value;
    if (const auto eq = key.find('='); eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
    } else if (i + 1 < args.size()) {
      value = args[++i];
    } else {
      return usage("option " + key + " needs a value");
    }
    if (key != "--data" && key != "--name" && key != "--role" && key != "--tenant" && key != "--id")
      return usage("unknown option " + key);
    opts[key] = value;
  }
  if (verb != "create" && verb != "list" && verb != "revoke")
    return usage("unknown subcommand '" + verb + "'");
  if (!opts.count("--data")) return usage("--data DIR is needed (the server's data folder)");
  const std::filesystem::path data = opts["--data"];
  std::error_code ec;
  std::filesystem::create_directories(data, ec);
  try {
    storage::TenantStore store(data / "mitralsph.sqlite3");
    if (verb == "create") {
      const std::string name = opts["--name"];
      if (!validName(name)) return usage("--name NAME is needed (printable ASCII, no spaces)");
      const auto role = auth::parseRole(opts["--role"]);
      if (!role) return usage("--role must be read, submit or admin");
      const std::string tenant = opts.count("--tenant") ? opts["--tenant"] : name;
      if (!validName(tenant)) return usage("--tenant must be printable ASCII without spaces");
      const auto token = auth::generateToken();
      storage::TokenRecord record;
      record.id = token.id;
      record.name = name;
      record.role = auth::toString(*role);
      record.tenant = tenant;
      record.salt = auth::newSalt();
      record.hash = auth::hashSecret(record.salt, token.secret);
      store.addToken(record);
      std::cout << token.text << std::endl;
      std::fprintf(stderr, "token %s (%s, role %s, tenant %s): shown once, store it now\n",
                   token.id.c_str(), name.c_str(), record.role.c_str(), tenant.c_str());
      return 0;
    }
    if (verb == "list") {
      std::printf("%-16s  %-20s  %-6s  %-20s  %-24s  %s\n", "id", "name", "role", "tenant",
                  "created", "revoked");
      for (const auto& t : store.tokens())
        std::printf("%-16s  %-20s  %-6s  %-20s  %-24s  %s\n", t.id.c_str(), t.name.c_str(),
                    t.role.c_str(), t.tenant.c_str(), t.created_at.c_str(),
                    t.revoked_at ? t.revoked_at->c_str() : "-");
      return 0;
    }
    int n = 0;
    if (opts.count("--id"))
      n = store.revokeById(opts["--id"]);
    else if (opts.count("--name"))
      n = store.revokeByName(opts["--name"]);
    else
      return usage("revoke needs --id ID or --name NAME");
    if (n == 0) {
      std::fprintf(stderr, "mitralsph-server token: no active token matches\n");
      return 1;
    }
    std::printf("revoked %d token(s)\n", n);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mitralsph-server token: %s\n", e.what());
    return 1;
  }
}

}  // namespace mitralsph::server::app
