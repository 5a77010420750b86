#include "jobs/tenant_slots.hpp"

namespace mitralsph::server::jobs {

TenantSlots::Slot TenantSlots::acquire(const std::string& tenant, long max) {
  {
    std::lock_guard lock(counts_->mutex);
    long& n = counts_->by_tenant[tenant];
    if (n >= max) return nullptr;
    ++n;
  }
  auto counts = counts_;
  return Slot(new int(0), [counts, tenant](void* p) {
    delete static_cast<int*>(p);
    std::lock_guard lock(counts->mutex);
    auto it = counts->by_tenant.find(tenant);
    if (it != counts->by_tenant.end() && --it->second <= 0) counts->by_tenant.erase(it);
  });
}

long TenantSlots::held(const std::string& tenant) const {
  std::lock_guard lock(counts_->mutex);
  auto it = counts_->by_tenant.find(tenant);
  return it == counts_->by_tenant.end() ? 0 : it->second;
}

}  // namespace mitralsph::server::jobs
