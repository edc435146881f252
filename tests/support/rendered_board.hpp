#pragma once
// The calibration board the GUI tests show: a 9 x 7 checkerboard of 20 mm squares lying on the
// belt at (320, 60) mm, rotation 0, rendered by the belt renderer (whose camera model is then the
// ground truth of a calibration made from the image) and saved as a PNG.
#include <string>

#include "pickline/vision/image_io.hpp"
#include "pickline/vision/renderer.hpp"

namespace pickline::testing {

[[nodiscard]] inline bool save_rendered_board(const vision::BeltRenderer& renderer, const std::string& path) {
  vision::CheckerboardScene board;
  board.pattern = {9, 7, 20};
  board.pose = {320, 60, 0};
  return vision::save_image(path, renderer.render_checkerboard(board, 0).view()).ok();
}

}  // namespace pickline::testing
