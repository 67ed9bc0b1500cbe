#include "viz/internal/signature.h"

#include <array>
#include <cstdint>

#include "common/errors.h"
#include "common/output_ownership.h"

namespace ferry::viz::internal {
namespace {

// CRC-32 of the PNG specification (ISO/IEC 15948, Annex D): reflected polynomial 0xEDB88320.
std::uint32_t png_crc(const std::string& bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char byte : bytes) {
    crc ^= byte;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

std::string big_endian(std::uint32_t value, int bytes) {
  std::string out;
  for (int shift = 8 * (bytes - 1); shift >= 0; shift -= 8) out += static_cast<char>((value >> shift) & 0xFFu);
  return out;
}

// PNG: 8-byte signature, then IHDR (length 13: 4 + 4 + 13 + 4 bytes), which must stay first.
constexpr std::size_t kPngAfterIhdr = 8 + 4 + 4 + 13 + 4;

std::string signed_png(std::string png) {
  FERRY_CHECK(png.size() > kPngAfterIhdr && png.compare(12, 4, "IHDR") == 0);
  const std::string type_and_data = std::string("tEXt") + "Software" + '\0' + kWrittenByFerry;
  const std::string chunk = big_endian(static_cast<std::uint32_t>(type_and_data.size() - 4), 4) + type_and_data +
                            big_endian(png_crc(type_and_data), 4);
  return png.insert(kPngAfterIhdr, chunk);
}

std::string signed_jpeg(std::string jpeg) {
  FERRY_CHECK(jpeg.size() > 2 && static_cast<unsigned char>(jpeg[0]) == 0xFF && static_cast<unsigned char>(jpeg[1]) == 0xD8);
  const std::string text = kWrittenByFerry;
  // After the JFIF header (APP0), which must follow the start marker directly; a segment's length
  // counts its own two bytes.
  std::size_t at = 2;
  if (jpeg.size() > 6 && static_cast<unsigned char>(jpeg[2]) == 0xFF && static_cast<unsigned char>(jpeg[3]) == 0xE0)
    at += 2 + (static_cast<std::size_t>(static_cast<unsigned char>(jpeg[4])) << 8 | static_cast<unsigned char>(jpeg[5]));
  FERRY_CHECK(at <= jpeg.size());
  // COM marker FF FE.
  return jpeg.insert(at, std::string("\xFF\xFE", 2) + big_endian(static_cast<std::uint32_t>(text.size() + 2), 2) + text);
}

std::string signed_svg(std::string svg) {
  const std::string comment = std::string("<!-- ") + kWrittenByFerry + " -->\n";
  // After the XML declaration, which must come first; without one, at the very start.
  const std::size_t line_end = svg.rfind("<?xml", 0) == 0 ? svg.find('\n') : std::string::npos;
  return line_end == std::string::npos ? svg.insert(0, comment) : svg.insert(line_end + 1, comment);
}

}  // namespace

std::string with_ferry_signature(std::string encoded, const std::string& format) {
  if (format == "png") return signed_png(std::move(encoded));
  if (format == "jpg" || format == "jpeg") return signed_jpeg(std::move(encoded));
  if (format == "svg") return signed_svg(std::move(encoded));
  if (format == "pdf") return encoded + "%" + kWrittenByFerry + "\n";  // a comment line, past %%EOF
  return encoded;
}

}  // namespace ferry::viz::internal
