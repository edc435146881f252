#pragma once
// Shared by `predict`, `predict-batch` and `compare`: JSON / CSV rendering of pick predictions
// and the mapping from core field names to command-line options and CSV columns.
#include <nlohmann/json.hpp>
#include <string>

#include "pickline/cell/cell.hpp"
#include "pickline/pick/comparison_study.hpp"
#include "pickline/pick/prediction.hpp"

namespace pickline::cli {

//! The command-line option that sets a PredictionInput field ("conveyor_velocity" -> "--vc").
std::string predict_option_for_field(const std::string& field);
//! The predict-batch column that sets a PredictionInput field ("conveyor_velocity" -> "vc").
std::string predict_column_for_field(const std::string& field);

//! One JSON object with the fields of a prediction result (and the critical points). With a cell,
//! `input` is that cell's problem (cell::prediction_input, belt frame) and every position is
//! written in the cell frame ("frame": "cell"); without, in the problem's frame ("frame": "problem").
nlohmann::json prediction_json(const pick::PredictionInput& input, const pick::PredictionResult& result,
                               const cell::Cell* cell = nullptr);

}  // namespace pickline::cli
