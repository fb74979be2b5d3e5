#include "render/image.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>

namespace egotwin::render {

const char* toString(DepthConvention convention) {
  return convention == DepthConvention::kRay ? "ray" : "optical_axis";
}

cv::Mat toMat(const Image& image) {
  if (image.channels != 3) throw std::invalid_argument("toMat: only 3-channel RGB images");
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat toMat(const DepthImage& depth) {
  return cv::Mat(depth.height, depth.width, CV_32FC1, const_cast<float*>(depth.data.data())).clone();
}

cv::Mat toMat(const SegmentationImage& segmentation) {
  return cv::Mat(segmentation.height, segmentation.width, CV_16UC1,
                 const_cast<std::uint16_t*>(segmentation.data.data()))
      .clone();
}

namespace {

void write(const std::string& path, const cv::Mat& mat) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, mat);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write the image: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write the image (does the folder exist?)");
}

}  // namespace

void writePng(const std::string& path, const Image& image) { write(path, toMat(image)); }

std::string encodeJpeg(const Image& image, int quality) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".jpg", toMat(image), bytes, {cv::IMWRITE_JPEG_QUALITY, quality}))
    throw std::runtime_error("cannot encode a " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                             " image as JPEG");
  return std::string(bytes.begin(), bytes.end());
}

void writeDepthPng(const std::string& path, const DepthImage& depth) {
  cv::Mat mm(depth.height, depth.width, CV_16UC1);
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const float d = depth.data[static_cast<std::size_t>(v) * depth.width + u];
      const double value = std::isfinite(d) && d > 0 ? std::round(d * 1000.0) : 0.0;
      mm.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::min(value, 65535.0));
    }
  write(path, mm);
}

void writeSegmentationPng(const std::string& path, const SegmentationImage& segmentation) {
  write(path, toMat(segmentation));
}

void writeCameraFile(const std::string& path, const twin::CameraDesc& camera, DepthConvention convention) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write the camera file: " + e.what());
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot write the camera file");
  const bool fisheye = camera.model == twin::CameraModel::kFisheye;
  cv::Mat K = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  std::vector<double> d = camera.distortion;
  d.resize(fisheye ? 4 : 5, 0.0);
  const double fov = fisheye ? camera.fov_deg : 2 * std::atan2(camera.width / 2.0, camera.fx) * 180 / M_PI;
  fs << "camera_name" << camera.name;
  fs << "model" << (fisheye ? "fisheye" : "pinhole");
  fs << "width" << camera.width << "height" << camera.height;
  fs << "camera_matrix" << K;
  fs << "distortion_coefficients" << cv::Mat(1, static_cast<int>(d.size()), CV_64F, d.data());
  fs << "fov" << fov;
  fs << "depth_convention" << toString(convention);
  fs << "depth_unit_png" << "mm";
  fs.release();
}

}  // namespace egotwin::render
