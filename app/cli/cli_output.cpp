// Checked input and output of pickline-cli (see cli_output.hpp).
#include "cli_output.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "command_registry.hpp"
#include "option_values.hpp"
#include "pickline/common/atomic_file.hpp"

namespace pickline::cli {

void write_stdout(std::string_view text) {
  std::cout.flush();  // keep the order with anything CLI11 printed through std::cout
  if (!text.empty() && std::fwrite(text.data(), 1, text.size(), stdout) != text.size())
    throw CommandFailure{fmt::format("standard output: {}", std::strerror(errno))};
  if (std::fflush(stdout) != 0) throw CommandFailure{fmt::format("standard output: {}", std::strerror(errno))};
}

std::string flush_stdout_error() {
  std::cout.flush();
  errno = 0;
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) != 0 || std::cout.fail();
  if (!failed) return {};
  return fmt::format("standard output: {}", errno != 0 ? std::strerror(errno) : "write failed");
}

void write_output(const std::string& text, const std::string& path, const std::string& option_name) {
  if (path.empty()) {
    write_stdout(text);
    return;
  }
  const WriteResult r = write_file_atomic(path, text);
  if (r.status == WriteStatus::CannotCreate) throw UsageError{option_name + ": " + r.message};
  if (r.status == WriteStatus::WriteFailed) throw CommandFailure{option_name + ": " + r.message};
}

std::string read_input_file(const std::string& path, const std::string& option, std::size_t max_bytes) {
  const std::string shown = quote_value(path);
  if (path.empty()) throw UsageError{option + ": the file name is empty"};
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw UsageError{fmt::format("{}: cannot open {}: {}", option, shown, std::strerror(errno))};
  if (S_ISDIR(st.st_mode)) throw UsageError{fmt::format("{}: {} is a directory, not a file", option, shown)};
  if (S_ISREG(st.st_mode) && static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw UsageError{fmt::format("{}: {} has {} bytes, more than the limit of {} bytes", option, shown,
                                 static_cast<std::uintmax_t>(st.st_size), max_bytes)};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw UsageError{fmt::format("{}: cannot open {}: {}", option, shown, std::strerror(errno))};
  std::string text;
  if (S_ISREG(st.st_mode)) text.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  while (true) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, f);
    text.append(buffer, n);
    if (text.size() > max_bytes) {
      std::fclose(f);
      throw UsageError{fmt::format("{}: {} has more than the limit of {} bytes", option, shown, max_bytes)};
    }
    if (n < sizeof buffer) break;
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw UsageError{fmt::format("{}: cannot read {}: {}", option, shown, std::strerror(err))};
  return text;
}

namespace {

template <class Json>
void check_finite(const Json& j, std::string& pointer) {
  if (j.is_number_float()) {
    const double v = j.template get<double>();
    if (!std::isfinite(v))
      throw CommandFailure{fmt::format("internal error: the output value {} is {} (a finite number is promised); "
                                       "please report the command line",
                                       pointer.empty() ? "/" : pointer, std::isnan(v) ? "NaN" : "infinite")};
    return;
  }
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::size_t keep = pointer.size();
      pointer += "/" + it.key();
      check_finite(it.value(), pointer);
      pointer.resize(keep);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::size_t keep = pointer.size();
      pointer += "/" + std::to_string(i);
      check_finite(j[i], pointer);
      pointer.resize(keep);
    }
  }
}

}  // namespace

std::string checked_dump(const nlohmann::json& j, int indent) {
  std::string pointer;
  check_finite(j, pointer);
  return j.dump(indent);
}

std::string checked_dump(const nlohmann::ordered_json& j, int indent) {
  std::string pointer;
  check_finite(j, pointer);
  return j.dump(indent);
}

std::string finite_text(double value, std::string_view what) {
  if (!std::isfinite(value))
    throw CommandFailure{fmt::format("internal error: {} is {} (a finite number is promised); please report the "
                                     "command line",
                                     what, std::isnan(value) ? "NaN" : "infinite")};
  return fmt::format("{}", value);
}

std::string finite_text(double value, std::string_view what, int significant_digits) {
  (void)finite_text(value, what);
  return fmt::format("{:.{}g}", value, significant_digits);
}

}  // namespace pickline::cli
