#pragma once
/// Standard base64 (RFC 4648 section 4, with padding): JSON's way of carrying bytes, as the
/// `contentEncoding: base64` fields of Foxglove's schemas, and data: URIs.

#include <string>

namespace catchsim::replay {

std::string base64(const std::string& bytes);

}  // namespace catchsim::replay
