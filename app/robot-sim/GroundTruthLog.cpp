#include "GroundTruthLog.h"

#include <cerrno>
#include <cstring>

namespace pickline::robotsim {

GroundTruthLog::~GroundTruthLog() { close(); }

bool GroundTruthLog::open(const std::string& path, std::string& error) {
  close();
  m_file = std::fopen(path.c_str(), "w");
  if (!m_file) {
    error = std::strerror(errno);
    return false;
  }
  return true;
}

void GroundTruthLog::write(double t, const char* event, const nlohmann::ordered_json& members) {
  ++m_counts[event];
  if (!m_file) return;
  nlohmann::ordered_json line;
  line["t"] = t;
  line["event"] = event;
  if (members.is_object())
    for (auto it = members.begin(); it != members.end(); ++it)
      if (it.key() != "t" && it.key() != "event") line[it.key()] = it.value();
  const std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  std::fwrite(text.data(), 1, text.size(), m_file);
  std::fflush(m_file);
}

std::size_t GroundTruthLog::count(const std::string& event) const {
  const auto it = m_counts.find(event);
  return it == m_counts.end() ? 0 : it->second;
}

void GroundTruthLog::close() {
  if (m_file) std::fclose(m_file);
  m_file = nullptr;
}

}  // namespace pickline::robotsim
