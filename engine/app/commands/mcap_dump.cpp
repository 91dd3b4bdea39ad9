// catchsim mcap-dump: any MCAP file's structure.

#include "commands.hpp"

#include "catchsim/replays/inspect.hpp"
#include "catchsim/replays/mcap.hpp"

#include <ostream>

namespace catchsim::app {
namespace {

class McapDumpCommand final : public Command {
 public:
  const char* name() const override { return "mcap-dump"; }
  const char* summary() const override {
    return "Print any MCAP file's structure (schemas, channels, message counts, attachments, metadata, "
           "statistics) as JSON, after checking every record and CRC.";
  }
  void define(Options& o) override {
    o.positional("FILE", path_, "MCAP file").required();
    o.flag("--salvage", salvage_, "read what is intact of a damaged file");
  }
  int run(const Context& ctx, const Options&) override {
    mcap::ReadOptions options;
    options.salvage = salvage_;
    const mcap::File f = mcap::read_file(path_, options);
    ctx.out << mcap::structure_json(f) << "\n";
    if (!f.complete) ctx.err << "catchsim: salvaged: " << f.salvage_note << "\n";
    return 0;
  }

 private:
  std::string path_;
  bool salvage_ = false;
};

}  // namespace

std::unique_ptr<Command> mcap_dump_command(const Context&) { return std::make_unique<McapDumpCommand>(); }

}  // namespace catchsim::app
