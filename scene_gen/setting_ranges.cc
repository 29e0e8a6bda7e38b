// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/setting_ranges.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>

#include "util/errors.h"
#include "util/random.h"

namespace nbv::scene_gen {
namespace {

// Salt of the draws, apart from every other stream the generator derives from a scene's seed.
constexpr uint64_t kSettingsStream = 0x5e771265ull;

std::string Where(const std::string& path, const YAML::Node& node, const std::string& key) {
  return path + ":" + std::to_string(node.Mark().line + 1) + ": " + key + ": ";
}

double Number(const YAML::Node& node, const std::string& where) {
  double value = 0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value))
    throw ConfigError(where + "expected a finite number, got '" +
                      (node.IsScalar() ? node.Scalar() : std::string("a list or mapping")) + "'");
  return value;
}

std::string FourDigits(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", value);
  return text;
}

}  // namespace

SettingRanges SettingRanges::Load(const std::string& path, const ParameterSet& parameters) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot read the ranges file");
  } catch (const YAML::Exception& error) {
    throw ConfigError(path + ":" + std::to_string(error.mark.line + 1) + ": " + error.msg);
  }
  if (!root.IsMap() || root.size() == 0)
    throw ConfigError(path + ": expected a mapping of generator parameters to ranges");
  const auto known = parameters.Values();
  SettingRanges out;
  for (const auto& item : root) {
    Range range;
    range.key = item.first.Scalar();
    const std::string where = Where(path, item.first, range.key);
    if (known.count(range.key) == 0)
      throw ConfigError(where + "not a generator parameter (see nbv_sim --print-config)");
    for (const Range& seen : out.ranges_) {
      if (seen.key == range.key) throw ConfigError(where + "given twice");
    }
    const YAML::Node& spec = item.second;
    if (!spec.IsMap() || spec.size() != 1)
      throw ConfigError(where +
                        "expected {uniform: [lo, hi]}, {integer: [lo, hi]} or {choice: [...]}");
    const auto entry = spec.begin();
    const std::string kind = entry->first.Scalar();
    const YAML::Node values = entry->second;
    if (!values.IsSequence() || values.size() == 0)
      throw ConfigError(where + kind + " needs a non-empty list");
    if (kind == "choice") {
      range.kind = Kind::kChoice;
      for (const YAML::Node& value : values) {
        if (!value.IsScalar()) throw ConfigError(where + "a choice must be a plain value");
        range.choices.push_back(value.Scalar());
      }
    } else if (kind == "uniform" || kind == "integer") {
      range.kind = kind == "uniform" ? Kind::kUniform : Kind::kInteger;
      if (values.size() != 2) throw ConfigError(where + kind + " needs [lo, hi]");
      std::vector<double> bounds;
      for (const YAML::Node& value : values) bounds.push_back(Number(value, where));
      range.low = bounds[0];
      range.high = bounds[1];
      if (range.low > range.high) throw ConfigError(where + "lo > hi");
      if (range.kind == Kind::kInteger &&
          (range.low != std::floor(range.low) || range.high != std::floor(range.high) ||
           std::abs(range.low) > 1e9 || std::abs(range.high) > 1e9))
        throw ConfigError(where + "integer bounds must be whole numbers within +-1e9");
    } else {
      throw ConfigError(where + "unknown range kind '" + kind + "' (uniform, integer or choice)");
    }
    out.ranges_.push_back(std::move(range));
  }
  return out;
}

std::vector<std::string> SettingRanges::Draw(uint64_t seed) const {
  std::vector<std::string> assignments;
  for (const Range& range : ranges_) {
    Rng rng(DeriveSeed(DeriveSeed(seed, kSettingsStream), HashString(range.key)));
    const double u = rng.Uniform();
    std::string value;
    switch (range.kind) {
      case Kind::kUniform:
        value = FourDigits(range.low + u * (range.high - range.low));
        break;
      case Kind::kInteger: {
        const double count = range.high - range.low + 1;
        value = std::to_string(static_cast<int64_t>(range.low + std::floor(u * count)));
        break;
      }
      case Kind::kChoice:
        value = range.choices[static_cast<size_t>(u * range.choices.size()) % range.choices.size()];
        break;
    }
    assignments.push_back(range.key + "=" + value);
  }
  return assignments;
}

}  // namespace nbv::scene_gen
