#pragma once
// Private to the export layer: <name>text</name> through tinyxml2, which escapes it; the text
// is made a valid XML character sequence first (map_text.hpp).
#include <tinyxml2.h>

#include <string>

#include "map_text.hpp"

namespace pdrnav::detail {

inline void text_element(tinyxml2::XMLPrinter& x, const char* name, const std::string& text) {
  x.OpenElement(name);
  x.PushText(map_text(text).c_str());
  x.CloseElement();
}

}  // namespace pdrnav::detail
