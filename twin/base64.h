// Base64 (RFC 4648, section 4: the standard alphabet, '=' padding), the
// text form of bytes inside JSON: Arrow's schema in Parquet metadata, JPEG
// frames on the live stream, images in MCAP's JSON messages.
#pragma once

#include <string>
#include <string_view>

namespace egotwin::twin {

std::string base64Encode(std::string_view bytes);

}  // namespace egotwin::twin
