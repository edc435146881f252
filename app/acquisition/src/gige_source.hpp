#pragma once
// Private: the Aravis (GigE Vision / GenICam) frame source.
#include <atomic>
#include <chrono>

#include "pickline/acquisition/frame_source.hpp"

typedef struct _ArvCamera ArvCamera;
typedef struct _ArvStream ArvStream;

namespace pickline::acquisition::detail {

class GigESource final : public FrameSource {
 public:
  explicit GigESource(SourceSpec spec) : spec_(std::move(spec)) {}
  ~GigESource() override { GigESource::close(); }
  [[nodiscard]] Validation open() override;
  [[nodiscard]] GrabResult grab(double timeout) override;
  void close() override;
  [[nodiscard]] LinkState state() const override { return state_; }
  [[nodiscard]] SourceStats stats() const override { return stats_; }
  [[nodiscard]] std::string description() const override { return description_; }

  std::atomic<bool> control_lost{false};

 private:
  SourceSpec spec_;
  ArvCamera* camera_{nullptr};
  ArvStream* stream_{nullptr};
  LinkState state_{LinkState::Disconnected};
  SourceStats stats_;
  std::string description_;
  double exposure_{0.0};
  bool have_id_{false};
  std::uint64_t last_id_{0};
  std::chrono::steady_clock::time_point last_frame_;
  std::uint64_t pending_failures_{0};
};

}  // namespace pickline::acquisition::detail
