/* Status codes of libidra: every fallible function returns one of these. */
#ifndef IDRA_STATUS_H
#define IDRA_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/* Results the caller must look at. */
#if defined(__GNUC__) || defined(__clang__)
#define IDRA_MUST_CHECK __attribute__((warn_unused_result))
#else
#define IDRA_MUST_CHECK
#endif

/* Zero is success, every failure a named negative code. The library never
 * prints and never aborts: these codes are its only way to say no. */
typedef enum idra_status {
  IDRA_OK = 0,
  IDRA_EINVAL = -1,    /* an argument is out of its documented domain */
  IDRA_ENOMEM = -2,    /* the caller's arena or buffer is too small */
  IDRA_ENOCONV = -3,   /* an iteration did not converge (result still usable) */
  IDRA_ECORRUPT = -4,  /* serialised data failed a check (CRC, bounds, magic) */
  IDRA_ERANGE = -5,    /* a value is outside what the operation can represent */
  IDRA_ESTATE = -6,    /* called in the wrong mode or before initialisation */
  IDRA_EMISMATCH = -7, /* data built for another shape or scalar kind */
} idra_status;

/* Lowest code in use, so callers and tests can iterate over all of them. */
#define IDRA_STATUS_MIN IDRA_EMISMATCH

/* A static, human-readable name for a status code ("unknown status" otherwise). */
const char *idra_strerror(int status);

#ifdef __cplusplus
}
#endif
#endif
