#include "core/coco.h"

#include <algorithm>
#include <optional>
#include <unordered_map>

#include "core/error.h"
#include "core/geometry.h"
#include "core/json_fields.h"
#include "core/qr_symbol.h"

namespace yardstick {
namespace {

int PixelSizeField(const Json& object, const char* key, const std::string& prefix) {
  const int64_t value = IntegerField(object, key, prefix);
  if (value < 1 || value > 1 << 20) ThrowWrongValue(prefix + key, value, "1 to " + std::to_string(1 << 20) + " pixels");
  return static_cast<int>(value);
}

}  // namespace

Json MakeCocoAnnotations(const std::vector<CocoImage>& images, const std::string& description) {
  Json coco;
  coco["info"] = {{"description", description}, {"version", "1.0"}};
  coco["licenses"] = Json::array();
  Json image_list = Json::array();
  Json annotation_list = Json::array();
  int annotation_id = 1;
  for (size_t i = 0; i < images.size(); ++i) {
    const CocoImage& image = images[i];
    const int image_id = static_cast<int>(i) + 1;
    image_list.push_back(
        {{"id", image_id}, {"file_name", image.file_name}, {"width", image.width}, {"height", image.height}});
    for (const CocoCode& code : image.codes) {
      Json polygon = Json::array();
      Json corners = Json::array();
      double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
      for (const auto& p : code.corners) {
        polygon.push_back(p.x);
        polygon.push_back(p.y);
        corners.push_back({p.x, p.y});
        x0 = std::min(x0, p.x);
        y0 = std::min(y0, p.y);
        x1 = std::max(x1, p.x);
        y1 = std::max(y1, p.y);
      }
      Json annotation = {{"id", annotation_id++},
                         {"image_id", image_id},
                         {"category_id", 1},
                         {"segmentation", Json::array({polygon})},
                         {"area", PolygonArea(code.corners)},
                         {"bbox", {x0, y0, x1 - x0, y1 - y0}},
                         {"iscrowd", 0},
                         {"payload", code.payload},
                         {"version", code.spec.version},
                         {"ec_level", QrEcLevelName(code.spec.ec_level)},
                         {"corners", corners}};
      if (code.occluded) annotation["occluded"] = true;
      annotation_list.push_back(std::move(annotation));
    }
  }
  coco["images"] = std::move(image_list);
  coco["annotations"] = std::move(annotation_list);
  coco["categories"] = Json::array({{{"id", 1}, {"name", "qr_code"}, {"supercategory", "marker"}}});
  return coco;
}

std::vector<CocoImage> CocoImagesFromJson(const Json& coco, const std::string& file) {
  const std::string top = "'" + file + "': ";
  const Json& images = RequireField(coco, "images", top);
  const Json& annotations = RequireField(coco, "annotations", top);
  if (!images.is_array()) ThrowWrongValue(top + "images", images, "a list");
  if (!annotations.is_array()) ThrowWrongValue(top + "annotations", annotations, "a list");
  std::vector<CocoImage> result;
  std::unordered_map<int64_t, size_t> by_id;
  for (size_t i = 0; i < images.size(); ++i) {
    const std::string prefix = top + "images[" + std::to_string(i) + "].";
    const int64_t id = IntegerField(images[i], "id", prefix);
    if (!by_id.emplace(id, result.size()).second) ThrowWrongValue(prefix + "id", id, "an id no other image has");
    CocoImage image;
    image.file_name = StringField(images[i], "file_name", prefix);
    image.width = PixelSizeField(images[i], "width", prefix);
    image.height = PixelSizeField(images[i], "height", prefix);
    result.push_back(std::move(image));
  }
  for (size_t a = 0; a < annotations.size(); ++a) {
    const Json& annotation = annotations[a];
    const std::string prefix = top + "annotations[" + std::to_string(a) + "].";
    const int64_t image_id = IntegerField(annotation, "image_id", prefix);
    const auto it = by_id.find(image_id);
    if (it == by_id.end()) ThrowWrongValue(prefix + "image_id", image_id, "the id of an image in 'images'");
    CocoCode code;
    code.payload = StringField(annotation, "payload", prefix);
    const std::array<Eigen::Vector2d, 4> corners = PointsField<2>(annotation, "corners", prefix);
    for (size_t k = 0; k < 4; ++k) code.corners[k] = cv::Point2d(corners[k].x(), corners[k].y());
    // Files from before the version was drawn per code hold 3 and "H" here; older ones nothing.
    if (annotation.contains("version"))
      code.spec.version = static_cast<int>(IntegerField(annotation, "version", prefix));
    if (code.spec.version < kQrMinVersion || code.spec.version > kQrMaxVersion)
      ThrowWrongValue(prefix + "version", code.spec.version, "a QR version in 1-40");
    if (annotation.contains("ec_level")) {
      const std::string level = StringField(annotation, "ec_level", prefix);
      const std::optional<QrEcLevel> parsed = ParseQrEcLevel(level);
      if (!parsed || level.size() != 1 || level[0] != QrEcLevelName(*parsed)[0])
        ThrowWrongValue(prefix + "ec_level", level, "one of L, M, Q, H");
      code.spec.ec_level = *parsed;
    }
    if (annotation.contains("occluded")) code.occluded = BoolField(annotation, "occluded", prefix);
    result[it->second].codes.push_back(std::move(code));
  }
  return result;
}

std::vector<CocoImage> ReadCocoAnnotations(const std::filesystem::path& path) {
  return CocoImagesFromJson(ReadJsonFile(path, InputKind::kCocoJson), path.string());
}

}  // namespace yardstick
