// Rendered images as plain values, and their files: PNG via OpenCV's
// imgcodecs, the camera file in OpenCV's FileStorage YAML.
//
// Ports: in  what render::Renderer read back (or any RGB / depth / id image);
//        out cv::Mat views, PNG files (8-bit RGB, 16-bit depth in mm, 16-bit
//            segment ids), camera files beside them.
// Called by the render command, the dataset writers and the tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "twin/robot_description.h"

namespace cv {
class Mat;
}

namespace egotwin::render {

// Row-major, top row first, pixel (u, v) at index v * width + u.
struct Image {
  int width = 0, height = 0;
  int channels = 3;                // 3: RGB
  std::vector<std::uint8_t> data;  // width * height * channels
};

// What a depth value measures: the pinhole's z along the optical axis, or the
// fisheye's distance along the pixel's ray from the optical centre.
enum class DepthConvention { kOpticalAxis, kRay };
const char* toString(DepthConvention convention);  // "optical_axis", "ray"

struct DepthImage {
  int width = 0, height = 0;
  DepthConvention convention = DepthConvention::kOpticalAxis;
  std::vector<float> data;  // m; 0 where nothing was hit or outside the field of view
};

struct SegmentationImage {
  int width = 0, height = 0;
  std::vector<std::uint16_t> data;  // Scene segment ids; 0: background or outside the view
};

// Deep copies: RGB becomes a CV_8UC3 in OpenCV's BGR order; depth CV_32FC1
// (m); segmentation CV_16UC1.
cv::Mat toMat(const Image& image);
cv::Mat toMat(const DepthImage& depth);
cv::Mat toMat(const SegmentationImage& segmentation);

// The colour image as JPEG bytes (quality 1-100), as cameras stream them;
// throws std::runtime_error when OpenCV cannot encode it.
std::string encodeJpeg(const Image& image, int quality = 90);

// PNG writers; each throws std::runtime_error naming the path on failure.
void writePng(const std::string& path, const Image& image);
// 16-bit, millimetres (rounded, saturated at 65535); 0 stays "no depth".
void writeDepthPng(const std::string& path, const DepthImage& depth);
// 16-bit segment ids as they are.
void writeSegmentationPng(const std::string& path, const SegmentationImage& segmentation);

// OpenCV FileStorage YAML: camera_name, model ("pinhole" or "fisheye"),
// width, height, camera_matrix (3x3), distortion_coefficients (1xN: k1 k2 p1
// p2 k3 for the pinhole, k1..k4 for the fisheye), fov (deg: the fisheye's
// lens field of view, the pinhole's horizontal one), depth_convention,
// depth_unit_png ("mm": the 16-bit depth PNGs; DepthImage holds m).
void writeCameraFile(const std::string& path, const twin::CameraDesc& camera,
                     DepthConvention convention);

}  // namespace egotwin::render
