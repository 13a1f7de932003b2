/* libFuzzer target for one received message type (FUZZ_TYPE, e.g.
 * motor_command): the input follows the type's fingerprint, which the
 * harness prepends so the fuzzer gets past it. Whatever the bytes, the
 * checked decoder must not crash, leak or over-allocate; a buffer it accepts
 * must re-encode to exactly the same bytes. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "idra_msgs.h"

#define CAT_(a, b) a##b
#define CAT(a, b) CAT_(a, b)
#define TYPE CAT(CAT(idra_, FUZZ_TYPE), _t)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > (1u << 20)) return 0;
  uint8_t *buf = malloc(size + 8);
  if (!buf) return 0;
  int64_t fp = CAT(idra_msg_fingerprint_, FUZZ_TYPE)();
  for (int i = 0; i < 8; i++) buf[i] = (uint8_t)((uint64_t)fp >> (56 - 8 * i));
  memcpy(buf + 8, data, size);
  /* Tight limits so the fuzzer reaches the length checks quickly. */
  idra_msg_limits lim = idra_msg_default_limits();
  lim.max_image_bytes = 1 << 16;
  TYPE msg;
  if (CAT(idra_msg_decode_, FUZZ_TYPE)(buf, size + 8, &lim, &msg) == IDRA_MSG_OK) {
    int n = CAT(TYPE, _encoded_size)(&msg);
    uint8_t *again = malloc((size_t)n);
    if (!again || n != (int)(size + 8) || CAT(TYPE, _encode)(again, 0, n, &msg) != n || memcmp(again, buf, (size_t)n))
      abort();
    free(again);
    CAT(TYPE, _decode_cleanup)(&msg);
  }
  free(buf);
  return 0;
}
