// Camera calibration from chessboard target images: per-camera intrinsics and lens distortion,
// the stereo pose, their uncertainty, rectification, and the two 3x4 matrices of the paper.
//
// Paper, "Vision system: coordinate transfer": each camera is one 3x4 matrix P estimated by
// calibration; here P comes from a chessboard calibration (Zhang, "A flexible new technique for
// camera calibration", PAMI 2000) whose closed-form seed is OpenCV's (calibrateCamera,
// stereoCalibrate) and whose final solution is one joint non-linear least-squares refinement of
// every parameter (Ceres, optionally with a robust loss), with outliers rejected (whole views
// that fit far worse than the median view, and single corners by the Hampel identifier on the
// residuals) and the problem solved again. Standard deviations come from the solution's
// covariance.
//
// Conventions (docs/conventions.md, docs/calibration.md): pixel (0, 0) is the centre of the
// top-left pixel, x right, y down (OpenCV's, so OpenCV's corners are used unchanged). The board
// frame has its origin at the first inner corner, x along a row of inner corners, y down the
// columns, z into the board; lengths in metres. Distortion is OpenCV's model and order:
// k1 k2 p1 p2 k3 (five parameters) or k1 k2 p1 p2 k3 k4 k5 k6 (rational). The stereo pose is
// OpenCV's: a point X_left in the left camera's frame is R X_left + T in the right camera's.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "stereo/camera.hpp"
#include "stereo/expected.hpp"

namespace stereo {

// A chessboard target: `columns` x `rows` inner corners (OpenCV's pattern size), squares of
// side `square_m` metres.
struct Chessboard {
  int columns = 9;
  int rows = 6;
  double square_m = 0.025;
};

// Parses "WxH" (inner corners, e.g. "9x6") and a square side in metres. Refuses a malformed
// size, fewer than 2 corners a side, a square that is not a positive finite length.
Expected<Chessboard> ParseChessboard(std::string_view size_wxh, double square_m);

// The inner corners in the board frame (metres, z = 0), in OpenCV's order: row by row.
std::vector<cv::Point3f> ChessboardPoints(const Chessboard& board);

// The board's inner corners in one image (grey or colour), refined to sub-pixel accuracy with
// cv::cornerSubPix. An image in which the whole board is not found is an Error ("board 9x6 not
// found"), never a partial set.
Expected<std::vector<cv::Point2f>> DetectChessboard(const cv::Mat& image, const Chessboard& board);

// One target view: the corners found in each camera's image, in ChessboardPoints' order.
struct BoardView {
  std::string name;                // for reports: the image's file name
  std::vector<cv::Point2f> left;   // the left camera's (or the only camera's) corners
  std::vector<cv::Point2f> right;  // the right camera's corners; empty for one camera
};

// When the detector numbered a stereo view's right corners from the opposite end of the board
// (its 180-degree ambiguity), reverses them so both images number the corners alike. Assumes
// cameras side by side and upright (the corner grid's direction agrees between the images).
void MatchCornerOrder(BoardView& view);

enum class LensModel { kFiveParameter, kRational };  // 5 or 8 distortion coefficients
enum class RobustLoss { kNone, kHuber, kCauchy };

struct CalibrationOptions {
  LensModel lens = LensModel::kFiveParameter;
  bool refine = true;  // the joint Ceres refinement; false keeps OpenCV's estimates
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale_px = 1.0;  // where the robust loss leaves the quadratic (pixels)
  // A view whose RMS exceeds reject_factor times the median view RMS is rejected and the
  // problem solved again (until no view is rejected); 0 turns rejection off.
  double reject_factor = 0.0;
  // Corner rejection, the Hampel identifier applied to the residuals: after a solve, the robust
  // per-coordinate standard deviation of the residuals is sigma = 1.4826 x the median of |r_x|
  // and |r_y| over every corner of the views in use, both cameras (1.4826 makes it the standard
  // deviation of Gaussian residuals); a corner whose x or y residual exceeds corner_reject_k x
  // sigma is left out of the next solve, in the camera where it is an outlier. Repeated, from
  // the current solution, until the set of rejected corners no longer changes (a corner whose
  // residual falls back below the threshold comes back); once they have settled, a view that has
  // lost more than half its corners in a camera is rejected whole. 0 turns it off; 3 is the usual
  // rule (Hampel's identifier; it rejects 0.54 % of corners whose residuals are Gaussian). With
  // reject_factor too, views are judged (on all their corners) each time the corners settle.
  double corner_reject_k = 0.0;
  int max_rejection_rounds = 30;  // solves of corner and view rejection together
  int min_views = 3;              // fewer usable views than this is an Error
  int max_iterations = 200;
  // The world frame of the 3x4 matrices: "" = the board frame of the first view used,
  // "camera" = the left (or only) camera's frame, otherwise the name of a view (its board).
  std::string world;

  // Refuses a non-finite or negative factor, k or scale, a corner_reject_k in (0, 1],
  // min_views < 3, max_iterations < 1, max_rejection_rounds < 1.
  Expected<void> Validate() const;
};

// One camera's intrinsics with their 1-sigma standard deviations.
struct CameraIntrinsics {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::vector<double> dist;     // 5 or 8 coefficients, OpenCV's order
  std::vector<double> sigma;    // fx fy cx cy, then one per coefficient of `dist`
  double rms_px = 0.0;          // over this camera's corners in the views used
  double rms_inliers_px = 0.0;  // over those corner rejection kept (= rms_px when off)
  // 1-sigma (worst direction) uncertainty of the projection at the image centre and its four
  // corners (top-left, top-right, bottom-left, bottom-right), in pixels, from the intrinsics'
  // covariance, for a direction fixed in the camera frame up to the camera rotation that best
  // absorbs the change of the intrinsics (docs/calibration.md).
  std::vector<double> projection_sigma_px;
};

// One view's fit: residuals (observed - projected, pixels) per corner, its RMS per camera.
struct ViewFit {
  std::string name;
  double rms_px = 0.0;  // both cameras together
  double rms_left_px = 0.0;
  double rms_right_px = 0.0;  // 0 for one camera
  bool rejected = false;
  Eigen::Matrix3d camera_from_board_R = Eigen::Matrix3d::Identity();  // left camera
  Eigen::Vector3d camera_from_board_t = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector2d> residual_left;
  std::vector<Eigen::Vector2d> residual_right;
  std::vector<cv::Point2f> corners_left;  // where each residual was measured
  std::vector<cv::Point2f> corners_right;
  // Corner rejection: per corner, true where it was left out of the solution as an outlier
  // (empty: none), and the counts. Always empty in a rejected view.
  std::vector<bool> outlier_left;
  std::vector<bool> outlier_right;
  int corners_rejected_left = 0;
  int corners_rejected_right = 0;
};

// A calibration of one camera (CalibrateCamera) or of a stereo pair (CalibrateStereo; then
// `left` is the first camera and `right` the second, otherwise `right` is unused).
struct Calibration {
  bool stereo = false;
  cv::Size image_size;
  Chessboard board;
  LensModel lens = LensModel::kFiveParameter;
  CameraIntrinsics left;
  CameraIntrinsics right;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // right_from_left rotation
  Eigen::Vector3d T = Eigen::Vector3d::Zero();      // right_from_left translation (metres)
  double baseline_m = 0.0;                          // |T|
  double baseline_sigma_m = 0.0;
  double rms_px = 0.0;             // all corners of the views used, both cameras (OpenCV's RMS)
  double rms_all_views_px = 0.0;   // the first solution, before any view or corner was rejected
  double epipolar_error_px = 0.0;  // mean point-to-epipolar-line distance, views used
  // Corner rejection (CalibrationOptions::corner_reject_k > 0); with it off, the inlier figures
  // equal the all-corner ones and the counts are 0.
  int corners_used = 0;                    // corner observations in the views used, both cameras
  int corners_rejected = 0;                // of those, left out as outliers
  double corner_sigma_px = 0.0;            // the robust sigma at the final solution
  double corner_threshold_px = 0.0;        // corner_reject_k x corner_sigma_px
  double rms_inliers_px = 0.0;             // over the corners not rejected (mrcal's RMS)
  double epipolar_error_inliers_px = 0.0;  // over the corner pairs kept in both cameras
  int rejection_rounds = 0;                // solves of the rejection loop
  bool rejection_settled = true;           // false: max_rejection_rounds ran out first
  std::vector<ViewFit> views;              // every view given, in order, the rejected ones marked
  std::vector<std::string> rejected;
  int iterations = 0;  // of the final refinement
  // Rectification (cv::stereoRectify, zero disparity at infinity, alpha = 0).
  Eigen::Matrix3d R1 = Eigen::Matrix3d::Identity(), R2 = Eigen::Matrix3d::Identity();
  Matrix34d P1 = Matrix34d::Zero(), P2 = Matrix34d::Zero();
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  // The paper's matrices, P = K [R | t] from the world frame, with K, R, t (and dist for the
  // five-parameter model) filled in.
  std::string world_frame;  // "board:NAME" or "camera"
  CameraModel left_camera;
  CameraModel right_camera;
};

// Calibrates one camera from its views (BoardView::left). Errors: options invalid, fewer than
// min_views views (also after rejection), corner counts that do not match the board, an
// unknown world view, a solution that does not converge to finite values.
Expected<Calibration> CalibrateCamera(const std::vector<BoardView>& views, cv::Size image_size,
                                      const Chessboard& board, const CalibrationOptions& options,
                                      const std::function<void(const std::string&)>& progress = {});

// Calibrates a stereo pair from views seen by both cameras; errors as CalibrateCamera.
Expected<Calibration> CalibrateStereo(const std::vector<BoardView>& views, cv::Size image_size,
                                      const Chessboard& board, const CalibrationOptions& options,
                                      const std::function<void(const std::string&)>& progress = {});

// The calibration as an OpenCV FileStorage YAML that cv::FileStorage reads: image_width,
// image_height, rms; one camera: K, D; stereo: K1, D1, K2, D2, R, T, E, F, R1, R2, P1, P2, Q,
// and the paper's P_left, P_right.
std::string OpenCvYaml(const Calibration& calibration);

// image_size and the cameras block of a stripe-scene/1 scene.yaml (P, K, dist, R, t per
// camera). Needs a stereo calibration with the five-parameter lens model (the scene format
// holds five coefficients).
Expected<std::string> SceneCamerasYaml(const Calibration& calibration);

// The same block for any two cameras of images `image_size`; `comment` becomes its first line
// ("# ...").
std::string SceneCamerasYaml(const CameraModel& left, const CameraModel& right, cv::Size image_size,
                             const std::string& comment);

}  // namespace stereo
