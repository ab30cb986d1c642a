#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "core/payload.h"
#include "core/qr_symbol.h"
#include "renderer/scene_yaml_sections.h"

namespace fs = std::filesystem;

namespace yardstick::scene_yaml {

QrSpec ParseQrSpec(YamlMapReader& r, const QrSpec& fallback) {
  QrSpec spec = fallback;
  spec.version = r.Int("version", fallback.version);
  if (spec.version < kQrMinVersion || spec.version > kQrMaxVersion)
    r.Fail(r.Get("version"), r.Field("version"), std::to_string(spec.version), "a QR version must lie in 1-40");
  const std::string level = r.String("ec_level", QrEcLevelName(fallback.ec_level));
  const std::optional<QrEcLevel> parsed = ParseQrEcLevel(level);
  if (!parsed) r.Fail(r.Get("ec_level"), r.Field("ec_level"), "'" + level + "'", "expected one of L, M, Q, H");
  spec.ec_level = *parsed;
  return spec;
}

void CheckPayloadFits(YamlMapReader& r, const std::string& payload, const QrSpec& spec) {
  try {
    EncodeQrSymbol(payload, spec);
  } catch (const InputError& e) {
    r.Fail(r.Get("version"), r.Field("version"), std::to_string(spec.version), e.what());
  }
}

// Ground codes: the payload is built from the pose, and the pose is the payload's (position
// in whole millimetres, yaw in whole degrees), so what the code says is exactly true.
MarkerSpec ParseGroundCode(YamlMapReader& g, size_t index) {
  GroundPayload payload;
  payload.id = g.String("code_id", std::to_string(index));
  const Eigen::Vector3d position = g.Vec<3>("position", Eigen::Vector3d::Zero());
  // Ranges checked in metres before rounding to the payload's integers, which would overflow
  // (and then be reported against another field).
  const double max_abs_m = kMaxAbsCoordinateMm / 1000.0;
  for (int axis = 0; axis < 3; ++axis) {
    if (!(std::abs(position[axis]) <= max_abs_m)) {
      g.Fail(g.Get("position"), g.Field("position") + "[" + std::to_string(axis) + "]", YamlNumberText(position[axis]),
             "a ground code's position must lie within +-" + YamlNumberText(max_abs_m) + " m (its payload's range)");
    }
  }
  payload.x_mm = std::llround(position.x() * 1000.0);
  payload.y_mm = std::llround(position.y() * 1000.0);
  payload.z_mm = std::llround(position.z() * 1000.0);
  const double yaw = g.Double("yaw_deg", 0.0);
  if (!(std::abs(yaw) <= 1e6))
    g.Fail(g.Get("yaw_deg"), g.Field("yaw_deg"), YamlNumberText(yaw), "must lie within +-1e6 degrees");
  payload.yaw_deg = static_cast<int>(((std::lround(yaw) % 360) + 360) % 360);
  const double side = g.Positive("side_m", 0.2);
  if (!(side >= 0.0005 && side < 9.9995)) {
    g.Fail(g.Get("side_m"), g.Field("side_m"), YamlNumberText(side),
           "a ground code's side must round to 1-9999 mm (its payload's range)");
  }
  payload.side_mm = static_cast<int>(std::lround(side * 1000.0));
  MarkerSpec marker;
  marker.kind = MarkerKind::kGround;
  marker.id = g.String("id", "G" + std::to_string(index));
  try {
    marker.payload = FormatGroundPayload(payload);
  } catch (const InputError& e) {
    g.Fail(g.node(), g.Field("code_id"), "'" + payload.id + "'", e.what());
  }
  if (g.Has("payload")) {
    const std::string given = g.RequiredString("payload");
    if (given != marker.payload) {
      g.Fail(g.Get("payload"), g.Field("payload"), "'" + given + "'",
             "does not match the code's pose, which gives '" + marker.payload + "'");
    }
  }
  marker.side_m = payload.side_mm / 1000.0;
  marker.T_world_marker = GroundMarkerPose(payload);
  marker.qr = ParseQrSpec(g);
  CheckPayloadFits(g, marker.payload, marker.qr);
  g.Finish();
  return marker;
}

MarkerSpec ParseExplicitMarker(YamlMapReader& m, size_t index) {
  MarkerSpec marker;
  char id[16];
  std::snprintf(id, sizeof(id), "M%03zu", index + 1);
  marker.id = m.String("id", id);
  const std::string kind = m.RequiredString("kind");
  if (kind == "ground") {
    marker.kind = MarkerKind::kGround;
  } else if (kind == "inventory") {
    marker.kind = MarkerKind::kInventory;
  } else {
    m.Fail(m.Get("kind"), m.Field("kind"), "'" + kind + "'", "expected ground or inventory");
  }
  marker.payload = m.RequiredString("payload");
  const PayloadParseResult parsed = ParsePayload(marker.payload);
  if (!parsed.payload) m.Fail(m.Get("payload"), m.Field("payload"), "'" + marker.payload + "'", parsed.error);
  if ((parsed.payload->kind == PayloadKind::kGround) != (marker.kind == MarkerKind::kGround)) {
    m.Fail(m.Get("payload"), m.Field("payload"), "'" + marker.payload + "'", "does not match kind " + kind);
  }
  marker.side_m = m.Positive("side_m", 0.2);
  marker.qr = ParseQrSpec(m);
  CheckPayloadFits(m, marker.payload, marker.qr);
  if (m.Has("surveyed_position")) {  // as a resolved scene with a survey error writes it
    if (marker.kind != MarkerKind::kInventory)
      m.Fail(m.Get("surveyed_position"), m.Field("surveyed_position"), "", "only inventory codes have one");
    marker.surveyed_position = m.RequiredVec<3>("surveyed_position");
  }
  marker.T_world_marker = m.Matrix(m.Require("T_world_marker"), m.Field("T_world_marker"));
  marker.bend_deg = m.NonNegative("bend_deg", 0.0);
  if (marker.bend_deg > kMaxBendDeg) {
    m.Fail(m.Get("bend_deg"), m.Field("bend_deg"), YamlNumberText(marker.bend_deg),
           "must lie in [0, " + YamlNumberText(kMaxBendDeg) + "] degrees");
  }
  m.Finish();
  return marker;
}

}  // namespace yardstick::scene_yaml
