#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "pdrnav/common/json_writer.hpp"

using pdrnav::JsonWriter;

TEST(JsonWriter, EscapesStrings) {
  EXPECT_EQ(JsonWriter::quote("plain"), "\"plain\"");
  EXPECT_EQ(JsonWriter::quote("a\"b\\c/d"), "\"a\\\"b\\\\c/d\"");
  EXPECT_EQ(JsonWriter::quote("\n\r\t\b\f"), "\"\\n\\r\\t\\b\\f\"");
  EXPECT_EQ(JsonWriter::quote(std::string_view("\x01\x1f\x7f", 3)), "\"\\u0001\\u001f\\u007f\"");
  EXPECT_EQ(JsonWriter::quote(std::string_view("nul\0in", 6)), "\"nul\\u0000in\"");
  // UTF-8 passes through unchanged.
  EXPECT_EQ(JsonWriter::quote("h\xC3\xA9llo \xE2\x86\x92"), "\"h\xC3\xA9llo \xE2\x86\x92\"");
}

TEST(JsonWriter, KeysAreEscapedToo) {
  JsonWriter w;
  w.begin_object().field("we\"ird\n", 1).end_object();
  EXPECT_EQ(w.str(), "{\"we\\\"ird\\n\":1}");
}

TEST(JsonWriter, Numbers) {
  JsonWriter w;
  w.begin_array()
      .value(0.1)
      .value(47.855)
      .value(-2.5)
      .value(1e300)
      .value(1e-7)
      .value(0.0)
      .value(42)
      .value(-7)
      .value(std::numeric_limits<std::uint64_t>::max())
      .value(std::size_t{34})
      .value(std::numeric_limits<double>::quiet_NaN())
      .value(std::numeric_limits<double>::infinity())
      .value(-std::numeric_limits<double>::infinity())
      .fixed(3.14159, 2)
      .fixed(2.0, 0)
      .fixed(std::nan(""), 3)
      .end_array();
  EXPECT_EQ(w.str(),
            "[0.1,47.855,-2.5,1e+300,1e-07,0,42,-7,18446744073709551615,34,null,null,null,3.14,2,"
            "null]");
}

TEST(JsonWriter, DoublesRoundTrip) {
  const double v = 0.1 + 0.2;  // 0.30000000000000004: shortest form must keep every bit
  JsonWriter w;
  w.value(v);
  EXPECT_EQ(std::stod(w.str()), v);
}

TEST(JsonWriter, NestedStructures) {
  JsonWriter w;
  w.begin_object()
      .field("mode", "gcp")
      .field("ok", true)
      .field("bad", false)
      .key("none")
      .null()
      .key("list")
      .begin_array()
      .value(1)
      .begin_object()
      .field("a", "b")
      .end_object()
      .begin_array()
      .end_array()
      .end_array()
      .key("empty")
      .begin_object()
      .end_object()
      .field("s", std::string("str"))
      .end_object();
  EXPECT_EQ(w.str(),
            "{\"mode\":\"gcp\",\"ok\":true,\"bad\":false,\"none\":null,"
            "\"list\":[1,{\"a\":\"b\"},[]],\"empty\":{},\"s\":\"str\"}");
}

TEST(JsonWriter, TopLevelScalar) {
  JsonWriter w;
  w.value("x");
  EXPECT_EQ(w.str(), "\"x\"");
}

TEST(JsonWriter, MisuseIsALogicError) {
  {
    JsonWriter w;
    w.begin_object();
    EXPECT_THROW(w.value(1), std::logic_error);  // no key
  }
  {
    JsonWriter w;
    w.begin_array();
    EXPECT_THROW(w.key("k"), std::logic_error);
    EXPECT_THROW(w.end_object(), std::logic_error);
    EXPECT_THROW(w.str(), std::logic_error);  // unfinished
  }
  {
    JsonWriter w;
    w.begin_object().key("k");
    EXPECT_THROW(w.end_object(), std::logic_error);  // dangling key
    EXPECT_THROW(w.key("again"), std::logic_error);
  }
  {
    JsonWriter w;
    EXPECT_THROW(w.str(), std::logic_error);  // empty
    w.value(1);
    EXPECT_THROW(w.value(2), std::logic_error);  // second top-level value
  }
}
