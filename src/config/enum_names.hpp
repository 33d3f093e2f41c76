// The file's spelling of every enumerated setting, in one place, so that parsing, printing and
// the "is not one of" messages cannot disagree.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "ugvwatch/config/config.hpp"

namespace ugvwatch::config::detail {

template <class E>
struct EnumNames;

// The camera module spells its enums itself, since its backends name them in their messages.
template <>
struct EnumNames<CameraBackend> {
  static constexpr auto& entries = camera::backend_kind_names;
};

template <>
struct EnumNames<PixelFormat> {
  static constexpr auto& entries = camera::pixel_format_names;
};

template <>
struct EnumNames<LaserFeatureSet> {
  static constexpr std::array<std::pair<LaserFeatureSet, std::string_view>, 4> entries{{
      {LaserFeatureSet::basis, "basis"},
      {LaserFeatureSet::basis_dist, "basis_dist"},
      {LaserFeatureSet::proposed, "proposed"},
      {LaserFeatureSet::proposed_context, "proposed_context"},
  }};
};

template <>
struct EnumNames<RoiMethod> {
  static constexpr std::array<std::pair<RoiMethod, std::string_view>, 2> entries{{
      {RoiMethod::fixed, "fixed"},
      {RoiMethod::adaptive, "adaptive"},
  }};
};

template <>
struct EnumNames<FusionRule> {
  static constexpr std::array<std::pair<FusionRule, std::string_view>, 3> entries{{
      {FusionRule::max, "max"},
      {FusionRule::mean, "mean"},
      {FusionRule::bayes, "bayes"},
  }};
};

template <>
struct EnumNames<ShedPolicy> {
  static constexpr std::array<std::pair<ShedPolicy, std::string_view>, 3> entries{{
      {ShedPolicy::drop_oldest, "drop_oldest"},
      {ShedPolicy::drop_newest, "drop_newest"},
      {ShedPolicy::laser_only, "laser_only"},
  }};
};

template <class E>
constexpr std::string_view enum_name(E value) {
  for (const auto& [candidate, name] : EnumNames<E>::entries)
    if (candidate == value) return name;
  return "?";
}

template <class E>
constexpr std::optional<E> enum_from_name(std::string_view name) {
  for (const auto& [candidate, candidate_name] : EnumNames<E>::entries)
    if (candidate_name == name) return candidate;
  return std::nullopt;
}

// `"max", "mean", "bayes"`.
template <class E>
std::string enum_name_list() {
  std::string list;
  for (const auto& entry : EnumNames<E>::entries) {
    if (!list.empty()) list += ", ";
    list += '"';
    list += entry.second;
    list += '"';
  }
  return list;
}

}  // namespace ugvwatch::config::detail
