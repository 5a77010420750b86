// mitralsph-server: the simulation service (HTTP/JSON API, SQLite job queue, HDF5 results).
#include <cstdio>
#include <string>
#include <vector>

#include "app/options.hpp"
#include "app/server_app.hpp"
#include "app/token_command.hpp"

int main(int argc, char** argv) {
  using namespace mitralsph::server::app;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "token")
    return runTokenCommand(std::vector<std::string>(args.begin() + 1, args.end()));
  std::string message;
  bool ok = false;
  const auto options = parseOptions(args, message, ok);
  if (!options) {
    std::fputs(message.c_str(), ok ? stdout : stderr);
    return ok ? 0 : 2;
  }
  return runServer(*options);
}
