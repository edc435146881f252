#pragma once
// The simulator's ground truth as JSON lines (--log FILE; docs/robot-sim.md, section 9): one
// object per line, flushed line by line, every line starting with "t" (simulated time [s]) and
// "event". Without a file the log only counts.
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace pickline::robotsim {

class GroundTruthLog {
 public:
  GroundTruthLog() = default;
  ~GroundTruthLog();
  GroundTruthLog(const GroundTruthLog&) = delete;
  GroundTruthLog& operator=(const GroundTruthLog&) = delete;

  //! Opens (truncates) `path`; false with `error` set when it cannot be written.
  bool open(const std::string& path, std::string& error);
  //! Writes {"t": t, "event": event, ...members} as one line.
  void write(double t, const char* event, const nlohmann::ordered_json& members = nlohmann::ordered_json::object());
  //! Lines written per event name (also without a file).
  [[nodiscard]] std::size_t count(const std::string& event) const;
  void close();

 private:
  std::FILE* m_file{nullptr};
  std::map<std::string, std::size_t> m_counts;
};

}  // namespace pickline::robotsim
