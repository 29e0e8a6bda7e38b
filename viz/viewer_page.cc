// SPDX-License-Identifier: Apache-2.0
#include "viz/viewer_page.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "util/atomic_file.h"
#include "util/check.h"
#include "util/errors.h"
#include "util/random.h"
#include "viz/png.h"
#include "viz/viewer_assets.h"

namespace nbv::viz {
namespace {

using nlohmann::json;

std::string Base64(const void* data, size_t size) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (size_t i = 0; i < size; i += 3) {
    const uint32_t chunk = (uint32_t{bytes[i]} << 16) |
                           (i + 1 < size ? uint32_t{bytes[i + 1]} << 8 : 0) |
                           (i + 2 < size ? uint32_t{bytes[i + 2]} : 0);
    out += kAlphabet[(chunk >> 18) & 63];
    out += kAlphabet[(chunk >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(chunk >> 6) & 63] : '=';
    out += i + 2 < size ? kAlphabet[chunk & 63] : '=';
  }
  return out;
}

// The page decodes with Float32Array / Uint32Array views, which read the host's byte order: every
// platform a browser runs on here is little-endian, as this writer's.
static_assert(sizeof(float) == 4, "float32 arrays");

void CheckFinite(double value, const std::string& what) {
  if (!std::isfinite(value)) throw ConfigError("viewer data: " + what + " is not finite");
}

std::string Float32Base64(const std::vector<float>& values, const std::string& what) {
  for (const float v : values) CheckFinite(v, what);
  return Base64(values.data(), values.size() * sizeof(float));
}

std::string PointsBase64(const std::vector<Eigen::Vector3f>& points, const std::string& what) {
  std::vector<float> flat;
  flat.reserve(points.size() * 3);
  for (const Eigen::Vector3f& p : points) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
  return Float32Base64(flat, what);
}

json Pose(const geometry::Rigid3d& pose, const std::string& what) {
  const std::array<double, 16> m = pose.ToRowMajor4x4();
  for (const double v : m) CheckFinite(v, what);
  return json(std::vector<double>(m.begin(), m.end()));
}

json Number(double value, const std::string& what) {
  CheckFinite(value, what);
  return value;
}

// The depth map as a PNG data URL: valid depths over their own [min, max] in OpenCV's turbo map,
// invalid pixels black; the range goes beside it.
json DepthImage(const std::vector<float>& depth, int width, int height, const std::string& what) {
  if (static_cast<int64_t>(depth.size()) != int64_t{width} * height)
    throw ConfigError("viewer data: " + what + " has " + std::to_string(depth.size()) +
                      " pixels, the camera " + std::to_string(width) + "x" +
                      std::to_string(height));
  float lo = std::numeric_limits<float>::max(), hi = 0;
  for (const float d : depth) {
    CheckFinite(d, what);
    if (d > 0) lo = std::min(lo, d), hi = std::max(hi, d);
  }
  if (hi <= 0) return json{{"min_m", 0}, {"max_m", 0}, {"png", ""}};
  // Valid depths map to levels 1..255, so level 0 marks the pixels that are blacked out.
  cv::Mat gray(height, width, CV_8UC1);
  const float span = std::max(hi - lo, 1e-6f);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const float d = depth[static_cast<size_t>(v) * width + u];
      gray.at<uint8_t>(v, u) =
          d > 0 ? static_cast<uint8_t>(1 + std::lround(254.0f * (d - lo) / span)) : 0;
    }
  }
  cv::Mat colour;
  cv::applyColorMap(gray, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar::all(0), gray == 0);
  const std::string png = EncodePng(colour, "viewer data: " + what);
  return json{{"min_m", lo},
              {"max_m", hi},
              {"png", "data:image/png;base64," + Base64(png.data(), png.size())}};
}

json CandidateJson(const ViewerCandidate& c, const ViewerData& data) {
  const std::string what = "candidate " + std::to_string(c.shell_index);
  json out = {{"shell_index", c.shell_index},
              {"T_world_cam", Pose(c.T_world_cam, what + " pose")},
              {"kept", c.kept},
              {"rejection", c.rejection}};
  if (!c.kept) return out;
  out["kept_index"] = c.kept_index;
  out["valid"] = c.valid;
  out["status"] = c.status;
  out["rri"] = Number(c.rri, what + " rri");
  out["accuracy"] = Number(c.accuracy, what + " accuracy");
  out["completeness"] = Number(c.completeness, what + " completeness");
  out["chamfer"] = Number(c.chamfer, what + " chamfer");
  out["num_points"] = c.num_points;
  out["hit_ratio"] = Number(c.hit_ratio, what + " hit_ratio");
  if (c.vin_expected_score) {
    out["vin_expected_score"] = Number(*c.vin_expected_score, what + " VIN score");
    out["vin_rri"] = Number(c.vin_rri.value_or(0), what + " VIN RRI");
    json probabilities = json::array();
    for (const double p : c.vin_probabilities) probabilities.push_back(Number(p, what + " VIN p"));
    out["vin_probabilities"] = probabilities;
  }
  if (!c.depth.empty())
    out["depth"] = DepthImage(c.depth, data.image_width, data.image_height, what + " depth");
  if (!c.entity_rri.empty()) {
    if (c.entity_rri.size() != data.entities.size())
      throw ConfigError("viewer data: " + what + " has " + std::to_string(c.entity_rri.size()) +
                        " entity RRIs for " + std::to_string(data.entities.size()) + " entities");
    json rri = json::array();
    for (const std::optional<double>& value : c.entity_rri)
      rri.push_back(value ? Number(*value, what + " entity RRI") : json(nullptr));
    out["entity_rri"] = rri;
  }
  return out;
}

json EntityJson(const ViewerEntity& e) {
  const std::string what = "entity " + std::to_string(e.uid);
  json low = json::array(), high = json::array();
  for (int k = 0; k < 3; ++k) {
    low.push_back(Number(e.box_min[k], what + " box"));
    high.push_back(Number(e.box_max[k], what + " box"));
  }
  return {{"uid", e.uid},
          {"class", e.class_name},
          {"status", e.status},
          {"T_world_object", Pose(e.T_world_object, what + " pose")},
          {"min", low},
          {"max", high}};
}

json EpisodeJson(const ViewerEpisode& episode) {
  json steps = json::array();
  for (const ViewerStep& s : episode.steps) {
    const std::string what = episode.policy + " step " + std::to_string(s.step);
    json step = {{"step", s.step},
                 {"T_world_rig", Pose(s.T_world_rig, what + " rig")},
                 {"rri", Number(s.rri, what + " rri")},
                 {"accuracy", Number(s.accuracy, what + " accuracy")},
                 {"completeness", Number(s.completeness, what + " completeness")},
                 {"chamfer", Number(s.chamfer, what + " chamfer")},
                 {"fscore", Number(s.fscore, what + " fscore")},
                 {"reconstruction_points", s.reconstruction_points},
                 {"added_points", PointsBase64(s.added_points, what + " points")}};
    if (s.T_world_cam) step["T_world_cam"] = Pose(*s.T_world_cam, what + " view");
    if (!s.way_back.empty()) {
      json way_back = json::array();
      for (const Eigen::Vector3d& p : s.way_back) {
        way_back.push_back({Number(p.x(), what + " way back"),
                            Number(p.y(), what + " way back"),
                            Number(p.z(), what + " way back")});
      }
      step["way_back"] = way_back;
    }
    steps.push_back(step);
  }
  return {{"policy", episode.policy}, {"ended_early", episode.ended_early}, {"steps", steps}};
}

std::string ScriptFile(const std::string& path) {
  try {
    return ReadFile(path);
  } catch (const std::exception&) {
    throw ConfigError("three.js not found: " + path +
                      " (install Debian's libjs-three, or pass its folder as the three.js dir)");
  }
}

// An inlined script must not end its own <script> element early.
std::string InlineScript(const std::string& source) {
  std::string out = "<script>";
  size_t from = 0;
  for (size_t at; (at = source.find("</script", from)) != std::string::npos; from = at + 2) {
    out += source.substr(from, at - from) + "<\\/";
  }
  return out + source.substr(from) + "</script>\n";
}

std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A file name as a relative URL: anything but [A-Za-z0-9._-] percent-encoded.
std::string UrlPath(const std::string& name) {
  static const char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (const char c : name) {
    const auto byte = static_cast<unsigned char>(c);
    if (std::isalnum(byte) || c == '.' || c == '_' || c == '-') {
      out += c;
    } else {
      out += '%';
      out += kHex[byte >> 4];
      out += kHex[byte & 15];
    }
  }
  return out;
}

// Every page of a folder writes the shared scripts: only a change (another build) rewrites them.
void WriteIfChanged(const std::filesystem::path& path, const std::string& content) {
  std::error_code error;
  if (std::filesystem::file_size(path, error) == content.size() && !error &&
      ReadFile(path.string()) == content) {
    return;
  }
  WriteFileAtomically(path.string(), content);
}

std::string Replace(std::string text, const std::string& placeholder, const std::string& value) {
  const size_t at = text.find(placeholder);
  NBV_CHECK(at != std::string::npos) << "viewer template lacks " << placeholder;
  return text.replace(at, placeholder.size(), value);
}

}  // namespace

bool ViewerPageOptions::Check(std::string* error) const {
  if (three_dir.empty()) {
    *error = "viewer: no three.js folder (libjs-three's /usr/share/javascript/three)";
    return false;
  }
  return true;
}

std::string DefaultThreeDir() { return NBV_THREE_JS_DIR; }

std::vector<Eigen::Vector3f> ThinPoints(const std::vector<Eigen::Vector3f>& points,
                                        size_t max_points) {
  if (max_points == 0) return {};
  if (points.size() <= max_points) return points;
  // One point from each window of `stride`, at an offset that varies from window to window: a
  // fixed offset would draw a capture's row-major pixels as stripes.
  const size_t stride = (points.size() + max_points - 1) / max_points;
  std::vector<Eigen::Vector3f> thinned;
  thinned.reserve(max_points);
  Rng rng(points.size());
  for (size_t first = 0; first < points.size(); first += stride) {
    const size_t index = first + static_cast<size_t>(rng.UniformInt(stride));
    if (index < points.size()) thinned.push_back(points[index]);
  }
  return thinned;
}

std::string ViewerDataScript(const ViewerData& data) {
  if (data.points.size() != data.inv_dist_std.size())
    throw ConfigError("viewer data: " + std::to_string(data.points.size()) + " points but " +
                      std::to_string(data.inv_dist_std.size()) + " inv_dist_std values");
  std::vector<uint32_t> indices;
  indices.reserve(data.mesh.faces.size() * 3);
  for (const auto& face : data.mesh.faces) {
    for (const uint32_t v : face) {
      if (v >= data.mesh.vertices.size())
        throw ConfigError("viewer data: mesh face index " + std::to_string(v) + " out of range");
      indices.push_back(v);
    }
  }
  json rig = json::array();
  for (const geometry::Rigid3d& pose : data.T_world_rig) rig.push_back(Pose(pose, "rig pose"));
  json candidates = json::array();
  for (const ViewerCandidate& c : data.candidates) candidates.push_back(CandidateJson(c, data));
  json episodes = json::array();
  for (const ViewerEpisode& e : data.episodes) episodes.push_back(EpisodeJson(e));
  json out = {{"title", data.title},
              {"scene_id", data.scene_id},
              {"snippet_index", data.snippet_index},
              {"mesh",
               {{"positions", PointsBase64(data.mesh.vertices, "mesh vertex")},
                {"indices", Base64(indices.data(), indices.size() * sizeof(uint32_t))}}},
              {"points",
               {{"positions", PointsBase64(data.points, "point")},
                {"inv_dist_std", Float32Base64(data.inv_dist_std, "inv_dist_std")}}},
              {"T_world_rig", rig},
              {"camera",
               {{"width", data.image_width},
                {"height", data.image_height},
                {"fx", Number(data.fx, "fx")},
                {"fy", Number(data.fy, "fy")},
                {"cx", Number(data.cx, "cx")},
                {"cy", Number(data.cy, "cy")}}},
              {"candidates", candidates},
              {"vin_model", data.vin_model},
              {"vin_pick", data.vin_pick},
              {"episodes", episodes}};
  if (!data.entities.empty()) {
    json entities = json::array();
    for (const ViewerEntity& e : data.entities) entities.push_back(EntityJson(e));
    out["entities"] = entities;
  }
  if (data.chamfer_before) {
    out["before"] = {
        {"accuracy", Number(data.accuracy_before.value_or(0), "accuracy before")},
        {"completeness", Number(data.completeness_before.value_or(0), "completeness before")},
        {"chamfer", Number(*data.chamfer_before, "chamfer before")}};
  }
  return "window.NBV_DATA = " + out.dump() + ";\n";
}

void WriteViewerPage(const std::string& html_path,
                     const ViewerData& data,
                     const ViewerPageOptions& options) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  const std::string three = ScriptFile(options.three_dir + "/build/three.min.js");
  const std::string controls =
      ScriptFile(options.three_dir + "/examples/js/controls/OrbitControls.js");
  const std::string data_script = ViewerDataScript(data);
  const std::filesystem::path page(html_path);
  const std::filesystem::path folder = page.parent_path().empty() ? "." : page.parent_path();
  std::filesystem::create_directories(folder);

  std::string html = Replace(ViewerHtmlTemplate(), "NBV_TITLE", EscapeHtml(data.title));
  if (options.single_file) {
    html = Replace(html, "<!--NBV_STYLE-->", "<style>\n" + std::string(ViewerCss()) + "</style>");
    html = Replace(html,
                   "<!--NBV_SCRIPTS-->",
                   InlineScript(three) + InlineScript(controls) + InlineScript(data_script) +
                       InlineScript(ViewerJs()));
  } else {
    // Shared by every page in the folder.
    const std::filesystem::path shared = folder / "nbv_viewer";
    std::filesystem::create_directories(shared);
    WriteIfChanged(shared / "three.min.js", three);
    WriteIfChanged(shared / "OrbitControls.js", controls);
    WriteIfChanged(shared / "viewer.js", ViewerJs());
    WriteIfChanged(shared / "viewer.css", ViewerCss());
    const std::string data_file = page.stem().string() + ".data.js";
    WriteFileAtomically((folder / data_file).string(), data_script);
    html = Replace(
        html, "<!--NBV_STYLE-->", "<link rel=\"stylesheet\" href=\"nbv_viewer/viewer.css\">");
    html = Replace(html,
                   "<!--NBV_SCRIPTS-->",
                   "<script src=\"nbv_viewer/three.min.js\"></script>\n"
                   "<script src=\"nbv_viewer/OrbitControls.js\"></script>\n"
                   "<script src=\"" +
                       UrlPath(data_file) +
                       "\"></script>\n"
                       "<script src=\"nbv_viewer/viewer.js\"></script>\n");
  }
  WriteFileAtomically(html_path, html);
}

}  // namespace nbv::viz
