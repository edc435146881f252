#pragma once
//! \file Tracking across frames: each workpiece is reported once, with its position in the belt
//! frame at the exposure instant of the reporting frame and the encoder count latched then. Its
//! position at any later time follows from the belt (position_at()).
//!
//! The tracker works in belt-material coordinates m = x - count / counts_per_mm (constant for a
//! piece riding on the belt), so matching needs no velocity model and several observations are
//! averaged. docs/vision.md describes the rules.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "pickline/camera/detection.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::camera {

//! Tracker settings.
struct TrackerConfig {
  double counts_per_mm{10.0};  //!< encoder resolution [counts/mm], in (0, 1e6]
  int min_observations{3};     //!< whole (not partial) sightings before a report, in [1, 1000]
  int max_missed{15};          //!< frames a track may go unseen before it is closed, in [0, 100000]
  double gate{8.0};            //!< match distance in material coordinates [mm], in (0, 1000]
  //! A new track closer than this (material coordinates) to a workpiece already reported is that
  //! workpiece again, never a second report [mm], in [0, 1000].
  double duplicate_radius{15.0};
  //! How far the belt moves past a closed, reported workpiece before it is forgotten [mm], in (0, 1e6].
  double memory_length{2000.0};
  //! Report a closed track with fewer than min_observations (but at least one) whole sightings.
  bool report_short_tracks{true};

  [[nodiscard]] Validation validate() const;
  bool operator==(const TrackerConfig&) const = default;
};

//! The detections of one frame, with its exposure instant and the encoder count latched then.
struct TrackerFrame {
  std::uint64_t frame_id{0};      //!< camera frame id
  double exposure_time{0.0};      //!< exposure instant (middle of the exposure) [s]
  std::int64_t encoder_count{0};  //!< encoder count latched at the exposure [counts]
  std::vector<Detection> detections;  //!< calibrated detections (uncalibrated ones are ignored)
};

//! One report per workpiece.
struct TrackReport {
  std::uint64_t id{0};                     //!< track id, 1, 2, ... in order of first sighting
  std::optional<sim::WorkpieceKind> kind;  //!< majority of the sightings (nullopt = unknown)
  BeltPoint position;                      //!< belt frame at the reporting frame's exposure [mm]
  double angle{0.0};                       //!< belt-frame angle, modulo the kind's symmetry [rad]
  std::int64_t encoder_count{0};           //!< encoder count latched at that exposure [counts]
  std::uint64_t frame_id{0};               //!< the reporting frame
  double exposure_time{0.0};               //!< its exposure instant [s]
  int observations{0};                     //!< whole sightings averaged
  double confidence{0.0};                  //!< mean detection confidence [0, 1]
};

//! Result of one update.
struct TrackerUpdate {
  std::vector<TrackReport> reports;                   //!< workpieces reported in this frame
  std::vector<std::optional<std::uint64_t>> track_ids;  //!< per input detection: its track (nullopt: ignored)
};

class Tracker {
 public:
  //! An invalid config makes every update() return nothing; config_error() says why.
  explicit Tracker(TrackerConfig config = {});

  [[nodiscard]] const Validation& config_error() const noexcept { return error_; }
  //! Associates the frame's detections with the tracks and returns what is reported now.
  TrackerUpdate update(const TrackerFrame& frame);
  //! Closes every open track (end of stream) and returns the reports that are still due.
  std::vector<TrackReport> finish();
  //! Tracks currently open.
  [[nodiscard]] std::size_t open_tracks() const noexcept { return tracks_.size(); }
  //! Reports made so far.
  [[nodiscard]] std::uint64_t reported() const noexcept { return reported_count_; }

 private:
  struct Track {
    struct Sighting {
      double angle;  // [rad]
      Shape shape;
    };
    std::uint64_t id{0};
    double m{0.0}, y{0.0};  // mean material position of the whole sightings [mm]
    double sum_m{0.0}, sum_y{0.0}, sum_confidence{0.0};
    int sightings{0};
    std::array<int, sim::kWorkpieceKindCount + 1> votes{};  // per kind, last = unknown
    std::vector<Sighting> angles;
    int missed{0};
    bool reported{false};
    std::uint64_t last_frame_id{0};
    double last_exposure{0.0};
    std::int64_t last_count{0};
  };
  struct Memory {
    double m{0.0};
    double y{0.0};
    std::uint64_t id{0};
    double forget_after_travel{0.0};  // [mm of belt travel]
  };
  std::optional<TrackReport> close_track(Track& track);
  [[nodiscard]] TrackReport make_report(const Track& track, const TrackerFrame& frame) const;

  TrackerConfig config_;
  Validation error_;
  std::vector<Track> tracks_;
  std::vector<Memory> memory_;
  std::uint64_t next_id_{1};
  std::uint64_t reported_count_{0};
  double travel_{0.0};  // belt travel of the latest frame [mm]
  TrackerFrame last_frame_;
};

//! Where a reported workpiece is at a later encoder count: x advances by the belt travel.
[[nodiscard]] BeltPoint position_at(const TrackReport& report, std::int64_t encoder_count,
                                    double counts_per_mm) noexcept;

}  // namespace pickline::camera
