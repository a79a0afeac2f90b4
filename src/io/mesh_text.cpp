// Tokens of the text mesh formats (OFF, PLY, OBJ) and the error of every reader.
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "dlap/support/errors.h"
#include "mesh_input_internal.h"

namespace dlap {
namespace internal {
namespace mesh_input {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t begin = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > begin) tokens.push_back(line.substr(begin, i - begin));
  }
  return tokens;
}

Number parse_real(std::string_view token, double& value) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (token.empty()) return Number::not_a_number;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ptr != token.data() + token.size()) return Number::not_a_number;
  if (ec == std::errc::result_out_of_range) {
    // Overflow or underflow: from_chars leaves value unchanged; strtod tells them apart.
    const double v = std::strtod(std::string(token).c_str(), nullptr);
    if (std::isfinite(v) && std::abs(v) < 1) {
      value = v;
      return Number::ok;
    }
    return Number::not_finite;
  }
  if (ec != std::errc()) return Number::not_a_number;
  return std::isfinite(value) ? Number::ok : Number::not_finite;
}

bool parse_integer(std::string_view token, long long& value) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size();
}

}  // namespace mesh_input
}  // namespace internal
}  // namespace dlap
