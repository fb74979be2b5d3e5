#include "replay/dataset/feature_stats.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

// The arithmetic below mirrors NumPy's, operation by operation and in the
// same precision, so that its roundings match LeRobot's (this file is built
// with -ffp-contract=off: a fused multiply-add would round differently).
// Facts from lerobot src/lerobot/datasets/compute_stats.py at v0.3.3 and
// v0.6.1 and from NumPy 2.2 (_core/_methods.py, function_base.py linspace,
// histogram's searchsorted, the pairwise sum of its add.reduce).

namespace egotwin::replay {

using nlohmann::json;

namespace {

constexpr std::size_t kNumpyBuffer = 8192;  // NumPy's reduction buffer: one pairwise sum per 8192 values
constexpr int kQuantileBins = 5000;         // RunningQuantileStats' num_quantile_bins
constexpr std::array<double, 5> kQuantiles{0.01, 0.10, 0.50, 0.90, 0.99};
constexpr std::array<const char*, 5> kQuantileKeys{"q01", "q10", "q50", "q90", "q99"};

// NumPy's pairwise summation (8 accumulators up to 128 values, halves above).
template <class T>
T pairwiseSum(const T* a, std::size_t n) {
  if (n < 8) {
    T r = 0;
    for (std::size_t i = 0; i < n; ++i) r = r + a[i];
    return r;
  }
  if (n <= 128) {
    T r[8];
    for (int j = 0; j < 8; ++j) r[j] = a[j];
    std::size_t i = 8;
    for (; i < n - n % 8; i += 8)
      for (int j = 0; j < 8; ++j) r[j] = r[j] + a[i + j];
    T res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) res = res + a[i];
    return res;
  }
  std::size_t n2 = n / 2;
  n2 -= n2 % 8;
  return pairwiseSum(a, n2) + pairwiseSum(a + n2, n - n2);
}

// add.reduce over axis 0: along a lone axis NumPy sums each buffer pairwise;
// with other axes beside it (a (N, D) array, D > 1) it adds row after row.
template <class T>
T numpySum(const std::vector<T>& x, bool lone_axis) {
  T acc = 0;
  if (!lone_axis) {
    for (T v : x) acc = acc + v;
    return acc;
  }
  for (std::size_t i = 0; i < x.size(); i += kNumpyBuffer)
    acc = acc + pairwiseSum(x.data() + i, std::min(kNumpyBuffer, x.size() - i));
  return acc;
}

// np.mean's division: the sum divided by an intp count in float64, then
// cast back to the sum's type.
template <class T>
T numpyMean(T sum, std::size_t n) {
  return static_cast<T>(static_cast<double>(sum) / static_cast<double>(n));
}

// np.linspace(start, stop, 5001) computed in T, as NumPy does for T scalars.
template <class T>
std::vector<T> histogramEdges(T start, T stop) {
  std::vector<T> e(kQuantileBins + 1);
  const T delta = stop - start;
  const T step = delta / T(kQuantileBins);
  for (int k = 0; k <= kQuantileBins; ++k) {
    T y = T(k);
    if (step != 0) {
      y = y * step;
    } else {
      y = y / T(kQuantileBins);
      y = y * delta;
    }
    e[k] = y + start;
  }
  e[kQuantileBins] = stop;
  return e;
}

// np.histogram's bin for x over explicit edges ([e_k, e_k+1), the last bin
// closed); -1 outside the edges.
template <class T>
int histogramBin(const std::vector<T>& e, T x) {
  if (x < e.front() || x > e.back()) return -1;
  return int(std::upper_bound(e.begin(), e.end() - 1, x) - e.begin()) - 1;
}

// _compute_single_quantile on cumulative counts.
template <class T>
double histogramQuantile(const std::vector<double>& cumsum, const std::vector<T>& e, double target) {
  const std::size_t idx = std::lower_bound(cumsum.begin(), cumsum.end(), target) - cumsum.begin();
  if (idx == 0) return e.front();
  if (idx >= cumsum.size()) return e.back();
  const double before = cumsum[idx - 1], in_bin = cumsum[idx] - before;
  if (in_bin == 0) return e[idx];
  const double fraction = (target - before) / in_bin;
  return double(e[idx]) + fraction * double(T(e[idx + 1] - e[idx]));
}

// The five quantiles of `counts` (per bin) over `total` values, appended
// to `out` (one value each).
template <class T>
void appendQuantiles(const std::vector<double>& counts, const std::vector<T>& e, double total, double scale,
                     FeatureStatistics& out) {
  std::vector<double> cumsum(counts.size());
  double run = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) cumsum[i] = run += counts[i];
  for (std::size_t q = 0; q < kQuantiles.size(); ++q) {
    StatValue& s = out.stats[kQuantileKeys[q]];
    s.type = StatType::kFloat64;
    s.values.push_back(histogramQuantile(cumsum, e, kQuantiles[q] * total) / scale);
  }
}

std::size_t product(const std::vector<std::size_t>& shape) {
  std::size_t n = 1;
  for (std::size_t d : shape) n *= d;
  return n;
}

// v0.3.3's get_feature_stats in T (float for float32 columns, double
// otherwise): np.min, np.max, np.mean, np.std over axis 0.
template <class T>
void statsV21(const std::vector<double>& values, std::size_t width, StatType type, FeatureStatistics& out) {
  const std::size_t n = values.size() / width;
  const bool lone = width == 1;
  const StatType moment = type == StatType::kFloat32 ? StatType::kFloat32 : StatType::kFloat64;
  for (const char* k : {"min", "max"}) out.stats[k].type = type;
  for (const char* k : {"mean", "std"}) out.stats[k].type = moment;
  std::vector<T> col(n);
  for (std::size_t j = 0; j < width; ++j) {
    for (std::size_t i = 0; i < n; ++i) col[i] = static_cast<T>(values[i * width + j]);
    const T mean = numpyMean(numpySum(col, lone), n);
    std::vector<T> dev(n);
    for (std::size_t i = 0; i < n; ++i) dev[i] = (col[i] - mean) * (col[i] - mean);
    const T var = numpyMean(numpySum(dev, lone), n);
    out.stats["min"].values.push_back(*std::min_element(col.begin(), col.end()));
    out.stats["max"].values.push_back(*std::max_element(col.begin(), col.end()));
    out.stats["mean"].values.push_back(mean);
    out.stats["std"].values.push_back(std::sqrt(var));
  }
}

// v0.6.1's RunningQuantileStats after its single update, in T: mean and
// mean of squares, std = sqrt(max(0, E[x^2] - E[x]^2)), histogram quantiles.
template <class T>
void statsV30(const std::vector<double>& values, std::size_t width, FeatureStatistics& out) {
  const std::size_t rows = values.size() / width;
  const bool lone = width == 1;
  const StatType type = std::is_same<T, float>::value ? StatType::kFloat32 : StatType::kFloat64;
  for (const char* k : {"min", "max", "mean", "std"}) out.stats[k].type = type;
  std::vector<T> col(rows), sq(rows);
  for (std::size_t j = 0; j < width; ++j) {
    for (std::size_t i = 0; i < rows; ++i) {
      col[i] = static_cast<T>(values[i * width + j]);
      sq[i] = col[i] * col[i];
    }
    const T lo = *std::min_element(col.begin(), col.end()), hi = *std::max_element(col.begin(), col.end());
    const T mean = numpyMean(numpySum(col, lone), rows), mean_sq = numpyMean(numpySum(sq, lone), rows);
    const T var = mean_sq - mean * mean;
    out.stats["min"].values.push_back(lo);
    out.stats["max"].values.push_back(hi);
    out.stats["mean"].values.push_back(mean);
    out.stats["std"].values.push_back(std::sqrt(std::max(T(0), var)));
    const std::vector<T> e = histogramEdges<T>(lo - T(1e-10), hi + T(1e-10));
    std::vector<double> counts(kQuantileBins, 0.0);
    for (T x : col)
      if (const int b = histogramBin(e, x); b >= 0) counts[b] += 1;
    appendQuantiles(counts, e, double(rows), 1.0, out);
  }
}

json shaped(const StatValue& s, const std::vector<std::size_t>& shape, std::size_t dim, std::size_t& at) {
  if (dim == shape.size()) {
    const double v = s.values.at(at++);
    return s.type == StatType::kInt64 ? json(static_cast<std::int64_t>(v)) : json(v);
  }
  json a = json::array();
  for (std::size_t i = 0; i < shape[dim]; ++i) a.push_back(shaped(s, shape, dim + 1, at));
  return a;
}

// Flattens nested arrays; the shape from the first element at each depth.
void flatten(const json& j, std::size_t dim, std::vector<std::size_t>& shape, StatValue& s, const std::string& where) {
  if (j.is_number()) {
    if (!j.is_number_integer()) s.type = StatType::kFloat64;
    s.values.push_back(j.get<double>());
    return;
  }
  if (!j.is_array() || j.empty()) throw std::runtime_error(where + ": expected a number or a non-empty array");
  if (dim == shape.size()) shape.push_back(j.size());
  if (shape[dim] != j.size()) throw std::runtime_error(where + ": rows of different lengths");
  for (const auto& e : j) flatten(e, dim + 1, shape, s, where);
}

StatType promoted(StatType a, StatType b) { return a == b ? a : StatType::kFloat64; }

double asType(double v, StatType t) { return t == StatType::kFloat32 ? double(float(v)) : v; }

}  // namespace

json FeatureStatistics::toJson() const {
  json j;
  for (const auto& [name, s] : stats) {
    std::size_t at = 0;
    j[name] = shaped(s, shape, 0, at);
  }
  j["count"] = {count};
  return j;
}

FeatureStatistics FeatureStatistics::fromJson(const json& j, const std::string& where) {
  FeatureStatistics f;
  if (!j.is_object() || !j.contains("count") || !j["count"].is_array() || j["count"].size() != 1 ||
      !j["count"][0].is_number_integer())
    throw std::runtime_error(where + ": expected an object with \"count\": [n]");
  f.count = j["count"][0].get<std::int64_t>();
  for (const auto& [name, v] : j.items()) {
    if (name == "count") continue;
    std::vector<std::size_t> shape;
    StatValue s;
    s.type = StatType::kInt64;
    flatten(v, 0, shape, s, where + "/" + name);
    if (f.stats.empty()) f.shape = shape;
    if (shape != f.shape) throw std::runtime_error(where + "/" + name + ": a shape unlike the other statistics'");
    f.stats[name] = std::move(s);
  }
  return f;
}

FeatureColumn::FeatureColumn(StatType type, std::vector<std::size_t> shape)
    : type_(type), shape_(std::move(shape)), width_(product(shape_)) {
  if (width_ == 0) throw std::invalid_argument("FeatureColumn: a shape with no values");
}

void FeatureColumn::add(const float* v) { values_.insert(values_.end(), v, v + width_); }

void FeatureColumn::add(double v) {
  if (width_ != 1) throw std::invalid_argument("FeatureColumn: a scalar added to a column of vectors");
  values_.push_back(type_ == StatType::kFloat32 ? double(float(v)) : v);
}

FeatureStatistics FeatureColumn::compute(LeRobotStatsVersion version) const {
  if (values_.empty()) throw std::logic_error("FeatureColumn: statistics of an empty episode");
  return version == LeRobotStatsVersion::kV21 ? computeV21() : computeV30();
}

FeatureStatistics FeatureColumn::computeV21() const {
  FeatureStatistics out;
  out.shape = shape_.empty() ? std::vector<std::size_t>{1} : shape_;
  out.count = std::int64_t(frames());
  if (type_ == StatType::kFloat32)
    statsV21<float>(values_, width_, type_, out);
  else
    statsV21<double>(values_, width_, type_, out);
  return out;
}

// v0.6.1 folds every axis but the last into rows (a (2, 32) feature's
// statistics are (32,), over 2N rows); with fewer than 2 rows it falls back
// to v0.3.3's statistics with each quantile set to the mean.
FeatureStatistics FeatureColumn::computeV30() const {
  const std::size_t last = shape_.empty() ? 1 : shape_.back();
  if (values_.size() / last < 2) {
    FeatureStatistics out = computeV21();
    for (const char* q : kQuantileKeys) out.stats[q] = out.stats["mean"];
    return out;
  }
  FeatureStatistics out;
  out.shape = {last};
  out.count = std::int64_t(frames());
  if (type_ == StatType::kFloat32)
    statsV30<float>(values_, last, out);
  else
    statsV30<double>(values_, last, out);  // int64 promoted to float64, as result_type(int64, float32)
  return out;
}

std::size_t leRobotImageSampleCount(std::size_t length) {
  const std::size_t lo = std::min<std::size_t>(length, 100);
  const auto grown = static_cast<std::size_t>(std::pow(double(length), 0.75));
  return std::max(lo, std::min<std::size_t>(grown, 10000));
}

std::vector<std::size_t> leRobotImageSampleIndices(std::size_t length) {
  const std::size_t num = leRobotImageSampleCount(length);
  std::vector<std::size_t> picks(num);
  if (num == 0) return picks;
  // np.round(np.linspace(0, length - 1, num)): float64 steps, ties to even.
  const double delta = double(length) - 1.0;
  const double step = num > 1 ? delta / double(num - 1) : 0.0;
  for (std::size_t i = 0; i < num; ++i) {
    const double y = num > 1 ? double(i) * step : double(i) * delta;
    picks[i] = static_cast<std::size_t>(std::nearbyint(y));
  }
  if (num > 1) picks.back() = length - 1;
  return picks;
}

int leRobotImageStride(int width, int height) {
  if (std::max(width, height) < 300) return 1;
  return width > height ? width / 150 : height / 150;
}

ImageColumn::ImageColumn(std::size_t length) : picks_(leRobotImageSampleIndices(length)) {}

void ImageColumn::add(std::size_t k, const render::Image& im) {
  if (next_ < picks_.size() && k > picks_[next_])
    throw std::logic_error("ImageColumn: sampled frame " + std::to_string(picks_[next_]) + " never came");
  if (!wants(k)) return;
  if (next_ == 0) {
    width_ = im.width;
    height_ = im.height;
  } else if (im.width != width_ || im.height != height_) {
    throw std::invalid_argument("ImageColumn: frame " + std::to_string(k) + " is " + std::to_string(im.width) + "x" +
                                std::to_string(im.height) + ", earlier frames " + std::to_string(width_) + "x" +
                                std::to_string(height_));
  }
  if (im.data.size() != std::size_t(im.width) * im.height * 3)
    throw std::invalid_argument("ImageColumn: frame " + std::to_string(k) + " is not packed RGB");
  const int stride = leRobotImageStride(width_, height_);
  for (int y = 0; y < height_; y += stride)
    for (int x = 0; x < width_; x += stride) {
      const std::uint8_t* p = &im.data[(std::size_t(y) * width_ + x) * 3];
      for (int c = 0; c < 3; ++c) {
        sum32_[c] = sum32_[c] + float(p[c]);
        sumsq32_[c] = sumsq32_[c] + float(int(p[c]) * p[c]);
        ++histogram_[c][p[c]];
      }
      ++pixels_;
    }
  ++next_;
}

FeatureStatistics ImageColumn::compute(LeRobotStatsVersion version) const {
  if (next_ != picks_.size() || pixels_ < 2)
    throw std::logic_error("ImageColumn: " + std::to_string(next_) + " of " + std::to_string(picks_.size()) +
                           " sampled frames came (at least 2 pixels needed)");
  FeatureStatistics out;
  out.shape = {3, 1, 1};
  out.count = std::int64_t(picks_.size());
  const bool v21 = version == LeRobotStatsVersion::kV21;
  for (const char* k : {"min", "max", "mean", "std"}) out.stats[k].type = v21 ? StatType::kFloat64 : StatType::kFloat32;
  for (int c = 0; c < 3; ++c) {
    const auto& h = histogram_[c];
    int lo = 0, hi = 255;
    while (h[lo] == 0) ++lo;
    while (h[hi] == 0) --hi;
    if (v21) {  // uint8 reduced in float64 (np.mean, np.std), then / 255.0
      double sum = 0, dev = 0;
      for (int v = 0; v < 256; ++v) sum += double(h[v]) * v;
      const double mean = sum / double(pixels_);
      for (int v = 0; v < 256; ++v) dev += double(h[v]) * ((v - mean) * (v - mean));
      out.stats["min"].values.push_back(lo / 255.0);
      out.stats["max"].values.push_back(hi / 255.0);
      out.stats["mean"].values.push_back(mean / 255.0);
      out.stats["std"].values.push_back(std::sqrt(dev / double(pixels_)) / 255.0);
      continue;
    }
    // float32 throughout, then / 255.0 in float32; quantiles in float64.
    const float mean = numpyMean(sum32_[c], pixels_), mean_sq = numpyMean(sumsq32_[c], pixels_);
    const float var = mean_sq - mean * mean;
    out.stats["min"].values.push_back(float(lo) / 255.0f);
    out.stats["max"].values.push_back(float(hi) / 255.0f);
    out.stats["mean"].values.push_back(mean / 255.0f);
    out.stats["std"].values.push_back(std::sqrt(std::max(0.0f, var)) / 255.0f);
    const std::vector<float> e = histogramEdges<float>(float(lo) - float(1e-10), float(hi) + float(1e-10));
    std::vector<double> counts(kQuantileBins, 0.0);
    for (int v = lo; v <= hi; ++v)
      if (const int b = histogramBin(e, float(v)); b >= 0) counts[b] += double(h[v]);
    appendQuantiles(counts, e, double(pixels_), 255.0, out);
  }
  return out;
}

// aggregate_feature_stats, in its dtypes: float32 statistics times int64
// counts become float64; std squared in the std's own dtype.
FeatureStatistics aggregateStats(const std::vector<FeatureStatistics>& parts) {
  if (parts.empty()) throw std::invalid_argument("aggregateStats: no statistics to aggregate");
  const FeatureStatistics& first = parts.front();
  const std::size_t n = product(first.shape);
  for (const auto& p : parts)
    for (const char* k : {"min", "max", "mean", "std"})
      if (p.shape != first.shape || !p.stats.count(k) || p.stats.at(k).values.size() != n)
        throw std::invalid_argument(std::string("aggregateStats: parts whose '") + k + "' differ in shape");
  FeatureStatistics out;
  out.shape = first.shape;
  for (const auto& p : parts) out.count += p.count;
  const double total = double(out.count);
  const bool lone = parts.size() > 1 && n == 1;
  // Sum over the parts of f(part, j), as np.sum(axis=0) adds them.
  auto over = [&](std::size_t j, const std::function<double(const FeatureStatistics&, std::size_t)>& f) {
    std::vector<double> terms;
    for (const auto& p : parts) terms.push_back(f(p, j));
    return numpySum(terms, lone);
  };
  StatValue mean{StatType::kFloat64, {}}, sd{StatType::kFloat64, {}}, lo{first.stats.at("min").type, {}},
      hi{first.stats.at("max").type, {}};
  for (const auto& p : parts) {
    lo.type = promoted(lo.type, p.stats.at("min").type);
    hi.type = promoted(hi.type, p.stats.at("max").type);
  }
  for (std::size_t j = 0; j < n; ++j) {
    const double m = over(j, [](const FeatureStatistics& p, std::size_t i) {
                       return p.stats.at("mean").values[i] * double(p.count);
                     }) / total;
    const double var = over(j, [m](const FeatureStatistics& p, std::size_t i) {
                         const StatValue& s = p.stats.at("std");
                         const double d = p.stats.at("mean").values[i] - m;
                         return (asType(s.values[i] * s.values[i], s.type) + d * d) * double(p.count);
                       }) / total;
    mean.values.push_back(m);
    sd.values.push_back(std::sqrt(var));
    double a = INFINITY, b = -INFINITY;
    for (const auto& p : parts) {
      a = std::min(a, p.stats.at("min").values[j]);
      b = std::max(b, p.stats.at("max").values[j]);
    }
    lo.values.push_back(a);
    hi.values.push_back(b);
  }
  out.stats = {{"min", lo}, {"max", hi}, {"mean", mean}, {"std", sd}};
  for (const char* q : kQuantileKeys) {
    const bool everywhere = std::all_of(parts.begin(), parts.end(), [&](const FeatureStatistics& p) {
      return p.stats.count(q) && p.stats.at(q).values.size() == n;
    });
    if (!everywhere) continue;
    StatValue s{StatType::kFloat64, {}};
    for (std::size_t j = 0; j < n; ++j)
      s.values.push_back(over(j, [q](const FeatureStatistics& p, std::size_t i) {
                           return p.stats.at(q).values[i] * double(p.count);
                         }) / total);
    out.stats[q] = std::move(s);
  }
  return out;
}

FeatureStatistics foldEpisodeStats(const std::vector<FeatureStatistics>& episodes) {
  if (episodes.empty()) throw std::invalid_argument("foldEpisodeStats: no episodes");
  FeatureStatistics running = episodes.front();
  for (std::size_t e = 1; e < episodes.size(); ++e) running = aggregateStats({running, episodes[e]});
  return running;
}

nlohmann::json aggregateStatsJson(const std::vector<nlohmann::json>& parts, bool fold) {
  std::map<std::string, std::vector<FeatureStatistics>> by_feature;
  for (const auto& part : parts)
    for (const auto& [feature, stats] : part.items())
      by_feature[feature].push_back(FeatureStatistics::fromJson(stats, "statistics of '" + feature + "'"));
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [feature, list] : by_feature)
    out[feature] = (fold ? foldEpisodeStats(list) : aggregateStats(list)).toJson();
  return out;
}

}  // namespace egotwin::replay
