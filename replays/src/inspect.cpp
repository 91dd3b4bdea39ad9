#include "catchsim/replays/inspect.hpp"

#include <nlohmann/json.hpp>

namespace catchsim::mcap {

std::string structure_json(const File& f) {
  using nlohmann::json;
  json j;
  j["profile"] = f.profile;
  j["library"] = f.library;
  j["schemas"] = json::array();
  for (const auto& [id, s] : f.schemas) j["schemas"].push_back({{"id", id}, {"name", s.name}, {"encoding", s.encoding}});
  std::map<std::uint16_t, std::uint64_t> counts;
  for (const Message& m : f.messages) ++counts[m.channel_id];
  j["channels"] = json::array();
  for (const auto& [id, c] : f.channels) {
    const auto schema = f.schemas.find(c.schema_id);
    j["channels"].push_back({{"id", id},
                             {"topic", c.topic},
                             {"schema", schema == f.schemas.end() ? "" : schema->second.name},
                             {"message_encoding", c.message_encoding},
                             {"messages", counts[id]}});
  }
  j["messages"] = f.messages.size();
  j["attachments"] = json::array();
  for (const Attachment& a : f.attachments)
    j["attachments"].push_back({{"name", a.name}, {"media_type", a.media_type}, {"bytes", a.data.size()}});
  j["metadata"] = json::array();
  for (const Metadata& m : f.metadata) {
    json keys = json::array();
    for (const auto& [k, v] : m.values) keys.push_back(k);
    j["metadata"].push_back({{"name", m.name}, {"keys", keys}});
  }
  if (f.has_statistics) {
    const Statistics& s = f.statistics;
    j["statistics"] = {{"messages", s.message_count}, {"schemas", s.schema_count},   {"channels", s.channel_count},
                       {"attachments", s.attachment_count}, {"metadata", s.metadata_count}, {"chunks", s.chunk_count}};
  } else {
    j["statistics"] = nullptr;
  }
  return j.dump();
}

}  // namespace catchsim::mcap
