// Shards and part files of the batch commands (docs/sharding.md).
#include "shard_parts.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <optional>

#include "cli_limits.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"
#include "option_values.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::cli {
namespace {

constexpr std::string_view kPartMagic = "# pickline-part ";

// One parsed part file.
struct Part {
  std::string path;
  std::string command, fingerprint;
  ShardSpec shard;
  RowRange rows;
  std::size_t total{0};
  std::vector<std::string_view> preamble;  // lines without '\n'
  std::string_view body;                   // the item lines, each ending in '\n'
  std::size_t body_lines{0};
  std::string text;  // owns the views (kept alive by the vector of parts, moved before views are made)
};

// A file name in a message: whole (up to 1024 characters, control characters escaped), so that
// the file is named even in a deep directory.
std::string shown(const std::string& path) { return "'" + escape_text(path, 1024) + "'"; }

[[noreturn]] void bad_part(const std::string& path, const std::string& what) {
  throw UsageError{fmt::format("sweep-merge: {}: {}", shown(path), what)};
}

std::size_t part_number(const std::string& path, std::string_view key, std::string_view value) {
  const UnsignedParse r = parse_unsigned(value);
  if (!r.value || *r.value > limits::kMaxCsvRows * 100)
    bad_part(path, fmt::format("line 1: {}= must be an unsigned integer, got {}", key, quote_value(value)));
  return static_cast<std::size_t>(*r.value);
}

void parse_part(Part& p) {
  const std::string& t = p.text;
  if (t.compare(0, kPartMagic.size(), kPartMagic) != 0)
    bad_part(p.path, fmt::format("not a part file of `--shard K/N` (line 1 must start with '{}')",
                                 std::string(kPartMagic.substr(0, kPartMagic.size() - 1))));
  const std::size_t eol = t.find('\n');
  if (eol == std::string::npos) bad_part(p.path, "line 1 has no end (the file is cut short)");
  const std::string_view header = std::string_view(t).substr(kPartMagic.size(), eol - kPartMagic.size());
  std::map<std::string, std::string, std::less<>> keys;
  std::size_t at = 0;
  while (at < header.size()) {
    std::size_t end = header.find(' ', at);
    if (end == std::string_view::npos) end = header.size();
    const std::string_view token = header.substr(at, end - at);
    const std::size_t eq = token.find('=');
    if (eq == std::string_view::npos || eq == 0) bad_part(p.path, fmt::format("line 1: bad field {}", quote_value(token)));
    if (!keys.emplace(std::string(token.substr(0, eq)), std::string(token.substr(eq + 1))).second)
      bad_part(p.path, fmt::format("line 1: field {} given twice", quote_value(token.substr(0, eq))));
    at = end + 1;
  }
  auto need = [&](const char* key) -> const std::string& {
    const auto it = keys.find(key);
    if (it == keys.end()) bad_part(p.path, fmt::format("line 1: the field {}= is missing", key));
    return it->second;
  };
  if (need("format") != "1") bad_part(p.path, fmt::format("part format {} is not supported (1 is)", quote_value(need("format"))));
  p.command = need("command");
  p.fingerprint = need("fingerprint");
  if (p.fingerprint.size() != 16 || p.fingerprint.find_first_not_of("0123456789abcdef") != std::string::npos)
    bad_part(p.path, fmt::format("line 1: fingerprint= must be 16 hex digits, got {}", quote_value(p.fingerprint)));
  try {
    p.shard = shard_option("shard=", need("shard"));
  } catch (const UsageError& e) {
    bad_part(p.path, "line 1: " + e.message);
  }
  p.rows.first = part_number(p.path, "first", need("first"));
  p.rows.count = part_number(p.path, "rows", need("rows"));
  p.total = part_number(p.path, "total", need("total"));
  const std::size_t preamble = part_number(p.path, "preamble", need("preamble"));
  if (preamble > 16) bad_part(p.path, fmt::format("line 1: preamble={} is more than 16 lines", preamble));
  if (keys.size() != 8) bad_part(p.path, "line 1: unknown fields (expected format, command, fingerprint, shard, first, rows, total, preamble)");
  std::size_t pos = eol + 1;
  for (std::size_t i = 0; i < preamble; ++i) {
    const std::size_t e = t.find('\n', pos);
    if (e == std::string::npos) bad_part(p.path, fmt::format("cut short inside the {} preamble lines", preamble));
    p.preamble.push_back(std::string_view(t).substr(pos, e - pos));
    pos = e + 1;
  }
  p.body = std::string_view(t).substr(pos);
  if (!p.body.empty() && p.body.back() != '\n') bad_part(p.path, "the last line has no end (the file is cut short)");
  p.body_lines = static_cast<std::size_t>(std::count(p.body.begin(), p.body.end(), '\n'));
}

}  // namespace

ShardSpec shard_option(std::string_view option, std::string_view text) {
  const std::size_t slash = text.find('/');
  const auto bad = [&](const std::string& why) {
    return UsageError{fmt::format("{}: expected K/N, shard K of N with 1 <= K <= N <= {}, got {}{}", option, kMaxShards,
                                  quote_value(text), why.empty() ? "" : " (" + why + ")")};
  };
  if (slash == std::string_view::npos) throw bad("no '/'");
  const UnsignedParse k = parse_unsigned(text.substr(0, slash));
  const UnsignedParse n = parse_unsigned(text.substr(slash + 1));
  if (!k.value) throw bad("K " + k.problem);
  if (!n.value) throw bad("N " + n.problem);
  if (*n.value < 1 || *n.value > kMaxShards) throw bad("N out of range");
  if (*k.value < 1 || *k.value > *n.value) throw bad("K out of range");
  return {static_cast<std::size_t>(*k.value), static_cast<std::size_t>(*n.value)};
}

RowRange shard_rows(const ShardSpec& s, std::size_t total) noexcept {
  // total <= 1e8 and n <= 1e4 here, so the products fit in 64 bits.
  const auto t = static_cast<std::uint64_t>(total);
  const std::uint64_t first = (s.k - 1) * t / s.n;
  const std::uint64_t end = s.k * t / s.n;
  return {static_cast<std::size_t>(first), static_cast<std::size_t>(end - first)};
}

std::string fingerprint(std::string_view canonical) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : canonical) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

std::string part_line(std::string_view command, std::string_view fingerprint_hex, const ShardSpec& s,
                      const RowRange& rows, std::size_t total, std::size_t preamble_lines) {
  return fmt::format("{}format=1 command={} fingerprint={} shard={}/{} first={} rows={} total={} preamble={}\n",
                     kPartMagic, command, fingerprint_hex, s.k, s.n, rows.first, rows.count, total, preamble_lines);
}

std::string merge_parts(const std::vector<std::string>& paths) {
  if (paths.empty()) throw UsageError{"sweep-merge: no part files given"};
  if (paths.size() > kMaxShards)
    throw UsageError{fmt::format("sweep-merge: {} part files, more than the limit of {}", paths.size(), kMaxShards)};
  std::vector<Part> parts(paths.size());
  std::size_t bytes = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    parts[i].path = paths[i];
    parts[i].text = read_input_file(paths[i], "sweep-merge", limits::kMaxInputBytes);
    bytes += parts[i].text.size();
    if (bytes > 4 * limits::kMaxInputBytes)
      throw UsageError{fmt::format("sweep-merge: the part files have more than {} bytes together", 4 * limits::kMaxInputBytes)};
    parse_part(parts[i]);
  }
  const Part& ref = parts.front();
  std::vector<const Part*> by_shard(ref.shard.n, nullptr);
  for (const Part& p : parts) {
    if (p.command != ref.command)
      bad_part(p.path, fmt::format("is a part of `{}`, {} is a part of `{}`", p.command, shown(ref.path), ref.command));
    if (p.fingerprint != ref.fingerprint)
      bad_part(p.path, fmt::format("comes from a different run than {} (fingerprint {} vs {}: other cell, options or "
                                   "version)",
                                   shown(ref.path), p.fingerprint, ref.fingerprint));
    if (p.shard.n != ref.shard.n || p.total != ref.total)
      bad_part(p.path, fmt::format("is shard {}/{} of {} rows, {} is shard {}/{} of {} rows", p.shard.k, p.shard.n,
                                   p.total, shown(ref.path), ref.shard.k, ref.shard.n, ref.total));
    if (p.preamble != ref.preamble) bad_part(p.path, fmt::format("its header lines differ from those of {}", shown(ref.path)));
    const RowRange want = shard_rows(p.shard, p.total);
    if (p.rows.first != want.first || p.rows.count != want.count)
      bad_part(p.path, fmt::format("claims rows {}..{} but shard {}/{} of {} rows is rows {}..{} (overlapping or edited part)",
                                   p.rows.first + 1, p.rows.first + p.rows.count, p.shard.k, p.shard.n, p.total,
                                   want.first + 1, want.first + want.count));
    if (p.body_lines != p.rows.count)
      bad_part(p.path, fmt::format("has {} rows, its line 1 says {} (the file is cut short or edited)", p.body_lines,
                                   p.rows.count));
    const Part*& slot = by_shard[p.shard.k - 1];
    if (slot)
      bad_part(p.path, fmt::format("is shard {}/{}, and so is {} (a part given twice)", p.shard.k, p.shard.n,
                                   shown(slot->path)));
    slot = &p;
  }
  std::string missing;
  std::size_t missing_count = 0;
  for (std::size_t k = 0; k < by_shard.size(); ++k) {
    if (by_shard[k]) continue;
    if (++missing_count <= 10) missing += fmt::format("{}{}/{}", missing.empty() ? "" : ", ", k + 1, ref.shard.n);
  }
  if (missing_count > 0)
    throw UsageError{fmt::format("sweep-merge: {} of {} shards missing: {}{}", missing_count, ref.shard.n, missing,
                                 missing_count > 10 ? ", ..." : "")};
  std::string out;
  for (const std::string_view line : ref.preamble) {
    out += line;
    out += '\n';
  }
  for (const Part* p : by_shard) out += p->body;
  return out;
}

}  // namespace pickline::cli
