// Apple EgoDex episodes (HDF5 with the episode's MP4 beside it).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>

#include "replay/log/hdf5_handle.h"
#include "replay/log/importer_common.h"
#include "replay/log/isolated_read.h"
#include "retarget/keypoint_angles.h"

namespace egotwin::replay::importers {

namespace fs = std::filesystem;
using twin::HandSide;

namespace {

constexpr double kEgoDexRate = 30.0;       // Hz, EgoDex's video and pose rate
constexpr double kRigidTolerance = 1e-3;   // on |RᵀR - I| and the last row of a 4x4 (float32 data)
constexpr hssize_t kMaxAttributeValues = 4096;  // longer attributes are not metadata

std::string shapeText(const std::vector<hsize_t>& dims) {
  std::string s = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? ", " : "") + std::to_string(dims[i]);
  return s + (dims.size() == 1 ? ",)" : ")");
}

// The shortest text that reads back to the stored value: float32 attributes
// (annotator_version) as floats, so 0.1f is "0.1", not 0.100000001.
std::string shortestNumber(double v, bool single) {
  char buf[40];
  const auto r = single ? std::to_chars(buf, buf + sizeof buf, static_cast<float>(v))
                        : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A string as JSON text; bytes that are not UTF-8 (files say nothing of
// their encoding) replaced, not thrown on.
std::string jsonText(const std::string& s) {
  return nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// One attribute's values as JSON texts ("\"text\"", "3", "true"); false for
// a kind that is neither strings, numbers nor booleans.
bool attributeValues(hid_t attr, hid_t type, std::size_t n, std::vector<std::string>& out) {
  switch (H5Tget_class(type)) {
    case H5T_STRING: {
      Hdf5Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_cset(memory.get(), H5Tget_cset(type));
      if (H5Tis_variable_str(type) > 0) {
        H5Tset_size(memory.get(), H5T_VARIABLE);
        std::vector<char*> text(n, nullptr);
        if (H5Aread(attr, memory.get(), text.data()) < 0) return false;
        // HDF5's strings freed before anything that may throw.
        std::vector<std::string> copies;
        for (char* s : text) {
          copies.emplace_back(s ? s : "");
          H5free_memory(s);
        }
        for (const std::string& c : copies) out.push_back(jsonText(c));
      } else {
        const std::size_t size = H5Tget_size(type);
        H5Tset_size(memory.get(), size);
        H5Tset_strpad(memory.get(), H5T_STR_NULLPAD);
        std::vector<char> text(size * n);
        if (H5Aread(attr, memory.get(), text.data()) < 0) return false;
        for (std::size_t i = 0; i < n; ++i) {
          const char* s = text.data() + i * size;
          out.push_back(jsonText(std::string(s, strnlen(s, size))));
        }
      }
      return true;
    }
    case H5T_INTEGER: {
      std::vector<long long> v(n);
      if (H5Aread(attr, H5T_NATIVE_LLONG, v.data()) < 0) return false;
      for (long long x : v) out.push_back(std::to_string(x));
      return true;
    }
    case H5T_FLOAT: {
      std::vector<double> v(n);
      if (H5Aread(attr, H5T_NATIVE_DOUBLE, v.data()) < 0) return false;
      for (double x : v) out.push_back(std::isfinite(x) ? shortestNumber(x, H5Tget_size(type) == 4) : "null");
      return true;
    }
    case H5T_ENUM: {
      // h5py writes a bool as an enum {FALSE, TRUE}; other enums by member name.
      Hdf5Handle memory(H5Tget_native_type(type, H5T_DIR_ASCEND), H5Tclose);
      const std::size_t size = H5Tget_size(memory.get());
      std::vector<unsigned char> raw(size * n);
      if (!memory.valid() || H5Aread(attr, memory.get(), raw.data()) < 0) return false;
      for (std::size_t i = 0; i < n; ++i) {
        char name[256];
        if (H5Tenum_nameof(memory.get(), raw.data() + i * size, name, sizeof name) < 0) return false;
        const std::string low = lower(name);
        out.push_back(low == "true" || low == "false" ? low : jsonText(name));
      }
      return true;
    }
    default:
      return false;
  }
}

// A scalar attribute as its text (a string unquoted), a 1-D one as a JSON
// array; nullopt for any other kind or shape. Never throws (it runs inside
// an HDF5 iteration callback).
std::optional<std::string> attributeText(hid_t loc, const char* name) noexcept {
  try {
    Hdf5Handle attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) return std::nullopt;
    Hdf5Handle type(H5Aget_type(attr.get()), H5Tclose);
    Hdf5Handle space(H5Aget_space(attr.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    const hssize_t points = H5Sget_simple_extent_npoints(space.get());
    if (rank < 0 || rank > 1 || points < 0 || points > kMaxAttributeValues) return std::nullopt;
    if (points == 0) return rank == 1 ? std::optional<std::string>("[]") : std::optional<std::string>("");
    std::vector<std::string> values;
    if (!attributeValues(attr.get(), type.get(), static_cast<std::size_t>(points), values)) return std::nullopt;
    if (rank == 1) {
      std::string list = "[";
      for (std::size_t i = 0; i < values.size(); ++i) list += (i ? ", " : "") + values[i];
      return list + "]";
    }
    if (values[0].front() == '"') return nlohmann::json::parse(values[0]).get<std::string>();
    return values[0];
  } catch (...) {
    return std::nullopt;
  }
}

struct RootAttributes {
  std::map<std::string, std::string> values;  // name -> text
  std::vector<std::string> skipped;           // names of attributes of a kind not kept
};

herr_t collectAttribute(hid_t loc, const char* name, const H5A_info_t*, void* out) noexcept {
  try {
    auto& attrs = *static_cast<RootAttributes*>(out);
    if (auto text = attributeText(loc, name))
      attrs.values[name] = std::move(*text);
    else
      attrs.skipped.push_back(name);
  } catch (...) {
    return -1;
  }
  return 0;
}

// An HDF5 file opened read-only; errors name the file and the object.
class H5File {
 public:
  explicit H5File(const std::string& path) : path_(path), file_(open(path), H5Fclose) {}

  const std::string& path() const { return path_; }

  // Whether an absolute object path ("/transforms/camera") exists.
  bool exists(const std::string& object) const {
    for (std::size_t at = object.find('/', 1);; at = object.find('/', at + 1)) {
      if (H5Lexists(file_.get(), object.substr(0, at).c_str(), H5P_DEFAULT) <= 0) return false;
      if (at == std::string::npos) return true;
    }
  }

  // A numeric dataset, any type converted to double, in C (row-major) order.
  std::vector<double> read(const std::string& dataset, std::vector<hsize_t>& dims) const {
    Hdf5Handle ds(H5Dopen2(file_.get(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.valid()) fail(dataset + " is missing or not a dataset");
    Hdf5Handle type(H5Dget_type(ds.get()), H5Tclose);
    const H5T_class_t kind = H5Tget_class(type.get());
    if (kind != H5T_FLOAT && kind != H5T_INTEGER) fail(dataset + " does not hold numbers");
    Hdf5Handle space(H5Dget_space(ds.get()), H5Sclose);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) fail(dataset + ": unreadable shape");
    dims.assign(static_cast<std::size_t>(rank), 0);
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    // The shape is the file's word: before anything is allocated for it, it
    // must fit in what the file could hold uncompressed (64 times its size:
    // gzip on poses gains far less), or 256 MiB of doubles where that is less.
    std::error_code ec;
    const double file_bytes = static_cast<double>(std::filesystem::file_size(path_, ec));
    double n_claimed = 1;
    for (hsize_t d : dims) n_claimed *= static_cast<double>(d);
    if (n_claimed * sizeof(double) > std::max(64 * file_bytes, 256.0 * (1 << 20)))
      fail(dataset + ": its shape claims " + std::to_string(static_cast<long long>(std::min(n_claimed, 9e18))) +
           " values, more than the file can hold");
    std::size_t n = 1;
    for (hsize_t d : dims) n *= static_cast<std::size_t>(d);
    std::vector<double> values(n);
    if (n > 0 && H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
      fail(dataset + ": cannot be read");
    return values;
  }

  // Every attribute of the root group: text where it can be, else named.
  RootAttributes rootAttributes() const {
    RootAttributes attrs;
    hsize_t index = 0;
    if (H5Aiterate2(file_.get(), H5_INDEX_NAME, H5_ITER_INC, &index, collectAttribute, &attrs) < 0)
      fail("the root group's attributes cannot be read");
    return attrs;
  }

  [[noreturn]] void fail(const std::string& what) const { throw LogError(path_, 0, what); }

 private:
  static hid_t open(const std::string& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw LogError(path, 0, "no such file");
    const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0) throw LogError(path, 0, "cannot be opened as an HDF5 file");
    return id;
  }

  std::string path_;
  Hdf5Handle file_;
};

// ------------------------------------------------------------- EgoDex ----

// ARKit's hand skeleton names for the 21 keypoints, HaMeR order: the wrist
// ("Hand"); thumb Knuckle (CMC), IntermediateBase (MCP), IntermediateTip
// (IP), Tip; per finger Knuckle (MCP), IntermediateBase (PIP),
// IntermediateTip (DIP), Tip. The four FingerMetacarpal joints are dropped.
std::array<std::string, 21> egodexJoints(HandSide side) {
  const std::string s = twin::toString(side);
  std::array<std::string, 21> names;
  names[0] = s + "Hand";
  const char* parts[] = {"Knuckle", "IntermediateBase", "IntermediateTip", "Tip"};
  for (int k = 0; k < 4; ++k) names[1 + k] = s + "Thumb" + parts[k];
  const char* fingers[] = {"Index", "Middle", "Ring", "Little"};
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 4; ++k) names[twin::fingerKeypoint(f, k)] = s + fingers[f] + "Finger" + parts[k];
  return names;
}

// A pose per frame; nullopt where the file holds non-finite values.
using PoseTrack = std::vector<std::optional<Eigen::Isometry3d>>;

// /transforms/<name>: (N, 4, 4) homogeneous transforms (m), row-major, the
// translation in the last column. Each finite one must be rigid.
PoseTrack readTransforms(const H5File& h5, const std::string& dataset, long frames) {
  std::vector<hsize_t> dims;
  const std::vector<double> m = h5.read(dataset, dims);
  if (dims.size() != 3 || dims[1] != 4 || dims[2] != 4)
    h5.fail(dataset + " has shape " + shapeText(dims) + " where (N, 4, 4) was expected");
  if (frames >= 0 && dims[0] != static_cast<hsize_t>(frames))
    h5.fail(dataset + " has " + std::to_string(dims[0]) + " frames where /transforms/camera has " +
            std::to_string(frames));
  PoseTrack track(dims[0]);
  for (std::size_t i = 0; i < track.size(); ++i) {
    const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> M(m.data() + 16 * i);
    if (!M.allFinite()) continue;
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    const double off_rigid = std::max((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
                                      (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff());
    if (off_rigid > kRigidTolerance || R.determinant() < 0)
      h5.fail(dataset + " frame " + std::to_string(i) + " is not a rigid transform");
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();  // float32 -> exactly orthonormal
    X.translation() = M.topRightCorner<3, 1>();
    track[i] = X;
  }
  return track;
}

// "egodex.<name>", the name's characters outside [A-Za-z0-9_.-] (which a
// native CSV's metadata key may not hold) made '_'.
std::string attributeKey(const std::string& name) {
  std::string key = "egodex.";
  for (char c : name) key += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' ? c : '_';
  return key;
}

// The task text: EgoDex's reversible tasks carry two descriptions and
// which_llm_description ("1" or "2") says which one this episode performs;
// older episodes have only description, and every one its task's name.
std::string egodexTask(const std::map<std::string, std::string>& attrs) {
  const auto get = [&](const std::string& key) {
    const auto it = attrs.find(key);
    return it == attrs.end() ? std::string() : it->second;
  };
  const bool second = get("which_llm_description") == "2";
  for (const char* key : {"llm_description", "description"}) {
    const std::string other = get(std::string(key) + "2");
    if (second && !other.empty()) return other;
    if (!get(key).empty()) return get(key);
  }
  return get("task");
}

// Per keypoint and frame, /confidences/<joint> (0-1; a non-finite value
// counts as 0); 1 where the file has none for the joint.
using JointConfidences = std::array<std::vector<double>, 21>;

JointConfidences readConfidences(const H5File& h5, HandSide side, long frames, const Warnings& warn) {
  JointConfidences c;
  for (auto& v : c) v.assign(static_cast<std::size_t>(frames), 1.0);
  if (!h5.exists("/confidences")) return c;
  std::vector<std::string> absent;
  const auto joints = egodexJoints(side);
  for (int k = 0; k < 21; ++k) {
    const std::string dataset = "/confidences/" + joints[k];
    if (!h5.exists(dataset)) {
      absent.push_back(dataset);
      continue;
    }
    std::vector<hsize_t> dims;
    const std::vector<double> v = h5.read(dataset, dims);
    if (dims.empty() || dims.size() > 2 || dims[0] != static_cast<hsize_t>(frames) || v.size() != dims[0])
      h5.fail(dataset + " has shape " + shapeText(dims) + " where (" + std::to_string(frames) + ",) was expected");
    for (std::size_t i = 0; i < v.size(); ++i) c[k][i] = std::isfinite(v[i]) ? v[i] : 0.0;
  }
  if (!absent.empty()) warn.add(std::string(twin::toString(side)) + " hand: no confidence in " + listNames(absent));
  return c;
}

// What one hand's frames came to.
struct HandCounts {
  std::size_t samples = 0;
  std::size_t gaps = 0;             // frames with a non-finite joint: skipped
  std::size_t untracked_wrist = 0;  // frames whose wrist joint is below the threshold: skipped
  std::size_t untracked_yet = 0;    // frames with a keypoint not yet confident once: skipped
  std::size_t no_palm = 0;          // frames whose keypoints give no wrist frame: no controller sample
  std::size_t behind = 0;           // frames with the wrist not in front of the camera
  std::size_t low = 0;              // frames with any keypoint below the threshold
  std::array<std::size_t, 21> held{};  // per keypoint, frames it held its last confident position
};

// One hand's keypoints and grip poses into the log. A keypoint below
// `min_confidence` holds its last confident position in the ARKit wrist
// joint's frame (rigid with the hand, whatever its axes), so it moves with
// the hand but does not steer the hand's shape.
HandCounts importHand(const H5File& h5, HandSide side, const PoseTrack& X_ArkitHeadset, double rate,
                      double min_confidence, const Warnings& warn, TeleopLog& log) {
  const auto joints = egodexJoints(side);
  std::vector<PoseTrack> tracks;
  for (const std::string& joint : joints)
    tracks.push_back(readTransforms(h5, "/transforms/" + joint, static_cast<long>(X_ArkitHeadset.size())));
  const JointConfidences confidence = readConfidences(h5, side, static_cast<long>(X_ArkitHeadset.size()), warn);
  std::array<std::optional<Eigen::Vector3d>, 21> last;  // m, in the wrist joint's frame
  HandCounts n;
  for (std::size_t i = 0; i < X_ArkitHeadset.size(); ++i) {
    if (!X_ArkitHeadset[i]) continue;
    if (!std::all_of(tracks.begin(), tracks.end(), [&](const PoseTrack& tr) { return tr[i].has_value(); })) {
      ++n.gaps;
      continue;
    }
    double lowest = 1;
    for (int k = 0; k < 21; ++k) lowest = std::min(lowest, confidence[k][i]);
    if (lowest < min_confidence) ++n.low;
    if (confidence[0][i] < min_confidence) {
      ++n.untracked_wrist;
      continue;
    }
    const Eigen::Isometry3d& X_ArkitJoint = *tracks[0][i];  // the ARKit wrist joint
    const Eigen::Isometry3d X_JointArkit = X_ArkitJoint.inverse(Eigen::Isometry);
    const Eigen::Isometry3d X_HeadsetArkit = X_ArkitHeadset[i]->inverse(Eigen::Isometry);
    KeypointSample sample;
    sample.t = static_cast<double>(i) / rate;  // s
    sample.confidence = lowest;
    bool complete = true;
    for (int k = 0; k < 21; ++k) {
      Eigen::Vector3d p_Arkit = tracks[k][i]->translation();  // m
      if (k == 0 || confidence[k][i] >= min_confidence) {
        last[k] = X_JointArkit * p_Arkit;
      } else if (last[k]) {
        p_Arkit = X_ArkitJoint * *last[k];
        ++n.held[k];
      } else {
        complete = false;
      }
      sample.points[k] = X_HeadsetArkit * p_Arkit;  // m, in the headset frame
    }
    if (!complete) {
      ++n.untracked_yet;
      continue;
    }
    log.keypointsOf(side).push_back(sample);
    ++n.samples;
    if (sample.points[0].z() >= 0) ++n.behind;  // OpenXR view axes: forward is -Z
    if (const auto grip = retarget::gripFromKeypoints(sample.points, side))
      log.controllerOf(side).push_back(poseSample(sample.t, *grip));
    else
      ++n.no_palm;
  }
  return n;
}

// The counts as warnings, and the held keypoints in the metadata.
void reportHand(HandSide side, const HandCounts& n, std::size_t frames, double min_confidence, const Warnings& warn,
                TeleopLog& log) {
  const std::string hand = std::string(twin::toString(side)) + " hand: ";
  const std::string threshold = number(min_confidence);
  const auto joints = egodexJoints(side);
  std::size_t held = 0;
  std::vector<std::string> which;
  for (int k = 0; k < 21; ++k)
    if (n.held[k]) {
      held += n.held[k];
      which.push_back(joints[k] + " " + std::to_string(n.held[k]));
    }
  log.meta.extra["import.held_keypoints." + std::string(twin::toString(side))] = std::to_string(held);
  if (n.gaps) warn.add(hand + std::to_string(n.gaps) + " frame(s) with non-finite joints (skipped)");
  if (n.low)
    warn.add(hand + std::to_string(n.low) + " of " + std::to_string(frames) +
             " frames have a keypoint confidence below " + threshold);
  if (held)
    warn.add(hand + std::to_string(held) + " keypoint value(s) below confidence " + threshold +
             " held their last confident position (" + listNames(which) + ")");
  if (n.untracked_wrist)
    warn.add(hand + std::to_string(n.untracked_wrist) + " frame(s) with the wrist below confidence " + threshold +
             " (skipped: the hand and arm hold)");
  if (n.untracked_yet)
    warn.add(hand + std::to_string(n.untracked_yet) + " frame(s) before every keypoint was once confident (skipped)");
  if (n.no_palm)
    warn.add(hand + std::to_string(n.no_palm) + " frame(s) whose keypoints give no wrist frame (no controller pose)");
  // Hands work in front of the face: a wrist behind the camera in most
  // frames means /transforms/camera does not have the axes assumed.
  if (n.behind)
    warn.add(hand + "the wrist is behind the head camera (z <= 0 in its OpenCV axes) in " +
             std::to_string(n.behind) + " of " + std::to_string(n.samples) + " frames" +
             (2 * n.behind > n.samples ? "; /transforms/camera may not have OpenCV's axes (x right, y down, z forward)"
                                       : ""));
}

void stateEgoDexAssumptions(TeleopLog& log, double rate, double min_confidence) {
  stateAssumption(log, "frames",
                  "/transforms/* are poses in the ARKit world (y up, m); /transforms/camera is the head camera with "
                  "OpenCV axes (x right, y down, z forward); keypoints and controllers are given in the headset "
                  "frame: the camera turned half a turn about x into OpenXR view axes (+Y up, -Z forward)");
  stateAssumption(log, "units", "metres; /camera/intrinsic in pixels of the episode's MP4");
  stateAssumption(log, "time", "frame / " + number(rate) + " Hz, from frame 0 (EgoDex stores no timestamps)");
  stateAssumption(log, "conventions",
                  "21 of ARKit's 25 hand joints in HaMeR order (the four metacarpals dropped)");
  stateAssumption(log, "controller",
                  "the OpenXR grip pose rebuilt from each frame's keypoints (wrist, index, middle and little "
                  "knuckles; retarget::gripFromKeypoints): the ARKit wrist joint's own axes are not used");
  stateAssumption(log, "confidence",
                  "a keypoint below " + number(min_confidence) +
                      " holds its last confident position relative to the wrist joint; a frame whose wrist is "
                      "below it is skipped");
}

// The root attributes as "egodex.<name>" metadata, the task text from them.
void recordAttributes(const H5File& h5, TeleopLog& log, const Warnings& warn) {
  const RootAttributes attrs = h5.rootAttributes();
  for (const auto& [name, text] : attrs.values) {
    std::string key = attributeKey(name);
    for (int k = 2; log.meta.extra.count(key); ++k) key = attributeKey(name) + "_" + std::to_string(k);
    log.meta.extra[key] = text;
  }
  if (!attrs.skipped.empty())
    warn.add("root attribute(s) " + listNames(attrs.skipped) +
             " not kept: neither strings, numbers nor booleans, or not scalars or lists");
  log.task = egodexTask(attrs.values);
}

void recordIntrinsics(const H5File& h5, TeleopLog& log, const Warnings& warn) {
  if (!h5.exists("/camera/intrinsic")) {
    warn.add("no /camera/intrinsic");
    return;
  }
  std::vector<hsize_t> dims;
  const std::vector<double> K = h5.read("/camera/intrinsic", dims);  // px
  if (dims.size() != 2 || dims[0] != 3 || dims[1] != 3) {
    warn.add("/camera/intrinsic has shape " + shapeText(dims) + " where (3, 3) was expected; ignored");
    return;
  }
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({K[3 * r], K[3 * r + 1], K[3 * r + 2]});
  log.meta.extra["camera_intrinsic"] = rows.dump();
}

}  // namespace

// An Apple EgoDex episode (HDF5, 30 Hz). Arkit, the recording's world, is
// ARKit's: y up, fixed where the session started, metres.
// /transforms/camera is X_ArkitCamera, the head camera in it, with OpenCV's
// axes (x right, y down, z forward: joints taken into it by its inverse and
// projected with /camera/intrinsic land on the hands in the episode's MP4).
// The log's headset frame is the camera turned half a turn about its x
// axis, which gives OpenXR's view axes (+X right, +Y up, -Z forward):
//   keypoints   p_Headset = R_HeadsetCamera X_ArkitCamera⁻¹ p_Arkit,
//               R_HeadsetCamera = diag(1, -1, -1)
//   controller  the grip pose rebuilt from those keypoints
//   headset     X_ArkitHeadset = X_ArkitCamera R_CameraHeadset (Arkit is
//               y up like an OpenXR stage space)
namespace {

TeleopLog importEgoDexHere(const std::string& path, const ImportOptions& options, const Warnings& warn) {
  const Hdf5ErrorsSilenced quiet;  // the importer reports failures itself
  const H5File h5(path);
  std::vector<std::string> missing;
  if (!h5.exists("/transforms/camera")) missing.push_back("/transforms/camera");
  for (HandSide side : kBothSides)
    for (const std::string& joint : egodexJoints(side))
      if (!h5.exists("/transforms/" + joint)) missing.push_back("/transforms/" + joint);
  if (!missing.empty()) h5.fail("not an EgoDex episode: missing dataset(s) " + listNames(missing));
  if (options.side)
    warn.add(std::string("--side ") + twin::toString(*options.side) + " is ignored: an EgoDex episode holds both hands");

  PoseTrack X_ArkitHeadset = readTransforms(h5, "/transforms/camera", -1);  // X_ArkitCamera until turned
  const std::size_t frames = X_ArkitHeadset.size();
  if (frames == 0) h5.fail("/transforms/camera holds no frames");
  const Eigen::Matrix3d R_CameraHeadset = Eigen::Vector3d(1, -1, -1).asDiagonal();
  for (auto& X : X_ArkitHeadset)
    if (X) X->linear() = X->linear() * R_CameraHeadset;
  const double rate = options.fps > 0 ? options.fps : kEgoDexRate;  // Hz

  TeleopLog log;
  log.file = path;
  log.meta.source = "egodex";
  log.meta.keypoint_frame = "headset";
  log.meta.xr_convention = "openxr";
  log.meta.length_units = "m";
  recordAttributes(h5, log, warn);
  log.meta.extra["rate_hz"] = number(rate);
  log.meta.extra["import.min_confidence"] = number(options.min_confidence);
  stateEgoDexAssumptions(log, rate, options.min_confidence);
  recordIntrinsics(h5, log, warn);

  // EgoDex keeps each episode's video beside it (<n>.hdf5, <n>.mp4): the
  // human view of the paired data (replay/dataset/render_job.h, HumanVideo).
  const fs::path video = fs::path(path).replace_extension(".mp4");
  if (fs::exists(video)) log.meta.extra["video"] = fs::absolute(video).lexically_normal().string();

  if (!h5.exists("/confidences")) warn.add("no /confidences: every keypoint confidence is taken as 1");

  std::size_t camera_gaps = 0;
  for (std::size_t i = 0; i < frames; ++i)
    if (X_ArkitHeadset[i])
      log.headset.push_back(poseSample(static_cast<double>(i) / rate, *X_ArkitHeadset[i]));
    else
      ++camera_gaps;
  if (camera_gaps)
    warn.add("/transforms/camera: " + std::to_string(camera_gaps) + " of " + std::to_string(frames) +
             " frames are not finite; both hands are skipped there");

  for (HandSide side : kBothSides) {
    const HandCounts n = importHand(h5, side, X_ArkitHeadset, rate, options.min_confidence, warn, log);
    reportHand(side, n, frames, options.min_confidence, warn, log);
  }
  return log;
}

}  // namespace

TeleopLog importEgoDex(const std::string& path, const ImportOptions& options, const Warnings& warn) {
  if (!(options.reader_timeout_s >= 0))
    throw std::invalid_argument("ImportOptions::reader_timeout_s must be >= 0, got " + number(options.reader_timeout_s));
  return readIsolated(path, options.reader_timeout_s, warn,
                      [&](const Warnings& w) { return importEgoDexHere(path, options, w); });
}

}  // namespace egotwin::replay::importers
