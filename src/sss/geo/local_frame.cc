#include "sss/geo/local_frame.h"

#include <fmt/format.h>
#include <proj.h>

#include <cmath>
#include <stdexcept>
#include <utility>

namespace sss::geo {
namespace {

struct ContextDeleter {
  void operator()(PJ_CONTEXT* context) const { proj_context_destroy(context); }
};
struct PjDeleter {
  void operator()(PJ* pj) const { proj_destroy(pj); }
};
using ContextPtr = std::unique_ptr<PJ_CONTEXT, ContextDeleter>;
using PjPtr = std::unique_ptr<PJ, PjDeleter>;

bool ValidLatLon(double latitude_deg, double longitude_deg) {
  return std::isfinite(latitude_deg) && std::isfinite(longitude_deg) &&
         std::abs(latitude_deg) <= 90.0 && std::abs(longitude_deg) <= 180.0;
}

std::string ProjError(PJ_CONTEXT* context, PJ* pj) {
  const int code = pj != nullptr ? proj_errno(pj) : proj_context_errno(context);
  const char* text = proj_context_errno_string(context, code);
  return text != nullptr ? text : "unknown PROJ error";
}

// The tmerc parameters shared by the operation and the CRS; fmt's "{}" writes the shortest text
// that parses back to the same double.
std::string TmercParameters(const GeodeticOrigin& origin) {
  return fmt::format("+proj=tmerc +lat_0={} +lon_0={} +k=1 +x_0=0 +y_0=0", origin.latitude_deg,
                     origin.longitude_deg);
}

}  // namespace

// Member order matters: the PJ objects must be destroyed before their context.
struct LocalFrame::Impl {
  GeodeticOrigin origin;
  std::string proj_string;
  ContextPtr context;
  PjPtr geodetic_to_map;  // (lon deg, lat deg, h) <-> (easting, northing, h)
  PjPtr crs;
};

LocalFrame::LocalFrame(const GeodeticOrigin& origin) : impl_(std::make_unique<Impl>()) {
  if (!ValidLatLon(origin.latitude_deg, origin.longitude_deg) || !std::isfinite(origin.height_m)) {
    throw std::invalid_argument(fmt::format(
        "LocalFrame: origin must have latitude in [-90, 90], longitude in [-180, 180] and a finite "
        "height; got {}, {}, {}",
        origin.latitude_deg, origin.longitude_deg, origin.height_m));
  }
  impl_->origin = origin;
  impl_->proj_string = TmercParameters(origin) + " +ellps=WGS84";
  impl_->context.reset(proj_context_create());
  if (impl_->context == nullptr) throw std::runtime_error("LocalFrame: cannot create PROJ context");
  PJ_CONTEXT* context = impl_->context.get();
  // proj_trans of a bare "+proj=tmerc" operation takes radians; the pipeline takes degrees so
  // no conversion happens outside PROJ.
  const std::string pipeline =
      "+proj=pipeline +step +proj=unitconvert +xy_in=deg +xy_out=rad +step " + impl_->proj_string;
  impl_->geodetic_to_map.reset(proj_create(context, pipeline.c_str()));
  if (impl_->geodetic_to_map == nullptr) {
    throw std::runtime_error("LocalFrame: PROJ rejected '" + pipeline +
                             "': " + ProjError(context, nullptr));
  }
  // The CRS uses the WGS 84 datum (same ellipsoid, so the same coordinates) so that GIS tools
  // can relate rasters to other WGS 84 based CRSs without a ballpark transformation.
  const std::string crs_definition =
      TmercParameters(origin) + " +datum=WGS84 +units=m +no_defs +type=crs";
  impl_->crs.reset(proj_create(context, crs_definition.c_str()));
  if (impl_->crs == nullptr) {
    throw std::runtime_error("LocalFrame: PROJ rejected '" + crs_definition +
                             "': " + ProjError(context, nullptr));
  }
}

LocalFrame::~LocalFrame() = default;
LocalFrame::LocalFrame(LocalFrame&& other) noexcept = default;
LocalFrame& LocalFrame::operator=(LocalFrame&& other) noexcept = default;

const GeodeticOrigin& LocalFrame::origin() const { return impl_->origin; }

Eigen::Vector3d LocalFrame::ToWorld(double latitude_deg, double longitude_deg,
                                    double height_m) const {
  if (!ValidLatLon(latitude_deg, longitude_deg) || !std::isfinite(height_m)) {
    throw std::invalid_argument(
        fmt::format("LocalFrame::ToWorld: expected latitude in [-90, 90], longitude in "
                    "[-180, 180] and a finite height; got {}, {}, {}",
                    latitude_deg, longitude_deg, height_m));
  }
  PJ* op = impl_->geodetic_to_map.get();
  proj_errno_reset(op);
  const PJ_COORD map =
      proj_trans(op, PJ_FWD, proj_coord(longitude_deg, latitude_deg, height_m, 0.0));
  if (!std::isfinite(map.xyz.x) || !std::isfinite(map.xyz.y) || map.xyz.x == HUGE_VAL) {
    throw std::runtime_error(fmt::format("LocalFrame::ToWorld: PROJ cannot project {}, {}: {}",
                                         latitude_deg, longitude_deg,
                                         ProjError(impl_->context.get(), op)));
  }
  return {map.xyz.y, map.xyz.x, impl_->origin.height_m - height_m};
}

GeodeticOrigin LocalFrame::ToGeodetic(const Eigen::Vector3d& world_m) const {
  if (!world_m.allFinite()) {
    throw std::invalid_argument("LocalFrame::ToGeodetic: expected a finite world position");
  }
  PJ* op = impl_->geodetic_to_map.get();
  proj_errno_reset(op);
  const double height_m = impl_->origin.height_m - world_m.z();
  const PJ_COORD geodetic =
      proj_trans(op, PJ_INV, proj_coord(world_m.y(), world_m.x(), height_m, 0.0));
  if (!std::isfinite(geodetic.lpz.lam) || !std::isfinite(geodetic.lpz.phi) ||
      geodetic.lpz.lam == HUGE_VAL) {
    throw std::runtime_error(fmt::format("LocalFrame::ToGeodetic: PROJ cannot invert ({}, {}): {}",
                                         world_m.x(), world_m.y(),
                                         ProjError(impl_->context.get(), op)));
  }
  // After unitconvert's inverse the pipeline returns degrees in (x = lon, y = lat).
  GeodeticOrigin result;
  result.longitude_deg = geodetic.xyz.x;
  result.latitude_deg = geodetic.xyz.y;
  result.height_m = geodetic.xyz.z;
  return result;
}

std::string LocalFrame::CrsWkt() const {
  const char* wkt = proj_as_wkt(impl_->context.get(), impl_->crs.get(), PJ_WKT2_2019, nullptr);
  if (wkt == nullptr) throw std::runtime_error("LocalFrame::CrsWkt: PROJ cannot export WKT2");
  return wkt;
}

std::string LocalFrame::ProjString() const { return impl_->proj_string; }

int UtmEpsg(double latitude_deg, double longitude_deg) {
  if (!ValidLatLon(latitude_deg, longitude_deg)) {
    throw std::invalid_argument(fmt::format(
        "UtmEpsg: expected latitude in [-90, 90] and longitude in [-180, 180]; got {}, {}",
        latitude_deg, longitude_deg));
  }
  int zone = static_cast<int>(std::floor((longitude_deg + 180.0) / 6.0)) + 1;
  if (zone > 60) zone = 60;
  if (latitude_deg >= 56.0 && latitude_deg < 64.0 && longitude_deg >= 3.0 && longitude_deg < 12.0) {
    zone = 32;
  }
  if (latitude_deg >= 72.0 && latitude_deg < 84.0 && longitude_deg >= 0.0 && longitude_deg < 42.0) {
    zone = longitude_deg < 9.0 ? 31 : longitude_deg < 21.0 ? 33 : longitude_deg < 33.0 ? 35 : 37;
  }
  return (latitude_deg >= 0.0 ? 32600 : 32700) + zone;
}

}  // namespace sss::geo
