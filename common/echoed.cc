#include "common/echoed.h"

namespace ferry {

std::string echoed_start(std::string_view text) {
  if (text.size() <= kMaxEchoedBytes) return std::string(text);
  std::size_t cut = kMaxEchoedBytes;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // a UTF-8 continuation byte
  return std::string(text.substr(0, cut)) + "…";
}

std::string echoed(std::string_view text) {
  if (text.size() <= kMaxEchoedBytes) return std::string(text);
  return echoed_start(text) + " (" + std::to_string(text.size()) + " bytes in all)";
}

}  // namespace ferry
