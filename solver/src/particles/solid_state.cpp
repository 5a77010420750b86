#include "mitralsph/particles/solid_state.hpp"

namespace mitralsph {

namespace {

template <class V>
void applyOrder(V& vec, const std::vector<Index>& order) {
  V out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = vec[order[k]];
  vec.swap(out);
}

template <class V>
void compact(V& vec, const std::vector<char>& remove) {
  std::size_t w = 0;
  for (std::size_t r = 0; r < remove.size(); ++r)
    if (!remove[r]) vec[w++] = vec[r];
  vec.resize(w);
}

}  // namespace

void SolidState::permute(const std::vector<Index>& order) {
  if (empty()) return;
  applyOrder(S, order), applyOrder(x0, order), applyOrder(clamped, order);
  applyOrder(column, order), applyOrder(v_end, order), applyOrder(density_offset, order);
}

void SolidState::removeReal(const std::vector<char>& remove) {
  if (empty()) return;
  compact(S, remove), compact(x0, remove), compact(clamped, remove);
  compact(column, remove), compact(v_end, remove), compact(density_offset, remove);
}

void SolidState::resize(Index n) {
  if (empty()) return;
  S.resize(n), x0.resize(n, Vec2::Zero()), clamped.resize(n, 0);
  column.resize(n, -1), v_end.resize(n, Vec2::Zero()), density_offset.resize(n, 0);
}

}  // namespace mitralsph
