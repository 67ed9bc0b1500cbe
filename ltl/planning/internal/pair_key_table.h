#pragma once
// A hash table from pairs of 64-bit words to values, for the search's hot paths: open addressing
// with linear probing and the keys kept inline, so a probe touches one cache line. Entries are
// never removed.
#include <cstdint>
#include <utility>
#include <vector>

namespace ferry::ltl::internal {

inline std::uint64_t mix_pair(std::uint64_t a, std::uint64_t b) {
  std::uint64_t x = a * 0x9e3779b97f4a7c15ULL ^ (b + 0x632be59bd9b4e019ULL + (a << 6) + (a >> 2));
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

template <class Value>
class PairKeyTable {
 public:
  PairKeyTable() : slots_(1 << 8) {}  // grows by doubling; small problems stay small

  /// The value stored under (a, b), or nullptr.
  const Value* find(std::uint64_t a, std::uint64_t b) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t slot = mix_pair(a, b) & mask; slots_[slot].used; slot = (slot + 1) & mask)
      if (slots_[slot].a == a && slots_[slot].b == b) return &slots_[slot].value;
    return nullptr;
  }

  /// The value under (a, b), inserting `value` if the key is new (`created` says which).
  Value& find_or_add(std::uint64_t a, std::uint64_t b, Value value, bool& created) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    std::size_t slot = mix_pair(a, b) & mask;
    for (; slots_[slot].used; slot = (slot + 1) & mask)
      if (slots_[slot].a == a && slots_[slot].b == b) {
        created = false;
        return slots_[slot].value;
      }
    slots_[slot] = {a, b, std::move(value), true};
    ++size_;
    created = true;
    return slots_[slot].value;
  }

  std::size_t size() const { return size_; }

 private:
  struct Slot {
    std::uint64_t a = 0, b = 0;
    Value value{};
    bool used = false;
  };
  void grow() {
    std::vector<Slot> slots(slots_.size() * 2);
    const std::size_t mask = slots.size() - 1;
    for (Slot& old : slots_) {
      if (!old.used) continue;
      std::size_t slot = mix_pair(old.a, old.b) & mask;
      while (slots[slot].used) slot = (slot + 1) & mask;
      slots[slot] = std::move(old);
    }
    slots_.swap(slots);
  }
  std::vector<Slot> slots_;
  std::size_t size_ = 0;
};

}  // namespace ferry::ltl::internal
