#include "pdrnav/export/gpx_track_exporter.hpp"

#include <tinyxml2.h>

#include "map_text.hpp"
#include "xml_text_element.hpp"
#include "pdrnav/export/utc_time.hpp"
#include "pdrnav/version.hpp"

namespace pdrnav {

namespace {

using detail::map_number;
using detail::text_element;

}  // namespace

std::string GpxTrackExporter::document(const std::vector<GeodeticTrack>& tracks, const std::string& title) const {
  tinyxml2::XMLPrinter x(nullptr, false);
  x.PushDeclaration("xml version=\"1.0\" encoding=\"UTF-8\"");
  x.OpenElement("gpx");
  x.PushAttribute("version", "1.1");
  x.PushAttribute("creator", (std::string("pdrnav ") + kVersion).c_str());
  x.PushAttribute("xmlns", "http://www.topografix.com/GPX/1/1");
  x.PushAttribute("xmlns:xsi", "http://www.w3.org/2001/XMLSchema-instance");
  x.PushAttribute("xsi:schemaLocation", "http://www.topografix.com/GPX/1/1 http://www.topografix.com/GPX/1/1/gpx.xsd");
  x.OpenElement("metadata");
  text_element(x, "name", title);
  x.CloseElement();
  for (const GeodeticTrack& track : tracks) {
    x.OpenElement("trk");
    text_element(x, "name", track.name);
    text_element(x, "desc", std::to_string(track.footfalls.size()) + " footfalls (foot-mounted dead reckoning)");
    x.OpenElement("trkseg");
    for (const GeodeticFootfall& f : track.footfalls) {
      x.OpenElement("trkpt");
      x.PushAttribute("lat", map_number(f.position.lat_deg, 9).c_str());
      x.PushAttribute("lon", map_number(f.position.lon_deg, 9).c_str());
      text_element(x, "ele", map_number(f.position.alt_m, 4));
      text_element(x, "time", format_utc_time(track.utc(f)));
      x.CloseElement();
    }
    x.CloseElement();
    x.CloseElement();
  }
  x.CloseElement();
  return std::string(x.CStr(), x.CStrSize() - 1);
}

}  // namespace pdrnav
