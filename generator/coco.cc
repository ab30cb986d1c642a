#include "generator/coco.h"

#include <algorithm>

#include "core/qr_symbol.h"

namespace yardstick {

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
    for (const CodeAnnotation& code : image.codes) {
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
                         {"version", kQrVersion},
                         {"ec_level", "H"},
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

}  // namespace yardstick
