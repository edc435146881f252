#pragma once
//! \file Calibration as JSON (the edge). A calibration file is
//! `{"format": "pickline-camera-calibration", "version": 1, "calibration": {...}}`; the inner
//! object is exactly what a cell file will hold at `/camera/calibration` (docs/vision.md), so the
//! member readers take the JSON pointer of that object as a prefix. Errors name the JSON pointer
//! and the allowed range; nothing throws for bad input.

#include <filesystem>
#include <string>
#include <string_view>

#include "pickline/camera/calibration.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::camera {

//! Version written by save and the newest one load accepts.
inline constexpr int kCalibrationFormatVersion = 1;
//! Value of the "format" member of a calibration file.
inline constexpr std::string_view kCalibrationFormatName = "pickline-camera-calibration";

//! Result of parsing or loading a calibration.
struct CalibrationLoadResult {
  Calibration calibration;  //!< valid when ok()
  Validation error;         //!< JSON pointer + message (file errors: field "file", the path in the message)
  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};

//! Parses a calibration file's text (strict: unknown and missing members are errors).
[[nodiscard]] CalibrationLoadResult parse_calibration_json(std::string_view text);
//! Reads and parses a file; a missing or unreadable file is an error naming the path.
[[nodiscard]] CalibrationLoadResult load_calibration_file(const std::filesystem::path& path);
//! Parses only the inner calibration object, with `pointer` (e.g. "/camera/calibration") put
//! before every member in errors. For the cell file once it holds the calibration.
[[nodiscard]] CalibrationLoadResult parse_calibration_object_json(std::string_view object_text,
                                                                  std::string_view pointer);
//! Canonical text of a calibration file (2-space indent, fixed member order, trailing newline).
[[nodiscard]] std::string to_json_text(const Calibration& calibration);
//! The inner object alone (what goes to /camera/calibration), 2-space indent, no trailing newline.
[[nodiscard]] std::string to_json_object_text(const Calibration& calibration);
//! Validates and writes to_json_text(calibration).
[[nodiscard]] Validation save_calibration_file(const Calibration& calibration, const std::filesystem::path& path);

}  // namespace pickline::camera
