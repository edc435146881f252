#pragma once
// Private: video files, image sequences and USB cameras (OpenCV VideoCapture), and image folders.
#include <filesystem>
#include <memory>
#include <vector>

#include "pickline/acquisition/frame_source.hpp"

namespace cv {
class VideoCapture;
}

namespace pickline::acquisition::detail {

class VideoSource final : public FrameSource {
 public:
  explicit VideoSource(SourceSpec spec);
  ~VideoSource() override;
  [[nodiscard]] Validation open() override;
  [[nodiscard]] GrabResult grab(double timeout) override;
  void close() override;
  [[nodiscard]] LinkState state() const override { return state_; }
  [[nodiscard]] SourceStats stats() const override { return stats_; }
  [[nodiscard]] std::string description() const override { return description_; }

 private:
  SourceSpec spec_;
  std::unique_ptr<cv::VideoCapture> capture_;
  LinkState state_{LinkState::Disconnected};
  SourceStats stats_;
  std::string description_;
  double fps_{0.0};
};

class FolderSource final : public FrameSource {
 public:
  explicit FolderSource(SourceSpec spec) : spec_(std::move(spec)) {}
  [[nodiscard]] Validation open() override;
  [[nodiscard]] GrabResult grab(double timeout) override;
  void close() override;
  [[nodiscard]] LinkState state() const override { return state_; }
  [[nodiscard]] SourceStats stats() const override { return stats_; }
  [[nodiscard]] std::string description() const override { return description_; }

 private:
  SourceSpec spec_;
  std::vector<std::filesystem::path> files_;
  std::size_t next_{0};
  LinkState state_{LinkState::Disconnected};
  SourceStats stats_;
  std::string description_;
};

}  // namespace pickline::acquisition::detail
