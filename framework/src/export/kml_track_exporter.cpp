#include "pdrnav/export/kml_track_exporter.hpp"

#include <tinyxml2.h>

#include "map_text.hpp"
#include "xml_text_element.hpp"
#include "pdrnav/export/utc_time.hpp"

namespace pdrnav {

namespace {

using detail::map_number;
using detail::text_element;

// "lon,lat,alt" (KML's coordinates tuple) or "lon lat alt" (gx:coord).
std::string coordinates(const geo::GeodeticPoint& p, char separator) {
  return map_number(p.lon_deg, 9) + separator + map_number(p.lat_deg, 9) + separator + map_number(p.alt_m, 4);
}

void point_placemark(tinyxml2::XMLPrinter& x, const std::string& name, const std::string& style,
                     const GeodeticTrack& track, const GeodeticFootfall& f) {
  x.OpenElement("Placemark");
  text_element(x, "name", name);
  text_element(x, "description", "t = " + map_number(f.t, 3) + " s, " + format_utc_time(track.utc(f)));
  text_element(x, "styleUrl", "#" + style);
  x.OpenElement("Point");
  text_element(x, "altitudeMode", "clampToGround");
  text_element(x, "coordinates", coordinates(f.position, ','));
  x.CloseElement();
  x.CloseElement();
}

}  // namespace

std::string KmlTrackExporter::document(const std::vector<GeodeticTrack>& tracks, const std::string& title) const {
  tinyxml2::XMLPrinter x(nullptr, false);
  x.PushDeclaration("xml version=\"1.0\" encoding=\"UTF-8\"");
  x.OpenElement("kml");
  x.PushAttribute("xmlns", "http://www.opengis.net/kml/2.2");
  x.PushAttribute("xmlns:gx", "http://www.google.com/kml/ext/2.2");
  x.OpenElement("Document");
  text_element(x, "name", title);
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    x.OpenElement("Style");
    x.PushAttribute("id", ("track-" + std::to_string(i + 1)).c_str());
    x.OpenElement("IconStyle");
    text_element(x, "color", tracks[i].color.kml());
    x.CloseElement();
    x.OpenElement("LineStyle");
    text_element(x, "color", tracks[i].color.kml());
    text_element(x, "width", "4");
    x.CloseElement();
    x.CloseElement();
  }
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const GeodeticTrack& track = tracks[i];
    const std::string style = "track-" + std::to_string(i + 1);
    const GeodeticFootfall& first = track.footfalls.front();
    const GeodeticFootfall& last = track.footfalls.back();
    x.OpenElement("Placemark");
    text_element(x, "name", track.name);
    text_element(x, "description", std::to_string(track.footfalls.size()) + " footfalls, " +
                                       format_utc_time(track.utc(first)) + " to " + format_utc_time(track.utc(last)));
    text_element(x, "styleUrl", "#" + style);
    x.OpenElement("gx:Track");
    text_element(x, "altitudeMode", "clampToGround");
    for (const GeodeticFootfall& f : track.footfalls) text_element(x, "when", format_utc_time(track.utc(f)));
    for (const GeodeticFootfall& f : track.footfalls) text_element(x, "gx:coord", coordinates(f.position, ' '));
    x.CloseElement();
    x.CloseElement();
    point_placemark(x, track.name + " start", style, track, first);
    point_placemark(x, track.name + " end", style, track, last);
  }
  x.CloseElement();
  x.CloseElement();
  return std::string(x.CStr(), x.CStrSize() - 1);
}

}  // namespace pdrnav
