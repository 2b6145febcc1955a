// terra::dem contact history: one ContactHistory per touching pair, keyed by the sorted pair of
// ids (not by a neighbour-list slot, so a list rebuild needs no transfer code), kept as a sorted
// list that is merged pass by pass.
#pragma once

#include <algorithm>
#include <compare>
#include <cstdint>
#include <utility>
#include <vector>

#include "terra/dem/contact.hpp"

namespace terra::dem {

/// (lo, hi) with lo < hi for two spheres; (sphere, wall) in a wall list.
struct PairKey {
  std::uint32_t first = 0;
  std::uint32_t second = 0;
  friend constexpr auto operator<=>(const PairKey&, const PairKey&) noexcept = default;
};

/// The histories of the contacts touched in the last pass. A pass: begin_pass(), touch() for every
/// contact with overlap (in any order, increasing keys are cheapest), end_pass(). A contact not
/// touched in a pass is dropped: separation clears the history.
class ContactHistoryMap {
 public:
  void begin_pass() {
    next_.clear();
    sorted_ = true;
  }
  /// The history of k from the previous pass (zero when the contact is new), carried to the next.
  /// The reference is valid until the next touch().
  auto touch(PairKey k) -> ContactHistory& {
    const auto it = std::lower_bound(current_.begin(), current_.end(), k,
                                     [](const Entry& e, const PairKey& key) { return e.first < key; });
    const ContactHistory h = (it != current_.end() && it->first == k) ? it->second : ContactHistory{};
    if (!next_.empty() && !(next_.back().first < k)) sorted_ = false;
    next_.emplace_back(k, h);
    return next_.back().second;
  }
  void end_pass() {
    if (!sorted_) std::sort(next_.begin(), next_.end(), [](const Entry& a, const Entry& b) { return a.first < b.first; });
    current_.swap(next_);
  }
  /// The history of k after the last pass, or nullptr.
  [[nodiscard]] auto find(PairKey k) const -> const ContactHistory* {
    const auto it = std::lower_bound(current_.begin(), current_.end(), k,
                                     [](const Entry& e, const PairKey& key) { return e.first < key; });
    return (it != current_.end() && it->first == k) ? &it->second : nullptr;
  }
  [[nodiscard]] auto size() const noexcept -> std::size_t { return current_.size(); }

 private:
  using Entry = std::pair<PairKey, ContactHistory>;
  std::vector<Entry> current_;
  std::vector<Entry> next_;
  bool sorted_ = true;
};

}  // namespace terra::dem
