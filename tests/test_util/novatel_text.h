// Test helper: a NovAtel ASCII record with its CRC-32 (reflected 0xEDB88320,
// init 0), written out independently of the reader's own CRC.
#ifndef BRIDGENAV_TESTS_TEST_UTIL_NOVATEL_TEXT_H_
#define BRIDGENAV_TESTS_TEST_UTIL_NOVATEL_TEXT_H_

#include <cstdint>
#include <cstdio>
#include <string>

namespace bridgenav::testing {

// sync + content + "*crc\r\n", the CRC over `content` (sync "#" or "%").
inline std::string NovatelWithCrc(const std::string& sync, const std::string& content) {
  uint32_t crc = 0;
  for (unsigned char c : content) {
    uint32_t v = (crc ^ c) & 0xFFu;
    for (int j = 0; j < 8; ++j) v = (v & 1u) ? (v >> 1) ^ 0xEDB88320u : v >> 1;
    crc = ((crc >> 8) & 0x00FFFFFFu) ^ v;
  }
  char buf[16];
  std::snprintf(buf, sizeof(buf), "*%08x", crc);
  return sync + content + buf + "\r\n";
}

}  // namespace bridgenav::testing

#endif  // BRIDGENAV_TESTS_TEST_UTIL_NOVATEL_TEXT_H_
