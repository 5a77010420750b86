#pragma once
// A per-tenant cap on something held open (event streams): a slot is held while the
// returned handle lives, and given back when it is destroyed.
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace mitralsph::server::jobs {

class TenantSlots {
 public:
  using Slot = std::shared_ptr<void>;
  TenantSlots() : counts_(std::make_shared<Counts>()) {}
  // nullptr when the tenant already holds `max` slots.
  Slot acquire(const std::string& tenant, long max);
  long held(const std::string& tenant) const;

 private:
  struct Counts {
    std::mutex mutex;
    std::map<std::string, long> by_tenant;
  };
  // Shared with every slot, so a slot that outlives this object still gives back safely.
  std::shared_ptr<Counts> counts_;
};

}  // namespace mitralsph::server::jobs
