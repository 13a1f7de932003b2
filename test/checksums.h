/* Checksums that pin the fixed-point results of the core: the same values on
 * every platform are the proof of bit-exactness (test/bitexact.c). */
#ifndef IDRA_TEST_CHECKSUMS_H
#define IDRA_TEST_CHECKSUMS_H

#include <stdint.h>

typedef struct checksum_entry {
  const char *name;
  uint32_t value;
} checksum_entry;

/* Fills out[0..max) with named checksums; returns how many were written. */
int compute_checksums(checksum_entry *out, int max);

#endif
