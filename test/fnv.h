/* FNV-1a over the four bytes of 32-bit values, low byte first: the hash of
 * every pinned checksum (test/checksums.c, test/agent_replay.c), the same
 * on every platform. */
#ifndef IDRA_TEST_FNV_H
#define IDRA_TEST_FNV_H

#include <stdint.h>

#define FNV_INIT 2166136261u

static inline uint32_t fnv(uint32_t h, int32_t v) {
  uint32_t u = (uint32_t)v;
  for (int i = 0; i < 4; i++) {
    h ^= (u >> (8 * i)) & 0xffu;
    h *= 16777619u;
  }
  return h;
}

#endif
