#include "sss/geo/projected_crs.h"

#include <proj.h>

#include <cmath>
#include <stdexcept>

namespace sss::geo {

struct ProjectedToGeodetic::Impl {
  PJ_CONTEXT* context = nullptr;
  PJ* transform = nullptr;  // normalised: (easting, northing) <-> (longitude, latitude)
  ~Impl() {
    if (transform) proj_destroy(transform);
    if (context) proj_context_destroy(context);
  }
};

ProjectedToGeodetic::ProjectedToGeodetic(const std::string& crs) : impl_(std::make_unique<Impl>()) {
  impl_->context = proj_context_create();
  if (!impl_->context) throw std::runtime_error("ProjectedToGeodetic: cannot create a PROJ context");
  PJ* source = proj_create(impl_->context, crs.c_str());
  if (!source) throw std::invalid_argument("'" + crs + "' is not a CRS PROJ knows");
  const PJ_TYPE type = proj_get_type(source);
  proj_destroy(source);
  if (type != PJ_TYPE_PROJECTED_CRS)
    throw std::invalid_argument("'" + crs + "' is not a projected CRS (expected easting/northing in metres)");
  PJ* raw = proj_create_crs_to_crs(impl_->context, crs.c_str(), "EPSG:4326", nullptr);
  if (!raw) throw std::invalid_argument("PROJ cannot convert '" + crs + "' to WGS 84");
  impl_->transform = proj_normalize_for_visualization(impl_->context, raw);
  proj_destroy(raw);
  if (!impl_->transform) throw std::invalid_argument("PROJ cannot normalise the conversion of '" + crs + "'");
}

ProjectedToGeodetic::~ProjectedToGeodetic() = default;

Eigen::Vector2d ProjectedToGeodetic::LatLon(double easting_m, double northing_m) const {
  if (!std::isfinite(easting_m) || !std::isfinite(northing_m))
    throw std::invalid_argument("ProjectedToGeodetic: non-finite easting/northing");
  const PJ_COORD out = proj_trans(impl_->transform, PJ_FWD, proj_coord(easting_m, northing_m, 0.0, 0.0));
  if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y) || out.xy.x == HUGE_VAL)
    throw std::invalid_argument("ProjectedToGeodetic: the point cannot be converted");
  return {out.xy.y, out.xy.x};
}

Eigen::Vector2d ProjectedToGeodetic::EastingNorthing(double latitude_deg, double longitude_deg) const {
  const PJ_COORD out = proj_trans(impl_->transform, PJ_INV, proj_coord(longitude_deg, latitude_deg, 0.0, 0.0));
  if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y) || out.xy.x == HUGE_VAL)
    throw std::invalid_argument("ProjectedToGeodetic: the point cannot be converted");
  return {out.xy.x, out.xy.y};
}

}  // namespace sss::geo
