// Test helper: an NMEA 0183 sentence with its checksum.
#ifndef BRIDGENAV_TESTS_TEST_UTIL_NMEA_TEXT_H_
#define BRIDGENAV_TESTS_TEST_UTIL_NMEA_TEXT_H_

#include <cstdio>
#include <string>

namespace bridgenav::testing {

// "$body*HH\r\n" with the NMEA checksum (XOR of the characters after '$').
inline std::string Nmea(const std::string& body) {
  unsigned char x = 0;
  for (char c : body) x ^= static_cast<unsigned char>(c);
  char buf[8];
  std::snprintf(buf, sizeof(buf), "*%02X", x);
  return "$" + body + buf + "\r\n";
}

}  // namespace bridgenav::testing

#endif  // BRIDGENAV_TESTS_TEST_UTIL_NMEA_TEXT_H_
