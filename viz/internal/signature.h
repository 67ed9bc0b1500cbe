#pragma once
// Ferry's mark in the images it encodes, so that a later run may replace them and never a user's file
// of the same name (common/output_ownership.h). The mark is metadata: no pixel changes.
#include <string>

namespace ferry::viz::internal {

/// `encoded` (a complete PNG, JPEG, SVG or PDF file, `format` its lower-case extension without the dot)
/// with common/output_ownership.h's kWrittenByFerry added where readers ignore it: a PNG `tEXt` chunk
/// "Software" right after IHDR, a JPEG comment segment right after the JFIF header, an XML comment
/// after an SVG's first line, a PDF comment line after its end. Other formats are returned unchanged.
std::string with_ferry_signature(std::string encoded, const std::string& format);

}  // namespace ferry::viz::internal
