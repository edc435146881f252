#pragma once
//! \file Geometry of the paper's five workpiece kinds as the camera sees them (Table 3 sizes from
//! pickline/sim/line_simulation.hpp). One definition of each kind's local frame, shared by the
//! renderer, the ground truth, the detector's angle and the tests:
//! - centre = centroid, angle 0 = the local frame aligned with the belt frame;
//! - PCB cable: its length along local x; red square: sides along local x and y;
//!   blue triangle: one vertex on local +x; round sheets: no angle (reported as 0).
//! Angles are reduced modulo the kind's symmetry to [-symmetry/2, symmetry/2).

#include <optional>
#include <string_view>
#include <vector>

#include "pickline/camera/frames.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::camera {

//! The kind's name ("white_round", ...), or "unknown" for nullopt.
[[nodiscard]] std::string_view kind_name(std::optional<sim::WorkpieceKind> kind) noexcept;
//! Inverse of kind_name: nullopt inside the optional for "unknown", nullopt overall for a bad name.
[[nodiscard]] std::optional<std::optional<sim::WorkpieceKind>> kind_from_name(std::string_view name) noexcept;

//! True for the round sheets (drawn as circles, no angle).
[[nodiscard]] bool is_round(sim::WorkpieceKind kind) noexcept;
//! Area of the top face [mm^2].
[[nodiscard]] double workpiece_area(sim::WorkpieceKind kind) noexcept;
//! Outline in the belt frame, counter-clockwise; a round sheet as a regular polygon with
//! `circle_segments` vertices on its circle.
[[nodiscard]] std::vector<BeltPoint> workpiece_outline(sim::WorkpieceKind kind, BeltPoint centre, double angle,
                                                       int circle_segments = 72);
//! Angle reduced modulo a symmetry [rad] to [-symmetry/2, symmetry/2); symmetry 0 (round) gives 0.
[[nodiscard]] double reduce_angle(double angle, double symmetry) noexcept;
//! Smallest |a - b| modulo a symmetry [rad]; 0 for symmetry 0.
[[nodiscard]] double angle_distance(double a, double b, double symmetry) noexcept;

}  // namespace pickline::camera
