// What an algorithm chose and found, as ordered "key: value" pairs (t, radius, nonzeros,
// fallbacks...), for summaries and logs. The library has no JSON dependency: the tool turns
// a Report into JSON, the Python module into a dict.
#ifndef DLAP_SUPPORT_REPORT_H
#define DLAP_SUPPORT_REPORT_H

#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace dlap {

/// Ordered key/value pairs; see the file comment.
class Report {
 public:
  /// One value: a flag, a count, a number or a word.
  using Value = std::variant<bool, long long, double, std::string>;
  /// A key and its value.
  using Entry = std::pair<std::string, Value>;

  /// Sets `key` (replacing an earlier value, else appending). Integers are kept as integers,
  /// string literals as strings (not as bool, which a plain variant would choose).
  template <class T>
  Report& set(const std::string& key, const T& value) {
    if constexpr (std::is_same_v<T, bool>)
      return put(key, Value(value));
    else if constexpr (std::is_integral_v<T>)
      return put(key, Value(static_cast<long long>(value)));
    else if constexpr (std::is_floating_point_v<T>)
      return put(key, Value(static_cast<double>(value)));
    else
      return put(key, Value(std::string(value)));
  }

  /// Sets every entry of `other` (as set() does, in its order).
  Report& merge(const Report& other) {
    for (const Entry& e : other.entries_) put(e.first, e.second);
    return *this;
  }

  /// The entries in the order they were first set.
  const std::vector<Entry>& entries() const { return entries_; }
  /// True when nothing was set.
  bool empty() const { return entries_.empty(); }
  /// The value of `key`, or nullptr.
  const Value* find(const std::string& key) const {
    for (const Entry& e : entries_)
      if (e.first == key) return &e.second;
    return nullptr;
  }

 private:
  Report& put(const std::string& key, Value value) {
    for (Entry& e : entries_)
      if (e.first == key) {
        e.second = std::move(value);
        return *this;
      }
    entries_.emplace_back(key, std::move(value));
    return *this;
  }

  std::vector<Entry> entries_;
};

}  // namespace dlap

#endif
