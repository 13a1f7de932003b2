/* libFuzzer target of the saved-state loader (idra/persist.h), built with
 * IDRA_PERSIST_NO_CRC so random bytes get past the CRC to the structural
 * checks. Whatever the bytes, idra_persist_peek and idra_net_load_blob must
 * not read or write out of bounds, and peek must accept every blob the
 * loader accepts; a blob it accepts must leave a network that steps and
 * saves back to a blob the loader accepts again. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "idra/persist.h"
#include "persist_fuzz_net.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static _Alignas(16) uint8_t arena_buf[1 << 20];
static uint8_t again[1 << 20];
static idra_s input[FZ_DIM];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > (1u << 20)) return 0;
  /* a copy of exactly size bytes, so ASan sees any read past the end */
  uint8_t *buf = malloc(size ? size : 1);
  if (!buf) return 0;
  memcpy(buf, data, size);
  idra_net_module_desc m[2];
  idra_net_desc d;
  fz_desc(m, &d);
  idra_net net;
  idra_arena a;
  if (idra_arena_init(&a, arena_buf, sizeof arena_buf) != IDRA_OK ||
      idra_net_init(&net, &d, IDRA_IM_STORAGE_RUN, &a, NULL) != IDRA_OK)
    abort();
  /* peek reads header and origin of any bytes; it accepts what the loader's reader accepts */
  idra_persist_info info;
  int peeked = idra_persist_peek(buf, size, &info);
  if ((peeked == IDRA_OK) != (info.fault == IDRA_PERSIST_FAULT_NONE) || !idra_persist_fault_name(info.fault)) abort();
  if (info.has_origin && !info.has_header) abort();
  if (idra_net_load_blob(&net, buf, size) == IDRA_OK) {
    if (peeked != IDRA_OK) abort();
    for (uint32_t j = 0; j < FZ_DIM; j++) input[j] = idra_from_double((j % 7) / 7.0);
    idra_filter_view v[IDRA_FILTER_KIND_COUNT] = {{0}};
    v[IDRA_FILTER_LOGPOLAR_GRAY] = (idra_filter_view){input, FZ_DIM};
    for (int t = 0; t < 3; t++)
      if (idra_net_step(&net, v, idra_from_double(t == 1 ? 0.9 : 0.0)) != IDRA_OK) abort();
    size_t len;
    if (idra_net_save_blob(&net, again, sizeof again, &len) != IDRA_OK) abort();
    if (idra_net_load_blob(&net, again, len) != IDRA_OK) abort();
  }
  free(buf);
  return 0;
}
