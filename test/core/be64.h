/* Big-endian int64 fields of LCM messages, for the test tools that forge them. */
#ifndef IDRA_TEST_BE64_H
#define IDRA_TEST_BE64_H

#include <stdint.h>

static inline int64_t get_be64(const uint8_t *p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; i++) v = v << 8 | p[i];
  return (int64_t)v;
}

static inline void put_be64(uint8_t *p, int64_t v) {
  uint64_t u = (uint64_t)v;
  for (int i = 7; i >= 0; i--) p[i] = (uint8_t)(u & 0xff), u >>= 8;
}

#endif
