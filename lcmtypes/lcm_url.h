/* LCM URL validation. lcm_create() only warns about unknown or misspelt
 * options (`?tll=1` still creates a multicast socket), so every IDRA program
 * checks its --lcm-url here first. Accepted:
 *   udpm://A.B.C.D[:PORT][?ttl=N&recv_buf_size=BYTES]  A.B.C.D a multicast
 *       address (224..239), PORT 1..65535, ttl 0..255; ttl > 0 (packets that
 *       may leave this host) only when allow_network is true;
 *   memq://                                   in-process;
 *   file://PATH[?mode=r|w|a&speed=X&start_timestamp=T]   an LCM log.
 * Anything else (tcpq, unknown options, repeated options, bad numbers) is an
 * error with a one-line reason. */
#ifndef IDRA_LCM_URL_H
#define IDRA_LCM_URL_H

#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The default URL: multicast on this host only. */
#define IDRA_LCM_DEFAULT_URL "udpm://239.255.76.67:7667?ttl=0"

/* Returns 0 if url is acceptable; otherwise -1 and a reason in err
 * (err_size bytes, always NUL-terminated when err_size > 0). */
int idra_lcm_url_check(const char *url, bool allow_network, char *err, size_t err_size);

#ifdef __cplusplus
}
#endif
#endif
