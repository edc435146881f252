// `pickline-cli sweep-merge PART... [--out FILE]`: joins the part files of `sweep --shard K/N`
// (or `optimize --shard K/N --grid-out`) into the output of the single run, byte for byte. The
// parts may be given in any order; a missing, duplicate, overlapping or foreign part is refused
// naming the file (shard_parts.hpp, docs/sharding.md).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_output.hpp"
#include "command_registry.hpp"
#include "option_values.hpp"
#include "shard_parts.hpp"

namespace pickline::cli {
namespace {

struct MergeOptions {
  std::vector<std::string> parts;
  std::optional<std::string> out_path;
};

const CommandRegistration kSweepMerge{[](CLI::App& root) {
  auto o = std::make_shared<MergeOptions>();
  auto* cmd = root.add_subcommand(
      "sweep-merge", "Join the part files of `sweep --shard K/N` (or `optimize --shard`) into the single run's output");
  cmd->add_option("parts", o->parts, "part files, in any order (every shard exactly once)")->required();
  add_text_option(cmd, "--out", o->out_path, "merged output (default: standard output)");
  cmd->callback([o] {
    const std::string out_path = path_option("--out", o->out_path);
    write_output(merge_parts(o->parts), out_path, "--out");
  });
}};

}  // namespace
}  // namespace pickline::cli
