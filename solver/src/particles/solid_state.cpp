#include "mitralsph/particles/solid_state.hpp"

namespace mitralsph {

namespace {

template <class V>
void applyOrder(V& vec, const std::vector<Index>& order) {
  V out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = vec[order[k]];
  vec.swap(out);
}

}  // namespace

void SolidState::permute(const std::vector<Index>& order) {
  if (empty()) return;
  applyOrder(S, order), applyOrder(x0, order), applyOrder(clamped, order);
}

}  // namespace mitralsph
