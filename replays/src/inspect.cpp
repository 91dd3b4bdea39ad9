#include "catchsim/replays/inspect.hpp"

#include "catchsim/core/fields.hpp"

#include <nlohmann/json.hpp>

namespace catchsim::mcap {

std::string structure_json(const File& f) {
  using nlohmann::json;
  // A file's strings should be UTF-8 and need not be (catchsim's own bag writer takes any topic):
  // shown with \xNN for the bytes that are not, as JSON can hold only UTF-8.
  const auto t = [](const std::string& s) { return fields::printable_utf8(s); };
  json j;
  j["profile"] = t(f.profile);
  j["library"] = t(f.library);
  j["schemas"] = json::array();
  for (const auto& [id, s] : f.schemas) j["schemas"].push_back({{"id", id}, {"name", t(s.name)}, {"encoding", t(s.encoding)}});
  std::map<std::uint16_t, std::uint64_t> counts;
  for (const Message& m : f.messages) ++counts[m.channel_id];
  j["channels"] = json::array();
  for (const auto& [id, c] : f.channels) {
    const auto schema = f.schemas.find(c.schema_id);
    j["channels"].push_back({{"id", id},
                             {"topic", t(c.topic)},
                             {"schema", schema == f.schemas.end() ? "" : t(schema->second.name)},
                             {"message_encoding", t(c.message_encoding)},
                             {"messages", counts[id]}});
  }
  j["messages"] = f.messages.size();
  j["attachments"] = json::array();
  for (const Attachment& a : f.attachments)
    j["attachments"].push_back({{"name", t(a.name)}, {"media_type", t(a.media_type)}, {"bytes", a.data.size()}});
  j["metadata"] = json::array();
  for (const Metadata& m : f.metadata) {
    json keys = json::array();
    for (const auto& [k, v] : m.values) keys.push_back(t(k));
    j["metadata"].push_back({{"name", t(m.name)}, {"keys", keys}});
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
