// The chessboard target: its size, its corners in the board frame, and their detection.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "stereo/calibrate.hpp"

namespace stereo {

Expected<Chessboard> ParseChessboard(std::string_view size_wxh, double square_m) {
  const std::string text(size_wxh);
  const std::size_t x = text.find_first_of("xX");
  Chessboard board;
  board.square_m = square_m;
  const auto number = [](std::string_view part, int& value) {
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), value);
    return error == std::errc() && end == part.data() + part.size() && !part.empty();
  };
  if (x == std::string::npos || !number(size_wxh.substr(0, x), board.columns) ||
      !number(size_wxh.substr(x + 1), board.rows)) {
    return Unexpected("board size '" + text + "' must be WxH, inner corners (e.g. 9x6)");
  }
  if (board.columns < 2 || board.rows < 2 || board.columns > 1000 || board.rows > 1000) {
    return Unexpected("board size '" + text + "': each side needs 2 to 1000 inner corners");
  }
  if (!std::isfinite(square_m) || square_m <= 0.0) {
    return Unexpected("square size " + std::to_string(square_m) +
                      " must be a positive length in metres");
  }
  return board;
}

std::vector<cv::Point3f> ChessboardPoints(const Chessboard& board) {
  std::vector<cv::Point3f> points;
  for (int row = 0; row < board.rows; ++row) {
    for (int column = 0; column < board.columns; ++column) {
      points.emplace_back(static_cast<float>(column * board.square_m),
                          static_cast<float>(row * board.square_m), 0.0f);
    }
  }
  return points;
}

Expected<std::vector<cv::Point2f>> DetectChessboard(const cv::Mat& image, const Chessboard& board) {
  if (image.empty()) return Unexpected("the image is empty");
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 1) {
    grey = image;
  } else {
    return Unexpected("the image has " + std::to_string(image.channels()) +
                      " channels: expected grey or colour");
  }
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  const cv::Size pattern(board.columns, board.rows);
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(grey, pattern, corners, flags)) {
    return Unexpected("board " + std::to_string(board.columns) + "x" + std::to_string(board.rows) +
                      " not found");
  }
  // The window OpenCV's stereo_calib sample uses (11 px half-size): below the squares' side in
  // its images and large enough to average the noise of the edges.
  cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-3));
  return corners;
}

void MatchCornerOrder(BoardView& view) {
  if (view.left.size() < 2 || view.right.size() != view.left.size()) return;
  const cv::Point2f left = view.left.back() - view.left.front();
  const cv::Point2f right = view.right.back() - view.right.front();
  if (left.dot(right) < 0.0f) std::reverse(view.right.begin(), view.right.end());
}

}  // namespace stereo
