/* CRC-32 (IEEE 802.3 / zlib: reflected polynomial 0xEDB88320, initial and
 * final XOR 0xFFFFFFFF): the check of saved state (idra/persist.h). */
#ifndef IDRA_CRC32_H
#define IDRA_CRC32_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Continues a CRC over data[0..n): start with crc = 0; idra_crc32(0, "123456789", 9) = 0xCBF43926. */
uint32_t idra_crc32(uint32_t crc, const void *data, size_t n);

#ifdef __cplusplus
}
#endif
#endif
