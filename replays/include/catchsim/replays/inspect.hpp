#pragma once
/// A file's structure as JSON, the same fields the @mcap/core conformance test prints, so the two
/// readers can be compared field by field (`catchsim mcap-dump FILE`).

#include <string>

#include "catchsim/replays/mcap.hpp"

namespace catchsim::mcap {

/// {"profile", "library", "schemas": [{"id", "name", "encoding"}], "channels": [{"id", "topic",
/// "schema", "message_encoding", "messages"}], "messages", "attachments": [{"name", "media_type",
/// "bytes"}], "metadata": [{"name", "keys"}], "statistics": {"messages", "schemas", "channels",
/// "attachments", "metadata", "chunks"} or null}, arrays in id / file order, keys sorted; the bytes
/// of a string that are not UTF-8 shown as \xNN.
std::string structure_json(const File& file);

}  // namespace catchsim::mcap
