#include "geotiff_args.h"

#include <fmt/format.h>

#include "commands.h"

namespace sss::app {

void AddGeoTiffOptions(CLI::App& app, io::GeoTiffOptions& options) {
  app.add_option("--tif-min-saving", options.min_deflate_saving,
                 fmt::format("GeoTIFF tiles whose DEFLATE would save less than this fraction (tried on 8 KiB of "
                             "their rows) are stored uncompressed, 0 = compress every tile; default {:g}",
                             io::GeoTiffOptions{}.min_deflate_saving))
      ->check(Fraction());
}

}  // namespace sss::app
