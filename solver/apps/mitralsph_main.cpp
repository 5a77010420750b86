// The mitralsph command line (run / check / defaults). Filled in with the solver.
#include <cstdio>
int main() {
  std::fprintf(stderr, "usage: mitralsph run|check|defaults\n");
  return 2;
}
